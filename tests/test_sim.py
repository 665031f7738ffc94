"""Collision model and simulator descriptions, proven in MuJoCo and read back by parsers."""

import json
import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest
import trimesh
import yaml
from reference import profile

from omniwheel.kinematics import BaseGeometry, wheel_speeds_from_body_twist


@pytest.fixture(scope="module")
def sim(default_out):
    return default_out / "sim"


@pytest.fixture(scope="module")
def wheel(sim):
    return json.loads((sim / "wheel.json").read_text())


@pytest.mark.parametrize("kind", ["big", "small"])
def test_roller_hulls_are_convex_in_metres_and_within_their_deviation(sim, wheel, default_build, kind):
    s = default_build.spec
    for ext in ("stl", "obj"):
        hull = trimesh.load(sim / "meshes" / f"roller_{kind}_hull.{ext}", file_type=ext)
        assert hull.is_watertight and hull.is_convex
        R = s.wheel.diameter / 2
        roller = getattr(s.rollers, kind)
        d = R - s.wheel.cover - roller.diameter / 2
        assert hull.extents[2] * 1000 == pytest.approx(roller.length, abs=1e-3)
        assert hull.extents[0] * 1000 == pytest.approx(2 * (R - d), abs=2 * s.sim.hull_tolerance)
    # every vertex on or inside the exact barrel, every facet within the stated deviation
    r, _ = profile(R, d, roller.length / 2, s.rollers.edge_fillet)
    v = hull.vertices * 1000
    rho = np.hypot(v[:, 0], v[:, 1])
    # on or inside, to the float32 of STL (1e-6 relative) times the profile's slope near its ends
    assert np.all(rho <= np.array([r(x) for x in v[:, 2]]) + 1e-4)
    tri = hull.vertices[hull.faces].mean(axis=1) * 1000
    x, rho_c = tri[:, 2], np.hypot(tri[:, 0], tri[:, 1])
    side = (np.abs(x) < roller.length / 2 - 1e-3) & (rho_c > 5)
    # distance from each facet centre to the exact profile, densely sampled
    h = roller.length / 2  # and finer towards the ends, where the fillet turns steep
    ends = h - np.geomspace(1e-9, 2 * s.rollers.edge_fillet, 20000)
    xs = np.concatenate([np.linspace(-h, h, 40001), ends, -ends])
    curve = np.column_stack([xs, [r(xx) for xx in xs]])
    pts = np.column_stack([x[side], rho_c[side]])
    from scipy.spatial import cKDTree

    gap = cKDTree(curve).query(pts)[0]
    info = wheel["roller_types"][kind]["collision"]
    assert gap.max() <= info["deviation_mm"] * 1.02 + 1e-4
    assert gap.max() >= info["deviation_mm"] * 0.5
    assert info["deviation_mm"] <= s.sim.hull_tolerance
    assert info["vertices"] == len(hull.vertices) and not info["capped"]


def test_capping_hull_vertices_costs_a_stated_deviation(default_build):
    from omniwheel.export.collision import collision_model
    from omniwheel.pipeline import build
    from omniwheel.wheel import load_spec

    capped = collision_model(build(load_spec(overrides=["sim.max_hull_vertices=200"]), simulated=False))
    full = collision_model(default_build)
    for kind in ("big", "small"):
        c = capped.rollers[kind]
        assert len(c.hull_m.vertices) <= 200 and c.capped
        assert c.deviation_mm > full.rollers[kind].deviation_mm


