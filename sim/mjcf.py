"""MJCF for MuJoCo: base.xml (the robot) and scene.xml (it on a floor).

Modelling choices (the sim README repeats them): each roller is a body with a
hinge on its own axis and one convex mesh geom, its hull not capped
(maxhullvert left at MuJoCo's default, no limit); rollers and the chassis
collide with the floor and with anything of the default collision class, never
with each other (contype 2 / conaffinity 1 against the floor's 1 / 2), with the
contact time constant and the step of `omniwheel.sim.contacts` (12 ms on 1 ms
where rollers take the floor one at a time) and a near-constant impedance (solimp 0.945
0.97 over 1 mm: the default ramp over 1 um made the stiffness depend on the
penetration, which rolling varies, and tripled the simulated ripple), which
the rollers' priority 1 makes every contact's, whatever floor a scene gives
them (at equal priority MuJoCo would mix the two geoms' values); hub and
brackets are visuals; every body has explicit inertials.  The wheel hinges
carry the paper's drive (`omniwheel.sim.motor`): back-EMF as joint damping,
the gearbox's friction as frictionloss that holds (a friction constraint as stiff
as the step allows, so a torque under it does not creep), and an actuator that is either the PI
speed loop (`speed`, what base.xml ships: ctrl is the wheel's target speed in
rad/s) or the bare H-bridge (`duty`, ctrl the signed duty -0.95..0.95, for a
controller of one's own such as `omniwheel simulate`'s firmware model).
Only the general actuator is used, so that any MuJoCo 3 reads the files.
"""

from __future__ import annotations

import numpy as np

from omniwheel.sim.model import BaseDescription
from omniwheel.sim.motor import MAX_DUTY, V_NOMINAL
from omniwheel.sim.shapes import collision_shapes

DRIVES = ("speed", "duty")


def _v(x) -> str:
    return " ".join(f"{float(c):.9g}" for c in np.ravel(x))


def _xyaxes(R: np.ndarray) -> str:
    return _v(np.concatenate([R[:, 0], R[:, 1]]))


def _inertial(b) -> str:
    c = b.components
    full = " ".join(f"{c[k]:.9g}" for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))  # MJCF's order
    return f'<inertial pos="{_v(b.com_m)}" mass="{b.mass_kg:.9g}" fullinertia="{full}"/>'


CONTACT_SOLIMP = "0.945 0.97 0.001"
# The gearbox's friction holds: a wheel driven under T_c stays put, as Coulomb friction does.  MuJoCo's
# friction constraint is soft by default (0.02 s, impedance 0.9), and a torque under T_c then creeps
# through it: the base crept on for seconds after a stop, the loops' friction dead band
# (`omniwheel.sim.motor.Drive.dead_band`) closing.  Here it is as stiff as the step allows (refsafe
# holds solreffriction at two steps or more) with an impedance of 0.99.
FRICTION_SOLIMP = "0.99 0.99 0.001"
FRICTION_STEPS = 2  # solreffriction's time constant, in model steps


def friction_solref(timestep_s: float) -> str:
    return f"{FRICTION_STEPS * timestep_s:.9g} 1"


def defaults(d: BaseDescription, classes: str = "", bits: tuple[int, int] = (2, 1)) -> list[str]:
    """The roller, wheel and visual default classes: contacts, friction, the drive's joint terms;
    their names after `classes` (a prefix), the rollers' (contype, conaffinity) `bits`."""
    m = d.drive
    return ["  <default>",
             f'    <default class="{classes}roller">',
             '      <joint type="hinge" axis="0 0 1" damping="1e-4" armature="1e-6"/>',
             f'      <geom type="mesh" contype="{bits[0]}" conaffinity="{bits[1]}" condim="3" '
             f'friction="{d.friction:g} 0.005 0.0001" '
             f'solref="{d.contact.solref}" solimp="{CONTACT_SOLIMP}" priority="1" group="0"/>',
             "    </default>",
             f'    <default class="{classes}wheel">',
             f'      <joint type="hinge" axis="0 0 1" damping="{m.back_emf_damping:.9g}" '
             f'frictionloss="{m.friction_torque:.9g}" solreffriction="{friction_solref(d.contact.timestep_s)}" '
             f'solimpfriction="{FRICTION_SOLIMP}"/>',
             "    </default>",
             f'    <default class="{classes}visual"><geom contype="0" conaffinity="0" group="1" density="0"/>'
             "</default>",
             "  </default>"]


