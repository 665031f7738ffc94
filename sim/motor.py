"""The paper's wheel drive as a model user code can step: a geared DC motor on a
PWM H-bridge, the magnetic encoder, and the PI speed loop (Section 5 of the
paper).

Motor (per wheel, at the wheel shaft, gear 43:1 included): with duty u
(-95..95 %, the H-bridge's sign the direction) of the battery voltage V, the
torque is T = T_s (u V / V_n - w / w_0) - T_c sgn w, T_s the stall torque and
w_0 the free speed at the nominal V_n = 12 V, T_c the Coulomb friction of the
gearbox.  At a steady speed T = 0, so w = w_0 (u V / V_n - T_c / T_s): the
three open-loop speeds of the paper (62/40/25 % -> 45/30/15 rpm) fix w_0 and
T_c / T_s by least squares, and its 80 % rise in 0.1 s fixes the mechanical
time constant J w_0 / T_s, hence T_s once J is known.

J is what one wheel drives when the robot translates (`wheel_inertia`): with
rim speeds v_i = t_i . v, sum v_i^2 = n/2 |v|^2 for n wheels evenly spaced (3/2
for the paper's three, 120 deg apart), so the robot's kinetic energy m |v|^2 / 2
is that of 2 m / n at each rim, plus the wheel's own spin.

Traction: the floor takes at most mu N r at the rim (N the wheel's share of the
weight); more torque spins the wheel, which the model reports.

Encoder: 3 pulses per motor turn, 129 per wheel turn; the speed is the time
between the last two pulses, as the paper's 16-bit timer gives it, and no
more than one pulse over the time since the last one when pulses stop coming.

PI: the error in wheel rpm, e, gives c = KP e + KI * integral of e dt (t in
seconds: KI 1.50 per second, the reading under which the paper's closed loop
reaches 80 % in "more than 1 s"), and the duty is 1.42 %/rpm * c, held in
-95..95 %.  The loop runs every `PERIOD` s (10 ms here; the paper does not say).

In MJCF the same drive is an actuator MuJoCo integrates itself (`omniwheel.sim.mjcf`):
the back-EMF is joint damping T_s / w_0, the gearbox friction is the joint's
frictionloss, which holds the wheel under any torque below T_c (stiction equal to
the sliding friction; no creep), and the PI is an integrator actuator whose force is
T_s 1.42 % KI (integral of the speed error), held at 95 % of T_s.  Its
proportional part (KP 0.01, 1 % of the back-EMF damping) is left out.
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
PERIOD = 0.01  # s, the speed loop
PAPER_OPEN_LOOP = ((62.0, 45.0), (40.0, 30.0), (25.0, 15.0))  # (duty %, wheel rpm), the paper's Fig. 18
PAPER_RISE_S = 0.1  # open loop: 80 % of the speed in 0.1 s
PAPER_PI_RISE_S = 1.0  # closed loop: 80 % "in more than 1 s" (Fig. 21)
RPM = 2 * math.pi / 60
G = 9.81


@dataclass(frozen=True)
class Drive:
    """One wheel's motor and gearbox, seen at the wheel shaft (SI units)."""

    free_speed: float  # rad/s at the wheel, 100 % duty of V_NOMINAL, no load
    stall_torque: float  # N m at the wheel, 100 % of V_NOMINAL
    friction_torque: float  # N m, the gearbox's Coulomb friction
    inertia: float  # kg m^2 the wheel drives (`wheel_inertia`)
    traction_torque: float  # N m the floor takes before the wheel spins
    volts: float = V_NOMINAL

    def torque(self, duty: float, speed: float) -> float:
        """Wheel-shaft torque at a duty (%) and speed (rad/s)."""
        drive = self.stall_torque * (duty / 100 * self.volts / V_NOMINAL - speed / self.free_speed)
        return drive - math.copysign(self.friction_torque, speed) if abs(speed) > 1e-9 else \
            math.copysign(max(abs(drive) - self.friction_torque, 0.0), drive)

    def steady_rpm(self, duty: float) -> float:
        w = self.free_speed * (duty / 100 * self.volts / V_NOMINAL - self.friction_torque / self.stall_torque)
        return max(w, 0.0) / RPM

    @property
    def top_speed(self) -> float:
        """rad/s at 95 % duty, no load but the gearbox's."""
        return self.steady_rpm(MAX_DUTY) * RPM

    @property
    def time_constant(self) -> float:
        return self.inertia * self.free_speed / self.stall_torque

    @property
    def back_emf_damping(self) -> float:
        """N m s/rad: the torque lost per rad/s of speed."""
        return self.stall_torque / self.free_speed

    @property
    def max_torque(self) -> float:
        """N m at 95 % duty from standstill, before friction."""
        return self.stall_torque * MAX_DUTY / 100 * self.volts / V_NOMINAL

    @property
    def proportional_gain(self) -> float:
        """N m per rad/s of wheel-speed error: the PI's KP through 1.42 %/rpm."""
        return self.stall_torque * self.volts / V_NOMINAL * PWM_PER_RPM / 100 * KP / RPM

    @property
    def integral_gain(self) -> float:
        """N m per rad of integrated wheel-speed error: the PI's KI through 1.42 %/rpm."""
        return self.stall_torque * self.volts / V_NOMINAL * PWM_PER_RPM / 100 * KI / RPM

    @property
    def dead_band(self) -> float:
        """rad: how far short of its set travel (or past it) a wheel may come to rest.  The PI's
        integral is the wheel's set angle less its measured one, and at rest its torque KI' times
        that is all that acts on the wheel; the gearbox holds it wherever that is under T_c."""
        return self.friction_torque / self.integral_gain


