"""MJCF for MuJoCo: base.xml (the robot) and scene.xml (it on a floor).

Modelling choices (the sim README repeats them): each roller is a body with a
hinge on its own axis and one convex mesh geom, its hull not capped
(maxhullvert left at MuJoCo's default, no limit); rollers collide with the
floor only, never with each other (contype 2 / conaffinity 1 against the
floor's 1 / 2); hub, brackets and body are visuals; every body has explicit
inertials; the wheel hinges have velocity actuators.
"""

from __future__ import annotations

import numpy as np

from .model import BaseDescription

KV = 300.0  # N m s / rad: velocity actuator gain of a wheel (stiff: the paper's PI loop holds speed)
TORQUE = 25.0  # N m: what a motor can give, through its 43:1 gear


def _v(x) -> str:
    return " ".join(f"{float(c):.9g}" for c in np.ravel(x))


def _xyaxes(R: np.ndarray) -> str:
    return _v(np.concatenate([R[:, 0], R[:, 1]]))


def _inertial(b) -> str:
    c = b.components
    full = " ".join(f"{c[k]:.9g}" for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))  # MJCF's order
    return f'<inertial pos="{_v(b.com_m)}" mass="{b.mass_kg:.9g}" fullinertia="{full}"/>'


def _header(d: BaseDescription, model: str) -> list[str]:
    """Compiler, options, the roller and visual defaults, and the mesh assets."""
    lines = [f'<mujoco model="{model}">',
             '  <compiler angle="radian" meshdir="meshes"/>',
             '  <option timestep="0.001" integrator="implicitfast"/>',
             "  <default>",
             '    <default class="roller">',
             '      <joint type="hinge" axis="0 0 1" damping="1e-4" armature="1e-6"/>',
             f'      <geom type="mesh" contype="2" conaffinity="1" condim="3" friction="{d.friction:g} 0.005 0.0001" '
             'solref="0.004 1" solimp="0.95 0.99 0.001" group="3"/>',
             "    </default>",
             '    <default class="visual"><geom contype="0" conaffinity="0" group="1" density="0"/></default>',
             "  </default>",
             "  <asset>"]
    lines += [f'    <mesh name="roller_{kind}" file="roller_{kind}_hull.stl"/>' for kind in d.collision.rollers]
    lines += ['    <mesh name="wheel_hub" file="wheel_hub_visual.stl"/>',
              '    <material name="cover" rgba="0.85 0.45 0.2 1"/>',
              '    <material name="aluminium" rgba="0.72 0.75 0.8 1"/>',
              "  </asset>"]
    return lines


def _wheel(d: BaseDescription, name: str, placement: str, indent: str) -> list[str]:
    """One wheel body: its hinge, the hub's inertial and visual, and every roller on its hinge."""
    lines = [f'{indent}<body name="{name}" {placement}>',
             f'{indent}  <joint name="{name}_joint" type="hinge" axis="0 0 1" damping="0.01"/>',
             f"{indent}  {_inertial(d.collision.hub_inertia)}",
             f'{indent}  <geom class="visual" type="mesh" mesh="wheel_hub" material="aluminium"/>']
    for r in d.rollers:
        lines += [f'{indent}  <body name="{name}_{r.name}" pos="{_v(r.pos_m)}" xyaxes="{_xyaxes(r.rotation)}">',
                  f'{indent}    <joint name="{name}_{r.name}_joint" class="roller"/>',
                  f"{indent}    {_inertial(d.collision.rollers[r.kind].inertia)}",
                  f'{indent}    <geom class="roller" mesh="roller_{r.kind}" material="cover"/>',
                  f"{indent}  </body>"]
    return lines + [f"{indent}</body>"]


def _motor(name: str, joint: str) -> str:
    return (f'    <velocity name="{name}" joint="{joint}" kv="{KV:g}" forcerange="{-TORQUE:g} {TORQUE:g}" '
            'forcelimited="true"/>')


def _floor(d: BaseDescription, size: str) -> str:
    return (f'    <geom name="floor" type="plane" size="{size}" contype="1" conaffinity="2" condim="3" '
            f'friction="{d.friction:g} 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>')


def base_mjcf(d: BaseDescription) -> str:
    lines = _header(d, d.name) + [
        "  <worldbody>",
        '    <body name="base_link" pos="0 0 0.002">',
        "      <freejoint/>",
        f"      {_inertial(d.body)}",
        f'      <geom class="visual" type="cylinder" size="{d.body_radius_m:.6g} 0.01" '
        f'pos="0 0 {2 * d.running_radius_m + 0.01:.6g}" rgba="0.3 0.3 0.35 1"/>']
    for w in d.wheels:
        lines += _wheel(d, w.name, f'pos="{_v(w.pos_m)}" xyaxes="{_xyaxes(w.rotation)}"', "      ")
    lines += ["    </body>", "  </worldbody>", "  <actuator>"]
    lines += [_motor(f"{w.name}_motor", f"{w.name}_joint") for w in d.wheels]
    return "\n".join(lines + ["  </actuator>", "</mujoco>", ""])


def scene_mjcf(d: BaseDescription) -> str:
    return "\n".join([
        f'<mujoco model="{d.name}_scene">',
        '  <include file="base.xml"/>',
        '  <visual><headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3"/></visual>',
        "  <worldbody>",
        '    <light pos="0 0 3" dir="0 0 -1" directional="true"/>',
        _floor(d, "10 10 0.1"),
        "  </worldbody>",
        "</mujoco>", ""])


def wheel_test_rig_mjcf(d: BaseDescription, load_kg: float) -> str:
    """One wheel on a carriage that may slide along x and rise and fall, its axis
    along world -y, carrying load_kg: for measuring the rolling radius."""
    rig = np.column_stack([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])  # wheel z (its axis) along world -y
    lines = _header(d, "omniwheel_wheel_rig") + [
        "  <worldbody>",
        _floor(d, "50 5 0.1"),
        f'    <body name="carriage" pos="0 0 {d.running_radius_m + 0.002:.6g}">',
        '      <joint name="slide_x" type="slide" axis="1 0 0"/>',
        '      <joint name="slide_z" type="slide" axis="0 0 1"/>',
        f'      <inertial pos="0 0 0" mass="{load_kg:.6g}" diaginertia="0.1 0.1 0.1"/>']
    lines += _wheel(d, "wheel", f'xyaxes="{_xyaxes(rig)}"', "      ")
    lines += ["    </body>", "  </worldbody>", "  <actuator>", _motor("motor", "wheel_joint"),
              "  </actuator>", "</mujoco>", ""]
    return "\n".join(lines)
