"""The loads the wheel is designed for, from the spec: the one home of the
wheel's share of the robot's weight, its dynamic load and the drive's torque."""

from __future__ import annotations

from omniwheel.wheel.layout import Layout
from omniwheel.wheel.spec import Spec

G = 9.81  # m/s^2


def wheel_loads(spec: Spec) -> tuple[float, float, float]:
    """(W, F, mu): the wheel's share of the robot's weight and its dynamic load
    (`checks.dynamic_factor` times W), N; the floor's friction (`sim.friction`)."""
    W = spec.base.robot_mass * G / 3
    return W, spec.checks.dynamic_factor * W, spec.sim.friction


def design_torque(layout: Layout) -> float:
    """The torque the drive must carry, N mm: the floor's grip under the wheel's dynamic load."""
    _, F, mu = wheel_loads(layout.spec)
    return mu * F * layout.running_radius_mm