def test_a_hub_visual_past_mujocos_face_limit_is_shown_by_coarser_parts(default_build, monkeypatch, tmp_path):
    """A fine mesh.tolerance (0.001) made the hub's visual 215,784 faces, past the 200,000 MuJoCo reads,
    so every MuJoCo run failed; past the limit the visual takes the pictures' coarser parts, whose
    extent is the same, and MuJoCo loads it."""
    import mujoco

    from omniwheel.export import collision

    full = collision.collision_model(default_build)
    limit = len(full.hub_visual_m.faces) - 1  # as if this wheel's visual were one face past the limit
    monkeypatch.setattr(collision, "MUJOCO_MESH_FACES", limit)
    coarse = collision.collision_model(default_build)
    assert len(coarse.hub_visual_m.faces) <= limit
    assert coarse.hub_visual_m.bounds == pytest.approx(full.hub_visual_m.bounds, abs=2e-4)  # m: 0.1 mm facets
    path = tmp_path / "hub.stl"
    coarse.hub_visual_m.export(path)
    xml = (f'<mujoco><asset><mesh name="h" file="{path}"/></asset>'
           '<worldbody><geom type="mesh" mesh="h"/></worldbody></mujoco>')
    assert mujoco.MjModel.from_xml_string(xml).nmesh == 1


def test_roller_inertia_is_the_integral(wheel, default_build):
    """Axial moment of barrel + cover: pi/2 * sum(rho * integral (r_out^4 - r_in^4) dx)."""
    from scipy import integrate

    s = default_build.spec
    R, f = 150.0, s.rollers.edge_fillet
    d = 149.2 - 26.52 / 2
    h = 30.25
    rm, xt = profile(149.2, d, h, f)
    rr, xr = profile(R, d, h, f)
    design = default_build.rollers["small"].design  # bearing seats at the ends, a relief bore between
    seat, relief, depth = design.seat_radius, design.relief_radius, design.seat_depth
    metal = (integrate.quad(lambda x: rm(x) ** 4, -h, h, points=[-xt, xt], limit=200)[0]
             - 2 * depth * seat**4 - (2 * h - 2 * depth) * relief**4)
    cover = integrate.quad(lambda x: rr(x) ** 4 - rm(x) ** 4, -h, h, points=[-xt, xt, -xr, xr], limit=200)[0]
    Izz = math.pi / 2 * (s.materials.aluminium_density * metal + s.materials.cover_density * cover) * 1e-12
    assert wheel["roller_types"]["small"]["inertia_kg_m2"][2][2] == pytest.approx(Izz, rel=2e-3)


def test_wheel_json_gives_what_kinematics_needs(wheel, default_build):
    rep = default_build.report
    assert wheel["rolling_radius_m"]["mean"] == pytest.approx(rep.check("rolling_radius_mean").value / 1000)
    assert wheel["rolling_radius_m"]["min"] < wheel["rolling_radius_m"]["mean"] <= wheel["rolling_radius_m"]["max"]
    assert len(wheel["rollers"]) == 14 and wheel["width_m"] == pytest.approx(0.046)
    assert wheel["rim_gap_mm"] == pytest.approx(default_build.layout.rim_gap_mm)
    total = 7 * (wheel["roller_types"]["big"]["mass_kg"] + wheel["roller_types"]["small"]["mass_kg"])
    assert total + wheel["hub"]["mass_kg"] == pytest.approx(wheel["mass_kg"], rel=1e-9)


def _yaw(q):
    return math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))


@pytest.fixture(scope="module")
def mj(sim):
    model = mujoco.MjModel.from_xml_path(str(sim / "scene.xml"))
    return model, mujoco.MjData(model)


WHEELS = ("wheel_1", "wheel_2", "wheel_3")


def _drive(mj, wheel, vx, vy, w, settle=3.0, T=1.5):
    """From the rest keyframe, a step of the wheels' target speeds for a body twist;
    the velocity measured over T once the PI loops have settled."""
    model, data = mj
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    rim = wheel_speeds_from_body_twist(BaseGeometry(0.22), vx, vy, w)
    # positive joint velocity about a radially outward axis drives the rim clockwise
    data.ctrl[:] = -rim / wheel["rolling_radius_m"]["mean"]
    for _ in range(int(settle / model.opt.timestep)):
        mujoco.mj_step(model, data)
    p0, y0, t0 = data.qpos[:3].copy(), _yaw(data.qpos[3:7]), data.time
    for _ in range(int(T / model.opt.timestep)):
        mujoco.mj_step(model, data)
    dt = data.time - t0
    return (data.qpos[:3] - p0) / dt, (_yaw(data.qpos[3:7]) - y0) / dt, _yaw(data.qpos[3:7])


