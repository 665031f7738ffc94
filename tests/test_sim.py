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
from omniwheel.pipeline import write_sim


@pytest.fixture(scope="module")
def sim(default_build, tmp_path_factory):
    return write_sim(default_build, tmp_path_factory.mktemp("sim") / "out")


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
    assert np.all(rho <= np.array([r(x) for x in v[:, 2]]) + 1e-5)
    tri = hull.vertices[hull.faces].mean(axis=1) * 1000
    x, rho_c = tri[:, 2], np.hypot(tri[:, 0], tri[:, 1])
    side = (np.abs(x) < roller.length / 2 - 1e-3) & (rho_c > 5)
    # distance from each facet centre to the exact profile, densely sampled
    xs = np.linspace(-roller.length / 2, roller.length / 2, 40001)
    curve = np.column_stack([xs, [r(xx) for xx in xs]])
    pts = np.column_stack([x[side], rho_c[side]])
    gap = np.array([np.min(np.hypot(*(curve - p).T)) for p in pts])
    info = wheel["roller_types"][kind]["collision"]
    assert gap.max() <= info["deviation_mm"] * 1.02 + 1e-4
    assert gap.max() >= info["deviation_mm"] * 0.5
    assert info["deviation_mm"] <= s.sim.hull_tolerance
    assert info["vertices"] == len(hull.vertices) and not info["capped"]


def test_capping_hull_vertices_costs_a_stated_deviation(default_build):
    from omniwheel.export.collision import collision_model
    from omniwheel.pipeline import build
    from omniwheel.wheel import load_spec

    capped = collision_model(build(load_spec(overrides=["sim.max_hull_vertices=200"])))
    full = collision_model(default_build)
    for kind in ("big", "small"):
        c = capped.rollers[kind]
        assert len(c.hull_m.vertices) <= 200 and c.capped
        assert c.deviation_mm > full.rollers[kind].deviation_mm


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


def _drive(mj, wheel, vx, vy, w, settle=0.5, T=1.5):
    model, data = mj
    mujoco.mj_resetData(model, data)
    for _ in range(300):  # let it land
        mujoco.mj_step(model, data)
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


@pytest.mark.parametrize("alpha_deg", [0, 45, 90, 135, 180, 225, 270, 315])
def test_base_moves_where_the_paper_s_inverse_model_says(mj, wheel, alpha_deg):
    a = math.radians(alpha_deg)
    v = 0.3
    vel, w, yaw = _drive(mj, wheel, v * math.cos(a), v * math.sin(a), 0.0)
    speed = math.hypot(vel[0], vel[1])
    direction = math.degrees(math.atan2(vel[1], vel[0]))
    assert speed == pytest.approx(v, rel=0.03)
    assert abs((direction - alpha_deg + 180) % 360 - 180) < 2.0
    assert abs(math.degrees(yaw)) < 2.0  # heading held
    assert abs(vel[2]) < 1e-3


def test_base_rotates_in_place(mj, wheel):
    vel, w, _ = _drive(mj, wheel, 0.0, 0.0, 0.5, T=1.0)
    assert w == pytest.approx(0.5, rel=0.03)
    assert math.hypot(vel[0], vel[1]) < 0.01


def test_one_wheel_rolls_with_the_rolling_radius_of_wheel_json(sim, wheel):
    model = mujoco.MjModel.from_xml_path(str(sim / "wheel_rig.xml"))
    data = mujoco.MjData(model)
    for _ in range(300):
        mujoco.mj_step(model, data)
    data.ctrl[0] = 2.0
    for _ in range(500):
        mujoco.mj_step(model, data)
    jx, jw = model.joint("slide_x").qposadr[0], model.joint("wheel_joint").qposadr[0]
    x0, a0 = data.qpos[jx], data.qpos[jw]
    for _ in range(5000):  # more than a revolution: every roller and every gap
        mujoco.mj_step(model, data)
    assert abs(data.qpos[jw] - a0) > 2 * math.pi
    measured = abs(data.qpos[jx] - x0) / abs(data.qpos[jw] - a0)
    assert measured == pytest.approx(wheel["rolling_radius_m"]["mean"], rel=5e-3)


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
    doc = yaml.safe_load((sim / "omni_wheel_drive_controller.yaml").read_text())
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
