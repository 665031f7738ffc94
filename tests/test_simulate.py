"""`omniwheel simulate`: the paper's experiments in MuJoCo through its firmware,
against the paper's bounds and against closed forms."""

import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest
from browser import check_page, pictures_alone

from omniwheel.kinematics.base import wheel_speeds_from_body_twist
from omniwheel.pipeline import simulate, write_simulation
from omniwheel.sim.experiments import MAX_STOP_S
from omniwheel.sim.motor import PULSES_PER_MOTOR_TURN, rise_time, step_response


@pytest.fixture(scope="module")
def sim(default_build):
    return simulate(default_build, ("validation", "rotation", "curve"))


@pytest.fixture(scope="module")
def written(sim, tmp_path_factory):
    return write_simulation(sim, tmp_path_factory.mktemp("simulate") / "out")


def _runs(sim, experiment):
    return [r for r in sim.runs if r.plan.experiment == experiment]


def test_the_eight_straight_runs_against_the_paper_s_bounds(sim):
    """Odometry and heading keep to the paper's bounds; where a run's end misses its 60 mm
    (Fig. 26), the run and the whole set say so, naming the bound and the value."""
    runs = _runs(sim, "validation")
    assert sorted(r.plan.direction_deg for r in runs) == [0, 45, 90, 135, 180, 225, 270, 315]
    for r in runs:
        assert r.plan.distance_mm == pytest.approx(1000.0)
        assert r.odometry_error_mm < 30.0, r.plan.name  # odometry against true
        assert abs(r.heading_error_deg) < 5.0, r.plan.name  # Fig. 27
        assert r.within_bounds == (r.position_error_mm < 60.0)
        assert r.misses == ([] if r.within_bounds else [f"position_mm {r.position_error_mm:.1f} (< 60)"])
    assert sim.passed == all(r.within_bounds for r in sim.runs + sim.real_runs)


def test_the_wheels_come_to_rest_at_the_drive_s_dead_band(sim):
    """The paper's PI pushes a wheel with KI' times its integral, the set angle less the
    measured one, and the gearbox holds it once that push falls under T_c: each moving wheel
    stops T_c / KI' short of its set travel, to two of the encoder's pulses (the measured angle,
    interval-timed speeds summed, trails the true by up to two on a slow wheel; the back-EMF
    damps any coast in 62 ms).  Friction that creeps, as MuJoCo's default constraint does,
    carried the wheels to 0.05-0.11 rad of their travel."""
    d = sim.description
    band, pulse = d.drive.dead_band, 2 * math.pi / (PULSES_PER_MOTOR_TURN * 43)
    assert band == pytest.approx(d.drive.friction_torque / d.drive.integral_gain)
    for r in sim.runs:
        set_travel = d.joint_velocity(wheel_speeds_from_body_twist(d.geometry, *r.plan.twist)) * r.plan.duration_s
        for s, travel in zip(r.wheel_shortfall_rad, set_travel):
            if abs(travel) < 1e-9:  # a wheel the run leaves still
                assert abs(s) < pulse, r.plan.name
                continue
            assert np.sign(s) == np.sign(travel), r.plan.name  # short of its travel, not past it
            assert band - 2 * pulse <= abs(s) <= band + 2 * pulse, r.plan.name


@pytest.mark.slow
@pytest.mark.parametrize("change", ["friction 3 steps, impedance 0.999", "contacts 8 ms", "contacts 16 ms"])
def test_the_verdicts_do_not_hinge_on_the_friction_and_contact_constants(sim, change, monkeypatch):
    """Over the stated range (the friction constraint's time constant 2-3 steps and impedance
    0.99-0.999; the floor contacts' time constant 8-16 ms about the 12 ms chosen), every straight
    run keeps its verdict, and its end moves by under 2 mm."""
    from dataclasses import replace

    import omniwheel.sim.mjcf as mjcf
    from omniwheel.sim.contacts import ContactModel
    from omniwheel.sim.experiments import plans, run_experiments
    from omniwheel.sim.files import simulator

    base = simulator(sim.build)
    d = base.description
    if change.startswith("friction"):
        monkeypatch.setattr(mjcf, "FRICTION_STEPS", 3)
        monkeypatch.setattr(mjcf, "FRICTION_SOLIMP", "0.999 0.999 0.001")
    else:
        timeconst = float(change.split()[1]) / 1000
        d = replace(d, contact=ContactModel(timeconst_s=timeconst, timestep_s=d.contact.timestep_s))
    s = sim.build.spec.sim
    runs = run_experiments(replace(base, description=d), plans(d, s.run_speed, s.run_distance, 0.0,
                                                                ("validation",)))
    for new, old in zip(runs, _runs(sim, "validation")):
        assert new.plan == old.plan
        assert new.within_bounds == old.within_bounds, (change, new.plan.name, new.misses, old.misses)
        assert new.position_error_mm == pytest.approx(old.position_error_mm, abs=2.0), new.plan.name