def test_mujoco_model_has_every_roller_on_a_hinge(mj):
    model, _ = mj
    assert model.nu == 3
    hinges = [model.joint(i).name for i in range(model.njnt) if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE]
    assert len(hinges) == 3 + 42
    # rollers of a wheel never collide with each other: only with the floor
    floor = model.geom("floor").id
    for g in range(model.ngeom):
        if g != floor and model.geom_contype[g]:
            assert not (model.geom_contype[g] & model.geom_conaffinity[g])
    # what collides is what the default viewer shows (groups 0-2): the rollers and the chassis
    colliding = [g for g in range(model.ngeom) if model.geom_contype[g] and g != floor]
    assert len(colliding) == 42 + 1 and all(model.geom_group[g] <= 2 for g in colliding)
    chassis = model.geom("chassis")
    assert model.geom_contype[chassis.id] & model.geom_conaffinity[floor] and chassis.bodyid[0] == model.body(
        "base_link").id


def test_the_actuators_are_the_fitted_drive_and_its_pi(mj, default_build):
    """Read back from the compiled model: the back-EMF damping, the friction, the PI's
    integral gain and torque limit are the paper's numbers through the fitted motor."""
    from omniwheel.sim.motor import PWM_PER_RPM, RPM, fitted_drive

    model, _ = mj
    s = default_build.spec
    d = fitted_drive(s.base.robot_mass, default_build.report.vibration.rolling_radius_mean_mm * 1e-3,
                     s.sim.friction, wheel_spin_inertia=default_build.assembly.mass_properties().inertia_kg_m2[2][2])
    for w in WHEELS:
        j, a = model.joint(f"{w}_joint"), model.actuator(f"{w}_motor")
        assert model.dof_damping[j.dofadr[0]] == pytest.approx(d.stall_torque / d.free_speed, rel=1e-6)
        assert model.dof_frictionloss[j.dofadr[0]] == pytest.approx(d.friction_torque, rel=1e-6)
        # 1.42 %/rpm of KI x the stall torque per % of duty, per rad/s (not rpm) of error
        ki = d.stall_torque * PWM_PER_RPM / 100 * 1.50 / RPM
        assert a.gainprm[0] == pytest.approx(ki, rel=1e-6) and a.biasprm[1] == pytest.approx(-ki, rel=1e-6)
        assert a.forcerange == pytest.approx([-0.95 * d.stall_torque, 0.95 * d.stall_torque], rel=1e-6)
        assert model.actuator_dyntype[a.id] == mujoco.mjtDyn.mjDYN_INTEGRATOR


@pytest.mark.parametrize("alpha_deg", [0, 45, 90, 135, 180, 225, 270, 315])
def test_base_moves_where_the_paper_s_inverse_model_says(mj, wheel, alpha_deg):
    """And the heading it keeps is the integral loops' answer to the gearbox friction:
    each loop's integral settles at T_c sgn(w_i) / KI' more lag, so the wheels' angles
    sum to -(T_c / KI') sum sgn(w_i), a heading of r T_c sum sgn(w_i) / (3 R KI')."""
    model, _ = mj
    a = math.radians(alpha_deg)
    v = 0.3
    vel, w, yaw = _drive(mj, wheel, v * math.cos(a), v * math.sin(a), 0.0)
    speed = math.hypot(vel[0], vel[1])
    direction = math.degrees(math.atan2(vel[1], vel[0]))
    assert speed == pytest.approx(v, rel=0.02)
    assert abs((direction - alpha_deg - math.degrees(yaw) + 180) % 360 - 180) < 1.0
    assert abs(vel[2]) < 1e-3
    r = wheel["rolling_radius_m"]["mean"]
    joint = -wheel_speeds_from_body_twist(BaseGeometry(0.22), v * math.cos(a), v * math.sin(a), 0.0) / r
    signs = sum(np.sign(np.round(joint, 9)))
    tc = model.dof_frictionloss[model.joint("wheel_1_joint").dofadr[0]]
    ki = model.actuator("wheel_1_motor").gainprm[0]
    expected = r * tc * signs / (3 * 0.22 * ki)
    assert yaw == pytest.approx(expected, abs=0.003)  # rad; 3 deg where one sign is left over


