"""The printed way of making (`wheel.making = printed`): its tolerances are the ones the chains
assume, its roller halves and flat plates print without support (measured on the meshes as
they lie on the bed), the roller's body check against beam statics done by brute force, the
paper's broken printed brackets still failing, and its plates sliced by PrusaSlicer."""

import math
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import trimesh

from omniwheel.checks.fast import evaluate
from omniwheel.checks.strength import roller_body_checks
from omniwheel.export.printing import lay_flat, roller_half
from omniwheel.rollers.solids import roller_design, roller_solids
from omniwheel.wheel import load_spec
from omniwheel.wheel.layout import compute_layout
from omniwheel.wheel.loads import roller_loads, wheel_loads
from omniwheel.wheel.materials import PETG_FDM
from omniwheel.wheel.rotation import rotation_design

PRINTED = ["wheel.making=printed"]


def test_across_the_layers_every_strength_is_the_weaker_one():
    z = PETG_FDM.across_layers()
    assert (z.tensile_mpa, z.yield_mpa) == (25.0, pytest.approx(25.0))
    assert z.fatigue_mpa == pytest.approx(11.0 * 25.0 / 44.0)
    assert z.across_layers() == z


def test_the_chains_assume_the_printed_tolerance_the_drawings_state():
    layout = compute_layout(load_spec(overrides=[*PRINTED, "print.tolerance=0.13"]))
    t = layout.tolerances
    assert (t.roller_length, t.seat_depth, t.seat_face, t.roller_diameter) == (0.13, 0.13, 0.13, 0.13)
    assert t.spacer_thickness == layout.spec.tolerances.spacer_thickness  # a bought part keeps its own
    rot = rotation_design(layout, "big")
    link = next(k for k in rot.play.links if k.name == "roller seat shoulders apart")
    assert link.upper == pytest.approx(2 * 0.13 + 0.13)  # two shoulders and the length
    # the spacer is ground to what the wider chain leaves: the least play is still the spec's
    assert rot.play.least >= layout.spec.bearings.axial_play - 1e-9


def _brute_force_stress(design, loads, mu, n=801):
    """The largest stress along the axis per newton: every load position against every section,
    each beam solved from its reactions (supports at +-span), the traction's couple added."""
    s = loads.span
    reach = min(loads.x, design.length / 2)
    a = np.linspace(0.0, reach, n)[:, None]  # load positions
    xi = np.linspace(-reach, reach, 2 * n - 1)[None, :]  # sections
    r_left = (s - a) / (2 * s)  # reaction at -s, per newton at +a
    r_right = 1 - r_left
    moment = np.where(xi < -s, 0.0, r_left * (xi + s))
    moment = moment - np.where(xi > a, xi - a, 0.0)
    moment = moment + np.where(xi > s, r_right * (xi - s), 0.0)
    m = np.abs(moment).max(axis=0) + mu * loads.radius
    x = np.abs(xi[0])
    ro, ri = design.metal.radius(x), design.inner_radius(x)
    return float((m / (math.pi * (ro**4 - ri**4) / (4 * ro)) + mu / (math.pi * (ro**2 - ri**2))).max())


def test_the_roller_body_check_is_the_worst_beam_of_every_load_position():
    layout = compute_layout(load_spec(overrides=PRINTED))
    designs = {k: roller_design(layout, k) for k in layout.kinds}
    W, F, mu = wheel_loads(layout.spec)
    material = PETG_FDM.across_layers()
    checks = {c.name: c for c in roller_body_checks(layout, designs, material, F, W, mu, 1.5)}
    loads = roller_loads(layout)
    worst = max(_brute_force_stress(designs[k], loads[k], mu) for k in layout.kinds)
    assert checks["roller_body_static"].value == pytest.approx(material.yield_mpa / (worst * F), rel=2e-3)


