"""The wheel's vibration measured in MuJoCo, beside the contact trace's.

The base turns in place with every wheel at the check's speed (`checks.wheel_speed_rpm`)
on the shipped PI actuators: the three wheels then roll in phase, so the chassis
rises and falls as one wheel's centre does, which is what the contact trace
predicts.  Once the loops have settled, the chassis height is sampled over whole
revolutions of the wheels and resampled on the wheel angle for its spectrum.

Limit (`sim_ripple`), fixed before the run from the design and the spec alone: a
rigid simulation of the exact barrels would show the trace's ripple; the collision
hulls are inscribed within `sim.hull_tolerance`, and at a transition each of the
two rollers in contact may stand on a facet up to that much low; and MuJoCo's
contacts are soft, which the limit grants `checks.sim_ripple_allowance_um` and no
more, whatever the contacts' stiffness.  So a softer contact, which sinks and
rings more at the trace's corners, fails the check rather than widening it
(MuJoCo's default contacts, solref 0.02 s, add some 170 um on the APR).  The
static penetration, measured standing still first, and the contact's time
constant are reported beside it, not counted in it.  More than the limit means
the simulator's wheel is not the designed one (coarse facets, primitives, soft
or chattering contacts set the vibration).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from omniwheel.core.memo import remember
from omniwheel.sim.experiments import Simulator
from omniwheel.sim.mjcf import base_mjcf, scene_mjcf
from omniwheel.sim.model import yaw
from omniwheel.sim.windup import clamp_integrals, integrals

REST_S = 0.5  # s standing still first, for the contacts' static penetration
SETTLE_S = 3.0  # s: the PI loops' rise and overshoot are over by then
REVOLUTIONS = 2
SAMPLES_PER_REV = 4096


def ripple_limit_um(geometric_um: float, hull_tolerance_mm: float, allowance_um: float) -> float:
    """The most the simulated chassis may ripple (see the module's note): the trace's ripple, a
    facet low under each of two rollers, and the stated allowance for soft contacts."""
    return geometric_um + 2 * hull_tolerance_mm * 1000 + allowance_um


@dataclass(frozen=True)
class SimulatedRipple:
    speed_rpm: float
    revolutions: int
    ripple_pp_um: float  # peak to peak of the chassis height
    ripple_rms_um: float
    order: np.ndarray  # per wheel revolution
    amplitude_um: np.ndarray  # one-sided amplitude at each order
    static_drop_um: float  # how far the chassis sinks standing still: the contacts' static penetration
    mean_drop_um: float  # the chassis's mean height below the rest pose while rolling
    rolling_radius_m: float  # R x the base's turn over the wheels' turn: the rims roll without slip
    contact_timeconst_s: float  # a roller's contact with the floor: solref's time constant, as MuJoCo mixes it
    wall_seconds: float
    sim_seconds: float

    def amplitude_at(self, order: int) -> float:
        return float(np.interp(order, self.order, self.amplitude_um))


def contact_solref(model, a: int, b: int) -> tuple[float, float]:
    """The solref MuJoCo gives a contact of geoms a and b: the higher priority's, or at
    equal priority the two mixed by their solmix weights (MuJoCo before 4) or evenly
    (MuJoCo 4, which dropped solmix)."""
    pa, pb = model.geom_priority[a], model.geom_priority[b]
    if pa != pb:
        ref = model.geom_solref[a if pa > pb else b]
    else:
        mix = getattr(model, "geom_solmix", None)
        w = 0.5 if mix is None else mix[a] / (mix[a] + mix[b])
        ref = w * model.geom_solref[a] + (1 - w) * model.geom_solref[b]
    return float(ref[0]), float(ref[1])


def chassis_ripple(sim: Simulator, speed_rpm: float) -> SimulatedRipple:
    """The base turning in place at `speed_rpm` a wheel: kept by the model's own files
    (`omniwheel.core.memo`), which are all it reads; a kept run's wall time is not kept
    (0), so what times the simulation runs `timed_chassis_ripple`."""
    d = sim.description
    key = (scene_mjcf(d), base_mjcf(d, drive=sim.drive), sim.meshes, float(speed_rpm), d.wheels[0].name,
           float(d.geometry.radius_m))
    return remember("mujoco-ripple", key, lambda: replace(timed_chassis_ripple(sim, speed_rpm), wall_seconds=0.0))


def timed_chassis_ripple(sim: Simulator, speed_rpm: float) -> SimulatedRipple:
    """The run itself, timed."""
    import time

    import mujoco

    model = sim.model()
    roller = next(i for i in range(model.ngeom) if model.geom_contype[i]
                  and "roller" in model.body(model.geom_bodyid[i]).name)
    timeconst = contact_solref(model, roller, model.geom("floor").id)[0]
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    pi = integrals(model)
    z0 = float(data.qpos[2])
    wall = time.perf_counter()
    for _ in range(int(REST_S / model.opt.timestep)):  # standing: the contacts' static compliance
        mujoco.mj_step(model, data)
    static_drop = (z0 - float(data.qpos[2])) * 1e6
    w = speed_rpm * 2 * math.pi / 60
    data.ctrl[:] = w  # every wheel the same way: a turn in place
    for _ in range(int(SETTLE_S / model.opt.timestep)):
        mujoco.mj_step(model, data)
        clamp_integrals(data, pi)
    q = model.joint(f"{sim.description.wheels[0].name}_joint").qposadr[0]
    a0 = data.qpos[q]
    angle, z, turned = [0.0], [float(data.qpos[2])], 0.0
    while angle[-1] < REVOLUTIONS * 2 * math.pi:
        before = yaw(data.qpos[3:7])
        mujoco.mj_step(model, data)
        clamp_integrals(data, pi)
        turned += (yaw(data.qpos[3:7]) - before + math.pi) % (2 * math.pi) - math.pi
        angle.append(float(data.qpos[q] - a0))
        z.append(float(data.qpos[2]))
    wall = time.perf_counter() - wall
    z_um = np.array(z) * 1e6
    n = REVOLUTIONS * SAMPLES_PER_REV
    grid = np.linspace(0.0, REVOLUTIONS * 2 * math.pi, n, endpoint=False)
    zg = np.interp(grid, np.array(angle), z_um)
    spectrum = np.abs(np.fft.rfft(zg - zg.mean())) * 2 / n
    order = np.arange(len(spectrum)) / REVOLUTIONS
    return SimulatedRipple(speed_rpm=speed_rpm, revolutions=REVOLUTIONS, ripple_pp_um=float(z_um.max() - z_um.min()),
                           ripple_rms_um=float(z_um.std()), order=order, amplitude_um=spectrum,
                           static_drop_um=static_drop, mean_drop_um=float(z0 * 1e6 - z_um.mean()),
                           rolling_radius_m=sim.description.geometry.radius_m * abs(turned) / angle[-1],
                           contact_timeconst_s=timeconst, wall_seconds=wall, sim_seconds=float(data.time))
