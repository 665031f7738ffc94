"""The README written into DIR/sim: a model directory is documentation."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from omniwheel.sim.model import BaseDescription
from omniwheel.sim.motor import MAX_DUTY, RPM

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult


def file_rows(d: BaseDescription) -> tuple[tuple[str, str], ...]:
    """The sim folder's files and what each is for, as the README's table lists them."""
    return (
        ('`scene.xml`',
         'MuJoCo: the base on a floor (includes `base.xml`)'),
        ('`base.xml`',
         'MuJoCo (MJCF): the base alone, a free body'),
        ('`wheel_rig.xml`',
         'MuJoCo: one wheel on a carriage, for measuring its rolling radius'),
        ('`wheel.xml`, `example_four_wheel_robot.xml`',
         'MuJoCo: one wheel to attach under a body of your model (`MjSpec.attach` with a prefix per '
         'wheel; classes named `omniwheel_*`; rollers that touch only geoms whose contype holds 2, '
         'so give your floor `contype="3"`), and a robot of four of them written out with the '
         'meshes once'),
        ('`base.urdf`',
         'URDF (ROS): continuous joints for wheels and rollers'),
        ('`base.sdf`',
         'SDF 1.9 (Gazebo): the same bodies and joints'),
        (f"`ros2/{d.name}_description/`",
         'ROS 2 description package: URDF with `<ros2_control>` (gz_ros2_control), `package://` '
         'meshes, `config/controllers.yaml` (omni_wheel_drive_controller, joint_state_broadcaster, '
         'simulated time), launch files for RViz and Gazebo; the wheel as xacro macros for a robot '
         'of your own (`urdf/omniwheel_wheel.xacro`), the base made from them '
         '(`use_mock_hardware`), and a four-wheel example'),
        (f"`gazebo/{d.name}/`",
         'Gazebo model folder: `model.config`, `model.sdf` with `model://` meshes and the drive '
         'plugins (JointController per wheel with the PI as force commands, joint-state and '
         'odometry publishers)'),
        ('`usd/base.usda`, `usd/scene.usda`, `usd/wheel_hub_visual.usdc`',
         'OpenUSD (Isaac Sim): UsdPhysics rigid bodies, revolute joints, velocity drives on the '
         "wheels, convex-hull colliders, each wheel's hub, brackets and axles drawn from the binary "
         'layer; the scene adds a floor and gravity'),
        ('`usd/wheel.usda`, `usd/example_four_wheel_robot.usda`',
         "one wheel as an OpenUSD asset to reference under a robot's prim (hub, rollers, their "
         "joints; the drive joint is the robot's), and a robot of four of them on a box chassis"),
        ('`wheel.json`',
         'what kinematics code needs of one wheel: rolling radius, width, roller poses, spans, gaps'),
        ('`meshes/roller_*_hull.stl`, `.obj`',
         "each roller's convex collision hull, metres"),
        ('`meshes/wheel_hub_visual.stl`',
         'brackets, hub plates and axles: visual only'),
    )


def sim_readme(d: BaseDescription, result: BuildResult) -> str:
    files = "\n".join(f"| {f} | {what} |" for f, what in file_rows(d))
    rows = "\n".join(
        f"| {k} | {len(c.hull_m.vertices)} | {c.deviation_mm:.4f} mm{' (capped)' if c.capped else ''} | "
        f"{c.inertia.mass_kg * 1000:.1f} g | r {c.cylinder['radius_m'] * 1000:.2f}, half-length "
        f"{c.cylinder['half_length_m'] * 1000:.2f} mm (up to {c.cylinder['largest_excess_mm']:.2f} mm proud) |"
        for k, c in d.collision.rollers.items())
    wheels = "\n".join(f"| {w.name} | {math.degrees(w.angle_rad):+.0f} deg | "
                       f"({w.pos_m[0]:.4f}, {w.pos_m[1]:.4f}, {w.pos_m[2]:.4f}) m |" for w in d.wheels)
    return f"""# {d.name}: simulator descriptions

Made by omniwheel from the same spec as the CAD files. SI units throughout.

| file | for |
| --- | --- |
{files}

## Frames

Robot frame (REP 103): x forward, y left, z up, origin on the floor under the
robot's centre. Each wheel's frame is the CAD's wheel frame with z (its axis)
pointing radially outward and x up; roller 0 is the {result.layout.ring.module.title} on top. Roller
frames have z along the roller's axis.

| wheel | angle | centre |
| --- | --- | --- |
{wheels}

