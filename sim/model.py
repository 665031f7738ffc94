"""The base as simulators see it: bodies, joints and frames in SI units.

Robot frame (REP 103): x forward, y left, z up, origin on the floor below the
robot's centre.  Wheel i sits at angle p_i (the paper's three: wheel 1 +60 deg
front-left, wheel 2 -60 deg front-right, wheel 3 180 deg back; `base.wheels`
evenly spaced the same way, `omniwheel.kinematics.base.wheel_angles_deg`),
`base.radius` from the centre, its centre at the wheel's running radius above the floor.  Each
wheel's own frame is the wheel frame of the CAD (z its axis): here z points
radially outward, as ROS 2's omni_wheel_drive_controller expects, and x
points up, so roller 0 starts on top.  A positive wheel-joint velocity then
drives the robot clockwise about its centre: the rim speed of the kinematics
(`omniwheel.kinematics`, counter-clockwise positive) is -joint velocity x
rolling radius.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from omniwheel.core.errors import DesignError
from omniwheel.export.collision import BodyInertia, CollisionModel
from omniwheel.kinematics.base import BaseGeometry, wheel_angles_deg
from omniwheel.sim.contacts import ONE_AT_A_TIME, ContactModel, contact_model
from omniwheel.sim.motor import Drive, fitted_drive

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult


ROBOT_NAME = "omniwheel_apr_base"  # the model's name in every simulator format, and its packages'


@dataclass(frozen=True)
class RollerJoint:
    name: str  # e.g. "wheel_1_roller_03"
    kind: str
    pos_m: tuple[float, float, float]  # in the wheel frame
    rotation: np.ndarray  # roller frame -> wheel frame (z: the roller's axis)


@dataclass(frozen=True)
class WheelMount:
    name: str  # "wheel_1"
    angle_rad: float  # position angle about the robot centre
    pos_m: tuple[float, float, float]  # wheel centre in the robot frame
    rotation: np.ndarray  # wheel frame -> robot frame (z radially outward, x up)


@dataclass(frozen=True)
class BaseDescription:
    name: str
    geometry: BaseGeometry
    wheel_radius_m: float  # the rolling radius: the contact trace's mean height
    running_radius_m: float
    wheels: tuple[WheelMount, ...]
    rollers: tuple[RollerJoint, ...]  # one wheel's rollers (the same in every wheel)
    body: BodyInertia  # the robot without its wheels, robot frame
    body_radius_m: float
    collision: CollisionModel
    friction: float
    drive: Drive  # each wheel's motor, gearbox and PI (`omniwheel.sim.motor`)
    rest_height_m: float  # the robot frame's height when the lowest hull vertex touches the floor
    roller_geoms: str = "hull"  # what rollers collide by in MJCF (`sim.collision`)
    contact: ContactModel = ONE_AT_A_TIME  # the rollers' floor contacts and the step (`omniwheel.sim.contacts`)

    @property
    def chassis_z_m(self) -> float:
        """Centre height of the chassis disc (20 mm thick, just above the wheels), robot frame."""
        return 2 * self.running_radius_m + 0.01

    def joint_velocity(self, rim_speed_m_s: np.ndarray) -> np.ndarray:
        """Wheel-joint velocities (rad/s) for rim speeds of the kinematics (wheels 1, 2, 3)."""
        return -np.asarray(rim_speed_m_s) / self.wheel_radius_m


def wheel_mounts(angles_deg, radius_m: float, height_m: float) -> list[WheelMount]:
    """Wheels round a robot's centre at these angles, `radius_m` out and `height_m` up, each
    axle pointing out from the centre (its local z) and its local x up."""
    wheels = []
    for i, deg in enumerate(angles_deg, start=1):
        p = math.radians(deg)
        z = np.array([math.cos(p), math.sin(p), 0.0])
        x = np.array([0.0, 0.0, 1.0])
        wheels.append(WheelMount(f"wheel_{i}", p, (radius_m * math.cos(p), radius_m * math.sin(p), height_m),
                                 np.column_stack([x, np.cross(z, x), z])))
    return wheels


EXAMPLE_ANGLES_DEG = (45.0, 135.0, 225.0, 315.0)  # the four wheels of the example robot of a user's own


@dataclass(frozen=True)
class ExampleChassis:
    """The example robot's chassis: a box over the wheels' centres, of a stated mass."""

    mass_kg: float
    size_m: tuple[float, float, float]
    centre_z_m: float


def example_chassis(d: BaseDescription) -> ExampleChassis:
    side = 1.2 * d.geometry.radius_m
    return ExampleChassis(8.0, (side, side, 0.06), d.wheels[0].pos_m[2] + d.wheel_radius_m * 0.5)


def example_mounts(d: BaseDescription) -> list[WheelMount]:
    """The example robot's four wheels: the base's radius and height, every 90 degrees from 45."""
    return wheel_mounts(EXAMPLE_ANGLES_DEG, d.geometry.radius_m, d.wheels[0].pos_m[2])


def base_description(result: BuildResult, collision: CollisionModel) -> BaseDescription:
    s = result.spec
    lay = result.layout
    R = s.base.radius * 1e-3
    r_roll = result.report.vibration.rolling_radius_mean_mm * 1e-3
    n = s.base.wheels
    wheels = wheel_mounts(wheel_angles_deg(n), R, r_roll)
    rollers = tuple(RollerJoint(r.body, r.kind, tuple(c * 1e-3 for c in r.centre_mm), r.rotation())
                    for r in lay.rollers)
    body_mass = s.base.robot_mass - n * collision.wheel_mass_kg
    if body_mass <= 0:
        raise DesignError("base mass", f"base.robot_mass {s.base.robot_mass:g} kg is not more than its {n} "
                          f"wheels ({n * collision.wheel_mass_kg:.2f} kg)", ("base.robot_mass", "base.wheels"))
    # the body as a solid cylinder of the base's footprint, its centre at the spec's height
    radius = R + lay.running_radius_mm * 1e-3 * 0.2
    height = 2 * s.base.com_height * 1e-3
    ixx = body_mass * (3 * radius**2 + height**2) / 12
    izz = body_mass * radius**2 / 2
    body = BodyInertia(body_mass, (0.0, 0.0, s.base.com_height * 1e-3),
                       ((ixx, 0.0, 0.0), (0.0, ixx, 0.0), (0.0, 0.0, izz)))
    spin = result.assembly.mass_properties().inertia_kg_m2[2][2]  # the wheel about its axis
    drive = fitted_drive(s.base.robot_mass, r_roll, s.sim.friction, wheel_spin_inertia=float(spin), wheels=n)
    return BaseDescription(name=ROBOT_NAME, geometry=BaseGeometry.even(R, n), wheel_radius_m=r_roll,
                           running_radius_m=lay.running_radius_mm * 1e-3, wheels=tuple(wheels),
                           rollers=rollers, body=body, body_radius_m=radius, collision=collision,
                           friction=s.sim.friction, drive=drive,
                           rest_height_m=rest_height(wheels, rollers, collision), roller_geoms=s.sim.collision,
                           contact=contact_model(lay))


def rest_height(wheels, rollers, collision: CollisionModel) -> float:
    """How far the robot frame is above the floor when its lowest collision vertex
    touches it, every joint at zero: the pose the model starts in."""
    lowest = math.inf
    for w in wheels:
        for r in rollers:
            v = collision.rollers[r.kind].hull_m.vertices
            in_wheel = v @ r.rotation.T + np.asarray(r.pos_m)
            z = (in_wheel @ w.rotation.T + np.asarray(w.pos_m))[:, 2]
            lowest = min(lowest, float(z.min()))
    return -lowest


def yaw(q) -> float:
    """Heading (rad) of a unit quaternion (w, x, y, z) about +z, as MuJoCo's free joints hold it."""
    return math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))


def pose6(pos, R: np.ndarray) -> str:
    """'x y z roll pitch yaw' as URDF origins and SDF poses write it."""
    return " ".join(f"{v:.12g}" for v in (*pos, *rpy(R)))


def rpy(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw (URDF/SDF: R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix."""
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    if abs(R[2, 0]) < 1 - 1e-12:
        roll = math.atan2(R[2, 1], R[2, 2])
        yaw = math.atan2(R[1, 0], R[0, 0])
    else:  # gimbal lock: put it all in yaw
        roll = 0.0
        yaw = math.atan2(-R[0, 1], R[1, 1])
    return roll, pitch, yaw
