"""The paper's experiments (its Section 5) run in MuJoCo on the wheel's own model.

Each run is what the robot's firmware did: a constant body twist is turned into
wheel speeds by the inverse kinematics (Eq. 2), those are the setpoints of the
wheels' PI loops (the paper's three, or `base.wheels`) for the ideal time
distance / speed, then the setpoints go to zero and the loops bring the robot
to rest.  The loops see the wheels only
through the 3-pulse encoders (`omniwheel.sim.motor`) and drive the H-bridges'
duty; MuJoCo does the rest.  Odometry integrates the encoders' counts through
the direct kinematics; the truth is MuJoCo's pose of the robot.

- validation: 8 directions (0, 45, ... 315 deg), heading held (Fig. 25-27);
- rotation: one turn in place, the rims at the run speed;
- curve: the 8 directions again, turning at `sim.curve_rate` of the robot's
  greatest turning rate (Fig. 28).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from omniwheel.kinematics.base import body_twist_from_wheel_speeds, integrate_odometry, wheel_speeds_from_body_twist
from omniwheel.sim.errors import RobotErrors
from omniwheel.sim.mjcf import base_mjcf, scene_mjcf
from omniwheel.sim.model import BaseDescription, yaw
from omniwheel.sim.motor import PERIOD, SpeedLoop

EXPERIMENTS = ("validation", "rotation", "curve")
DIRECTIONS_DEG = (0, 45, 90, 135, 180, 225, 270, 315)
# the paper's bounds (Section 5): true against planned position and heading for the straight runs,
# odometry against true (its LIDAR) for the straight and the curved ones; the rotation it does not report
PAPER_BOUNDS = {"position_mm": 60.0, "odometry_mm": 30.0, "heading_deg": 5.0, "odometry_heading_deg": 5.0}
BOUNDS_OF = {"validation": ("position_mm", "odometry_mm", "heading_deg"),
             "curve": ("odometry_mm", "odometry_heading_deg"),
             "rotation": ()}
STOP_SPEED = 1e-3  # m/s: the robot is at rest when nothing of it moves faster
MAX_STOP_S = 8.0  # how long the loops may take to stop the robot once the setpoints are zero


@dataclass(frozen=True)
class Plan:
    """A run as the firmware is told it: a body twist held for a time."""

    experiment: str
    direction_deg: float  # the body-frame direction of travel (alpha)
    twist: tuple[float, float, float]  # (vx m/s, vy m/s, w rad/s), body frame
    duration_s: float  # the ideal time

    @property
    def name(self) -> str:
        return f"{self.experiment} {self.direction_deg:g} deg" if self.experiment != "rotation" else "rotation"

    @property
    def distance_mm(self) -> float:
        return math.hypot(*self.twist[:2]) * self.duration_s * 1e3

    @property
    def turn_deg(self) -> float:
        return math.degrees(self.twist[2] * self.duration_s)

    def final_pose(self) -> np.ndarray:
        """(x m, y m, heading rad) where the plan ends, a constant twist integrated exactly."""
        return integrate_odometry(np.array([self.twist]), self.duration_s)[-1]


def plans(d: BaseDescription, speed: float, distance_mm: float, curve_rate: float,
          experiments: tuple[str, ...] = EXPERIMENTS) -> list[Plan]:
    R = d.geometry.radius_m
    T = distance_mm * 1e-3 / speed
    # the greatest turning rate: every rim at its top speed
    w_max = d.drive.top_speed * d.wheel_radius_m / R
    out = []
    for e in experiments:
        if e == "validation":
            out += [Plan(e, a, (speed * math.cos(math.radians(a)), speed * math.sin(math.radians(a)), 0.0), T)
                    for a in DIRECTIONS_DEG]
        elif e == "rotation":
            w = speed / R
            out.append(Plan(e, 0.0, (0.0, 0.0, w), 2 * math.pi / w))
        elif e == "curve":
            w = curve_rate * w_max
            out += [Plan(e, a, (speed * math.cos(math.radians(a)), speed * math.sin(math.radians(a)), w), T)
                    for a in DIRECTIONS_DEG]
        else:
            raise ValueError(f"experiment must be one of {EXPERIMENTS}, not {e!r}")
    return out


@dataclass(frozen=True)
class RunResult:
    plan: Plan
    t: np.ndarray  # s, every control period
    truth: np.ndarray  # (n, 3) x m, y m, heading rad: MuJoCo's pose
    odometry: np.ndarray  # (n, 3): the encoders through the direct kinematics
    wheel_rpm: np.ndarray  # (n, 3) true wheel speeds
    measured_rpm: np.ndarray  # (n, 3) the encoders' estimates
    target_rpm: np.ndarray  # (n, 3) the setpoints
    duty: np.ndarray  # (n, 3) %
    largest_slip_m_s: float  # the worst rim speed against the floor seen at a wheel
    sim_seconds: float
    wall_seconds: float
    wheel_shortfall_rad: np.ndarray  # (wheels,) each wheel's set travel less its true travel, at rest

    @property
    def planned(self) -> np.ndarray:
        return self.plan.final_pose()

    @property
    def position_error_mm(self) -> float:
        return float(np.hypot(*(self.truth[-1, :2] - self.planned[:2])) * 1e3)

    @property
    def odometry_error_mm(self) -> float:
        return float(np.hypot(*(self.odometry[-1, :2] - self.truth[-1, :2])) * 1e3)

    @property
    def heading_error_deg(self) -> float:
        return _wrap_deg(self.truth[-1, 2] - self.planned[2])

    @property
    def odometry_heading_error_deg(self) -> float:
        return _wrap_deg(self.odometry[-1, 2] - self.truth[-1, 2])

    @property
    def errors(self) -> dict[str, float]:
        """Each quantity the paper bounds, as a size (mm, deg)."""
        return {"position_mm": self.position_error_mm, "odometry_mm": self.odometry_error_mm,
                "heading_deg": abs(self.heading_error_deg),
                "odometry_heading_deg": abs(self.odometry_heading_error_deg)}

    @property
    def bounds(self) -> dict[str, float]:
        """The paper's bounds for this kind of run."""
        return {k: PAPER_BOUNDS[k] for k in BOUNDS_OF[self.plan.experiment]}

    @property
    def within_bounds(self) -> bool:
        return not self.misses

    @property
    def misses(self) -> list[str]:
        """Each bound the run misses, with its value: "position_mm 60.4 (< 60)"."""
        return [f"{k} {self.errors[k]:.1f} (< {v:g})" for k, v in self.bounds.items() if not self.errors[k] < v]