def _header(d: BaseDescription, model: str, classes: str = "", bits: tuple[int, int] = (2, 1)) -> list[str]:
    """Compiler, options, the default classes and the mesh assets."""
    lines = [f'<mujoco model="{model}">',
             '  <compiler angle="radian" meshdir="meshes"/>',
             f'  <option timestep="{d.contact.timestep_s:g}" integrator="implicitfast"/>',
             *defaults(d, classes, bits),
             "  <asset>"]
    lines += [f'    <mesh name="roller_{kind}" file="roller_{kind}_hull.stl"/>' for kind in d.collision.rollers]
    lines += ['    <mesh name="wheel_hub" file="wheel_hub_visual.stl"/>',
              '    <material name="cover" rgba="0.85 0.45 0.2 1"/>',
              '    <material name="aluminium" rgba="0.72 0.75 0.8 1"/>',
              "  </asset>"]
    return lines


def _roller_geoms(d: BaseDescription, kind: str, indent: str, classes: str = "") -> list[str]:
    """What a roller collides by (`omniwheel.sim.shapes`): its hull, a capsule, or a row of
    spheres; the primitives show the hull as a visual beside them."""
    shapes = collision_shapes(d, kind)
    hull = f'{indent}<geom class="{classes}roller" mesh="roller_{kind}" material="cover"'
    if shapes[0].kind == "hull":
        return [hull + "/>"]
    out = [f'{indent}<geom class="{classes}visual" type="mesh" mesh="roller_{kind}" material="cover"/>']
    for s in shapes:
        if s.kind == "capsule":
            out.append(f'{indent}<geom class="{classes}roller" type="capsule" size="{s.radius_m:.9g} '
                       f'{s.half_length_m:.9g}" rgba="0.85 0.45 0.2 0.3"/>')
        else:
            out.append(f'{indent}<geom class="{classes}roller" type="sphere" size="{s.radius_m:.9g}" '
                       f'pos="0 0 {s.z_m:.9g}" rgba="0.85 0.45 0.2 0.3"/>')
    return out


def _wheel(d: BaseDescription, name: str, placement: str, indent: str, classes: str = "") -> list[str]:
    """One wheel body: its hinge, the hub's inertial and visual, and every roller on its hinge."""
    attrs = f" {placement}" if placement else ""
    lines = [f'{indent}<body name="{name}"{attrs}>',
             f'{indent}  <joint name="{name}_joint" class="{classes}wheel"/>',
             f"{indent}  {_inertial(d.collision.hub_inertia)}",
             f'{indent}  <geom class="{classes}visual" type="mesh" mesh="wheel_hub" material="aluminium"/>']
    for r in d.rollers:
        lines += [f'{indent}  <body name="{name}_{r.name}" pos="{_v(r.pos_m)}" xyaxes="{_xyaxes(r.rotation)}">',
                  f'{indent}    <joint name="{name}_{r.name}_joint" class="{classes}roller"/>',
                  f"{indent}    {_inertial(d.collision.rollers[r.kind].inertia)}",
                  *_roller_geoms(d, r.kind, f"{indent}    ", classes),
                  f"{indent}  </body>"]
    return lines + [f"{indent}</body>"]


def motor(d: BaseDescription, name: str, joint: str, drive: str) -> str:
    m = d.drive
    if drive == "speed":  # the PI: force = KI' * integral of (target - speed), act that integral's angle
        k = m.integral_gain
        return (f'    <general name="{name}" joint="{joint}" dyntype="integrator" gainprm="{k:.9g}" '
                f'biastype="affine" biasprm="0 {-k:.9g} 0" forcelimited="true" '
                f'forcerange="{-m.max_torque:.9g} {m.max_torque:.9g}" ctrllimited="true" '
                f'ctrlrange="{-m.top_speed:.9g} {m.top_speed:.9g}"/>')
    if drive == "duty":  # the H-bridge: torque = T_s * duty * V / V_n
        u = MAX_DUTY / 100
        return (f'    <general name="{name}" joint="{joint}" gainprm="{m.stall_torque * m.volts / V_NOMINAL:.9g}" '
                f'ctrllimited="true" ctrlrange="{-u:g} {u:g}"/>')
    raise ValueError(f"drive must be one of {DRIVES}, not {drive!r}")


