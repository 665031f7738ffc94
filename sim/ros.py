"""The ROS 2 description package: DIR/sim/ros2/<name>_description.

It holds the URDF (meshes by `package://`, a `<ros2_control>` block for the
three wheel joints on gz_ros2_control), the controllers' parameters
(omni_wheel_drive_controller and joint_state_broadcaster, simulated time),
launch files for RViz and for Gazebo, and the meshes.  The URDF names its
controller parameters with `$(find ...)`, so the launch files read it through
xacro, as ROS 2 robots do.

omni_wheel_drive_controller numbers wheels anticlockwise from `wheel_offset`
(the first wheel's angle from +x) and takes a positive wheel velocity with the
joint axis pointing radially outward -- the axes of the URDF.  Wheel 1 (+60
deg) comes first, then wheel 3 (180 deg), then wheel 2 (300 deg).  The
controller is in ros2_controllers from 4.30.0 (Jazzy) and 5.5.0 (Kilted,
Rolling).
"""

from __future__ import annotations

import math

from omniwheel.sim.model import BaseDescription
from omniwheel.sim.urdf import base_urdf, ros2_control
from omniwheel.sim.xacro import EXAMPLE, WHEEL_MACROS, xacro_files, xacro_paths


def mesh_names(kinds: tuple[str, ...]) -> tuple[str, ...]:
    """The meshes the descriptions name: one hull per kind of roller, and the hub."""
    return (*(f"roller_{k}_hull.stl" for k in kinds), "wheel_hub_visual.stl")



CONTROLLER = "omni_wheel_drive_controller"


def package_name(d: BaseDescription | str) -> str:
    return f"{d if isinstance(d, str) else d.name}_description"


def package_paths(name: str) -> tuple[str, ...]:
    """The package's text files, by path inside it, for a robot of this name."""
    return ("package.xml", "CMakeLists.txt", f"urdf/{name}.urdf", *xacro_paths(name), "config/controllers.yaml",
            "launch/display.launch.py", "launch/gazebo.launch.py", "README.md", f"hooks/{package_name(name)}.dsv.in")


def package_files(d: BaseDescription) -> dict[str, str]:
    """Text files of the package, by path inside it (the meshes are the sim folder's)."""
    pkg = package_name(d)
    control = ros2_control(d, "gz_ros2_control/GazeboSimSystem", f"$(find {pkg})/config/controllers.yaml")
    return {
        "package.xml": package_xml(d),
        "CMakeLists.txt": cmakelists(d),
        f"urdf/{d.name}.urdf": base_urdf(d, meshes=f"package://{pkg}/meshes/", control=control),
        **xacro_files(d, pkg),
        "config/controllers.yaml": controllers_yaml(d),
        "launch/display.launch.py": display_launch(d),
        "launch/gazebo.launch.py": gazebo_launch(d),
        "README.md": package_readme(d),
        f"hooks/{pkg}.dsv.in": "prepend-non-duplicate;GZ_SIM_RESOURCE_PATH;share\n",
    }


def package_xml(d: BaseDescription) -> str:
    runs = ("robot_state_publisher", "joint_state_publisher_gui", "rviz2", "xacro", "ros_gz_sim", "ros_gz_bridge",
            "gz_ros2_control", "controller_manager", "joint_state_broadcaster", CONTROLLER)
    deps = "\n".join(f"  <exec_depend>{p}</exec_depend>" for p in runs)
    return f"""<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>{package_name(d)}</name>
  <version>0.1.0</version>
  <description>URDF, meshes, ros2_control parameters and launch files of {d.name}, made by omniwheel</description>
  <maintainer email="omniwheel@example.invalid">omniwheel</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
{deps}
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
"""


def cmakelists(d: BaseDescription) -> str:
    return f"""cmake_minimum_required(VERSION 3.8)
project({package_name(d)} NONE)
find_package(ament_cmake REQUIRED)
install(DIRECTORY config launch meshes urdf DESTINATION share/${{PROJECT_NAME}})
# Gazebo finds the meshes' package:// URIs through GZ_SIM_RESOURCE_PATH
ament_environment_hooks("${{CMAKE_CURRENT_SOURCE_DIR}}/hooks/${{PROJECT_NAME}}.dsv.in")
ament_package()
"""


def controllers_yaml(d: BaseDescription) -> str:
    order = sorted(d.wheels, key=lambda w: (w.angle_rad - d.wheels[0].angle_rad) % (2 * math.pi))
    names = ", ".join(f"{w.name}_joint" for w in order)
    first = math.degrees(d.wheels[0].angle_rad)
    return f"""# ros2_control for {d.name}; SI units
controller_manager:
  ros__parameters:
    update_rate: 100
    use_sim_time: true
    joint_state_broadcaster:
      type: joint_state_broadcaster/JointStateBroadcaster
    {CONTROLLER}:
      type: {CONTROLLER}/OmniWheelDriveController

joint_state_broadcaster:
  ros__parameters:
    use_sim_time: true

{CONTROLLER}:
  ros__parameters:
    use_sim_time: true
    wheel_names: [{names}]
    wheel_offset: {d.wheels[0].angle_rad % (2 * math.pi):.12g}  # rad: wheel 1 at {first:+g} deg, the rest anticlockwise
    robot_radius: {d.geometry.radius_m:.12g}  # m, robot centre to wheel centre
    wheel_radius: {d.wheel_radius_m:.12g}  # m, the rolling radius of the contact trace (mean height)
    base_frame_id: base_link
    odom_frame_id: odom
"""