def test_a_wheel_s_gearbox_stops_and_holds_it_as_coulomb_friction_does(default_build):
    """The shipped wheel class alone, on the drive's inertia: let go at top speed it stops
    when J w' = -b w - T_c says, t = (J / b) ln(1 + b w0 / T_c), after the angle that law
    integrates to; under 0.9 T_c it stays put (under 1 mrad in 5 s), over it, at 1.2 T_c, it
    speeds up as J w' = 0.2 T_c - b w.  MuJoCo's default friction constraint crept 31 mrad under
    0.9 T_c and stopped 56 % late."""
    import mujoco

    from omniwheel.sim.files import simulator
    from omniwheel.sim.mjcf import defaults

    d = simulator(default_build).description
    m = d.drive
    J, b, Tc, w0 = m.inertia, m.back_emf_damping, m.friction_torque, m.top_speed
    xml = "\n".join(["<mujoco>", f'<option timestep="{d.contact.timestep_s:g}" integrator="implicitfast"/>',
                     *defaults(d), '<worldbody><body><joint name="j" class="wheel"/>',
                     f'<inertial pos="0 0 0" mass="1" diaginertia="{J:.9g} {J:.9g} {J:.9g}"/>',
                     "</body></worldbody></mujoco>"])
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qvel[0] = w0
    while data.qvel[0] > 1e-6:
        mujoco.mj_step(model, data)
    stop = J / b * math.log(1 + b * w0 / Tc)
    assert data.time == pytest.approx(stop, rel=0.03)
    assert data.qpos[0] == pytest.approx(J / b * (w0 - Tc / b * math.log(1 + b * w0 / Tc)), rel=0.01)
    for share in (0.9, 1.2):
        data = mujoco.MjData(model)
        data.qfrc_applied[0] = share * Tc
        while data.time < 5.0:
            mujoco.mj_step(model, data)
        if share < 1:
            assert abs(data.qpos[0]) < 1e-3
        else:
            assert data.qvel[0] == pytest.approx((share - 1) * Tc / b * (1 - math.exp(-b * 5.0 / J)), rel=1e-3)


def test_the_curved_runs_and_the_rotation(sim):
    curves = _runs(sim, "curve")
    assert len(curves) == 8
    for r in curves:
        assert r.odometry_error_mm < 30.0 and abs(r.odometry_heading_error_deg) < 5.0, r.plan.name
    (rot,) = _runs(sim, "rotation")
    assert rot.plan.turn_deg == pytest.approx(360.0)
    # it turns its wheels' set travel less their dead band: r / 3R times the three shortfalls
    d = sim.description
    short = d.wheel_radius_m * abs(sum(rot.wheel_shortfall_rad)) / (3 * d.geometry.radius_m)
    assert abs(rot.truth[-1, 2] - rot.truth[0, 2]) == pytest.approx(2 * math.pi - short, abs=math.radians(0.5))
    assert rot.position_error_mm < 10.0  # it turns in place


def test_the_planned_ends_are_the_closed_form_arcs(sim):
    """A constant body twist (vx, vy, w) from the origin ends at
    ((vx sin wT - vy (1 - cos wT)) / w, (vx (1 - cos wT) + vy sin wT) / w, wT)."""
    for r in sim.runs:
        vx, vy, w = r.plan.twist
        T = r.plan.duration_s
        if abs(w) < 1e-12:
            expected = (vx * T, vy * T, 0.0)
        else:
            s, c = math.sin(w * T), math.cos(w * T)
            expected = ((vx * s - vy * (1 - c)) / w, (vx * (1 - c) + vy * s) / w, w * T)
        assert r.planned == pytest.approx(expected, abs=1e-9)
    # the curve's turning rate is 5 % of the greatest: every rim at its top speed
    d = sim.description
    w_max = d.drive.top_speed * d.wheel_radius_m / d.geometry.radius_m
    assert _runs(sim, "curve")[0].plan.twist[2] == pytest.approx(0.05 * w_max)