def test_base_rotates_in_place(mj, wheel):
    vel, w, _ = _drive(mj, wheel, 0.0, 0.0, 0.5, T=1.0)
    assert w == pytest.approx(0.5, rel=0.03)
    assert math.hypot(vel[0], vel[1]) < 0.01


def test_no_wheel_spins_on_a_step_to_0_7_m_s(mj, wheel):
    """The wheels' rims keep to the floor (rim speed against the base's motion at each
    wheel) through a step of the setpoints from rest to 0.7 m/s, in every direction."""
    model, data = mj
    g = BaseGeometry(0.22)
    r = wheel["rolling_radius_m"]["mean"]
    dofs = [model.joint(f"{w}_joint").dofadr[0] for w in WHEELS]
    for alpha in (0, 90, 210):
        a = math.radians(alpha)
        mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
        data.ctrl[:] = -wheel_speeds_from_body_twist(g, 0.7 * math.cos(a), 0.7 * math.sin(a), 0.0) / r
        worst = 0.0
        for _ in range(3000):
            mujoco.mj_step(model, data)
            yaw = _yaw(data.qpos[3:7])
            c, s = math.cos(yaw), math.sin(yaw)
            body = [c * data.qvel[0] + s * data.qvel[1], -s * data.qvel[0] + c * data.qvel[1], data.qvel[5]]
            worst = max(worst, np.abs(-data.qvel[dofs] * r - g.matrix @ body).max())
        assert worst < 0.007  # m/s, 1 % of the speed
        assert math.hypot(*data.qvel[:2]) == pytest.approx(0.7, rel=0.03)


def test_the_rest_pose_stays_still_with_the_motors_off(mj):
    model, data = mj
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    z0 = data.qpos[2]
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_ACTUATION)
    try:
        for _ in range(5000):  # 5 s
            mujoco.mj_step(model, data)
    finally:
        model.opt.disableflags = 0
    assert abs(math.degrees(_yaw(data.qpos[3:7]))) < 0.05
    assert math.hypot(*data.qpos[:2]) < 1e-3 and abs(data.qpos[2] - z0) < 2e-4
    assert np.abs(data.qvel[:6]).max() < 1e-3


def test_sensors_read_the_pose_the_imu_and_the_encoders(mj):
    model, data = mj
    names = {model.sensor(i).name for i in range(model.nsensor)}
    assert {"imu_accel", "imu_gyro", "imu_quat", "base_pos", "base_quat", "base_linvel", "base_angvel"} <= names
    assert {f"{w}_{q}" for w in WHEELS for q in ("angle", "speed")} <= names
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    for _ in range(500):
        mujoco.mj_step(model, data)
    # standing still, the accelerometer reads g upward and the pose sensor the base's position
    mujoco.mj_forward(model, data)  # the sensors of this state (a step reads them before it moves)
    assert data.sensor("imu_accel").data == pytest.approx([0, 0, 9.81], abs=0.02)
    assert data.sensor("base_pos").data == pytest.approx(data.qpos[:3], abs=1e-12)
    assert data.sensor("wheel_1_angle").data[0] == pytest.approx(data.qpos[model.joint("wheel_1_joint").qposadr[0]])