_LAUNCH_HEAD = '''"""{doc}"""

from launch import LaunchDescription
from launch.substitutions import Command, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

PACKAGE = "{pkg}"
URDF = PathJoinSubstitution([FindPackageShare(PACKAGE), "urdf", "{name}.urdf"])
'''


def display_launch(d: BaseDescription) -> str:
    head = _LAUNCH_HEAD.format(doc="The base in RViz, its joints on sliders.", pkg=package_name(d), name=d.name)
    return head + '''

def generate_launch_description():
    description = ParameterValue(Command(["xacro ", URDF]), value_type=str)
    return LaunchDescription([
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             parameters=[{"robot_description": description}]),
        Node(package="joint_state_publisher_gui", executable="joint_state_publisher_gui"),
        Node(package="rviz2", executable="rviz2"),
    ])
'''


def gazebo_launch(d: BaseDescription) -> str:
    head = _LAUNCH_HEAD.format(doc="The base in Gazebo on an empty floor, driven by omni_wheel_drive_controller "
                                   "(TwistStamped on /omni_wheel_drive_controller/cmd_vel).",
                               pkg=package_name(d), name=d.name)
    return head + f'''from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource


def generate_launch_description():
    description = ParameterValue(Command(["xacro ", URDF]), value_type=str)
    gazebo = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(PathJoinSubstitution([FindPackageShare("ros_gz_sim"), "launch",
                                                            "gz_sim.launch.py"])),
        launch_arguments={{"gz_args": "-r empty.sdf"}}.items())
    spawners = [Node(package="controller_manager", executable="spawner", arguments=[name])
                for name in ("joint_state_broadcaster", "{CONTROLLER}")]
    return LaunchDescription([
        gazebo,
        Node(package="robot_state_publisher", executable="robot_state_publisher",
             parameters=[{{"robot_description": description, "use_sim_time": True}}]),
        Node(package="ros_gz_bridge", executable="parameter_bridge",
             arguments=["/clock@rosgraph_msgs/msg/Clock[gz.msgs.Clock"]),
        Node(package="ros_gz_sim", executable="create",
             arguments=["-name", "{d.name}", "-topic", "robot_description", "-z", "{d.rest_height_m + 0.002:.6g}"]),
        *spawners,
    ])
'''


def package_readme(d: BaseDescription) -> str:
    pkg = package_name(d)
    return f"""# {pkg}

Made by omniwheel. Copy this folder into a ROS 2 workspace's `src`, then

    colcon build --packages-select {pkg} && source install/setup.bash
    ros2 launch {pkg} display.launch.py   # RViz
    ros2 launch {pkg} gazebo.launch.py    # Gazebo, driven by {CONTROLLER}

and drive it with a `geometry_msgs/msg/TwistStamped` on `/{CONTROLLER}/cmd_vel`
(linear x and y, angular z; the controller takes stamped twists only, so a plain
`Twist` there does nothing: put a teleop tool's Twist through `twist_stamper`), e.g.

    ros2 topic pub -r 20 /{CONTROLLER}/cmd_vel geometry_msgs/msg/TwistStamped \\
      "{{header: {{frame_id: base_link}}, twist: {{linear: {{x: 0.3}}}}}}"

`{CONTROLLER}` is in
ros2_controllers from 4.30.0 (Jazzy) and 5.5.0 (Kilted, Rolling). The wheel
joints take velocity commands (rad/s) through gz_ros2_control; every joint,
rollers included, is published by joint_state_broadcaster.

## The wheel on a robot of your own

`urdf/{WHEEL_MACROS}` holds the wheel as two xacro macros:

- `omniwheel_wheel` (`name`, `parent`, `mesh_dir`, and an `<origin>` block): the
  hub link `name`, the continuous joint `name_joint` that drives it from
  `parent`, and its {len(d.rollers)} rollers' links and joints. The joint turns about the
  wheel's local z; put that axis where your wheel's axle points.
- `omniwheel_wheel_ros2_control` (`name`): that wheel's joints inside your
  `<ros2_control>` block (velocity in; every joint's state out).

`urdf/{d.name}.urdf.xacro` is this base made from them, with a
`use_mock_hardware` argument as the ros2_control demos have
(`mock_components/GenericSystem` in place of Gazebo's system, and no Gazebo
plugin): `xacro urdf/{d.name}.urdf.xacro use_mock_hardware:=true`.
`urdf/{EXAMPLE}` is a robot of four of these wheels on a
chassis of its own, every 90 degrees from 45:

    <xacro:include filename="$(find {pkg})/urdf/{WHEEL_MACROS}"/>
    <xacro:omniwheel_wheel name="wheel_1" parent="base_link">
      <origin xyz="..." rpy="..."/>
    </xacro:omniwheel_wheel>
"""
