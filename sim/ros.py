"""ROS 2 ros2_control configuration for omni_wheel_drive_controller.

The controller numbers wheels anticlockwise from `wheel_offset` (the first
wheel's angle from +x) and takes a positive wheel velocity with the joint axis
pointing radially outward -- the axes of base.urdf.  Wheel 1 (+60 deg) comes
first, then wheel 3 (180 deg), then wheel 2 (300 deg).
"""

from __future__ import annotations

import math

from .model import BaseDescription


def ros_controller_yaml(d: BaseDescription) -> str:
    order = sorted(d.wheels, key=lambda w: (w.angle_rad - d.wheels[0].angle_rad) % (2 * math.pi))
    names = ", ".join(f"{w.name}_joint" for w in order)
    return f"""# omni_wheel_drive_controller for {d.name}; SI units
controller_manager:
  ros__parameters:
    update_rate: 100
    omni_wheel_drive_controller:
      type: omni_wheel_drive_controller/OmniWheelDriveController

omni_wheel_drive_controller:
  ros__parameters:
    wheel_names: [{names}]
    wheel_offset: {d.wheels[0].angle_rad % (2 * math.pi):.12g}  # rad: wheel 1 at +60 deg, the rest anticlockwise
    robot_radius: {d.geometry.radius_m:.12g}  # m, robot centre to wheel centre
    wheel_radius: {d.wheel_radius_m:.12g}  # m, the rolling radius of the contact trace (mean height)
    base_frame_id: base_link
    odom_frame_id: odom
"""