def test_the_odometry_heading_is_the_truth_to_the_encoder_s_resolution(sim):
    """The direct kinematics gives the heading as the rims' travel summed over 3 R:
    counting whole pulses, each wheel is at most one pulse (2 pi r / 129) behind, so
    the odometry's heading is the truth's within three such quanta, over a whole turn
    too (a wrong radius or sign would be off by degrees there)."""
    d = sim.description
    quantum = d.wheel_radius_m * 2 * math.pi / (PULSES_PER_MOTOR_TURN * 43) / (3 * d.geometry.radius_m)
    for r in sim.runs:
        assert abs(math.radians(r.odometry_heading_error_deg)) <= 3 * quantum + math.radians(0.1), r.plan.name


def test_no_wheel_spins_and_every_run_comes_to_rest(sim):
    for r in sim.runs:
        assert r.largest_slip_m_s < 0.01 * sim.build.spec.sim.run_speed, r.plan.name
        assert r.sim_seconds < r.plan.duration_s + MAX_STOP_S
        assert np.abs(r.duty).max() <= 95.0


def test_the_loops_rise_in_mujoco_as_the_model_says(sim):
    """The PI's 80 % rise of each wheel in the first straight run, MuJoCo against the
    one-wheel model of omniwheel.sim.motor at the same target."""
    r = _runs(sim, "validation")[0]
    moving = r.t < r.plan.duration_s
    for i in range(3):
        target = abs(r.target_rpm[0, i])
        if target < 1.0:
            continue
        model = step_response(sim.description.drive, target_rpm=target, seconds=3.0)
        assert rise_time(r.t[moving], r.wheel_rpm[moving, i]) == pytest.approx(rise_time(model.t, model.rpm),
                                                                              rel=0.1)


def test_validation_json_readme_and_pictures(sim, written, tmp_path):
    doc = json.loads((written / "validation.json").read_text())
    assert doc["passed"] == all(r.within_bounds for r in sim.runs) and len(doc["runs"]) == len(sim.runs) == 17
    assert doc["paper_bounds"]["validation"] == {"position_mm": 60.0, "odometry_mm": 30.0, "heading_deg": 5.0}
    for row, r in zip(doc["runs"], sim.runs):
        assert row["position_error_mm"] == pytest.approx(r.position_error_mm, abs=1e-3)
        assert row["odometry_error_mm"] == pytest.approx(r.odometry_error_mm, abs=1e-3)
        assert row["true_final_mm_deg"][:2] == pytest.approx(r.truth[-1, :2] * 1e3, abs=1e-3)
    open_loop = doc["drive"]["open_loop"]["runs"]
    assert [o["paper_rpm"] for o in open_loop] == [45.0, 30.0, 15.0]
    assert all(abs(o["model_rpm"] - o["paper_rpm"]) < 2.0 for o in open_loop)
    readme = (written / "README.md").read_text()
    assert all(r.plan.name in readme for r in sim.runs)
    from PIL import Image

    for name in ("trajectories.png", "errors.png", "wheels.png", "drive.png"):
        with Image.open(written / name) as im:
            assert im.size[0] > 600 and len(np.unique(np.asarray(im.convert("L")))) > 10
    # each run's drawn path starts at the origin and ends where the run ends, true and by odometry
    for row, r in zip(doc["runs"], sim.runs):
        path = row["path_mm"]
        assert path["true"][0] == pytest.approx(r.truth[0, :2] * 1e3, abs=0.01)
        assert path["true"][-1] == pytest.approx(r.truth[-1, :2] * 1e3, abs=0.01)
        assert path["odometry"][-1] == pytest.approx(r.odometry[-1, :2] * 1e3, abs=0.01)
        assert path["planned"][-1] == pytest.approx(r.planned[:2] * 1e3, abs=0.5)
    page = (written / "validation.html").read_text()
    assert json.loads(re.search(r'id="omniwheel-data">(.*?)</script>', page, re.DOTALL).group(1)) == doc
    drawn = check_page(written / "validation.html", {"paths-validation", "paths-curve", "paths-rotation", "run-errors"})
    assert drawn["run-errors"] == 2 * len(sim.runs)
    # copied on its own, the page keeps its pictures: the PNGs beside it, inline at their sizes
    from PIL import Image

    names = ("trajectories.png", "errors.png", "wheels.png", "drive.png")
    assert pictures_alone(written / "validation.html", tmp_path / "alone") == [
        Image.open(written / n).size for n in names]