@pytest.mark.parametrize("kind", ["big", "small"])
def test_a_roller_half_stands_on_its_mid_face_and_nothing_overhangs(kind):
    layout = compute_layout(load_spec(overrides=PRINTED))
    rs = roller_solids(layout, kind)
    from omniwheel.core.csg import to_trimesh

    whole = to_trimesh(rs.metal)
    half = roller_half(whole)
    assert 2 * half.volume == pytest.approx(whole.volume, rel=1e-9)
    posed = half.copy().apply_transform(lay_flat(half))
    z = posed.vertices[posed.faces][:, :, 2]
    on_bed = z.max(axis=1) < 1e-6
    d = rs.design
    mid_face = math.pi * (float(d.metal.radius(0.0)) ** 2 - d.relief_radius**2)
    assert posed.area_faces[on_bed].sum() == pytest.approx(mid_face, rel=2e-3)
    assert posed.bounds[1][2] == pytest.approx(d.length / 2, abs=1e-6)  # standing: half its length tall
    down = posed.face_normals[:, 2] < -math.cos(math.radians(45)) + 1e-9
    assert posed.area_faces[down & ~on_bed].sum() < 1e-6


def _overhangs(mesh):
    """The posed mesh's faces steeper than 45 deg downwards, off the bed, as connected groups."""
    z = mesh.vertices[mesh.faces][:, :, 2]
    down = np.flatnonzero((mesh.face_normals[:, 2] < -math.cos(math.radians(45))) & (z.max(axis=1) > 1e-6))
    keep = set(down.tolist())
    edges = [(a, b) for a, b in mesh.face_adjacency if a in keep and b in keep]
    groups = trimesh.graph.connected_components(edges, nodes=down, min_len=1)
    return [np.unique(mesh.faces[g]) for g in groups]


def test_the_bracket_bridges_only_its_seat_holes_as_wide_as_the_check_says():
    report = evaluate(load_spec(overrides=PRINTED))
    bridge = next(c for c in report.checks if c.name == "print_bridge")
    from omniwheel.bracket.plate import bracket_solid
    from omniwheel.core.csg import to_trimesh

    mesh = to_trimesh(bracket_solid(report.structure.bracket))
    posed = mesh.copy().apply_transform(lay_flat(mesh))
    assert posed.bounds[1][2] == pytest.approx(report.layout.spec.bracket.thickness, abs=1e-6)  # flat
    widths = []
    for vertices in _overhangs(posed):
        xy = posed.vertices[vertices][:, :2]
        xy = xy - xy.mean(axis=0)
        across = np.linalg.svd(xy, full_matrices=False)[2][1]  # the group's narrow direction
        widths.append(float(np.ptp(xy @ across)))
    # the edge seats, and at each mouth the spot face's slivers where it breaks through the faces:
    # the faces steeper than 45 deg span sin(45) of a hole's width, which the printer bridges whole
    assert len(widths) >= 2 and all(w <= bridge.value for w in widths)
    assert max(widths) == pytest.approx(bridge.value * math.sin(math.radians(45)), rel=0.02)
    assert bridge.passed and bridge.value <= report.layout.spec.print.max_bridge


def test_the_papers_printed_brackets_still_break_and_the_rest_says_why():
    checks = {c.name: c for c in evaluate(load_spec(overrides=PRINTED)).checks}
    assert not checks["bracket_finger_static"].passed and not checks["bracket_finger_fatigue"].passed
    assert "PETG" in checks["bracket_finger_static"].note
    assert checks["roller_body_static"].passed  # at the APR's size a printed roller holds
    assert "across its layers" in checks["roller_body_static"].note
    wall = checks["print_least_wall"]
    assert wall.limit == f">= {3 * 1.125 * 0.4:g}"


SLICER = shutil.which("prusa-slicer")
SCRIPT = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"


