"""The wheel as xacro macros, for a robot of the user's own: `urdf/omniwheel_wheel.xacro`
in the ROS 2 description package holds

- `omniwheel_wheel` (name, parent, mesh_dir, and an <origin> block): the hub link, the
  continuous joint `<name>_joint` that drives it from `parent`, and every roller's link and
  joint, exactly as the base's URDF has them;
- `omniwheel_wheel_ros2_control` (name): that wheel's joints in a ros2_control block.

`urdf/<robot>.urdf.xacro` builds the base from them, with a `use_mock_hardware` argument as
the ros2_control demos have (mock_components/GenericSystem in place of Gazebo's system, and no
Gazebo plugin); `urdf/example_four_wheel_robot.urdf.xacro` is a robot of four of these wheels
on a chassis of its own, the example the README walks through.  The macros' links, joints,
inertias and dynamics are written by the same functions as the base's URDF
(`omniwheel.sim.urdf`), so the base through xacro is the base.
"""

from __future__ import annotations

from omniwheel.sim.model import BaseDescription, example_chassis, example_mounts
from omniwheel.sim.urdf import MATERIALS, base_link, gazebo_control, origin, roller_states, wheel_command, wheel_links

XMLNS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
WHEEL_MACROS = "omniwheel_wheel.xacro"
EXAMPLE = "example_four_wheel_robot.urdf.xacro"


def xacro_paths(name: str) -> tuple[str, ...]:
    """The xacro files, by path inside the description package of a robot of this name."""
    return (f"urdf/{WHEEL_MACROS}", f"urdf/{name}.urdf.xacro", f"urdf/{EXAMPLE}")


def wheel_macros(d: BaseDescription, package: str) -> str:
    links = wheel_links(d, "${name}", "${parent}", '<xacro:insert_block name="origin"/>', "${mesh_dir}")
    return "\n".join([
        '<?xml version="1.0"?>',
        f"<!-- one omni wheel of {d.name} ({len(d.rollers)} rollers), made by omniwheel; SI units, the wheel's",
        "     joint axis along its local z (the hub's axis), positive turning it anticlockwise seen from +z -->",
        f"<robot {XMLNS}>",
        *MATERIALS,
        f"  <xacro:macro name=\"omniwheel_wheel\" params=\"name parent mesh_dir:='package://{package}/meshes/' "
        "*origin\">",
        *("  " + line for line in links),
        "  </xacro:macro>",
        '  <xacro:macro name="omniwheel_wheel_ros2_control" params="name">',
        *("  " + line for line in wheel_command(d, "${name}") + roller_states(d, "${name}")),
        "  </xacro:macro>",
        "</robot>", ""])


def _control_block(names: list[str], block: str = "GazeboSimSystem", parameters: str | None = None) -> list[str]:
    """A ros2_control block of these wheels, its hardware Gazebo's or, with use_mock_hardware,
    ros2_control's mock; with `parameters`, Gazebo's plugin that runs the controller manager."""
    out = [f'  <ros2_control name="{block}" type="system">',
           '    <hardware><xacro:if value="$(arg use_mock_hardware)"><plugin>mock_components/GenericSystem</plugin>'
           '</xacro:if><xacro:unless value="$(arg use_mock_hardware)"><plugin>gz_ros2_control/GazeboSimSystem'
           '</plugin></xacro:unless></hardware>']
    out += [f'    <xacro:omniwheel_wheel_ros2_control name="{n}"/>' for n in names]
    out.append("  </ros2_control>")
    if parameters is not None:
        out += ['  <xacro:unless value="$(arg use_mock_hardware)">', "  " + gazebo_control(parameters),
                "  </xacro:unless>"]
    return out


def base_xacro(d: BaseDescription, package: str) -> str:
    """The base of `omniwheel.sim.urdf.base_urdf`, its wheels by the macro."""
    parameters = f"$(find {package})/config/controllers.yaml"
    out = ['<?xml version="1.0"?>', f'<robot name="{d.name}" {XMLNS}>',
           '  <xacro:arg name="use_mock_hardware" default="false"/>',
           f'  <xacro:include filename="$(find {package})/urdf/{WHEEL_MACROS}"/>', *base_link(d)]
    for w in d.wheels:
        out += [f'  <xacro:omniwheel_wheel name="{w.name}" parent="base_link">',
                f"    {origin(w.pos_m, w.rotation)}",
                "  </xacro:omniwheel_wheel>"]
    out += _control_block([w.name for w in d.wheels], parameters=parameters)
    out += ["</robot>", ""]
    return "\n".join(out)


def example_xacro(d: BaseDescription, package: str) -> str:
    """A robot of the user's own: a box chassis and four of these wheels round it
    (`omniwheel.sim.model.example_mounts`), their axles pointing out from its centre."""
    chassis = example_chassis(d)
    mass, box, z = chassis.mass_kg, chassis.size_m, chassis.centre_z_m
    ixx, iyy, izz = (mass / 12 * (box[1] ** 2 + box[2] ** 2), mass / 12 * (box[0] ** 2 + box[2] ** 2),
                     mass / 12 * (box[0] ** 2 + box[1] ** 2))
    out = ['<?xml version="1.0"?>',
           f"<!-- a robot of four {d.name} wheels on a chassis of its own: what a user's URDF takes",
           f"     from omniwheel's macros (urdf/{WHEEL_MACROS}) -->",
           f'<robot name="four_omniwheel_robot" {XMLNS}>',
           '  <xacro:arg name="use_mock_hardware" default="true"/>',
           f"  <xacro:arg name=\"mesh_dir\" default=\"package://{package}/meshes/\"/>",
           f'  <xacro:include filename="$(find {package})/urdf/{WHEEL_MACROS}"/>',
           '  <link name="base_link">',
           f'    <inertial><origin xyz="0 0 {z:.6g}" rpy="0 0 0"/><mass value="{mass:g}"/>'
           f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>',
           f'    <visual><origin xyz="0 0 {z:.6g}" rpy="0 0 0"/><geometry><box size="{box[0]:.6g} {box[1]:.6g} '
           f'{box[2]:.6g}"/></geometry></visual>',
           f'    <collision><origin xyz="0 0 {z:.6g}" rpy="0 0 0"/><geometry><box size="{box[0]:.6g} '
           f'{box[1]:.6g} {box[2]:.6g}"/></geometry></collision>',
           "  </link>"]
    names = []
    for w in example_mounts(d):
        names.append(w.name)
        out += [f'  <xacro:omniwheel_wheel name="{w.name}" parent="base_link" mesh_dir="$(arg mesh_dir)">',
                f"    {origin(w.pos_m, w.rotation)}",
                "  </xacro:omniwheel_wheel>"]
    out += [*_control_block(names, "four_wheels"), "</robot>", ""]
    return "\n".join(out)


def xacro_files(d: BaseDescription, package: str) -> dict[str, str]:
    return {f"urdf/{WHEEL_MACROS}": wheel_macros(d, package), f"urdf/{d.name}.urdf.xacro": base_xacro(d, package),
            f"urdf/{EXAMPLE}": example_xacro(d, package)}