def test_the_rest_keyframe_puts_the_lowest_hull_vertex_on_the_floor(mj, sim):
    """A second method: the lowest vertex of every roller's collision mesh, placed by
    MuJoCo's own kinematics at the keyframe, is at the floor's height."""
    model, data = mj
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    mujoco.mj_kinematics(model, data)
    lowest = math.inf
    for g in range(model.ngeom):
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and model.geom_contype[g]:
            m = model.geom_dataid[g]
            v = model.mesh_vert[model.mesh_vertadr[m]:model.mesh_vertadr[m] + model.mesh_vertnum[m]]
            world = v @ data.geom_xmat[g].reshape(3, 3).T + data.geom_xpos[g]
            lowest = min(lowest, world[:, 2].min())
    assert lowest == pytest.approx(0.0, abs=1e-6)


def test_one_wheel_rolls_with_the_rolling_radius_of_wheel_json(sim, wheel, default_build):
    model = mujoco.MjModel.from_xml_path(str(sim / "wheel_rig.xml"))
    data = mujoco.MjData(model)
    # the rig carries a third of the robot, its wheel included
    assert sum(model.body_mass) == pytest.approx(default_build.spec.base.robot_mass / 3, rel=1e-6)
    for _ in range(300):
        mujoco.mj_step(model, data)
    data.ctrl[0] = 2.0
    for _ in range(1500):
        mujoco.mj_step(model, data)
    jx, jw = model.joint("slide_x").qposadr[0], model.joint("wheel_joint").qposadr[0]
    x0, a0 = data.qpos[jx], data.qpos[jw]
    for _ in range(5000):  # more than a revolution: every roller and every gap
        mujoco.mj_step(model, data)
    assert abs(data.qpos[jw] - a0) > 2 * math.pi
    measured = abs(data.qpos[jx] - x0) / abs(data.qpos[jw] - a0)
    assert measured == pytest.approx(wheel["rolling_radius_m"]["mean"], rel=5e-3)


def test_friction_is_the_same_in_every_format(sim, mj, default_build):
    mu = default_build.spec.sim.friction
    model, _ = mj
    for g in range(model.ngeom):
        if model.geom_contype[g]:
            assert model.geom_friction[g][0] == pytest.approx(mu)
    urdf = ET.parse(sim / "base.urdf").getroot()
    tags = urdf.findall("gazebo")
    assert len(tags) == 42 and all(float(t.find(k).text) == mu for t in tags for k in ("mu1", "mu2"))
    sdf = ET.parse(sim / "base.sdf").getroot()
    ode = list(sdf.iter("ode"))
    assert len(ode) == 42 and all(float(o.find(k).text) == mu for o in ode for k in ("mu", "mu2"))


def test_urdf_loads_with_every_mesh(sim):
    import yourdfpy

    urdf = yourdfpy.URDF.load(str(sim / "base.urdf"), load_meshes=True, build_scene_graph=True)
    assert len(urdf.link_map) == 1 + 3 + 42 and len(urdf.joint_map) == 3 + 42
    assert all(j.type == "continuous" for j in urdf.joint_map.values())
    meshes = [g.geometry.mesh.filename for link in urdf.link_map.values() for g in link.visuals + link.collisions
              if g.geometry.mesh is not None]
    assert meshes and all((sim / m).is_file() for m in meshes)
    assert len(urdf.scene.geometry) >= 3 + 42  # trimesh loaded every mesh
    # wheel 1 is front-left at 0.22 m, its axis radially outward
    T = urdf.get_transform("wheel_1", "base_link")
    assert T[:2, 3] == pytest.approx([0.11, 0.22 * math.sin(math.pi / 3)], abs=1e-9)
    assert T[:3, 2] == pytest.approx([0.5, math.sin(math.pi / 3), 0.0], abs=1e-9)


