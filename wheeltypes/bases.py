"""The bases a wheel type rides in the type comparison (`omniwheel.checks.compare`,
`omniwheel.sim.types_base`): where its wheels sit, how they are driven for the
vibration run, and how evenly the base translates.

The omni types ride the APR's three wheels 120 deg apart, driving sideways to the
left with the back wheel at the run's speed (the front two at half of it, their
rollers spinning); mecanum rides four wheels of opposed hands at the corners of a
square, driving straight ahead, where its rollers do not spin.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

Mount = tuple[str, np.ndarray, np.ndarray, bool]  # name, position (m), the wheel frame's rotation, mirrored


class ThreeWheelBase:
    """The APR's base: three omni wheels 120 deg apart."""

    def isotropy(self, wheel: Any) -> tuple[float, str]:
        return 1.0, "three wheels 120 deg apart: M^T M = diag(3/2, 3/2, 3 R^2)"

    def mounts(self, apr: Any) -> list[Mount]:
        return [(w.name, np.array(w.pos_m[:2] + (0.0,)), w.rotation, False) for w in apr.wheels]

    def drive(self, apr: Any, w: float) -> tuple[np.ndarray, int, int]:
        """(every wheel's speed, rad/s; the leading wheel's index; the velocity index across the path)."""
        from omniwheel.kinematics.base import wheel_speeds_from_body_twist

        return apr.joint_velocity(wheel_speeds_from_body_twist(apr.geometry, 0.0, w * apr.wheel_radius_m, 0.0)), 2, 0


class FourWheelMecanumBase:
    """Four mecanum wheels of opposed hands at the corners of a square."""

    def isotropy(self, wheel: Any) -> tuple[float, str]:
        g = math.radians(wheel.roller_angle_deg)
        return 1 / math.tan(g), "four wheels, opposed hands: rows (1, +-cot angle)"

    def mounts(self, apr: Any) -> list[Mount]:
        a = apr.geometry.radius_m * math.cos(math.pi / 6)
        mounts = [("wheel_fl", (a, a, 0.0), True), ("wheel_fr", (a, -a, 0.0), False),
                  ("wheel_rl", (-a, a, 0.0), False), ("wheel_rr", (-a, -a, 0.0), True)]
        # the wheel's axis along +y, x up: a positive joint speed rolls it forward
        R_w = np.column_stack([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        return [(n, np.array(p), R_w, m) for n, p, m in mounts]

    def drive(self, apr: Any, w: float) -> tuple[float, int, int]:
        return w, 0, 1  # straight ahead: every wheel the same, no roller spins
