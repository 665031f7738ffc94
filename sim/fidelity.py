"""What each collision model (`sim.collision`) costs and gives, measured in MuJoCo
on the design's own base (`omniwheel simulate --experiment collision`).

For each model: the chassis ripple and the rolling radius with the base turning
in place at the check's speed (`omniwheel.sim.ripple`), the drift of a straight
1000 mm run forward (wheels 1 and 2 drive, wheel 3 rolls sideways on its
rollers), and the real-time factor over both runs, on the shipped PI actuators.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from omniwheel.export.collision import collision_model
from omniwheel.kinematics.base import wheel_speeds_from_body_twist
from omniwheel.sim.experiments import Simulator
from omniwheel.sim.model import base_description, yaw
from omniwheel.sim.ripple import timed_chassis_ripple
from omniwheel.sim.windup import clamp_integrals, integrals

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult

# (label, sim.collision, hull vertex cap, hull tolerance): the spec's hull, a coarser one, the most PhysX
# cooks (255) and its default (64), and the primitives
MODELS = (("hull (sim.hull_tolerance)", "hull", None, None), ("hull, 0.05 mm", "hull", None, 0.05),
          ("hull, 255 vertices", "hull", 255, None), ("hull, 64 vertices", "hull", 64, None),
          ("capsule", "capsule", None, None),
          ("spheres (sim.spheres)", "spheres", None, None))
DRIFT_DISTANCE_M = 1.0


@dataclass(frozen=True)
class Fidelity:
    label: str
    collision: str
    vertices: int | None  # per big roller's hull, where the model is a hull
    ripple_um: float
    ripple_ratio: float  # to the contact trace's
    rolling_radius_error_pct: float  # against the contact trace's mean
    drift_mm: float  # true end against the planned one, 1000 mm forward
    heading_deg: float  # the turn over that run
    real_time_factor: float

    def to_dict(self) -> dict:
        return {k: (round(v, 4) if isinstance(v, float) else v) for k, v in self.__dict__.items()}


def _drift(sim: Simulator, speed: float) -> tuple[float, float, float, float]:
    """(drift mm, heading deg, sim seconds, wall seconds) of a straight run forward."""
    import mujoco

    d = sim.description
    model = sim.model()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    T = DRIFT_DISTANCE_M / speed
    target = d.joint_velocity(wheel_speeds_from_body_twist(d.geometry, speed, 0.0, 0.0))
    wall = time.perf_counter()
    pi = integrals(model)
    data.ctrl[:] = target
    while data.time < T:
        mujoco.mj_step(model, data)
        clamp_integrals(data, pi)
    data.ctrl[:] = 0.0
    while data.time < T + 6.0 and (data.time < T + 1.0 or math.hypot(*data.qvel[:2]) > 1e-3):
        mujoco.mj_step(model, data)
        clamp_integrals(data, pi)
    wall = time.perf_counter() - wall
    drift = math.hypot(data.qpos[0] - DRIFT_DISTANCE_M, data.qpos[1]) * 1e3
    return drift, math.degrees(yaw(data.qpos[3:7])), float(data.time), wall


def measure(result: BuildResult, progress: Callable[[str], None] | None = None, models=MODELS) -> list[Fidelity]:
    """Every collision model of `models` on this design."""
    say = progress or (lambda _m: None)
    s = result.spec
    v = result.report.vibration
    out = []
    for label, kind, cap, tol in models:
        say(f"collision model: {label}")
        model = collision_model(result, max_hull_vertices=cap, hull_tolerance=tol) if cap or tol else (
            result.collision or collision_model(result))
        desc = replace(base_description(result, model), roller_geoms=kind)
        sim = Simulator(desc, model.stl_files, drive="speed")
        ripple = timed_chassis_ripple(sim, s.checks.wheel_speed_rpm)  # its real-time factor: timed, not kept
        drift, heading, sim_s, wall_s = _drift(sim, s.sim.run_speed)
        out.append(Fidelity(
            label=label, collision=kind,
            vertices=len(model.rollers[result.layout.kinds[0]].hull_m.vertices) if kind == "hull" else None,
            ripple_um=ripple.ripple_pp_um, ripple_ratio=ripple.ripple_pp_um / v.ripple_pp_um,
            rolling_radius_error_pct=(ripple.rolling_radius_m / (v.rolling_radius_mean_mm * 1e-3) - 1) * 100,
            drift_mm=drift, heading_deg=heading,
            real_time_factor=(ripple.sim_seconds + sim_s) / (ripple.wall_seconds + wall_s)))
    return out


def fidelity_md(rows: list[Fidelity], geometric_um: float) -> str:
    lines = ["| collision model | big roller hull vertices | chassis ripple | / trace's "
             f"{geometric_um:.1f} um | rolling radius error | drift over 1000 mm | heading | real-time factor |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append(f"| {r.label} | {r.vertices if r.vertices is not None else '-'} | {r.ripple_um:.1f} um | "
                     f"{r.ripple_ratio:.2f} | {r.rolling_radius_error_pct:+.3f} % | {r.drift_mm:.1f} mm | "
                     f"{r.heading_deg:+.2f} deg | {r.real_time_factor:.1f} |")
    return "\n".join(lines) + "\n"