def test_sdf_parses_with_every_mesh(sim):
    root = ET.parse(sim / "base.sdf").getroot()
    model = root.find("model")
    assert root.get("version") == "1.9"
    assert len(model.findall("link")) == 46 and len(model.findall("joint")) == 45
    uris = [u.text for u in model.iter("uri")]
    assert len(uris) == 3 + 2 * 42 and all((sim / u).is_file() for u in uris)


def test_ros_controller_parameters_agree_with_the_model(sim, wheel):
    doc = yaml.safe_load((sim / "ros2" / "omniwheel_apr_base_description" / "config" / "controllers.yaml").read_text())
    p = doc["omni_wheel_drive_controller"]["ros__parameters"]
    assert p["robot_radius"] == pytest.approx(0.22)
    assert p["wheel_radius"] == pytest.approx(wheel["rolling_radius_m"]["mean"])
    # the controller's own kinematics (ros2_controllers odometry.cpp): w_i r = sin(t) vx - cos(t) vy - R wz,
    # t = wheel_offset + i 2pi/n in wheel_names order; ours: joint = -(rim speed) / r
    names = p["wheel_names"]
    rng = np.random.default_rng(3)
    for vx, vy, wz in rng.normal(size=(5, 3)):
        ours = -wheel_speeds_from_body_twist(BaseGeometry(0.22), vx, vy, wz) / p["wheel_radius"]
        for i, name in enumerate(names):
            t = p["wheel_offset"] + i * 2 * math.pi / len(names)
            ros = (math.sin(t) * vx - math.cos(t) * vy - p["robot_radius"] * wz) / p["wheel_radius"]
            assert ros == pytest.approx(ours[int(name.split("_")[1]) - 1], abs=1e-9)


def test_the_simulated_ripple_is_the_contact_trace_s(default_build):
    """MuJoCo's chassis, the base turning in place at the check's speed, rises and falls
    by the trace's ripple within the hulls' allowance, and at the roller transitions:
    its strongest lines are multiples of the 7 roller pairs, not the hulls' facets."""
    from omniwheel.sim.files import simulator
    from omniwheel.sim.ripple import chassis_ripple

    rep = default_build.report
    check = rep.check("sim_ripple")
    geometric = rep.check("ripple").value
    measured = chassis_ripple(simulator(default_build, drive="speed"), default_build.spec.checks.wheel_speed_rpm)
    assert measured.ripple_pp_um == pytest.approx(check.value, rel=1e-6)  # the same run, deterministic
    # the trace's dips are seen, and no more is added than the facets and the stated allowance:
    # the limit is the spec's alone, written before the run
    s = default_build.spec
    limit = geometric + 2 * s.sim.hull_tolerance * 1000 + s.checks.sim_ripple_allowance_um
    assert check.passed and 0.5 * geometric <= check.value <= limit
    assert check.limit == f"<= {limit:g}" and check.judged_by == "checks.sim_ripple_allowance_um"
    assert 0 < measured.static_drop_um < 200  # um: a soft contact, not a body sunk into the floor
    orders = measured.order[1:400]
    amps = measured.amplitude_um[1:400]
    strongest = orders[np.argsort(amps)[-4:]]
    assert all(o % 7 == 0 for o in strongest), strongest
    assert rep.check("sim_ripple_14_per_rev").value == pytest.approx(measured.amplitude_at(14), rel=1e-6)



def test_mujoco_s_default_contacts_fail_the_simulated_ripple(default_build, monkeypatch):
    """Soft contacts sink and ring at the trace's corners; the limit, fixed from the design and
    the spec before the run, does not widen with them (it once added the run's own static
    penetration and a give that grew with the contacts' time constant, and passed them)."""
    from omniwheel.sim import mjcf, model
    from omniwheel.sim.contacts import ContactModel
    from omniwheel.sim.files import simulator
    from omniwheel.sim.ripple import chassis_ripple

    s = default_build.spec
    limit = default_build.report.check("ripple").value + 2 * s.sim.hull_tolerance * 1000 \
        + s.checks.sim_ripple_allowance_um
    monkeypatch.setattr(model, "contact_model", lambda layout: ContactModel(0.02, 0.001))  # MuJoCo's defaults
    monkeypatch.setattr(mjcf, "CONTACT_SOLIMP", "0.9 0.95 0.001")
    soft = chassis_ripple(simulator(default_build, drive="speed"), s.checks.wheel_speed_rpm)
    assert soft.ripple_pp_um > 3 * limit
    assert soft.static_drop_um > 100  # um: and they stand deep, which the limit does not count