@pytest.mark.slow
def test_the_command_writes_its_folder_only_and_refuses_bad_input(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    run = subprocess.run([sys.executable, "-m", "omniwheel.cli", "simulate", "--experiment", "rotation",
                          "--out", str(out), "--quiet"], capture_output=True, text=True)
    assert run.returncode == 2 and "notes.txt" in run.stderr  # a folder with a file of the user's
    out2 = tmp_path / "sim"
    run = subprocess.run([sys.executable, "-m", "omniwheel.cli", "simulate", "--experiment", "rotation",
                          "--out", str(out2)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "rotation" in run.stdout and "simulating run 1/1: rotation" in run.stderr
    files = sorted(p.relative_to(out2).as_posix() for p in out2.rglob("*") if p.is_file()
                   and not p.relative_to(out2).as_posix().startswith(".omniwheel"))
    assert files == ["simulation/README.md", "simulation/drive.png", "simulation/errors.png",
                     "simulation/trajectories.png", "simulation/validation.html", "simulation/validation.json",
                     "simulation/wheels.png"]
    doc = json.loads((out2 / "simulation" / "validation.json").read_text())
    assert [r["name"] for r in doc["runs"]] == ["rotation"]
    bad = subprocess.run([sys.executable, "-m", "omniwheel.cli", "simulate", "--set", "sim.run_speed=-1",
                          "--out", str(tmp_path / "bad")], capture_output=True, text=True)
    assert bad.returncode == 2 and "sim.run_speed" in bad.stderr and not (tmp_path / "bad").exists()


def test_the_collision_models_are_measured_against_the_contact_trace(default_build, tmp_path):
    """The exact hull rolls as the design does; a capsule, whose hemispherical ends
    fall far inside the running circle at every transition, does not."""
    from omniwheel.sim.fidelity import MODELS, measure

    capsule_model = next(m for m in MODELS if m[1] == "capsule")
    rows = measure(default_build, models=(MODELS[0], capsule_model))
    hull, capsule = rows
    assert hull.collision == "hull" and hull.vertices > 1000
    assert hull.ripple_ratio < 2.0 and abs(hull.rolling_radius_error_pct) < 0.1
    assert capsule.ripple_ratio > 10 * hull.ripple_ratio
    assert all(r.real_time_factor > 0 and r.drift_mm < 60 for r in rows)
    from omniwheel.pipeline import SimulationResult, write_simulation
    from omniwheel.sim.files import simulator

    sim = SimulationResult(default_build, simulator(default_build).description, [], {"experiments": ["collision"]},
                           rows)
    out = write_simulation(sim, tmp_path / "out")
    doc = json.loads((out / "validation.json").read_text())
    assert [m["label"] for m in doc["collision_models"]["models"]] == [hull.label, capsule.label]
    assert "## Collision models" in (out / "README.md").read_text()


def test_the_runs_again_with_a_real_robot_s_errors(sim, written):
    """The straight and curved runs are run again with the errors a built robot has
    (`omniwheel.sim.errors`), and reported beside the model's, with their own verdict."""
    spec = sim.build.spec
    assert [r.plan.name for r in sim.real_runs] == [r.plan.name for r in sim.runs if r.plan.experiment != "rotation"]
    t = spec.tolerances
    worst = t.roller_diameter / 2 + t.cover_thickness + t.axis_position  # every tolerance on the radius one way
    assert [abs(e) for e in sim.errors.radius_mm] == pytest.approx([worst] * 3, abs=1e-12)
    assert sim.errors.jitter_s == pytest.approx(spec.sim.encoder_jitter_us * 1e-6)
    doc = json.loads((written / "validation.json").read_text())
    real = doc["with_robot_errors"]
    assert len(real["runs"]) == 16 and real["passed"] == all(r.within_bounds for r in sim.real_runs)
    assert sim.passed == (doc["passed"] and real["passed"])
    for row, r in zip(real["runs"], sim.real_runs):
        assert row["odometry_error_mm"] == pytest.approx(r.odometry_error_mm, abs=1e-3)
    assert "With a real robot's errors" in (written / "README.md").read_text()
    # the errors change the runs: no run is the model's again
    assert all(a.odometry_error_mm != b.odometry_error_mm for a, b in zip(sim.real_runs, sim.runs))


def test_the_rough_floor_is_the_height_field_the_spec_states(default_build):
    """Second method: rays cast down on MuJoCo's compiled floor hit it at the drawn heights,
    and those heights have the stated RMS about a zero mean."""
    import mujoco

    from omniwheel.sim.errors import RobotErrors
    from omniwheel.sim.files import simulator

    spec = default_build.spec
    errors = RobotErrors.of(spec, 3)
    h = errors.floor_heights()
    assert float(np.sqrt(np.mean(h * h))) == pytest.approx(spec.sim.floor_roughness / 1000, rel=1e-12)
    assert abs(float(h.mean())) < 1e-15
    assert (len(h) - 1) * errors.floor_cell_m >= 2 * (spec.sim.run_distance / 1000 + spec.base.radius / 1000)
    from dataclasses import replace

    sim = replace(simulator(default_build), errors=errors)
    model = sim.model()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    floor = model.geom("floor").id
    half = (len(h) - 1) * errors.floor_cell_m / 2
    rng = np.random.default_rng(4)
    for i, j in rng.integers(1, len(h) - 1, size=(40, 2)):
        x, y = -half + j * errors.floor_cell_m, -half + i * errors.floor_cell_m
        hit = np.array([-1], dtype=np.int32)
        top = 2.0
        dist = mujoco.mj_ray(model, data, np.array([x, y, top]), np.array([0.0, 0.0, -1.0]), None, 1, -1, hit)
        if hit[0] != floor:  # a ray that met the robot first
            continue
        assert top - dist == pytest.approx(h[i, j], abs=1e-6 * spec.sim.floor_roughness)


def test_an_encoder_s_jitter_is_the_stated_spread():
    """An encoder turned at a steady speed times its pulses off by normal draws of the stated
    3 sigma; without jitter every interval is the exact one."""
    from omniwheel.sim.motor import Encoder

    def intervals(jitter: float) -> np.ndarray:
        enc = Encoder(jitter_s=jitter, rng=np.random.default_rng(1))
        w, dt, out = 5.0, 1e-4, []
        for k in range(200_000):
            enc.update(w * k * dt, k * dt)
            if enc.interval != math.inf and (not out or enc.interval != out[-1]):
                out.append(enc.interval)
        return np.array(out)

    exact = Encoder().step / 5.0
    assert intervals(0.0) == pytest.approx(exact, rel=1e-9)
    jittered = intervals(300e-6)
    # an interval is the difference of two captures, each off by sigma: its spread sigma * sqrt(2)
    assert float(np.std(jittered)) == pytest.approx(100e-6 * math.sqrt(2), rel=0.1)
    assert float(np.mean(jittered)) == pytest.approx(exact, rel=1e-3)


def test_a_wheel_larger_than_the_odometry_assumes_shortens_its_odometry(default_build):
    """Only the rolling radii wrong (no jitter, a flat floor): the physics is the model's, so the
    true path is the same to the bit, and the odometry, which takes every wheel 1 mm smaller than
    it is, reads the run short by R / (R + 1 mm), the closed form of counts times radius."""
    from dataclasses import replace

    from omniwheel.sim.errors import RobotErrors
    from omniwheel.sim.experiments import plans
    from omniwheel.sim.files import simulator

    base = simulator(default_build)
    R = default_build.spec.wheel.diameter / 2
    errors = RobotErrors(jitter_s=0.0, radius_mm=(1.0, 1.0, 1.0), nominal_radius_mm=R, floor_rms_m=0.0,
                         floor_cell_m=0.02, floor_half_m=2.0, seed=1)
    plan = plans(base.description, 0.3, 1000.0, 0.05, ("validation",))[1]  # 45 deg
    ideal, wrong = base.run(plan), replace(base, errors=errors).run(plan)
    assert np.array_equal(ideal.truth, wrong.truth)
    k = R / (R + 1.0)
    # the heading is scaled with the rest of the twist, which turns the path a little: 1 mm of the
    # 6.6 mm the scale gives over 1000 mm (taken the wrong way round it would be 13 mm off)
    assert np.linalg.norm(wrong.odometry[-1, :2] - k * ideal.odometry[-1, :2]) * 1e3 < 1.0
    assert abs(np.linalg.norm(wrong.odometry[-1, :2]) - np.linalg.norm(ideal.odometry[-1, :2])) * 1e3 > 6.0


@pytest.mark.slow
def test_a_four_wheel_base_runs_and_is_written_as_its_kinematics_say(tmp_path):
    """`base.wheels = 4`: four wheels at the corners (read back off MuJoCo's compiled bodies and
    the URDF), a drive fitted to a quarter of the robot (J = m r^2 / 2 + the wheel's spin), each
    wheel designed for half its weight (a rigid base on three of four wheels), and straight runs
    whose odometry, through the four-wheel direct model, keeps to the paper's bounds, each wheel
    at rest within the drive's dead band."""
    import mujoco

    from omniwheel.pipeline import build, write_sim
    from omniwheel.sim.experiments import plans, run_experiments
    from omniwheel.sim.files import simulator
    from omniwheel.wheel.loads import G, wheel_loads
    from omniwheel.wheel.spec import load_spec

    spec = load_spec(overrides=["base.wheels=4", "base.robot_mass=22"])
    assert wheel_loads(spec)[0] == pytest.approx(22 * G / 2)
    result = build(spec, simulated=False, strict=False)
    sim = simulator(result)
    d = sim.description
    r, m = d.wheel_radius_m, d.drive
    spin = result.assembly.mass_properties().inertia_kg_m2[2][2]
    assert m.inertia == pytest.approx(22 * r * r / 2 + spin, rel=1e-12)
    assert m.traction_torque == pytest.approx(spec.sim.friction * 22 / 4 * G * r, rel=1e-12)
    model = sim.model()
    assert model.nu == 4
    centres = [model.body(f"wheel_{k}").pos for k in range(1, 5)]
    angles = [math.degrees(math.atan2(c[1], c[0])) for c in centres]
    assert angles == pytest.approx([45.0, -45.0, -135.0, 135.0], abs=1e-6)
    assert all(math.hypot(c[0], c[1]) == pytest.approx(spec.base.radius / 1000, abs=1e-9) for c in centres)
    band, pulse = d.drive.dead_band, 2 * math.pi / (PULSES_PER_MOTOR_TURN * 43)
    s = spec.sim
    for run in run_experiments(sim, plans(d, s.run_speed, s.run_distance, s.curve_rate, ("validation",))[::3]):
        assert run.odometry_error_mm < 30.0 and abs(run.heading_error_deg) < 5.0, run.plan.name
        for short in run.wheel_shortfall_rad:
            assert abs(short) < pulse or band - 2 * pulse <= abs(short) <= band + 2 * pulse, run.plan.name
    folder = write_sim(result, tmp_path / "out")
    urdf = (folder / "base.urdf").read_text()
    assert len(re.findall(r'<joint name="wheel_\d_joint" type="continuous">', urdf)) == 4
    yaml = next((folder / "ros2").glob("*/config/controllers.yaml")).read_text()
    assert "wheel_names: [wheel_1_joint, wheel_4_joint, wheel_3_joint, wheel_2_joint]" in yaml  # anticlockwise
    scene = mujoco.MjModel.from_xml_path(str(folder / "scene.xml"))
    assert scene.nu == 4
    import shutil

    if shutil.which("check_urdf"):  # the URDF's own client, where it is installed
        run = subprocess.run(["check_urdf", str(folder / "base.urdf")], capture_output=True, text=True)
        assert run.returncode == 0 and "wheel_4_roller_13" in run.stdout, run.stdout + run.stderr