def _floor(d: BaseDescription, size: str) -> str:
    return (f'    <geom name="floor" type="plane" size="{size}" contype="1" conaffinity="2" condim="3" '
            f'friction="{d.friction:g} 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>')


def _sensors(d: BaseDescription) -> list[str]:
    lines = ["  <sensor>",
             '    <accelerometer name="imu_accel" site="imu"/>',
             '    <gyro name="imu_gyro" site="imu"/>',
             '    <framequat name="imu_quat" objtype="site" objname="imu"/>',
             '    <framepos name="base_pos" objtype="xbody" objname="base_link"/>',
             '    <framequat name="base_quat" objtype="xbody" objname="base_link"/>',
             '    <framelinvel name="base_linvel" objtype="xbody" objname="base_link"/>',
             '    <frameangvel name="base_angvel" objtype="xbody" objname="base_link"/>']
    for w in d.wheels:
        lines += [f'    <jointpos name="{w.name}_angle" joint="{w.name}_joint"/>',
                  f'    <jointvel name="{w.name}_speed" joint="{w.name}_joint"/>']
    return lines + ["  </sensor>"]


def base_mjcf(d: BaseDescription, drive: str = "speed") -> str:
    top = d.chassis_z_m
    lines = _header(d, d.name) + [
        "  <worldbody>",
        f'    <body name="base_link" pos="0 0 {d.rest_height_m:.9g}">',
        "      <freejoint/>",
        f"      {_inertial(d.body)}",
        f'      <geom name="chassis" type="cylinder" size="{d.body_radius_m:.6g} 0.01" pos="0 0 {top:.6g}" '
        'contype="2" conaffinity="1" group="0" density="0" rgba="0.3 0.3 0.35 1"/>',
        f'      <site name="imu" pos="0 0 {d.body.com_m[2]:.6g}" size="0.01"/>']
    for w in d.wheels:
        lines += _wheel(d, w.name, f'pos="{_v(w.pos_m)}" xyaxes="{_xyaxes(w.rotation)}"', "      ")
    lines += ["    </body>", "  </worldbody>", "  <actuator>"]
    lines += [motor(d, f"{w.name}_motor", f"{w.name}_joint", drive) for w in d.wheels]
    lines += ["  </actuator>"] + _sensors(d)
    nq = 7 + len(d.wheels) * (1 + len(d.rollers))
    qpos = ["0", "0", f"{d.rest_height_m:.9g}", "1", "0", "0", "0"] + ["0"] * (nq - 7)
    lines += ["  <keyframe>", f'    <key name="rest" qpos="{" ".join(qpos)}"/>', "  </keyframe>"]
    return "\n".join(lines + ["</mujoco>", ""])


def scene_mjcf(d: BaseDescription, base: str = "base.xml", floor: tuple[str, str] | None = None) -> str:
    """The base on a plane, or on another floor: (its asset, its geom)."""
    return "\n".join([
        f'<mujoco model="{d.name}_scene">',
        f'  <include file="{base}"/>',
        '  <visual><headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3"/></visual>',
        *([floor[0]] if floor else []),
        "  <worldbody>",
        '    <light pos="0 0 3" dir="0 0 -1" directional="true"/>',
        floor[1] if floor else _floor(d, "10 10 0.1"),
        "  </worldbody>",
        "</mujoco>", ""])


