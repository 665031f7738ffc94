"""SDF 1.9 of the base (Gazebo): the same bodies and joints as the URDF, each
pose relative to its parent link, per-roller continuous joints, the wheel joints
with the drive's back-EMF damping and gearbox friction.  `base.sdf` refers to its
meshes by relative paths; the Gazebo model folder's `model.sdf` by `model://`
URIs and adds the drive plugins: gz-sim's JointController per wheel with the
paper's PI as force commands (the same gains as the MJCF actuators), and the
joint-state and odometry publishers."""

from __future__ import annotations

import numpy as np

from omniwheel.sim.model import BaseDescription, pose6
from omniwheel.sim.shapes import collision_shapes


def _pose(pos, R, rel: str | None = None) -> str:
    attr = f' relative_to="{rel}"' if rel else ""
    return f"<pose{attr}>{pose6(pos, R)}</pose>"


def _inertial(b) -> str:
    inertia = "".join(f"<{k}>{v:.9g}</{k}>" for k, v in b.components.items())
    return f"<inertial>{_pose(b.com_m, np.eye(3))}<mass>{b.mass_kg:.9g}</mass><inertia>{inertia}</inertia></inertial>"


def drive_plugins(d: BaseDescription) -> list[str]:
    m = d.drive
    kp = m.proportional_gain
    out = []
    for w in d.wheels:
        out.append(
            '    <plugin filename="gz-sim-joint-controller-system" name="gz::sim::systems::JointController">'
            f"<joint_name>{w.name}_joint</joint_name><use_force_commands>true</use_force_commands>"
            f"<p_gain>{kp:.9g}</p_gain><i_gain>{m.integral_gain:.9g}</i_gain><d_gain>0</d_gain>"
            f"<i_max>{m.max_torque:.9g}</i_max><i_min>{-m.max_torque:.9g}</i_min>"
            f"<cmd_max>{m.max_torque:.9g}</cmd_max><cmd_min>{-m.max_torque:.9g}</cmd_min></plugin>")
    out += ['    <plugin filename="gz-sim-joint-state-publisher-system" '
            'name="gz::sim::systems::JointStatePublisher"/>',
            '    <plugin filename="gz-sim-odometry-publisher-system" name="gz::sim::systems::OdometryPublisher">'
            "<odom_frame>odom</odom_frame><robot_base_frame>base_link</robot_base_frame><dimensions>2</dimensions>"
            "</plugin>"]
    return out


def _collisions(d: BaseDescription, kind: str, mesh: str, friction: str) -> str:
    """A roller's collision elements (`omniwheel.sim.shapes`), each with the cover's friction."""
    out = []
    shapes = collision_shapes(d, kind)
    for k, s in enumerate(shapes):
        name = "running_surface" if len(shapes) == 1 else f"running_surface_{k}"
        if s.kind == "hull":
            geometry = mesh
        elif s.kind == "capsule":
            geometry = (f"<geometry><capsule><radius>{s.radius_m:.9g}</radius><length>{2 * s.half_length_m:.9g}"
                        "</length></capsule></geometry>")
        else:
            geometry = (f"<pose>0 0 {s.z_m:.9g} 0 0 0</pose><geometry><sphere><radius>{s.radius_m:.9g}</radius>"
                        "</sphere></geometry>")
        out.append(f'<collision name="{name}">{geometry}{friction}</collision>')
    return "".join(out)


def base_sdf(d: BaseDescription, meshes: str = "meshes/", plugins: bool = False) -> str:
    eye = np.eye(3)
    m = d.drive
    friction = (f"<surface><friction><ode><mu>{d.friction:g}</mu><mu2>{d.friction:g}</mu2></ode></friction>"
                "</surface>")
    top = d.chassis_z_m
    chassis = (f"<geometry><cylinder><radius>{d.body_radius_m:.6g}</radius><length>0.02</length></cylinder>"
               "</geometry>")
    out = ['<?xml version="1.0"?>', '<sdf version="1.9">', f'  <model name="{d.name}">',
           f"    {_pose((0, 0, d.rest_height_m), eye)}",
           f'    <link name="base_link">{_inertial(d.body)}',
           f'      <visual name="body">{_pose((0, 0, top), eye)}{chassis}</visual>',
           f'      <collision name="chassis">{_pose((0, 0, top), eye)}{chassis}</collision>',
           "    </link>"]
    for w in d.wheels:
        out += [f'    <link name="{w.name}">{_pose(w.pos_m, w.rotation, "base_link")}'
                f"{_inertial(d.collision.hub_inertia)}",
                f'      <visual name="hub"><geometry><mesh><uri>{meshes}wheel_hub_visual.stl</uri></mesh></geometry>'
                "</visual>",
                "    </link>",
                f'    <joint name="{w.name}_joint" type="continuous"><parent>base_link</parent>'
                f"<child>{w.name}</child><axis><xyz>0 0 1</xyz>"
                f"<limit><effort>{m.max_torque:.9g}</effort><velocity>{m.top_speed:.9g}</velocity></limit>"
                f"<dynamics><damping>{m.back_emf_damping:.9g}</damping><friction>{m.friction_torque:.9g}</friction>"
                "</dynamics></axis></joint>"]
        for r in d.rollers:
            name = f"{w.name}_{r.name}"
            mesh = f"<geometry><mesh><uri>{meshes}roller_{r.kind}_hull.stl</uri></mesh></geometry>"
            out += [f'    <link name="{name}">{_pose(r.pos_m, r.rotation, w.name)}'
                    f"{_inertial(d.collision.rollers[r.kind].inertia)}",
                    f'      <visual name="cover">{mesh}</visual>{_collisions(d, r.kind, mesh, friction)}',
                    "    </link>",
                    f'    <joint name="{name}_joint" type="continuous"><parent>{w.name}</parent>'
                    f"<child>{name}</child><axis><xyz>0 0 1</xyz></axis></joint>"]
    if plugins:
        out += drive_plugins(d)
    out += ["  </model>", "</sdf>", ""]
    return "\n".join(out)


def model_config(d: BaseDescription) -> str:
    return f"""<?xml version="1.0"?>
<model>
  <name>{d.name}</name>
  <version>1.0</version>
  <sdf version="1.9">model.sdf</sdf>
  <author><name>omniwheel</name></author>
  <description>The three-wheel holonomic base of the APR with its omni wheels, made by omniwheel from its spec:
    one body per roller on its own joint, convex collision hulls, the paper's drive and PI loop as
    JointController force commands (topic /model/{d.name}/joint/wheel_N_joint/cmd_vel, rad/s).</description>
</model>
"""