def test_the_lighter_collision_models_compile_and_the_spheres_are_inscribed(default_build):
    from dataclasses import replace

    from omniwheel.sim.mjcf import base_mjcf, scene_mjcf
    from omniwheel.sim.model import base_description

    s = default_build.spec
    model = default_build.collision
    d = base_description(default_build, model)
    assets = model.stl_files
    for kind, geom, count in (("capsule", mujoco.mjtGeom.mjGEOM_CAPSULE, 42),
                              ("spheres", mujoco.mjtGeom.mjGEOM_SPHERE, 42 * s.sim.spheres)):
        dk = replace(d, roller_geoms=kind)
        m = mujoco.MjModel.from_xml_string(scene_mjcf(dk), assets={**assets, "base.xml": base_mjcf(dk).encode()})
        colliding = [g for g in range(m.ngeom) if m.geom_contype[g] and m.geom_type[g] == geom]
        assert len(colliding) == count
        assert not any(m.geom_contype[g] for g in range(m.ngeom) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH)
    # every sphere inside the exact running surface (the reference profile) and its end faces
    R = s.wheel.diameter / 2
    for kind in ("big", "small"):
        roller = getattr(s.rollers, kind)
        dist = R - s.wheel.cover - roller.diameter / 2
        r, _ = profile(R, dist, roller.length / 2, s.rollers.edge_fillet)
        xs = np.linspace(-roller.length / 2, roller.length / 2, 20001)
        rs = np.array([r(x) for x in xs])
        spheres = model.rollers[kind].spheres
        assert len(spheres) == s.sim.spheres
        for z, radius in spheres:
            z, radius = z * 1000, radius * 1000
            assert radius <= np.min(np.hypot(xs - z, rs)) + 1e-6
            assert radius <= roller.length / 2 - abs(z) + 1e-9


def test_a_user_s_floor_gets_the_rollers_contact_parameters(default_build):
    """The shipped base on a floor of MuJoCo's defaults (solref 0.02, solimp 0.9 0.95):
    every roller contact takes the rollers' own solref and solimp (their priority), as the
    shipped scene's do, instead of a mix that would depend on the user's floor."""
    from omniwheel.sim.files import simulator
    from omniwheel.sim.mjcf import base_mjcf

    sim = simulator(default_build, drive="speed")
    ours = sim.model()
    roller = next(i for i in range(ours.ngeom) if ours.geom_contype[i]
                  and ours.body(ours.geom_bodyid[i]).name.endswith("roller_00"))
    xml = ('<mujoco><include file="base.xml"/><worldbody><geom name="floor" type="plane" size="5 5 0.1"/>'
           '</worldbody></mujoco>')
    model = mujoco.MjModel.from_xml_string(xml, {**sim.meshes, "base.xml": base_mjcf(sim.description).encode()})
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("rest").id)
    for _ in range(200):
        mujoco.mj_step(model, data)
    assert data.ncon >= 3
    for c in data.contact[:data.ncon]:
        assert np.allclose(c.solref, ours.geom_solref[roller]) and np.allclose(c.solimp, ours.geom_solimp[roller])


