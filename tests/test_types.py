"""The four wheel types of the paper's Fig. 1 and the three-dimensional contact
trace, against closed forms and against the two-dimensional trace."""

import json
import math
import re
from dataclasses import replace

import numpy as np
import pytest
from browser import check_page, pictures_alone

from omniwheel.checks.compare import type_surfaces
from omniwheel.checks.trace3d import trace3d
from omniwheel.wheel import load_spec
from omniwheel.wheel.types import ring_surfaces

STEP = 0.05  # deg


@pytest.mark.parametrize("diameter, n", [(300.0, 12), (200.0, 10)])
def test_single_row_dips_at_its_gaps_by_the_sagitta(diameter, n):
    """Sharp-edged barrels of the running circle (wheel.type = single-row, no fillets):
    at a gap's centre the wheel stands on the two end edges, gap apart on the circle R,
    so it sinks R (1 - cos(D / 2)), D = 2 asin(gap / 2R); on a barrel it stands at R."""
    R = diameter / 2
    spec = load_spec(overrides=["wheel.type=single-row", f"wheel.diameter={diameter}", f"single_row.count={n}",
                                "rollers.edge_fillet=0", "single_row.length=40"])
    w = type_surfaces(spec, "single-row")
    tr = trace3d(w, STEP)
    gap = w.largest_gap_mm
    assert gap == pytest.approx(2 * R * math.sin(math.pi / n - math.asin(20 / R)), rel=1e-12)
    D = 2 * math.asin(gap / (2 * R))
    dip = R * (1 - math.cos(D / 2))
    assert tr.height_mm.max() == pytest.approx(R, abs=1e-9)
    assert tr.ripple_mm == pytest.approx(dip, rel=1e-6)
    centres = np.isclose((tr.psi_rad - math.pi / n) % (2 * math.pi / n), 0, atol=1e-9) | np.isclose(
        (tr.psi_rad - math.pi / n) % (2 * math.pi / n), 2 * math.pi / n, atol=1e-9)
    assert centres.sum() == n
    assert tr.height_mm[centres] == pytest.approx(R - dip, abs=1e-9)
    assert tr.transitions_per_rev == n and np.all(tr.lateral_mm == 0)


def test_the_double_row_alternates_between_its_planes_at_half_the_spacing():
    """wheel.type = double-row: the contact lies in one row's plane or the other's,
    +-spacing / 2, both taken in turn; each row's rollers reach over the other's
    gaps, so the wheel stands at R throughout."""
    spec = load_spec(overrides=["wheel.type=double-row"])
    w = type_surfaces(spec, "double-row")
    tr = trace3d(w, STEP)
    half = spec.double_row.spacing / 2
    assert np.allclose(np.abs(tr.lateral_mm), half, atol=1e-9)
    assert (tr.lateral_mm > 0).any() and (tr.lateral_mm < 0).any()
    # the rows overlap: half a pitch is less than a running surface's span on the circle R
    R, n, L = 150.0, spec.double_row.count, spec.double_row.length
    assert math.pi / n < 2 * math.asin((L / 2 - spec.rollers.edge_fillet) / R)
    # exact on the layout's solids of revolution; the 3-D trace's profiles (vertices on them) within 1 nm
    from omniwheel.wheel.contact import SupportModel, contact_trace
    from omniwheel.wheel.layout import compute_layout

    exact = contact_trace(SupportModel.from_layout(compute_layout(spec)), STEP)
    assert exact.ripple_mm < 1e-9 and exact.height_mm.max() == pytest.approx(R, abs=1e-9)
    assert np.array_equal(np.abs(exact.lateral_mm), np.full(len(exact.lateral_mm), half))
    assert tr.ripple_mm < 1e-6 and tr.height_mm.max() == pytest.approx(R, abs=1e-6)
    assert tr.transitions_per_rev == 2 * n and w.largest_gap_mm == 0


