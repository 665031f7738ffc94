"""Kinematics of the three-wheel holonomic base (the paper's Eq. 2 and 9-11)."""

from omniwheel.kinematics.base import (
                   BaseGeometry,
                   body_twist_from_wheel_speeds,
                   integrate_odometry,
                   paper_direct,
                   wheel_speeds_from_body_twist,
)

__all__ = ["BaseGeometry", "body_twist_from_wheel_speeds", "integrate_odometry", "paper_direct",
           "wheel_speeds_from_body_twist"]