def _wrap_deg(rad: float) -> float:
    return (math.degrees(rad) + 180.0) % 360.0 - 180.0


@dataclass
class Simulator:
    """The base in MuJoCo, compiled from the same MJCF and meshes as DIR/sim: with bare
    H-bridges (`duty` actuators) for the firmware model to drive, or with the PI
    actuators of the shipped base.xml (`speed`)."""

    description: BaseDescription
    meshes: dict[str, bytes]  # file name -> STL bytes, as DIR/sim/meshes holds them
    drive: str = "duty"
    errors: RobotErrors | None = None  # a built robot's (`omniwheel.sim.errors`); None: the model's exact one
    _model: object = field(default=None, init=False, repr=False)

    def model(self):
        import mujoco

        if self._model is None:
            d = self.description
            assets = {**self.meshes, "base.xml": base_mjcf(d, drive=self.drive).encode()}
            floor = self.errors.floor_mjcf(d.friction) if self.errors else None
            self._model = mujoco.MjModel.from_xml_string(scene_mjcf(d, floor=floor), assets=assets)
        return self._model

    def run(self, plan: Plan) -> RunResult:
        import time

        import mujoco

        d = self.description
        model = self.model()
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
        mujoco.mj_forward(model, data)
        g, r = d.geometry, d.wheel_radius_m
        joints = [model.joint(f"{w.name}_joint") for w in d.wheels]
        qadr = np.array([j.qposadr[0] for j in joints])
        vadr = np.array([j.dofadr[0] for j in joints])
        e = self.errors
        loops = [SpeedLoop.new(e.jitter_s, e.encoder_rng(i)) if e else SpeedLoop.new() for i in range(len(joints))]
        setpoint = d.joint_velocity(wheel_speeds_from_body_twist(g, *plan.twist))
        substeps = int(round(PERIOD / model.opt.timestep))
        wall = time.perf_counter()
        t_log, truth, counts, w_log, m_log, s_log, u_log = [], [], [], [], [], [], []
        slip = 0.0
        step = loops[0].encoder.step
        for i, loop in enumerate(loops):
            loop.encoder.update(data.qpos[qadr[i]], data.time)
        count0 = [loop.encoder.count for loop in loops]
        start, travel = data.qpos[qadr].copy(), np.zeros(len(joints))
        limit = plan.duration_s + MAX_STOP_S
        while True:
            t = data.time
            target = setpoint if t < plan.duration_s - 1e-9 else np.zeros(len(joints))
            duty = [loop.duty(target[i], data.qpos[qadr[i]], t) for i, loop in enumerate(loops)]
            data.ctrl[:] = np.array(duty) / 100
            travel += target * PERIOD  # what the loops are told to turn, as their integrals sum it
            for _ in range(substeps):
                mujoco.mj_step(model, data)
                for i, loop in enumerate(loops):  # each pulse timed within the physics step
                    loop.encoder.update(data.qpos[qadr[i]], data.time)
            heading = yaw(data.qpos[3:7])
            c, s = math.cos(heading), math.sin(heading)
            body = np.array([c * data.qvel[0] + s * data.qvel[1], -s * data.qvel[0] + c * data.qvel[1], data.qvel[5]])
            rim = -data.qvel[vadr] * r
            slip = max(slip, float(np.abs(rim - g.matrix @ body).max()))
            t_log.append(data.time)
            truth.append((data.qpos[0], data.qpos[1], heading))
            counts.append([loop.encoder.count for loop in loops])
            w_log.append(data.qvel[vadr] * 60 / (2 * math.pi))
            m_log.append([loop.encoder.speed * 60 / (2 * math.pi) for loop in loops])
            s_log.append(target * 60 / (2 * math.pi))
            u_log.append(duty)
            still = math.hypot(body[0], body[1]) < STOP_SPEED and abs(body[2]) < STOP_SPEED / d.geometry.radius_m
            if data.time > plan.duration_s and still or data.time > limit:
                break
        truth = np.array(truth)
        truth[:, 2] = np.unwrap(truth[:, 2])
        # odometry: the pulses counted each period, as rim travel, through the direct kinematics
        angles = np.vstack([np.zeros(len(joints)), np.array(counts) - np.array(count0)]) * step
        rims = -np.diff(angles, axis=0) * r / PERIOD
        if e is not None:  # the radii the odometry assumes, over the simulated wheels'
            rims = rims * np.array(e.odometry_scale)
        twists = np.array([body_twist_from_wheel_speeds(g, v) for v in rims])
        odo = integrate_odometry(twists, PERIOD)[1:]
        return RunResult(plan=plan, t=np.array(t_log), truth=truth, odometry=odo,
                         wheel_rpm=np.array(w_log), measured_rpm=np.array(m_log), target_rpm=np.array(s_log),
                         duty=np.array(u_log), largest_slip_m_s=slip, sim_seconds=float(data.time),
                         wall_seconds=time.perf_counter() - wall,
                         wheel_shortfall_rad=travel - (data.qpos[qadr] - start))


def run_experiments(sim: Simulator, plan_list: list[Plan],
                    progress: Callable[[str], None] | None = None) -> list[RunResult]:
    say = progress or (lambda _m: None)
    out = []
    for k, p in enumerate(plan_list, start=1):
        say(f"simulating run {k}/{len(plan_list)}: {p.name}")
        out.append(sim.run(p))
    return out