@pytest.mark.parametrize("floor, ball", [("", ""), ('solmix="3"', ""), ('priority="1"', ""), ("", 'priority="2"')])
def test_contact_solref_is_what_mujoco_gives_the_contact(floor, ball):
    """The mixing rule the ripple's limit reads, against the contact MuJoCo itself makes
    (solmix weights before MuJoCo 4, an even mix from 4 on, the higher priority's always)."""
    from omniwheel.sim.ripple import contact_solref

    xml = f"""<mujoco><worldbody>
      <geom name="floor" type="plane" size="5 5 .1" solref="0.02 1" {floor}/>
      <body pos="0 0 0.09"><freejoint/><geom name="ball" type="sphere" size="0.1" solref="0.004 0.5" {ball}/></body>
    </worldbody></mujoco>"""
    try:
        model = mujoco.MjModel.from_xml_string(xml)
    except ValueError as e:  # MuJoCo 4.0 and 4.1 refuse the solmix attribute
        pytest.skip(f"MuJoCo {mujoco.__version__} does not read this model: {e}")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert data.ncon == 1
    got = contact_solref(model, model.geom("ball").id, model.geom("floor").id)
    assert got == pytest.approx(tuple(data.contact[0].solref), abs=1e-12)


def _held_then_let_go(clamp: bool, hold_s: float = 2.0):
    """The paper's drive on one wheel (its back-EMF as damping, its gearbox as frictionloss, the
    robot's share of inertia) under base.xml's PI at full target speed, held still for hold_s,
    then let go with a zero target: (the activation's lead over the joint at release, the
    farthest the wheel turns after it)."""
    import types

    from omniwheel.sim.mjcf import motor
    from omniwheel.sim.motor import fitted_drive
    from omniwheel.sim.windup import clamp_integrals, integrals

    m = fitted_drive()
    xml = (f'<mujoco><option timestep="0.001"/><worldbody><body><joint name="j" type="hinge" axis="0 0 1" '
           f'damping="{m.back_emf_damping:.9g}" frictionloss="{m.friction_torque:.9g}"/>'
           f'<inertial pos="0 0 0" mass="1" diaginertia="{m.inertia:.9g} {m.inertia:.9g} {m.inertia:.9g}"/>'
           f'</body></worldbody><actuator>{motor(types.SimpleNamespace(drive=m), "pi", "j", "speed")}'
           f'</actuator></mujoco>')
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    pi = integrals(model)
    assert len(pi.act) == 1
    data.ctrl[:] = m.top_speed
    for _ in range(int(hold_s / model.opt.timestep)):
        mujoco.mj_step(model, data)
        data.qpos[0] = data.qvel[0] = 0.0  # held: a wall
        if clamp:
            clamp_integrals(data, pi)
    lead = float(data.act[0] - data.qpos[0])
    data.ctrl[:] = 0.0
    travel = 0.0
    for _ in range(5000):
        mujoco.mj_step(model, data)
        if clamp:
            clamp_integrals(data, pi)
        travel = max(travel, abs(float(data.qpos[0])))
    return m, lead, travel


def test_a_held_wheels_integral_is_clamped_at_the_torque_limit_as_gazebos_is():
    """MuJoCo's integrator winds up while a wheel is held: its lead grows as the target speed
    times the hold (7.56 rad/s for 2 s). Clamped as Gazebo's i_max is, it holds the torque limit's
    worth, T / KI', and the wheel, an overdamped spring KI' on its inertia (damping ratio from
    the drive's own numbers), turns no farther than that when let go."""
    m, lead, travel = _held_then_let_go(clamp=False)
    assert lead == pytest.approx(m.top_speed * 2.0, rel=1e-3)
    assert travel > m.top_speed * 2.0 - m.max_torque / m.integral_gain
    m, lead, travel = _held_then_let_go(clamp=True)
    bound = m.max_torque / m.integral_gain
    assert lead == pytest.approx(bound, rel=1e-6)
    assert m.back_emf_damping / (2 * math.sqrt(m.integral_gain * m.inertia)) > 1  # overdamped: no overshoot
    assert travel <= bound
