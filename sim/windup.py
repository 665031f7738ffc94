"""The speed PI's anti-windup, which MJCF cannot state.

base.xml's PI is an integrator actuator (`omniwheel.sim.mjcf.motor`): its activation
integrates the target speed, and its force k (act - q) is the integral of the speed
error, held to the actuator's forcerange.  MuJoCo clamps an activation only to fixed
bounds (`actrange`), never relative to its joint, so a wheel held still (by a wall, a
kerb, a stall) winds the integral up without end, and lurches when let go, whatever
its target then is.  Gazebo's JointController clamps its integral term to `i_max`,
the same torque limit (`omniwheel.sim.sdf`); `clamp_integrals`, called after each
`mj_step`, does the same to MuJoCo's state: each activation is kept where the force
it gives stays within its forcerange.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Integrals:
    """A model's PI actuators: integrators with an affine bias on a joint, force-limited."""

    act: np.ndarray  # their activations' addresses in data.act
    qpos: np.ndarray  # their joints' addresses in data.qpos
    dof: np.ndarray  # and in data.qvel
    gear: np.ndarray
    gain: np.ndarray
    bias: np.ndarray  # (n, 3): force = gain act + bias . (1, gear q, gear qdot)
    low: np.ndarray
    high: np.ndarray


def integrals(model) -> Integrals:
    """The model's actuators whose integral `clamp_integrals` holds."""
    import mujoco

    ids = np.array([i for i in range(model.nu)
                    if model.actuator_dyntype[i] == mujoco.mjtDyn.mjDYN_INTEGRATOR
                    and model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_AFFINE
                    and model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_JOINT
                    and model.actuator_forcelimited[i] and model.actuator_gainprm[i, 0] > 0], dtype=int)
    joints = model.actuator_trnid[ids, 0] if len(ids) else np.zeros(0, dtype=int)
    return Integrals(act=model.actuator_actadr[ids].astype(int), qpos=model.jnt_qposadr[joints].astype(int),
                     dof=model.jnt_dofadr[joints].astype(int), gear=model.actuator_gear[ids, 0].copy(),
                     gain=model.actuator_gainprm[ids, 0].copy(), bias=model.actuator_biasprm[ids, :3].copy(),
                     low=model.actuator_forcerange[ids, 0].copy(), high=model.actuator_forcerange[ids, 1].copy())


def clamp_integrals(data, pi: Integrals) -> None:
    """Hold each PI's activation where gain act + bias stays within its forcerange."""
    if not len(pi.act):
        return
    rest = pi.bias[:, 0] + pi.gear * (pi.bias[:, 1] * data.qpos[pi.qpos] + pi.bias[:, 2] * data.qvel[pi.dof])
    data.act[pi.act] = np.clip(data.act[pi.act], (pi.low - rest) / pi.gain, (pi.high - rest) / pi.gain)