def wheel_inertia(robot_mass: float, wheel_radius: float, wheel_spin_inertia: float = 0.0, wheels: int = 3) -> float:
    """kg m^2 one of `wheels` wheels evenly spaced drives as the robot translates."""
    return 2 / wheels * robot_mass * wheel_radius**2 + wheel_spin_inertia


def fitted_drive(robot_mass: float = 35.0, wheel_radius: float = 0.150, friction: float = 1.0,
                 wheel_spin_inertia: float = 0.0, volts: float = V_NOMINAL, wheels: int = 3) -> Drive:
    """The drive whose steady speeds fit the paper's open-loop run and whose rise
    (80 % in 0.1 s, a first-order response: t80 = ln 5 tau) fits its Fig. 18."""
    duty = np.array([d for d, _ in PAPER_OPEN_LOOP]) / 100
    rpm = np.array([w for _, w in PAPER_OPEN_LOOP])
    # w = w0 u - w0 (Tc / Ts): a line in u
    slope, intercept = np.polyfit(duty, rpm * RPM, 1)
    w0 = float(slope)
    friction_ratio = float(-intercept / slope)
    inertia = wheel_inertia(robot_mass, wheel_radius, wheel_spin_inertia, wheels)
    tau = PAPER_RISE_S / math.log(5)
    stall = inertia * w0 / tau
    traction = friction * robot_mass / wheels * G * wheel_radius
    return Drive(free_speed=w0, stall_torque=stall, friction_torque=friction_ratio * stall, inertia=inertia,
                 traction_torque=traction, volts=volts)


@dataclass
class Encoder:
    """3 pulses per motor turn; speed from the time between the last two pulses,
    each pulse timed where the angle crossed its edge (a hardware timer's capture),
    interpolated between the samples it is given.  A pulse against the last one's
    direction (chatter at an edge, or a reversal) restarts the timing."""

    pulses_per_wheel_turn: int = PULSES_PER_MOTOR_TURN * int(GEAR)
    angle: float = 0.0  # wheel angle, rad
    time: float | None = None  # when the angle was last given
    last: float | None = None  # time of the last pulse
    interval: float = math.inf  # time between the last two pulses
    direction: int = 0  # of the last pulse: +1, -1, or 0 before the first
    speed: float = 0.0  # the last estimate, rad/s at the wheel
    jitter_s: float = 0.0  # each pulse's capture time off by a normal draw of this 3 sigma (`omniwheel.sim.errors`)
    rng: np.random.Generator | None = None  # the draws, where jitter_s is not 0

    @property
    def step(self) -> float:
        return 2 * math.pi / self.pulses_per_wheel_turn

    @property
    def count(self) -> int:
        """Pulses counted (signed): all the odometry sees of the wheel's angle."""
        return math.floor(self.angle / self.step)

    def update(self, angle: float, t: float) -> float:
        before, now = self.count, math.floor(angle / self.step)
        a0, t0 = self.angle, self.time
        self.angle, self.time = angle, t
        if now != before:
            edge = (now if now > before else now + 1) * self.step  # the last edge crossed
            at = t if t0 is None or angle == a0 else t0 + (edge - a0) / (angle - a0) * (t - t0)
            if self.jitter_s and self.rng is not None:
                at += float(self.rng.normal(0.0, self.jitter_s / 3))
            sign = 1 if now > before else -1
            if sign != self.direction:  # the first pulse, or the wheel turned back: no interval yet
                self.interval, self.speed = math.inf, 0.0
            elif at > self.last:
                self.interval = (at - self.last) / abs(now - before)
                self.speed = sign * self.step / self.interval
            self.last, self.direction = at, sign
        elif self.last is not None and t - self.last > self.interval:
            # no pulse for longer than the last interval: the wheel is slower than that
            self.speed = math.copysign(min(abs(self.speed), self.step / (t - self.last)), self.speed)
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
        return min(max(PWM_PER_RPM * (self.kp * e + self.ki * self.integral), -MAX_DUTY), MAX_DUTY)


@dataclass
class SpeedLoop:
    """One wheel's firmware: its encoder and its PI, run every PERIOD."""

    encoder: Encoder
    pi: PI

    @classmethod
    def new(cls, jitter_s: float = 0.0, rng: np.random.Generator | None = None) -> SpeedLoop:
        return cls(Encoder(jitter_s=jitter_s, rng=rng), PI())

    def duty(self, target: float, angle: float, t: float) -> float:
        """Duty (%) for a target wheel speed (rad/s), given the wheel's true angle now."""
        self.encoder.update(angle, t)
        return self.pi.duty(target / RPM, self.encoder.speed / RPM, PERIOD)


@dataclass(frozen=True)
class Run:
    t: np.ndarray  # s
    rpm: np.ndarray  # true wheel speed
    measured_rpm: np.ndarray  # the encoder's estimate
    duty: np.ndarray  # %
    spun: bool  # the drive asked more of the floor than it takes


def step_response(drive: Drive, duty: float | None = None, target_rpm: float | None = None,
                  seconds: float = 4.0, period: float = PERIOD, substeps: int = 20) -> Run:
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


def rise_time(t: np.ndarray, speed: np.ndarray, fraction: float = 0.8) -> float:
    """When a speed first reaches `fraction` of its final value (the mean of its last tenth)."""
    speed = np.abs(np.asarray(speed))
    final = float(np.mean(speed[-max(1, len(speed) // 10):]))
    return float(np.asarray(t)[np.argmax(speed >= fraction * final)])