@pytest.mark.slow
@pytest.mark.skipif(SLICER is None, reason="PrusaSlicer is not installed (Debian package prusa-slicer)")
def test_a_printed_wheels_plates_hold_every_printed_part_and_prusaslicer_slices_them(tmp_path):
    from omniwheel.outputs import GROUPS
    from omniwheel.pipeline import build, write

    spec = load_spec(overrides=[*PRINTED, "print.bed_x=300", "print.bed_y=300"])
    result = build(spec, strict=False, simulated=False)
    out = tmp_path / "out"
    write(result, out, without=tuple(g for g in GROUPS if g != "print"))
    assert not (out / "laser").exists() and not (out / "turning").exists()
    counts: dict[str, int] = {}
    for path in sorted((out / "print").glob("*.3mf")):
        with zipfile.ZipFile(path) as z:
            model = z.read("3D/3dmodel.model").decode()
        names = dict(re.findall(r'<object id="(\d+)" name="[^ ]+ ([^"]+)"', model))
        for oid in re.findall(r'<item objectid="(\d+)"', model):
            counts[names[oid]] = counts.get(names[oid], 0) + 1
        gcode = tmp_path / f"{path.stem}.gcode"
        r = subprocess.run([SLICER, "--export-gcode", str(path), "--output", str(gcode), "--bed-shape",
                            "0x0,300x0,300x300,0x300", "--dont-arrange", "--layer-height", "0.3",
                            "--first-layer-height", "0.3", "--fill-density", "0", "--skirts", "0",
                            "--loglevel", "1"], capture_output=True, text=True, timeout=900)
        assert r.returncode == 0, r.stderr[-2000:]
        xy = np.array(re.findall(r"^G1 X([-\d.]+) Y([-\d.]+) E[\d.]+", gcode.read_text(), flags=re.M), dtype=float)
        assert xy.min() >= 0.0 and xy.max() <= 300.0
    n = spec.wheel.pairs
    assert counts == {"roller_big_half": 2 * n, "roller_small_half": 2 * n, "bracket": 2 * n, "hub_plate": 2,
                      "roller_big_cover": n, "roller_small_cover": n}