def _mecanum(diameter: float = 300.0, width: float = 46.0, angle: float = 45.0, *more: str):
    """The spec's mecanum wheel, its running radius R, axis distance d, contact station s_e and count n."""
    spec = load_spec(overrides=["wheel.type=mecanum", f"wheel.diameter={diameter}", f"wheel.width={width}",
                                f"mecanum.angle={angle}", *more])
    R = diameter / 2
    d = R - spec.wheel.cover - spec.mecanum.diameter / 2
    g = math.radians(angle)
    s_e = width / 2 / math.cos(g)
    n = spec.mecanum.count or math.ceil(math.pi / math.atan(s_e * math.sin(g) / d))
    return spec, R, d, s_e, n


@pytest.mark.parametrize("diameter, width, angle", [(300.0, 46.0, 45.0), (200.0, 60.0, 45.0), (300.0, 46.0, 30.0)])
def test_mecanum_silhouette_is_the_circle_and_its_contact_runs_along_the_roller(diameter, width, angle):
    """Every roller touches the wheel's cylinder, so the centre never rises or sinks;
    the sphere on the axis at station s touches it where the radial line through its
    centre (d, s sin g) meets it, at the wheel angle phi = atan(s sin g / d) and the
    lateral z = s cos g: z = d tan(phi) cot(g).  Both traces: the exact one (the
    spheres in closed form) and the 3-D one on the built rollers' profiles."""
    from omniwheel.wheel.contact import SupportModel, contact_trace
    from omniwheel.wheel.layout import compute_layout

    spec, R, d, s_e, n = _mecanum(diameter, width, angle)
    g = math.radians(angle)
    w = type_surfaces(spec, "mecanum")
    assert len(w.rollers) == n and w.roller_angle_deg == angle
    exact = contact_trace(SupportModel.from_layout(compute_layout(spec)), STEP)
    for tr in (trace3d(w, STEP), exact):
        assert tr.ripple_mm < 1e-6 and tr.height_mm.max() == pytest.approx(R, abs=1e-6)
        theta = np.array([math.atan2(r.centre[1], r.centre[0]) for r in w.rollers])
        phi = (tr.psi_rad - theta[tr.roller] + math.pi) % (2 * math.pi) - math.pi
        assert tr.lateral_mm == pytest.approx(d * np.tan(phi) / math.tan(g), abs=1e-4)
    tr = trace3d(w, STEP)
    # the travel per roller: at least from one pitch's middle to the next (less what the grid's
    # step misses at each end), at most the roller's reach
    phi_e = math.atan(s_e * math.sin(g) / d)
    grid = 2 * d / math.cos(math.pi / n) ** 2 / math.tan(g) * math.radians(STEP)
    assert 2 * d * math.tan(math.pi / n) / math.tan(g) - grid <= tr.lateral_excursion_mm
    assert tr.lateral_excursion_mm <= 2 * d * math.tan(phi_e) / math.tan(g) + 1e-3
    assert tr.transitions_per_rev == n


def test_the_mecanum_count_is_the_least_that_keeps_a_roller_under_the_wheel():
    from omniwheel.wheel.spec import SpecError

    spec, R, d, s_e, n = _mecanum()
    assert spec.mecanum.count == 0 and len(type_surfaces(spec, "mecanum").rollers) == n
    with pytest.raises(SpecError) as refused:  # one roller short, the wheel would drop between them
        load_spec(overrides=["wheel.type=mecanum", f"mecanum.count={n - 1}"])
    assert refused.value.key == "mecanum.count" and f">= {n}" in str(refused.value)
    # and on the exact trace, the spec's check passed by: with one roller fewer the wheel drops between them
    from omniwheel.wheel.contact import SupportModel, contact_trace
    from omniwheel.wheel.layout import compute_layout

    fewer = replace(spec, mecanum=replace(spec.mecanum, count=n - 1))
    assert contact_trace(SupportModel.from_layout(compute_layout(fewer)), STEP).ripple_mm > 1e-3


