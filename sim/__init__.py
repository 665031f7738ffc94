"""Simulator descriptions of the wheel and the three-wheel base (MJCF, URDF, SDF, ROS 2)."""