def test_slice_refuses_a_slicer_it_cannot_find_before_any_work(tmp_path):
    r = subprocess.run([SCRIPT, "slice", "--slicer", "no-such-slicer", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "--slicer = 'no-such-slicer'" in r.stderr and r.stderr.count("\n") == 1
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
@pytest.mark.skipif(SLICER is None, reason="PrusaSlicer is not installed (Debian package prusa-slicer)")
def test_slice_writes_the_slicers_own_figures_and_its_gcode(tmp_path):
    import json

    from omniwheel.pipeline import build

    out = tmp_path / "out"
    r = subprocess.run([SCRIPT, "slice", "--quiet", "--set", "print.layer_height=0.3", "--out", str(out)],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads((out / "slicing" / "slicing.json").read_text())
    (plate,) = doc["plates"]  # the default wheel prints its covers alone
    assert plate["filament"] == "TPU" and plate["objects"] == 14
    # the plate's own volume, from the covers' exact volumes (an independent sum)
    covers = [p for p in build(load_spec(), simulated=False, swept=False).parts if p.name.endswith("_cover")]
    exact = sum(p.exact_volume_mm3 * p.quantity for p in covers) / 1000
    assert plate["mesh_cm3"] == pytest.approx(exact, rel=5e-3)
    assert plate["filament_cm3"] == pytest.approx(exact, rel=0.15)  # the slicer's extrusion comes close
    assert plate["filament_g"] == pytest.approx(plate["filament_cm3"] * 1.21, rel=1e-3)
    assert plate["time_s"] > 600
    gcode = (out / "slicing" / plate["gcode"]).read_text()
    assert "; layer_height = 0.3" in gcode and "; perimeters = 3" in gcode


def test_the_seat_face_gap_widens_as_far_as_the_printed_tolerances_need():
    """A 60 mm double row printed: print.tolerance's 0.1 mm on the roller's length, its seats and the
    spider's seat faces would eat the 0.25 mm gap (0.2 mm clearance rounded up to 0.05), leaving no
    0.05 mm spacer. The gap widens in 0.05 mm steps to the least that leaves the spacer and 0.01 mm
    at the end face's worst case: one step less fails, and its chains hold at it. Machined, the same
    sizes keep 0.25 mm."""
    from omniwheel.wheel.rotation import _designed, seat_face_gap

    sizes = ["wheel.type=double-row", "wheel.diameter=60", "wheel.width=15", "double_row.count=6",
             "double_row.diameter=13", "double_row.length=16", "double_row.spacing=13", "axle.diameter=3",
             "bracket.clearance=0.2", "bracket.thickness=6", "bracket.engagement=3.5", "hub.carrier=spider"]

    def holds(layout, gap: float) -> bool:
        return all(d.spacer.thickness >= 0.05 - 1e-9 and d.face_clearance.least >= 0.01 - 1e-9 and
                   d.play.least >= layout.spec.bearings.axial_play - 1e-9
                   for d in (_designed(layout, k, None, gap) for k in layout.kinds))

    machined = compute_layout(load_spec(None, sizes, geometry=False))
    assert seat_face_gap(machined) == pytest.approx(0.25) and holds(machined, 0.25)
    printed = compute_layout(load_spec(None, [*sizes, "wheel.making=printed"], geometry=False))
    gap = seat_face_gap(printed)
    assert gap > 0.25 + 1e-9 and round(gap / 0.05, 9).is_integer()
    assert holds(printed, gap) and not holds(printed, gap - 0.05)
    for kind in printed.kinds:  # the design itself, at that gap, keeps them too
        d = rotation_design(printed, kind)
        assert d.face_gap == gap and d.spacer.thickness >= 0.05 and d.face_clearance.least >= 0.01 - 1e-9


def test_a_refusal_names_the_key_that_sets_a_tolerance_as_the_way_of_making_sets_it():
    """Printed, a printed part's dimensions are held to print.tolerance (the drawings say so) and a
    bought or ground part's to its tolerances.* key; machined, every one to its tolerances.* key."""
    from omniwheel.makings.printed import PRINTED_DIMENSIONS
    from omniwheel.wheel.registry import making
    from omniwheel.wheel.spec import Spec

    spec = load_spec(None, ["wheel.making=printed"])
    printed, machined = making("printed"), making("machined")
    for name in Spec().tolerances.__dataclass_fields__:
        assert machined.tolerance_key(name) == f"tolerances.{name}"
        held = printed.tolerances(spec).__getattribute__(name) == spec.print.tolerance and name in PRINTED_DIMENSIONS
        assert printed.tolerance_key(name) == ("print.tolerance" if held else f"tolerances.{name}")


@pytest.mark.slow
@pytest.mark.skipif(SLICER is None, reason="PrusaSlicer is not installed (Debian package prusa-slicer)")
def test_design_writes_a_printed_60_mm_double_row_that_builds_and_whose_plates_slice(tmp_path):
    """From the diameter, type, width and printing alone (on a spider, two perimeters, a ripple over
    the tolerances of up to 300 um at the 99th percentile, which print.tolerance's 0.1 mm on every
    printed diameter needs): `design` finds the rollers, `build` passes every check, and PrusaSlicer
    slices both plates: the TPU treads and the PETG spider halves and roller halves."""
    import json

    asked = ["wheel.type=double-row", "wheel.diameter=60", "wheel.width=15", "wheel.making=printed",
             "hub.carrier=spider", "print.perimeters=2", "checks.max_ripple_p99_um=300"]
    given = [a for kv in asked for a in ("--set", kv)]
    spec = tmp_path / "d.toml"
    r = subprocess.run([SCRIPT, "design", *given, "--samples", "64", "--tries", "2", "--out", str(spec)],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    out = tmp_path / "out"
    r = subprocess.run([SCRIPT, "build", "--quiet", "--spec", str(spec), "--out", str(out)],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads((out / "report.json").read_text())
    assert doc["passed"] and not doc.get("not_evaluated")
    r = subprocess.run([SCRIPT, "slice", "--quiet", "--spec", str(spec), "--out", str(out)],
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-2000:]
    plates = {p["filament"]: p for p in json.loads((out / "slicing" / "slicing.json").read_text())["plates"]}
    n = load_spec(spec).double_row.count
    assert plates["TPU"]["objects"] == 2 * n  # a tread on every roller of both rows
    assert plates["PETG"]["objects"] == 4 + 2 * 2 * n  # two spider halves a row, two halves a roller
    for p in plates.values():  # the slicer's extrusion comes near the plate's own volume
        assert p["filament_cm3"] == pytest.approx(p["mesh_cm3"], rel=0.15) and p["time_s"] > 600