def test_the_mecanum_roller_lies_inside_the_wheel_s_cylinder_and_touches_it():
    """A second method: points of the built roller's surface of revolution, swept round its
    axis, never leave the cylinder of radius R, and reach it."""
    spec, R, d, s_e, n = _mecanum()
    roller = type_surfaces(spec, "mecanum").rollers[0]
    a = roller.axis
    e1 = np.cross(a, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    t = np.linspace(0, 2 * math.pi, 721)
    s, r = roller.profile[:, 0], roller.profile[:, 1]
    pts = (roller.centre + s[:, None, None] * a + r[:, None, None] * (np.cos(t)[None, :, None] * e1
                                                                       + np.sin(t)[None, :, None] * e2))
    rho = np.hypot(pts[..., 0], pts[..., 1])
    assert rho.max() <= R + 1e-6 and rho.max() >= R - 1e-3
    assert roller.profile[:, 1].max() == pytest.approx(R - d, abs=1e-9)  # the largest radius


@pytest.mark.parametrize("diameter, apart", [(28.4, True), (34.4, False)])
def test_neighbouring_mecanum_rollers_keep_clear_at_the_default_size(diameter, apart):
    """Two neighbours' solids (their surfaces revolved within 5 um, placed as on the
    wheel) share no volume and keep a gap at 30 mm over the cover; 36 mm ones would run
    into each other."""
    import manifold3d as m3

    from omniwheel.export.collision import profile_hull, roller_frame
    from omniwheel.sim.types_base import HULL_MM

    spec = _mecanum(300.0, 46.0, 45.0, f"mecanum.diameter={diameter}", "mecanum.count=19")[0]
    w = type_surfaces(spec, "mecanum")
    solids = []
    for r in w.rollers[:2]:
        mesh = profile_hull(r.profile, HULL_MM)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = roller_frame(r.centre, r.axis), r.centre
        mesh.apply_transform(T)
        solids.append(m3.Manifold(m3.Mesh(vert_properties=np.asarray(mesh.vertices, np.float32),
                                          tri_verts=np.asarray(mesh.faces, np.uint32))))
    overlap = (solids[0] ^ solids[1]).volume()
    if apart:
        assert overlap == 0 and solids[0].min_gap(solids[1], 10.0) > 1.0
    else:
        assert overlap > 100.0


def test_the_alternating_wheel_s_3d_trace_is_its_2d_trace_and_stays_in_the_mid_plane(default_build):
    from omniwheel.wheel.contact import SupportModel, contact_trace

    lay = default_build.layout
    w = ring_surfaces(lay, {k: v.design for k, v in default_build.rollers.items()})
    tr = trace3d(w, STEP)
    ref = contact_trace(SupportModel.from_layout(lay), STEP)
    # the profile's vertices lie on it, chords within 1e-6 mm: the support within 10 nm, never above
    assert tr.height_mm == pytest.approx(ref.height_mm, abs=1e-5)
    assert tr.height_mm.max() <= ref.height_mm.max() + 1e-9
    assert np.all(tr.lateral_mm == 0) and tr.transitions_per_rev == 2 * lay.spec.wheel.pairs


@pytest.mark.slow
def test_compare_writes_the_table_and_refuses_an_unknown_type(tmp_path):
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    exe = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
    bad = subprocess.run([exe, "compare", "--types", "tricycle", "--out", str(tmp_path / "x")], capture_output=True,
                         text=True)
    assert bad.returncode == 2 and "--types" in bad.stderr and "tricycle" in bad.stderr
    assert not (tmp_path / "x").exists()
    # a valid spec whose alternating wheel cannot be designed (its base's bolt hole too near its sector's side) is
    # refused by name, as `build` refuses it, not compared as its rollers alone
    unbuilt = subprocess.run([exe, "compare", "--types", "alternating", "--out", str(tmp_path / "u"), "--no-mujoco",
                              "--set", "bracket.base_length=75", "--set", "checks.trace_step_deg=0.05",
                              "--set", "mesh.tolerance=0.05", "--set", "tolerances.samples=200"],
                             capture_output=True, text=True)
    assert unbuilt.returncode == 2, unbuilt.stderr
    assert "the alternating wheel" in unbuilt.stderr and "wheel.pairs" in unbuilt.stderr
    assert not (tmp_path / "u").exists()
    run = subprocess.run([exe, "compare", "--types", "single-row,mecanum", "--out", str(tmp_path / "o"),
                          "--set", "checks.trace_step_deg=0.05", "--set", "rollers.edge_fillet=0", "--set", "mesh.tolerance=0.02",
                          "--set", "tolerances.samples=200", "--no-mujoco"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    out = tmp_path / "o" / "compare"
    assert sorted(p.name for p in out.iterdir()) == ["compare.html", "compare.json", "compare.md", "traces.png",
                                                        "wheels.png"]
    doc = json.loads((out / "compare.json").read_text())
    single, mecanum = doc["types"]
    D = 2 * math.asin(single["largest_gap_mm"] / 300.0)
    assert single["vertical_ripple_um"] == pytest.approx(150 * (1 - math.cos(D / 2)) * 1000, abs=0.05)
    assert single["lateral_excursion_mm"] == 0 and mecanum["vertical_ripple_um"] < 1e-3
    # the roll moment: a third of 35 kg at the contact's largest lateral offset
    assert mecanum["roll_moment_N_m"] == pytest.approx(35 / 3 * 9.81 * mecanum["largest_lateral_offset_mm"] / 1000,
                                                       rel=1e-3)
    assert "| single-row | 12 |" in (out / "compare.md").read_text()
    page = (out / "compare.html").read_text()
    assert json.loads(re.search(r'id="omniwheel-data">(.*?)</script>', page, re.DOTALL).group(1)) == doc
    assert check_page(out / "compare.html", {"type-height", "type-lateral-trace", "type-ripple", "type-lateral",
                                             "type-roll"}) == {"type-height": 1440, "type-lateral-trace": 1440,
                                                               "type-ripple": 2, "type-lateral": 2, "type-roll": 2}
    # copied on its own, the page keeps its pictures: the PNGs beside it, inline at their sizes
    from PIL import Image

    assert pictures_alone(out / "compare.html", tmp_path / "alone") == [
        Image.open(out / n).size for n in ("traces.png", "wheels.png")]
    # the drawn traces keep each type's extremes: the ripple and the lateral excursion
    for t in (single, mecanum):
        tr = t["trace"]
        assert max(tr["height_hi_um"]) - min(tr["height_lo_um"]) == pytest.approx(t["vertical_ripple_um"], abs=1e-3)
        assert max(tr["lateral_hi_mm"]) - min(tr["lateral_lo_mm"]) == pytest.approx(t["lateral_excursion_mm"], abs=1e-3)
    # the built type carries its parts and mass: at least each roller with its cover, two bearings and two
    # spacers, a bracket each and two hub plates; heavier than its twelve barrels' solid cylinders of the
    # end faces' radius (a lower bound of the metal alone), lighter than the wheel's own disc of aluminium
    assert single["parts"] >= 12 * 6 + 12 + 2
    # the mecanum wheel: each roller with its cover, two bearings, two spacers, its axle and nut; two side plates
    assert mecanum["parts"] >= 19 * 8 + 2 and mecanum["mass_kg"] > 0
    R, d, h = 149.2, 149.2 - 20.0, 25.0
    end = math.sqrt(R * R - h * h) - d  # the barrel's radius at its end face
    assert 12 * math.pi * (end**2 - 2.5**2) * 50.0 * 2.7e-6 < single["mass_kg"] < math.pi * 150**2 * 46 * 2.7e-6


def test_the_types_ride_a_base_in_mujoco_and_the_single_row_shakes_most(default_build):
    """Each type's rollers as solid aluminium bodies of revolution (mass against
    pi x integral of r^2 ds x density), on the APR's base; the single row's gaps
    shake the chassis vertically more than the APR's wheel does (Fig. 1a against d)."""
    import mujoco

    from omniwheel.sim.files import simulator
    from omniwheel.sim.types_base import DENSITY, type_base, vibration

    base = simulator(default_build).description
    single = type_surfaces(default_build.spec, "single-row")
    xml, assets, names = type_base(single, base)
    m = mujoco.MjModel.from_xml_string(xml, assets=assets)
    rollers = [m.body(i) for i in range(m.nbody) if "_r" in m.body(i).name]
    assert len(names) == 3 and len(rollers) == 3 * 12
    s, r = single.rollers[0].profile.T
    exact = math.pi * np.trapezoid(r**2, s) * 1e-9 * DENSITY
    assert m.body_mass[rollers[0].id] == pytest.approx(exact, rel=2e-3)
    apr = ring_surfaces(default_build.layout, {k: v.design for k, v in default_build.rollers.items()})
    shaken = {w.type: vibration(w, base, 45.0) for w in (single, apr)}
    assert shaken["single-row"].vertical_um > 2 * shaken["alternating"].vertical_um


@pytest.mark.parametrize("size", [
    (),  # the defaults: 12 rollers 40 x 50 mm
    ("wheel.diameter=250", "wheel.width=40", "single_row.count=10", "single_row.diameter=36", "single_row.length=46"),
])
@pytest.mark.slow
def test_a_single_row_builds_checks_and_exports(size, tmp_path):
    """wheel.type = single-row: equal cup-less barrels, every other one on a solid axle in a
    module and the others on split pins, get brackets derived from free space, seats with
    their walls, a proved assembly sequence and no interference; every part watertight;
    its trace is the 3-D one of the same running surfaces; the gap and ripple checks fail
    the APR's limits (Fig. 1a's point) and every other check passes."""
    from omniwheel.pipeline import build, write
    from omniwheel.wheel.contact import SupportModel, contact_trace

    spec = load_spec(overrides=["wheel.type=single-row", *size, "mesh.tolerance=0.02", "tolerances.samples=200",
                                "checks.trace_step_deg=0.05"])
    result = build(spec, strict=False, simulated=False)
    assert result.structure is not None and result.interference.passed
    assert all(w >= spec.bracket.wall - 1e-9 for w in result.structure.bracket.walls_mm.values())
    assert all(p.mesh.is_watertight for p in result.parts)
    n = spec.single_row.count
    names = {p.name: p.quantity for p in result.parts}
    assert names["roller_a"] == names["roller_b"] == names["axle_a"] == n // 2 and names["pin_b"] == n
    assert names["bracket"] == n
    failing = {c.name for c in result.report.failures}
    assert failing == {"rim_gap", "running_gap", "ripple", "ripple_p99"}, failing
    lay = result.layout
    R = lay.metal_radius_mm  # the metal rim gap: the chord between end edges, as the layout's closed form
    half = math.asin(spec.single_row.length / (2 * R))
    assert result.report.check("rim_gap").value == pytest.approx(2 * R * math.sin(math.pi / n - half), rel=1e-9)
    w = ring_surfaces(lay, {k: v.design for k, v in result.rollers.items()})
    tr = trace3d(w, 0.05)
    ref = contact_trace(SupportModel.from_layout(lay), 0.05)
    assert tr.height_mm == pytest.approx(ref.height_mm, abs=1e-4)
    assert tr.transitions_per_rev == n
    if not size:  # the files, once
        out = write(result, tmp_path / "o")
        for name in ("step/roller_a.step", "parts/pin_b.stl", "laser/OW-201_bracket_6082-T6_8mm_x12.dxf",
                     "sim/meshes/roller_b_hull.stl", "sim/base.xml", "drawings/OW-303_pin_b.pdf"):
            assert (out / name).stat().st_size > 0, name


def test_compare_writes_each_type_s_mujoco_scene_and_mecanum_rollers_lean_45_degrees(default_build, tmp_path):
    """compare/mujoco/<type>/scene.xml opens from its folder in MuJoCo: the mecanum base
    has four wheels, every roller's hinge at 45 deg to its wheel's axis, the hands opposed
    across each axle; the omni base's roller hinges are square to the wheel axes."""
    import mujoco

    from omniwheel.checks.compare import compare_types
    from omniwheel.pipeline import write_compare
    from omniwheel.sim.files import simulator
    from omniwheel.sim.types_base import type_base

    spec = default_build.spec.replace(checks__trace_step_deg=0.05)
    base = simulator(default_build).description
    results = [replace(r, scene=type_base(r.wheel, base)[:2]) for r in compare_types(spec, ("double-row", "mecanum"))]
    out = write_compare(results, spec, tmp_path / "o")
    for kind, wheels in (("double-row", 3), ("mecanum", 4)):
        model = mujoco.MjModel.from_xml_path(str(out / "mujoco" / kind / "scene.xml"))
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        names = [model.body(i).name for i in range(model.nbody)]
        chassis = model.body("base_link").id
        hubs = [n for i, n in enumerate(names) if model.body_parentid[i] == chassis]
        assert len(hubs) == wheels
        lean, hand = {}, {}
        for hub in hubs:
            h = model.body(hub).id
            wheel_axis = data.xmat[h].reshape(3, 3)[:, 2]
            for i, n in enumerate(names):
                if model.body_parentid[i] == h:
                    axis = data.xmat[i].reshape(3, 3) @ model.jnt_axis[model.body(i).jntadr[0]]
                    tangent = np.cross(wheel_axis, data.xpos[i] - data.xpos[h])
                    lean.setdefault(hub, []).append(math.degrees(math.acos(abs(float(axis @ wheel_axis)))))
                    hand.setdefault(hub, set()).add(int(np.sign(round(float((axis @ wheel_axis) * (axis @ tangent)), 9))))
        angles = np.concatenate(list(lean.values()))
        assert angles == pytest.approx(45.0 if kind == "mecanum" else 90.0, abs=1e-6)
        assert len(angles) == wheels * (16 if kind == "double-row" else 19)
        if kind == "mecanum":  # one hand per wheel, opposed across each axle and along each side
            assert all(len(v) == 1 for v in hand.values())
            assert hand["wheel_fl"] == hand["wheel_rr"] != hand["wheel_fr"] == hand["wheel_rl"]


@pytest.mark.parametrize("size", [
    (),  # the defaults: two rows of 8 rollers 40 x 70 mm, 44 mm apart
    ("wheel.diameter=250", "double_row.count=6", "double_row.diameter=36", "double_row.length=76",
     "double_row.spacing=40"),
])
@pytest.mark.slow
def test_a_double_row_builds_checks_and_exports(size, tmp_path):
    """wheel.type = double-row: two rows, each a ring of modules and inserts between its
    own two hub plates, the second turned half a pitch and spacing lower, the boss's bolts
    through all four plates; no interference, every part watertight, a proved assembly
    sequence that builds each row and then stacks them; the contact steps between the
    rows' planes (Fig. 1c's point), which the lateral offset check allows for the type and
    no more: every check passes."""
    from omniwheel.pipeline import build, write

    spec = load_spec(overrides=["wheel.type=double-row", *size, "mesh.tolerance=0.02", "tolerances.samples=200",
                                "checks.trace_step_deg=0.05"])
    result = build(spec, strict=False, simulated=False)
    assert result.structure is not None and result.interference.passed
    assert all(p.mesh.is_watertight for p in result.parts)
    n = spec.double_row.count
    names = {p.name: p.quantity for p in result.parts}
    assert names["roller_a"] == names["roller_b"] == names["axle_a"] == n and names["pin_b"] == 2 * n
    assert names["bracket"] == 2 * n and names["hub_plate"] == 4 and names["boss_tube"] == 4
    failing = {c.name for c in result.report.failures}
    assert not failing, failing
    lateral = result.report.check("lateral_offset")  # the rows' planes, judged as such
    assert lateral.value == pytest.approx(spec.double_row.spacing / 2, abs=1e-9)
    assert lateral.limit == f"<= {spec.double_row.spacing / 2 + spec.checks.max_lateral_offset:g}"
    # every roller of the second row sits half a pitch on and `spacing` below its twin in the first
    lay = result.layout
    for r in lay.rollers[:n]:
        twin = lay.rollers[r.index + n]
        assert twin.angle_rad - r.angle_rad == pytest.approx(math.pi / n, abs=1e-12)
        assert r.centre_mm[2] - twin.centre_mm[2] == pytest.approx(spec.double_row.spacing, abs=1e-12)
    # a boss bolt passes every plate: each plate has a hole on the bolt's axis, however its row turns it
    boss = result.structure.hub.boss
    for k, (x, y) in enumerate(boss.bolt_centres()):
        for plate in ("hub_plate_a", "hub_plate_b", "hub_plate_c", "hub_plate_d"):
            pose = result.assembly.body(plate).pose
            holes = [pose[:2, :2] @ np.array(h) + pose[:2, 3] for h in result.structure.hub.boss_holes()]
            assert min(math.dist(h, (x, y)) for h in holes) < 1e-9, (k, plate)
    seq = result.sequence
    assert seq.passed and {s.move.group for s in seq.steps} >= {"5 hub (row 1)", "5 hub (row 2)", "6 rows"}
    if not size:  # the files, once
        out = write(result, tmp_path / "o")
        for name in ("step/boss_tube.step", "parts/pin_b.stl", "laser/OW-201_bracket_6082-T6_8mm_x16.dxf",
                     "laser/OW-202_hub_plate_6082-T6_3mm_x4.dxf", "sim/base.xml", "drawings/OW-405_boss_tube.pdf",
                     "views/section.png"):
            assert (out / name).stat().st_size > 0, name


@pytest.mark.parametrize("size", [
    (),  # the defaults: 19 rollers 28.4 mm across (30 mm covered) at 45 deg, 46 mm wide
    ("wheel.diameter=250", "wheel.width=40", "mecanum.diameter=24"),
])
@pytest.mark.slow
def test_a_mecanum_wheel_builds_checks_and_exports(size, tmp_path):
    """wheel.type = mecanum: the rollers between the side plates' bent tabs, each tab square
    to its roller's axis (its normal the axis, 45 deg from the wheel's), the axle through
    both; no interference, every part watertight, a proved assembly sequence; the exact
    running clearance is the gap to the tabs; the silhouette is the circle on the meshes
    within their tolerance; the lateral offset is the contact's reach along the roller,
    width / 2 (Fig. 1b's point), which its check allows for the type and no more: every
    check passes."""
    from omniwheel.pipeline import build, write

    spec = load_spec(overrides=["wheel.type=mecanum", *size, "mesh.tolerance=0.02", "tolerances.samples=200",
                                "checks.trace_step_deg=0.05"])
    result = build(spec, strict=False, simulated=False)
    assert result.structure.side is not None and result.interference.passed
    assert all(p.mesh.is_watertight for p in result.parts)
    lay = result.layout
    n = len(lay.rollers)
    names = {p.name: p.quantity for p in result.parts}
    assert names["roller_mecanum"] == names["axle_mecanum"] == names["axle_nut"] == n
    assert names["side_plate"] == 2 and names["bearing"] == names["spacer"] == 2 * n
    failing = {c.name for c in result.report.failures}
    assert not failing, failing
    lateral = result.report.check("lateral_offset")  # the side faces, judged as such
    assert lateral.value == pytest.approx(spec.wheel.width / 2, abs=0.05)
    assert lateral.limit == f"<= {spec.wheel.width / 2 + spec.checks.max_lateral_offset:g}"
    # each tab's normal is its roller's axis, and its hole on that axis
    side = result.structure.side
    for i in (0, n // 2):
        r = lay.rollers[i]
        T = side.tab_pose(i, result.assembly.body("side_plate_a").pose)
        assert T[:3, 2] == pytest.approx(np.array(r.axis), abs=1e-12)
        assert math.degrees(math.acos(T[2, 2])) == pytest.approx(spec.mecanum.angle, abs=1e-9)
        hole = T @ np.array([side.tab.hole_rho, side.tab.hole_e, 0.0, 1.0])
        off = hole[:3] - np.array(r.centre_mm)
        assert np.linalg.norm(off - (off @ np.array(r.axis)) * np.array(r.axis)) < 1e-9
    # the running clearance: the gap from a roller's end face to its tab, the design's
    gap = result.structure.axles["mecanum"].rotation.face_gap
    assert result.report.check("running_clearance").value == pytest.approx(gap, abs=1e-12)
    assert result.report.check("running_clearance_mesh").passed
    # the cover meshes stand the wheel at R within their tolerance all round
    assert result.report.check("ripple_mesh").value <= 2 * spec.mesh.tolerance * 1000
    assert result.sequence.passed and {s.move.group for s in result.sequence.steps} == {
        "1 roller units (bench)", "2 side plates", "3 rollers"}
    if not size:  # the files, once; the simulator's rollers hinge at the lean from their wheels' axes
        import mujoco

        out = write(result, tmp_path / "o")
        for name in ("step/side_plate.step", "step/roller_mecanum.step", "laser/cutlist.csv",
                     "drawings/OW-204_side_plate.pdf", "views/side_plate.png", "sim/base.xml"):
            assert (out / name).stat().st_size > 0, name
        # the flat pattern: a bend line per tab, each tab's axle hole marked to be reamed after bending
        import ezdxf

        laser = ezdxf.readfile(next((out / "laser").glob("OW-204_side_plate_*.dxf")))
        layers = [e.dxf.layer for e in laser.modelspace() if e.dxftype() in ("LINE", "CIRCLE")]
        assert layers.count("BEND") == n and sum(1 for e in laser.modelspace()
                                                  if e.dxftype() == "CIRCLE" and e.dxf.layer == "DRILL") == n
        model = mujoco.MjModel.from_xml_path(str(out / "sim" / "base.xml"))
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        leans = []
        for i in range(model.njnt):
            body = model.jnt_bodyid[i]
            if "roller" in model.body(body).name and model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE:
                axis = data.xmat[body].reshape(3, 3) @ model.jnt_axis[i]
                wheel = data.xmat[model.body_parentid[body]].reshape(3, 3)[:, 2]
                leans.append(math.degrees(math.acos(abs(float(axis @ wheel)))))
        assert leans and np.allclose(leans, spec.mecanum.angle, atol=1e-6)


def _sized_mecanum(diameter: float, width: float, roller: float) -> list[str]:
    from omniwheel.wheel.hardware import scaled_hardware

    hardware = [f"{k}={v!r}" if isinstance(v, str) else f"{k}={v}" for k, v in scaled_hardware(diameter, width).items()]
    return ["wheel.type=mecanum", f"wheel.diameter={diameter}", f"wheel.width={width}", f"mecanum.diameter={roller}",
            *hardware]


@pytest.mark.slow
def test_a_small_mecanum_wheel_keeps_its_tabs_heads_and_nuts_off_the_floor():
    """At 203 mm, 50 wide, with the hardware for the size, 4 mm axles and a 0.45 mm clearance, on 23
    mm rollers every check passes; the closed form of every fixed part's reach (the rim, the bent
    tabs' corners, the heads, the nuts at any turn) bounds the meshes' and the fast path's contact
    margin holds. On 19.2 mm rollers the tabs reached R103.97, past the running circle R101.5
    (the build's contact margin -2.46 mm): now no tab fits there, and both the fast path and the
    build refuse it by name, as at 100 mm on 12 mm rollers."""
    from omniwheel.checks.fast import evaluate
    from omniwheel.pipeline import build

    sized = _sized_mecanum(203, 50, 23.0)
    spec = load_spec(overrides=[*sized, "axle.diameter=4", "bracket.clearance=0.45", "mesh.tolerance=0.02",
                                "tolerances.samples=200"])
    result = build(spec, strict=False, simulated=False)
    assert not result.report.failures, [c.name for c in result.report.failures]
    side = result.structure.side
    tab = side.tab
    # the tab's far outer corner, by hand: its mid-surface box and half the sheet along its normal
    far_t = tab.bend_t + tab.length * math.cos(tab.angle) + side.thickness / 2 * math.sin(tab.angle)
    assert side.reach >= math.hypot(tab.rho[1], far_t) - 1e-9
    assert tab.rho[1] - tab.hole_rho >= 1.5 * tab.hole_diameter - 1e-9
    meshes = {}
    for pl in result.assembly.placements:
        if pl.part.name in ("side_plate", "axle_mecanum", "axle_nut"):
            v = pl.part.mesh.vertices @ pl.pose[:3, :3].T + pl.pose[:3, 3]
            meshes[pl.part.name] = max(meshes.get(pl.part.name, 0.0), float(np.linalg.norm(v[:, :2], axis=1).max()))
    assert side.reach >= max(meshes.values()) - 1e-5, (side.reach, meshes)
    assert side.reach <= spec.wheel.diameter / 2 - spec.bracket.clearance
    fast = evaluate(spec)
    assert fast.check("contact_margin").passed
    assert fast.check("contact_margin").value <= result.report.check("contact_margin").value + 2e-5
    for rollers, size in ((19.2, (203, 50)), (12.0, (100, 30))):
        small = evaluate(load_spec(overrides=_sized_mecanum(*size, rollers)))
        assert small.refused is not None and small.refused.constraint == "side plate tab", small.refused
        assert "mecanum.diameter" in small.refused.keys
    refused = build(load_spec(overrides=[*_sized_mecanum(203, 50, 19.2), "mesh.tolerance=0.05",
                                         "tolerances.samples=200"]), strict=False, simulated=False)
    assert refused.refused is not None and refused.refused.constraint == "side plate tab"
