"""The paper's wheel drive as a model user code can step: a geared DC motor on a
PWM H-bridge, the magnetic encoder, and the PI speed loop (Section 5 of the
paper).

Motor (per wheel, at the wheel shaft, gear 43:1 included): with duty u (0-95 %)
of the battery voltage V, the torque is T = T_s (u V / V_n - w / w_0) - T_c sgn w,
T_s the stall torque and w_0 the free speed at the nominal V_n = 12 V, T_c the
Coulomb friction of the gearbox.  The wheel carries J, its share of the robot's
mass at the rim, m r^2 / 3.  At a steady speed T = 0, so w = w_0 (u V / V_n - T_c / T_s);
the three open-loop speeds of the paper (62/40/25 % -> 45/30/15 rpm) fix
w_0 and T_c / T_s by least squares, and its 80 % rise in 0.1 s fixes the
mechanical time constant J w_0 / T_s, hence T_s.

Traction: the floor takes at most mu N r at the rim (N the wheel's share of the
weight); more torque spins the wheel, which the model reports.

Encoder: 3 pulses per motor turn, 129 per wheel turn; the speed is estimated
from the time between the last two pulses, as the paper's 16-bit timer does.

PI: the error in wheel rpm, e, gives c = KP e + KI * integral of e dt (t in
seconds: KI 1.50 per second, the reading under which the paper's closed loop
reaches 80 % in "more than 1 s"), and the duty is 1.42 %/rpm * c, held in
0-95 %.  The loop runs every `period` s (10 ms here; the paper does not say).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GEAR = 43.0
PULSES_PER_MOTOR_TURN = 3
V_NOMINAL = 12.0
V_FULL = 13.8
MAX_DUTY = 95.0  # %
KP, KI = 0.01, 1.50
PWM_PER_RPM = 1.42  # %/rpm
PAPER_OPEN_LOOP = ((62.0, 45.0), (40.0, 30.0), (25.0, 15.0))  # (duty %, wheel rpm), the paper's Fig. 18
PAPER_RISE_S = 0.1  # open loop: 80 % of the speed in 0.1 s
RPM = 2 * math.pi / 60


@dataclass(frozen=True)
class Drive:
    """One wheel's motor and gearbox, seen at the wheel shaft (SI units)."""

    free_speed: float  # rad/s at the wheel, 100 % duty of V_NOMINAL, no load
    stall_torque: float  # N m at the wheel, 100 % of V_NOMINAL
    friction_torque: float  # N m, the gearbox's Coulomb friction
    inertia: float  # kg m^2 the wheel carries (its share of the robot at the rim)
    traction_torque: float  # N m the floor takes before the wheel spins

    def torque(self, duty: float, speed: float, volts: float = V_NOMINAL) -> float:
        """Wheel-shaft torque at a duty (%) and speed (rad/s)."""
        drive = self.stall_torque * (duty / 100 * volts / V_NOMINAL - speed / self.free_speed)
        return drive - math.copysign(self.friction_torque, speed) if abs(speed) > 1e-9 else \
            math.copysign(max(abs(drive) - self.friction_torque, 0.0), drive)

    def steady_rpm(self, duty: float, volts: float = V_NOMINAL) -> float:
        w = self.free_speed * (duty / 100 * volts / V_NOMINAL - self.friction_torque / self.stall_torque)
        return max(w, 0.0) / RPM

    @property
    def time_constant(self) -> float:
        return self.inertia * self.free_speed / self.stall_torque


def fitted_drive(robot_mass: float = 35.0, wheel_radius: float = 0.150, friction: float = 1.0) -> Drive:
    """The drive whose steady speeds fit the paper's open-loop run and whose rise
    (80 % in 0.1 s, a first-order response: t80 = ln 5 tau) fits its Fig. 18."""
    duty = np.array([d for d, _ in PAPER_OPEN_LOOP]) / 100
    rpm = np.array([w for _, w in PAPER_OPEN_LOOP])
    # w = w0 u - w0 (Tc / Ts): a line in u
    slope, intercept = np.polyfit(duty, rpm * RPM, 1)
    w0 = float(slope)
    friction_ratio = float(-intercept / slope)
    inertia = robot_mass / 3 * wheel_radius**2
    tau = PAPER_RISE_S / math.log(5)
    stall = inertia * w0 / tau
    traction = friction * robot_mass / 3 * 9.81 * wheel_radius
    return Drive(free_speed=w0, stall_torque=stall, friction_torque=friction_ratio * stall, inertia=inertia,
                 traction_torque=traction)


@dataclass
class Encoder:
    """3 pulses per motor turn; speed from the time between the last two pulses."""

    pulses_per_wheel_turn: int = PULSES_PER_MOTOR_TURN * int(GEAR)
    angle: float = 0.0  # wheel angle, rad
    last: float | None = None  # time of the last pulse
    speed: float = 0.0  # the last estimate, rad/s at the wheel

    def update(self, angle: float, t: float) -> float:
        step = 2 * math.pi / self.pulses_per_wheel_turn
        before, now = math.floor(self.angle / step), math.floor(angle / step)
        if now != before:
            if self.last is not None and t > self.last:
                self.speed = step * (now - before) / (t - self.last)
            self.last = t
        self.angle = angle
        return self.speed


@dataclass
class PI:
    """The paper's PI on wheel rpm, its output turned into duty by 1.42 %/rpm."""

    kp: float = KP
    ki: float = KI
    integral: float = 0.0

    def duty(self, target_rpm: float, measured_rpm: float, dt: float) -> float:
        e = target_rpm - measured_rpm
        self.integral += e * dt
        return min(max(PWM_PER_RPM * (self.kp * e + self.ki * self.integral), 0.0), MAX_DUTY)


@dataclass(frozen=True)
class Run:
    t: np.ndarray  # s
    rpm: np.ndarray  # true wheel speed
    measured_rpm: np.ndarray  # the encoder's estimate
    duty: np.ndarray  # %
    spun: bool  # the drive asked more of the floor than it takes


def step_response(drive: Drive, duty: float | None = None, target_rpm: float | None = None,
                  seconds: float = 4.0, period: float = 0.01, substeps: int = 20) -> Run:
    """A wheel from rest: open loop at a fixed duty, or closed loop on a target speed."""
    pi, enc = PI(), Encoder()
    dt = period / substeps
    w = a = 0.0
    u = duty if duty is not None else 0.0
    spun = False
    ts, ws, ms, us = [], [], [], []
    for k in range(int(round(seconds / period))):
        t = k * period
        measured = enc.speed / RPM
        if target_rpm is not None:
            u = pi.duty(target_rpm, measured, period)
        for _ in range(substeps):
            torque = drive.torque(u, w)
            if abs(torque) > drive.traction_torque:
                spun = True
            w += dt * torque / drive.inertia
            a += dt * w
            enc.update(a, t)
            t += dt
        ts.append(t)
        ws.append(w / RPM)
        ms.append(enc.speed / RPM)
        us.append(u)
    return Run(np.array(ts), np.array(ws), np.array(ms), np.array(us), spun)


def rise_time(run: Run, fraction: float = 0.8) -> float:
    """When the true speed first reaches `fraction` of its final value."""
    final = float(np.mean(run.rpm[-max(1, len(run.rpm) // 10):]))
    return float(run.t[np.argmax(run.rpm >= fraction * final)])
