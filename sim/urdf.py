"""URDF of the base: continuous joints for the wheels and every roller, SI units,
REP 103 axes (x forward, y left, z up).  The wheel joints carry the drive's
back-EMF damping and gearbox friction; every roller link its cover's friction
for Gazebo.  Mesh paths are relative to the file, or `package://` URIs for the
ROS 2 description package, whose URDF also has a `<ros2_control>` block."""

from __future__ import annotations

import numpy as np

from omniwheel.sim.model import BaseDescription, pose6
from omniwheel.sim.shapes import collision_shapes


def _origin(pos, R) -> str:
    v = pose6(pos, R).split()
    return f'<origin xyz="{" ".join(v[:3])}" rpy="{" ".join(v[3:])}"/>'


def _inertial(b) -> str:
    inertia = " ".join(f'{k}="{v:.9g}"' for k, v in b.components.items())
    return (f'<inertial>{_origin(b.com_m, np.eye(3))}'
            f'<mass value="{b.mass_kg:.9g}"/><inertia {inertia}/></inertial>')


def ros2_control(d: BaseDescription, plugin: str, parameters: str) -> list[str]:
    """The ros2_control block: velocity commands on the wheels, states of every joint
    (so that joint_state_broadcaster gives robot_state_publisher every roller too),
    and the Gazebo plugin that runs the controller manager on `parameters`."""
    out = ['  <ros2_control name="GazeboSimSystem" type="system">',
           f"    <hardware><plugin>{plugin}</plugin></hardware>"]
    for w in d.wheels:
        out += wheel_command(d, w.name)
    for w in d.wheels:
        out += roller_states(d, w.name)
    out += ["  </ros2_control>", gazebo_control(parameters)]
    return out


def wheel_command(d: BaseDescription, name: str) -> list[str]:
    """A wheel joint's interfaces in a ros2_control block: velocity in, position and velocity out."""
    top = d.drive.top_speed
    return [f'    <joint name="{name}_joint">',
            f'      <command_interface name="velocity"><param name="min">{-top:.9g}</param>'
            f'<param name="max">{top:.9g}</param></command_interface>',
            '      <state_interface name="position"/><state_interface name="velocity"/>',
            "    </joint>"]


def roller_states(d: BaseDescription, name: str) -> list[str]:
    """A wheel's roller joints in a ros2_control block: their states, for joint_state_broadcaster."""
    return [f'    <joint name="{name}_{r.name}_joint"><state_interface name="position"/>'
            '<state_interface name="velocity"/></joint>' for r in d.rollers]


def gazebo_control(parameters: str) -> str:
    return ('  <gazebo><plugin filename="gz_ros2_control-system" name="gz_ros2_control::GazeboSimROS2ControlPlugin">'
            f"<parameters>{parameters}</parameters></plugin></gazebo>")


def wheel_links(d: BaseDescription, name: str, parent: str, origin: str, meshes: str) -> list[str]:
    """One wheel: its hub link, the continuous joint that drives it from `parent` at `origin`
    (an <origin> element), and its rollers' links and joints.  The base writes it with names;
    the xacro macro (`omniwheel.sim.xacro`) with the macro's parameters in their place."""
    m = d.drive
    out = [f'  <link name="{name}">{_inertial(d.collision.hub_inertia)}',
           f'    <visual><geometry><mesh filename="{meshes}wheel_hub_visual.stl"/></geometry>'
           '<material name="aluminium"/></visual>',
           "  </link>",
           f'  <joint name="{name}_joint" type="continuous"><parent link="{parent}"/>'
           f'<child link="{name}"/>{origin}<axis xyz="0 0 1"/>'
           f'<dynamics damping="{m.back_emf_damping:.9g}" friction="{m.friction_torque:.9g}"/>'
           f'<limit effort="{m.max_torque:.9g}" velocity="{m.top_speed:.9g}"/></joint>']
    for r in d.rollers:
        mesh = f'<geometry><mesh filename="{meshes}roller_{r.kind}_hull.stl"/></geometry>'
        roller = f"{name}_{r.name}"
        out += [f'  <link name="{roller}">{_inertial(d.collision.rollers[r.kind].inertia)}',
                f'    <visual>{mesh}<material name="cover"/></visual>{_collisions(d, r.kind, mesh)}',
                "  </link>",
                f'  <joint name="{roller}_joint" type="continuous"><parent link="{name}"/>'
                f'<child link="{roller}"/>{_origin(r.pos_m, r.rotation)}<axis xyz="0 0 1"/></joint>',
                f'  <gazebo reference="{roller}"><mu1>{d.friction:g}</mu1><mu2>{d.friction:g}</mu2></gazebo>']
    return out


def _collisions(d: BaseDescription, kind: str, mesh: str) -> str:
    """A roller's collision elements (`omniwheel.sim.shapes`); URDF has no capsule, so a
    capsule is its cylinder and a sphere at each end."""
    eye = np.eye(3)
    out = []
    for s in collision_shapes(d, kind):
        if s.kind == "hull":
            out.append(f"<collision>{mesh}</collision>")
        elif s.kind == "capsule":
            out.append(f'<collision><geometry><cylinder radius="{s.radius_m:.9g}" '
                       f'length="{2 * s.half_length_m:.9g}"/></geometry></collision>')
            out += [f'<collision>{_origin((0, 0, z), eye)}<geometry><sphere radius="{s.radius_m:.9g}"/></geometry>'
                    "</collision>" for z in (-s.half_length_m, s.half_length_m)]
        else:
            out.append(f'<collision>{_origin((0, 0, s.z_m), eye)}<geometry><sphere radius="{s.radius_m:.9g}"/>'
                       "</geometry></collision>")
    return "".join(out)


MATERIALS = ['  <material name="cover"><color rgba="0.85 0.45 0.2 1"/></material>',
             '  <material name="aluminium"><color rgba="0.72 0.75 0.8 1"/></material>']


def base_link(d: BaseDescription) -> list[str]:
    eye = np.eye(3)
    top = d.chassis_z_m
    chassis = f'<geometry><cylinder radius="{d.body_radius_m:.6g}" length="0.02"/></geometry>'
    return [f'  <link name="base_link">{_inertial(d.body)}',
            f"    <visual>{_origin((0, 0, top), eye)}{chassis}</visual>",
            f"    <collision>{_origin((0, 0, top), eye)}{chassis}</collision>",
            "  </link>"]


def base_urdf(d: BaseDescription, meshes: str = "meshes/", control: list[str] | None = None) -> str:
    out = ['<?xml version="1.0"?>', f'<robot name="{d.name}">', *MATERIALS, *base_link(d)]
    for w in d.wheels:
        out += wheel_links(d, w.name, "base_link", origin(w.pos_m, w.rotation), meshes)
    out += (control or []) + ["</robot>", ""]
    return "\n".join(out)


def origin(pos, R) -> str:
    """An <origin> element: a position in m and a rotation as URDF's roll, pitch, yaw."""
    return _origin(pos, R)