A positive wheel-joint velocity drives the robot clockwise about its centre
(the ROS 2 controller's convention for outward axes). The rim speeds of the
paper's inverse model (counter-clockwise positive) map to joint velocities as
`-v / {d.wheel_radius_m:.7f}` rad/s.

## Modelling choices

- Every roller is a body with a hinge on its own axis and one convex mesh geom.
  A barrel is convex, so its hull is exact up to tessellation: the deviation
  below is measured against the exact barrel. Hulls are not capped
  (MuJoCo's `maxhullvert` is left unlimited): a cap of 8-32 vertices spoils
  the rolling.
- Each hull is turned half a facet about its axis, so that a roller at rest
  stands on a facet rather than balancing on a ridge of vertices.
- Roller contacts: `solref {d.contact.solref}` ({1000 * d.contact.timeconst_s:g} ms, critically damped) and `solimp
  0.945 0.97 0.001`, on a {1000 * d.contact.timestep_s:g} ms step. A wheel whose rollers hand the
  floor over one at a time (the APR's) gets 12 ms on a 1 ms step, which the chassis stands about
  53 um deep in; one where two rollers touch the floor at once (a double row, a mecanum wheel) gets
  3 ms on a 0.25 ms step, since the sink, as the square of the time constant, changes as the load
  is handed over (see `omniwheel.sim.contacts`). The rollers
  have `priority 1`, so that every contact takes these, on whatever floor a
  scene gives them: at equal priority MuJoCo mixes the two geoms' values, and
  with its defaults on both (20 ms, 0.9-0.95) the chassis ripple measured
  179 um against the contact trace's 11, with a stiff 4 ms / 0.99 contact
  21 um, with these 12.6 um.
- Rollers and the chassis disc collide with the floor and with anything of
  MuJoCo's default collision class, never with each other
  (`contype 2 / conaffinity 1` against the floor's `1 / 2`); they are in geom
  group 0, which the default viewer shows.
- Hub, brackets and axles are visuals that do not collide.
- `sim.collision` = `{d.roller_geoms}`: rollers collide by their hulls (`hull`),
  a capsule (`capsule`) or a row of `sim.spheres` inscribed spheres
  (`spheres`), the hull then a visual. The lighter models run faster and roll
  far less true: `omniwheel simulate --experiment collision` measures each on
  this design (chassis ripple, rolling radius, drift over 1000 mm, real-time
  factor) into `simulation/README.md`. URDF, SDF and USD collide by the same
  shapes (URDF, which has no capsule, by its cylinder and a sphere at each end;
  USD draws the hull with its collision off).
- Inertials are explicit: rollers (aluminium barrel and cover) and the wheel
  hub (brackets, hub plates, axles) from the parts' exact volumes; the body is
  the rest of the robot's {result.spec.base.robot_mass:g} kg
  ({d.body.mass_kg:.2f} kg), a solid cylinder with its centre of mass
  {result.spec.base.com_height:g} mm above the floor.
- Wheel hinges carry the paper's drive, fitted to its measured runs
  (`omniwheel.sim.motor`): a 12 V geared DC motor of {d.drive.stall_torque:.1f} N m stall
  torque and {d.drive.free_speed / RPM:.1f} rpm free speed at the wheel, its back-EMF as joint
  damping ({d.drive.back_emf_damping:.3f} N m s/rad) and its gearbox's friction as
  frictionloss ({d.drive.friction_torque:.2f} N m), a friction constraint as stiff
  as the step allows (solreffriction two steps, solimpfriction 0.99), so that a
  torque under it holds the wheel where MuJoCo's softer default lets it creep.
  The actuator is the paper's PI speed
  loop: ctrl is the wheel's target speed in rad/s (up to {d.drive.top_speed:.3f}, what
  {MAX_DUTY:g} % duty gives), the force KI' times the integrated speed error
  (KI' = {d.drive.integral_gain:.3f} N m/rad), held at {d.drive.max_torque:.1f} N m. It reaches 80 %
  of a step in about 1 s, as the paper's loop does, so that the wheels do not spin
  on the floor, which takes {d.drive.traction_torque:.1f} N m per wheel.
  MJCF cannot clamp the integral: a wheel held still winds it up without end and
  lurches when let go. Gazebo's JointController clamps it at the torque limit
  (`i_max`); to match it, call `clamp_integrals(data, integrals(model))` from
  `omniwheel.sim.windup` after each `mj_step`, as omniwheel's own runs do: a held
  wheel then keeps at most {d.drive.max_torque:.1f} N m of integral, so it turns at most
  {d.drive.max_torque / d.drive.integral_gain:.2f} rad when let go with a zero target.
- Sensors: `imu_accel`, `imu_gyro`, `imu_quat` (site `imu` at the centre of
  mass), `base_pos`, `base_quat`, `base_linvel`, `base_angvel`, and per wheel
  `wheel_N_angle` and `wheel_N_speed`. Keyframe `rest`: the robot standing on
  the floor, every joint at zero (also the model's initial pose).
- wheel_radius = {d.wheel_radius_m:.7f} m is the mean wheel-centre height of the
  contact trace (the running circle is {d.running_radius_m:.4f} m): a wrong
  wheel_radius makes a robot drift.

| roller | hull vertices | deviation | mass | cylinder fallback |
| --- | --- | --- | --- | --- |
{rows}
"""
