"""`omniwheel design`: requirements in, a spec that builds with every check passing out,
or the constraint that stops it, by how much, and the nearest requirement that passes."""

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from omniwheel.wheel import load_spec

EXE = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
APR = ["--set", "wheel.diameter=300", "--set", "wheel.pairs=7", "--set", "wheel.width=46",
       "--set", "mesh.tolerance=0.02", "--set", "tolerances.samples=200"]


def _run(*args: str, cwd: Path, timeout: float | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([EXE, "design", *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)


@pytest.mark.slow
def test_the_apr_s_requirements_give_a_design_that_builds_with_every_check_passing(tmp_path):
    from omniwheel.pipeline import build

    run = _run(*APR, "--samples", "32", "--tries", "3", "--out", "d.toml", "--quiet", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    spec = load_spec(tmp_path / "d.toml")
    assert (spec.wheel.diameter, spec.wheel.pairs, spec.wheel.width) == (300, 7, 46)  # the requirements kept
    free = dict(re.findall(r"^(rollers\.\S+) = (\S+)$", run.stdout, re.M))
    assert len(free) == 6 and all(spec.get(k) == pytest.approx(float(v)) for k, v in free.items())
    # the rim gap from the written sizes, in closed form, within the limit the search held it to
    Rm = 150 - spec.wheel.cover
    pitch = math.pi / 7
    gap = pitch - math.asin(spec.rollers.big.length / (2 * Rm)) - math.asin(spec.rollers.small.length / (2 * Rm))
    assert 2 * Rm * math.sin(gap / 2) <= spec.checks.max_rim_gap
    result = build(spec, simulated=False)  # strict: it raises if any part cannot be built
    assert result.report.passed, [c.name for c in result.report.failures]
    # the goal (the ripple, on the exact trace) within half a percent of the paper's own sizes: with
    # the loads at the roller's end (a 635 in the big roller, brackets grown for the seat loads) those
    # sizes lie on the edge of what passes, and 32 samples come within 0.3 % of them
    from omniwheel.design import fast_check

    assert result.report.check("ripple").value <= 1.005 * fast_check(load_spec())[0]


@pytest.mark.slow
def test_the_hidden_requirements_name_the_constraint_by_how_much_and_the_nearest(tmp_path):
    """A 200 mm wheel of 6 pairs with big 30 x 44 and small 18 x 40 mm rollers on 4 mm axles,
    32 mm wide, has only the cups free: its stated lengths leave a rim gap (closed form) whose
    ripple no cup can mend; the message says so and what a pair fewer or more gives."""
    out = tmp_path / "d.toml"
    run = _run("--set", "wheel.diameter=200", "--set", "wheel.pairs=6", "--set", "rollers.big.diameter=30",
               "--set", "rollers.big.length=44", "--set", "rollers.small.diameter=18",
               "--set", "rollers.small.length=40", "--set", "axle.diameter=4", "--set", "wheel.width=32",
               "--set", "mesh.tolerance=0.02", "--samples", "16", "--tries", "2", "--out", str(out), "--quiet",
               cwd=tmp_path)
    assert run.returncode == 1 and not out.exists(), run.stderr
    Rm = 100 - 0.8
    gap = math.pi / 6 - math.asin(22 / Rm) - math.asin(20 / Rm)
    stated = float(re.search(r"the rim gap is ([\d.]+) mm", run.stderr).group(1))
    assert stated == pytest.approx(2 * Rm * math.sin(gap / 2), abs=1e-3)
    assert "checks.max_ripple_um" in run.stderr and "wheel.pairs = 5" in run.stderr and "wheel.pairs = 7" in run.stderr
    assert "axle.diameter = 3" in run.stderr


@pytest.mark.parametrize("args, key", [
    (("--goal", "speed"), "--goal"),
    (("--samples", "0"), "--samples"),
    (("--samples", "1000000000"), "--samples"),  # once 44.7 GiB asked for before any work
    (("--tries", "-1"), "--tries"),
    (("--tries", "100000"), "--tries"),
    (("--set", "wheel.pairs=0"), "wheel.pairs"),
])
def test_bad_requests_are_refused_before_any_work(args, key, tmp_path):
    run = _run(*args, "--out", "d.toml", cwd=tmp_path)
    assert run.returncode == 2 and key in run.stderr and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_file_omniwheel_did_not_write_is_left_as_it_is(tmp_path):
    mine = tmp_path / "notes.toml"
    mine.write_text("my notes\n")
    run = _run(*APR, "--out", str(mine), cwd=tmp_path)
    assert run.returncode == 2 and "did not write" in run.stderr
    assert mine.read_text() == "my notes\n" and sorted(p.name for p in tmp_path.iterdir()) == ["notes.toml"]



def _written(tmp_path):
    from omniwheel.design import DesignResult, write_design
    from omniwheel.wheel.spec import Spec

    return write_design(DesignResult(Spec(), "ripple", 1.0, ("rollers.big.length",), 1, 1), tmp_path / "d.toml")


def test_a_design_omniwheel_wrote_is_replaced_but_not_once_it_is_edited(tmp_path):
    """The design's first line carries the digest of the rest: a design left as omniwheel
    wrote it may be replaced, one a user changed (its first line kept) may not."""
    from omniwheel.core.errors import OutputError
    from omniwheel.design import check_out

    out = _written(tmp_path)
    check_out(out)  # ours, unchanged
    assert load_spec(out) == load_spec(None)  # and it loads back as the spec it holds
    head, body = out.read_text().split("\n", 1)
    out.write_text(head + "\n" + body.replace("diameter = 300", "diameter = 301", 1))
    with pytest.raises(OutputError, match="did not write"):
        check_out(out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.toml"]  # the probe is gone


def test_an_outsize_file_with_the_header_is_not_read_whole(tmp_path):
    from omniwheel.core.errors import OutputError
    from omniwheel.design import DESIGN_MOST_BYTES, check_out

    big = tmp_path / "big.toml"
    with open(big, "wb") as f:
        f.write(b"# omniwheel design\n")
        f.truncate(4 * DESIGN_MOST_BYTES)  # sparse: a big file costs nothing to make
    with pytest.raises(OutputError, match="did not write"):
        check_out(big)


@pytest.mark.parametrize("what", ["fifo", "link", "proc", "long name", "no folder"])
def test_a_design_out_that_cannot_be_written_is_refused_before_any_work(what, tmp_path):
    """Each once hung, was overwritten, or ended in exit 3 after the whole search."""
    import os

    target = tmp_path / "d.toml"
    if what == "fifo":
        os.mkfifo(target)
    elif what == "link":
        (tmp_path / "elsewhere.toml").write_text("mine\n")
        target.symlink_to(tmp_path / "elsewhere.toml")
    elif what == "proc":
        target = Path("/proc/self/mem")
    elif what == "long name":
        target = tmp_path / ("d" * 300 + ".toml")
    else:
        target = tmp_path / "missing" / "d.toml"
    before = sorted(p.name for p in tmp_path.iterdir())
    run = _run(*APR, "--out", str(target), cwd=tmp_path, timeout=60)
    assert run.returncode == 2 and "--out" in run.stderr and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert "closed forms" not in run.stderr  # no search ran
    assert sorted(p.name for p in tmp_path.iterdir()) == before

def test_the_hardware_rules_give_the_apr_s_hardware_at_its_size():
    """At the APR's 300 mm and 46 mm the rules land on the spec's defaults, key by key."""
    from omniwheel.wheel.hardware import scaled_hardware
    from omniwheel.wheel.spec import Spec

    default = Spec()
    for key, value in scaled_hardware(300.0, 46.0).items():
        assert default.get(key) == value, key


@pytest.mark.parametrize("diameter, width", [(60, 20), (100, 30), (127, 36), (150, 24), (200, 32), (250, 38),
                                             (400, 60), (500, 70)])
def test_the_hardware_rules_give_sizes_that_can_be_bought_or_cut(diameter, width):
    """Every size standard: an axle with bearings in the catalogue, a sheet gauge, an ISO 273
    medium hole and an ISO 8734 dowel; a seat's wall to the plate faces; the base long enough
    for both holes 1.5 diameters from its ends and a web between; 12.9 only from M5 (class 12
    nuts); a keyed bore from 8 mm (DIN 6885 starts over 6) and a flat below."""
    from omniwheel.wheel.bearings import CATALOGUE
    from omniwheel.wheel.hardware import scaled_hardware

    h = scaled_hardware(float(diameter), float(width))
    axle, t, wall = h["axle.diameter"], h["bracket.thickness"], h["bracket.wall"]
    assert axle in {b.d for b in CATALOGUE.values()}
    assert t in (1.5, 2, 3, 4, 5, 6, 8, 10) and h["hub.plate_thickness"] in (1.5, 2, 3, 4, 5, 6, 8, 10)
    assert (t - axle) / 2 >= wall - 1e-9
    hole, dowel = h["hub.bolt_diameter"], h["hub.dowel_diameter"]
    assert hole in (2.4, 2.9, 3.4, 4.5, 5.5, 6.6) and dowel in (1.5, 2, 2.5, 3, 4, 5, 6)
    assert h["bracket.base_length"] >= 1.5 * (dowel + hole) + (dowel + hole) / 2 + max(1.0, t / 2) - 1e-9
    assert h["bracket.base_width"] >= 3 * hole - 1e-9
    assert (h["hub.bolt_grade"] == "12.9") <= (hole >= 5.3)
    assert (h["hub.drive"] == "key") == (h["hub.bore_diameter"] >= 8)
    assert h["base.radius"] > diameter / 2


@pytest.mark.slow
def test_a_250_mm_wheel_takes_hardware_for_its_size_and_builds(tmp_path):
    """The issue's 250 mm, 7 pairs, 38 mm wide was refused with the APR's hardware (the big seat's
    1.5 mm wall had 0.41 mm); with the hardware for its size (4 mm axles, 634 bearings, M5 bases)
    and a 20 kg robot it designs, and the design builds with every check passing."""
    from omniwheel.pipeline import build

    run = _run("--set", "wheel.diameter=250", "--set", "wheel.pairs=7", "--set", "wheel.width=38",
               "--set", "base.robot_mass=20", "--set", "mesh.tolerance=0.02", "--set", "tolerances.samples=200",
               "--samples", "64", "--tries", "3", "--out", "d.toml", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "hardware for the size: axle.diameter = 4" in run.stderr
    spec = load_spec(tmp_path / "d.toml")
    assert (spec.axle.diameter, spec.hub.bolt_diameter, spec.base.robot_mass) == (4.0, 5.5, 20.0)
    result = build(spec, simulated=False)
    assert result.report.passed, [c.name for c in result.report.failures]


@pytest.mark.slow
def test_a_refusal_names_the_step_of_a_key_it_names_that_would_pass(tmp_path):
    """The APR's requirements with a 25 mm bracket base: a 4 mm dowel and a 6.6 mm clearance hole,
    each 1.5 diameters from its end, with 4 mm of web between them, need 1.5 * (4 + 6.6) + 5.3 + 4
    = 25.2 mm, by any roller sizes; the answer names the key's step that passes (28.75 mm, 15 %
    longer), found by the same stages, and writes nothing."""
    assert 1.5 * (4 + 6.6) + (4 + 6.6) / 2 + 4 == pytest.approx(25.2)
    run = _run(*APR, "--set", "bracket.base_length=25", "--samples", "32", "--tries", "3", "--out", "d.toml",
               cwd=tmp_path)
    assert run.returncode == 1 and not (tmp_path / "d.toml").exists(), run.stderr
    assert "need bracket.base_length >= 25.20 mm" in run.stderr
    assert "the nearest that passes has bracket.base_length = 28.75" in run.stderr


@pytest.mark.slow
def test_a_mecanum_wheel_is_designed_from_its_size_and_builds(tmp_path):
    """A 203 mm mecanum wheel, 50 mm wide: the design chooses its rollers' diameter, the clearance and
    the axle (no thicker than the hardware for the size), the lightest whose carriers the closed forms,
    the fast path and the whole build pass; the requirements are kept and the design builds with every
    check passing. A type with no sizes to choose is refused by name before any work."""
    from omniwheel.pipeline import build

    run = _run("--set", "wheel.type=mecanum", "--set", "wheel.diameter=203", "--set", "wheel.width=50",
               "--set", "mesh.tolerance=0.02", "--set", "tolerances.samples=200", "--samples", "64", "--tries", "2",
               "--out", "d.toml", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    spec = load_spec(tmp_path / "d.toml")
    assert (spec.wheel.type, spec.wheel.diameter, spec.wheel.width) == ("mecanum", 203, 50)
    chosen = dict(re.findall(r"^(\S+) = (\S+)$", run.stdout, re.M))
    assert set(chosen) == {"mecanum.diameter", "bracket.clearance", "axle.diameter"}
    assert 0.3 * 50 <= spec.mecanum.diameter <= 0.8 * 50 and spec.axle.diameter <= 5
    result = build(spec, simulated=False)  # strict: it raises if any part cannot be built
    assert result.report.passed, [c.name for c in result.report.failures]
    # the side plates' tabs and the axles' nuts stay inside the running circle less the clearance
    assert result.structure.side.reach <= 203 / 2 - spec.bracket.clearance
    refused = _run("--set", "wheel.type=single-row", "--out", "s.toml", cwd=tmp_path)
    assert refused.returncode == 2 and "wheel.type" in refused.stderr and "mecanum" in refused.stderr
    assert not (tmp_path / "s.toml").exists()


def test_a_check_s_limit_is_never_moved_to_let_a_design_pass():
    """A miss judged by a limit key (the ripple's) is not relaxed by loosening that limit."""
    import numpy as np

    from omniwheel.design import Candidate, DesignResult, _relax
    from omniwheel.wheel.spec import Spec

    tried = []
    result = DesignResult(None, "ripple", math.nan, (), 1, 0)
    result.miss = (0.1, ("checks.max_ripple_um", "checks.max_rim_gap"), Candidate(np.zeros(6), {}, Spec(), 0.0, {}))
    assert _relax(Spec(), result, (), lambda _m: None, lambda moved: tried.append(moved)) is None
    assert tried == []


def test_a_binding_key_is_tried_a_step_either_way():
    from omniwheel.design import _steps

    assert _steps("bracket.base_width", 40.0) == [34.0, 46.0]
    assert _steps("bracket.clearance", 0.33) == pytest.approx([0.3, 0.4])  # to 0.05 mm
    assert _steps("axle.diameter", 4.0) == [3.0, 5.0]  # whole bores
    assert _steps("hub.bolt_grade", "12.9") == [] and _steps("hub.spokes", 7) == [6, 8]


def test_a_check_s_shortfall_is_its_miss_as_a_share_of_its_limit():
    from omniwheel.checks.report import Check
    from omniwheel.design import _shortfall

    assert _shortfall(Check("w", 0.58, "mm", ">= 0.8", False)) == pytest.approx(0.275)
    assert _shortfall(Check("r", 18.0, "um", "<= 15", False)) == pytest.approx(0.2)
    assert _shortfall(Check("n", 0.0, "mm", "> 0", False)) == math.inf  # no share of nothing
    assert _shortfall(Check("s", 1.0, "", "= 0", False)) == math.inf


def test_a_whole_build_s_failure_names_where_it_stopped():
    """A refusal's failed check carries its note: the sequence's step, not "assembly_sequence = 0 mm" alone."""
    from omniwheel.checks.report import Check
    from omniwheel.design import FAILED_NOTE_CHARS, _failed

    step = "step 4 (push pin a) cannot be done: pin_a touch roller_02 with 55.50 mm still to go"
    said = _failed([Check("assembly_sequence", 0.0, "mm", "> 0", False, step)])
    assert said == f"assembly_sequence = 0 mm (limit > 0): {step}"
    long = _failed([Check("ripple", 20.0, "um", "<= 15", False, "x" * 500)])
    assert len(long) < FAILED_NOTE_CHARS + 40 and long.endswith("...")