def wheel_test_rig_mjcf(d: BaseDescription, load_kg: float) -> str:
    """One wheel on a carriage that may slide along x and rise and fall, its axis
    along world -y, the wheel and carriage together weighing load_kg: for
    measuring the rolling radius under a wheel's share of the robot."""
    carriage = load_kg - d.collision.wheel_mass_kg
    rig = np.column_stack([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])  # wheel z (its axis) along world -y
    lines = _header(d, "omniwheel_wheel_rig") + [
        "  <worldbody>",
        _floor(d, "50 5 0.1"),
        f'    <body name="carriage" pos="0 0 {d.running_radius_m + 0.002:.6g}">',
        '      <joint name="slide_x" type="slide" axis="1 0 0"/>',
        '      <joint name="slide_z" type="slide" axis="0 0 1"/>',
        f'      <inertial pos="0 0 0" mass="{carriage:.6g}" diaginertia="0.1 0.1 0.1"/>']
    lines += _wheel(d, "wheel", f'xyaxes="{_xyaxes(rig)}"', "      ")
    lines += ["    </body>", "  </worldbody>", "  <actuator>", motor(d, "motor", "wheel_joint", "speed"),
              "  </actuator>", "</mujoco>", ""]
    return "\n".join(lines)


# A wheel for a model of the user's own: its classes named apart from the user's, and rollers that
# touch only geoms whose contype holds bit 1 (value 2), which a floor opts into (contype="3"):
# never each other, the user's chassis or anything else of MuJoCo's default class
USER_CLASSES = "omniwheel_"
USER_BITS = (0, 2)


def wheel_mjcf(d: BaseDescription) -> str:
    """One wheel, `wheel`, its hinge `wheel_joint` about its local z, to attach under a body of
    the user's model (MjSpec.attach, or <attach> in MJCF) with a prefix per wheel."""
    head = _header(d, "omniwheel_wheel", USER_CLASSES, USER_BITS)
    option = next(k for k, line in enumerate(head) if line.lstrip().startswith("<option"))
    # the options are the user's model's (attach keeps the parent's and warns of a child's): what
    # the rollers' contacts were made for, said instead
    head[option] = (f"  <!-- the rollers' contacts are made for <option timestep=\"{d.contact.timestep_s:g}\" "
                    'integrator="implicitfast"/>; they touch only geoms whose contype holds 2 (a floor: '
                    'contype="3") -->')
    lines = head + ["  <worldbody>"]
    lines += _wheel(d, "wheel", "", "    ", USER_CLASSES)
    return "\n".join(lines + ["  </worldbody>", "</mujoco>", ""])


def example_mjcf(d: BaseDescription) -> str:
    """A robot of the user's own in MJCF: a free box chassis, four wheels
    (`omniwheel.sim.model.example_mounts`) written out with the meshes once, the PI drive on
    each, and a floor that opts into the rollers' contacts."""
    from omniwheel.sim.model import example_chassis, example_mounts

    box = example_chassis(d)
    side, z = box.size_m[0], box.centre_z_m
    lines = _header(d, "four_omniwheel_robot", USER_CLASSES, USER_BITS) + [
        "  <worldbody>",
        '    <light pos="0 0 3" dir="0 0 -1" directional="true"/>',
        f'    <geom name="floor" type="plane" size="10 10 0.1" contype="3" conaffinity="1" condim="3" '
        f'friction="{d.friction:g} 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>',
        f'    <body name="base_link" pos="0 0 {d.rest_height_m:.9g}">',
        "      <freejoint/>",
        f'      <geom name="chassis" type="box" size="{side / 2:.6g} {side / 2:.6g} {box.size_m[2] / 2:g}" '
        f'pos="0 0 {z:.6g}" mass="{box.mass_kg:g}" rgba="0.3 0.3 0.35 1"/>']
    mounts = example_mounts(d)
    for w in mounts:
        lines += _wheel(d, w.name, f'pos="{_v(w.pos_m)}" xyaxes="{_xyaxes(w.rotation)}"', "      ", USER_CLASSES)
    lines += ["    </body>", "  </worldbody>", "  <actuator>"]
    lines += [motor(d, f"{w.name}_motor", f"{w.name}_joint", "speed") for w in mounts]
    lines += ["  </actuator>"]
    return "\n".join(lines + ["</mujoco>", ""])
