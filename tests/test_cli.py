"""The command line end to end, through the installed console script."""

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import trimesh
from reference import swept_volume

from omniwheel.cli import main

# the console script installed beside this interpreter (its venv need not be on PATH)
SCRIPT = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"


def run(*args, cwd=None):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, cwd=cwd)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "out"
    r = run("build", "--out", str(out))
    return r, out


def test_build_writes_layout_and_parts(built):
    r, out = built
    assert r.returncode == 0, r.stderr
    assert "rim gap" in r.stdout and "running gap" in r.stdout
    doc = json.loads((out / "layout.json").read_text())
    lay = doc["layout"]
    Rm = 149.2
    gamma = math.pi / 7 - math.asin(33.75 / Rm) - math.asin(30.25 / Rm)
    assert abs(lay["rim_gap_mm"] - 2 * Rm * math.sin(gamma / 2)) < 0.01
    assert lay["rim_gap_mm"] <= 2.5
    assert len(lay["rollers"]) == 14 and len(lay["junctions"]) == 14
    assert [x["type"] for x in lay["rollers"][:3]] == ["big", "small", "big"]
    assert doc["spec"]["wheel"]["diameter"] == 300.0
    names = sorted(p.name for p in (out / "parts").iterdir())
    assert names == ["axle_big.stl", "bearing_big.stl", "bearing_small.stl", "bolt.stl", "boss.stl", "boss_bolt.stl",
                     "boss_spacer.stl", "bracket.stl", "dowel.stl", "hub_plate.stl",
                     "nut.stl", "pin_small.stl", "pin_spring.stl", "roller_big.stl", "roller_big_cover.stl",
                     "roller_small.stl", "roller_small_cover.stl", "spacer.stl", "washer.stl"]
    for f in ("assembly/wheel.3mf", "assembly/wheel.glb", "assembly.json", "parts.csv", "laser/cutlist.csv",
              "turning/roller_big_profile.dxf", "laser/bracket_drilling.csv", "assembly/steps.json",
              "assembly/assembly.md", "assembly/exploded.png", "README.md"):
        assert (out / f).stat().st_size > 0, f
    assert len(list((out / "laser").glob("OW-*.dxf"))) == 2
    assert (out / "views" / "rollers.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # the folder's README names every folder there is, and only those
    guide = (out / "README.md").read_text()
    for d in (p for p in out.iterdir() if p.is_dir() and not p.name.startswith(".")):
        assert f"`{d.name}/`" in guide, d.name
    assert not any(p.name.endswith(".partial") for p in out.parent.iterdir())


def test_stl_read_back_by_trimesh_has_the_exact_volume(built):
    _, out = built
    mesh = trimesh.load(out / "parts" / "roller_small.stl", file_type="stl")
    assert mesh.is_watertight
    d = 149.2 - 13.26
    # no cups on the small roller: a 625's seat (16 x 5) in each end face, a 12 mm relief bore between
    exact = swept_volume(149.2, d, 30.25, 0.5) - 2 * math.pi * 8.0**2 * 5.0 - math.pi * 6.0**2 * (60.5 - 10.0)
    assert mesh.volume == pytest.approx(exact, rel=1e-3)
    header = (out / "parts" / "roller_small.stl").read_bytes()[:80]
    assert b"units=mm" in header


def test_builds_are_byte_identical(built, tmp_path):
    """A second build, into a copy of the first's folder, writes the same bytes; with
    --without step it leaves the STEP files out and removes those the first one wrote."""
    _, out = built
    again = tmp_path / "again"
    shutil.copytree(out, again)
    assert main(["build", "--quiet", "--without", "step", "--out", str(again)]) == 0
    assert not (again / "step").exists() and any((out / "step").iterdir())
    for f in sorted(p for p in out.rglob("*") if p.is_file() and ".omniwheel" not in p.parts):
        rel = f.relative_to(out)
        if rel.parts[0] == "step":
            continue
        if rel.name == "README.md" and len(rel.parts) == 1:  # the folder's guide names the folders there are
            assert "step/" not in (again / rel).read_text() and "step/" in f.read_text()
            continue
        if rel.name == "report.html":  # the page links to the files beside it: STEP's folder no more
            assert '["step/","STEP"]' not in (again / rel).read_text() and '["step/","STEP"]' in f.read_text()
            assert f.read_text().replace(',["step/","STEP"]', "") == (again / rel).read_text()
            continue
        assert f.read_bytes() == (again / rel).read_bytes(), f.name


def test_bad_spec_exits_2_names_the_key_and_writes_nothing(tmp_path):
    out = tmp_path / "o"
    r = run("build", "--set", "rollers.big.length=80", "--out", str(out))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "rollers.big.length = 80" in lines[0]
    assert "Traceback" not in r.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_bad_spec_file_exits_2(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text("[wheel]\ndiameter = 'big'\n")
    r = run("spec", "--spec", str(f))
    assert r.returncode == 2 and "wheel.diameter = 'big'" in r.stderr
    r = run("spec", "--spec", str(tmp_path / "none.toml"))
    assert r.returncode == 2 and "--spec" in r.stderr


@pytest.mark.slow
def test_an_own_output_folder_is_kept_on_failure_and_replaced_on_success(tmp_path):
    out = tmp_path / "o"
    assert main(["build", "--quiet", "--out", str(out), "--set", "mesh.tolerance=0.05"]) == 0
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert main(["build", "--quiet", "--out", str(out), "--set", "bracket.thickness=1",
                 "--set", "mesh.tolerance=0.05"]) == 2  # a design error
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert main(["build", "--quiet", "--out", str(out), "--set", "mesh.tolerance=0.04"]) == 0
    assert (out / "parts" / "roller_big.stl").read_bytes() != before[out / "parts" / "roller_big.stl"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]
    assert sorted(p.name for p in (out / ".omniwheel").iterdir()) == ["manifest.json"]


def test_spec_prints_toml_that_loads_back(tmp_path):
    r = run("spec", "--set", "wheel.pairs=8", "--set", "rollers.big.length=58", "--set", "rollers.small.length=52")
    assert r.returncode == 0
    f = tmp_path / "s.toml"
    f.write_text(r.stdout)
    again = run("spec", "--spec", str(f))
    assert again.returncode == 0 and again.stdout == r.stdout


def test_help_and_module_entry():
    r = run("--help")
    assert r.returncode == 0 and "build" in r.stdout and "spec" in r.stdout
    r = subprocess.run([sys.executable, "-m", "omniwheel.cli", "build", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "--out" in r.stdout


def test_version_names_the_libraries_and_report_json_records_them(built):
    """What a bug report needs, read back against the installed distributions' metadata."""
    from importlib.metadata import version

    r = run("--version")
    assert r.returncode == 0 and r.stdout.startswith("omniwheel ")
    assert f"Python {sys.version.split()[0]}" in r.stdout
    for dist in ("manifold3d", "trimesh", "numpy", "python-fcl", "mujoco", "cadquery-ocp-novtk", "ezdxf"):
        line = next(ln for ln in r.stdout.splitlines()[1:] if dist in ln.lower())
        assert line.split()[-1] == version(dist), line
    _, out = built
    recorded = json.loads((out / "report.json").read_text())["versions"]
    assert recorded["manifold3d"] == version("manifold3d") and recorded["mujoco"] == version("mujoco")
    assert recorded["python"] == sys.version.split()[0]


@pytest.mark.slow
def test_check_passes_on_the_default_and_writes_the_report(tmp_path):
    out = tmp_path / "rep"
    r = run("check", "--out", str(out), "--speed", "0.5m/s")
    assert r.returncode == 0, r.stderr
    assert "all checks pass" in r.stdout and "rim_gap" in r.stdout and "ripple_p99" in r.stdout
    doc = json.loads((out / "report.json").read_text())
    fundamental = next(c for c in doc["checks"] if c["name"] == "fundamental")["value"]
    rpm = 0.5 / 0.150 * 60 / (2 * math.pi)
    assert fundamental == pytest.approx(14 * rpm / 60)
    assert (out / "report.html").exists()


@pytest.mark.slow
def test_check_exits_1_naming_the_broken_limit(tmp_path):
    r = run("check", "--quiet", "--out", str(tmp_path / "r"), "--set", "checks.max_ripple_um=5")
    assert r.returncode == 1
    assert r.stdout == ""
    assert "check failed: ripple" in r.stderr
    doc = json.loads((tmp_path / "r" / "report.json").read_text())
    assert [c["name"] for c in doc["checks"] if not c["passed"]] == ["ripple"]
    # the line says what the check measured, from its note (a failed sequence names its step there)
    note = next(c["note"] for c in doc["checks"] if c["name"] == "ripple")
    line = next(x for x in r.stderr.splitlines() if "check failed: ripple" in x)
    assert line.endswith(": " + note[:240]) or line.endswith(": " + note[:240] + f"... ({len(note)} characters)")


def test_check_exits_2_on_bad_input(tmp_path):
    for args in (["--set", "wheel.pairs=x"], ["--speed", "fast"], ["--speed", "-3rpm"]):
        r = run("check", "--out", str(tmp_path / "r"), *args)
        assert r.returncode == 2 and "Traceback" not in r.stderr, args
        assert not (tmp_path / "r").exists()


def test_the_file_groups_the_command_offers_are_the_outputs_groups():
    from omniwheel.cli import FILE_BUNDLES, FILE_GROUPS
    from omniwheel.outputs import BUNDLES, GROUPS, without_groups

    assert FILE_GROUPS == tuple(GROUPS) and FILE_BUNDLES == tuple(BUNDLES)
    assert all(set(groups) <= set(GROUPS) for groups in BUNDLES.values())
    # a bundle leaves out what its groups named one by one leave out
    assert without_groups(only=("shop",)) == without_groups(only=("step", "drawings", "laser", "turning", "print"))
    assert without_groups(only=("proofs", "sim")) == ("step", "drawings", "laser", "turning", "print")


@pytest.mark.slow
def test_only_writes_the_groups_named_and_the_files_in_none(built, tmp_path):
    """--only step --only laser: a shop's CAD and cut files beside the parts list, the STL and the
    assembly's 3MF, and no pictures, drawings, report, assembly instructions or simulator files;
    the same bytes as the whole build's; --only with --without is refused before any work."""
    _, out = built
    shop = tmp_path / "shop"
    assert main(["build", "--quiet", "--only", "step", "--only", "laser", "--out", str(shop)]) == 0
    made = {p.relative_to(shop) for p in shop.rglob("*") if p.is_file() and ".omniwheel" not in p.parts}
    tops = {p.parts[0] for p in made}
    assert {"step", "laser", "parts", "parts.csv", "assembly", "layout.json", "README.md"} <= tops
    assert not tops & {"views", "drawings", "sim", "print", "turning", "report.json", "report.html"}
    assert not any(p.name.endswith(".png") for p in made)
    assert Path("assembly/wheel.3mf") in made and Path("assembly/assembly.md") not in made
    for p in made - {Path("README.md")}:
        assert (shop / p).read_bytes() == (out / p).read_bytes(), p
    # the shop's files alone: MuJoCo's ripple judges the simulator files' model, and is left out, saying so
    r = run("build", "--only", "shop", "--out", str(tmp_path / "alone"))
    assert r.returncode == 0, r.stderr
    rows = [line.split()[0] for line in r.stdout.splitlines() if line.strip()]
    assert "MuJoCo left out" in r.stderr and "sim_ripple" not in rows and "report in" not in r.stdout
    assert "not evaluated: sim_ripple: MuJoCo was not run" in r.stdout  # the table says what it leaves out
    # nor is the assembly sequence swept: neither its instructions nor the report's check are written
    assert "assembly sequence left out" in r.stderr and "assembly_sequence" not in rows
    assert "not evaluated: assembly_sequence" in r.stdout
    r = run("build", "--only", "sequence", "--out", str(tmp_path / "seq"))
    assert "assembly_sequence" in r.stdout and (tmp_path / "seq" / "assembly" / "assembly.md").is_file()
    assert not (tmp_path / "seq" / "assembly" / "step_1.png").exists()  # a picture: left out with `pictures`
    assert "sim_ripple" in run("build", "--only", "sim", "--out", str(tmp_path / "sim")).stdout
    r = run("build", "--only", "step", "--without", "sim", "--out", str(tmp_path / "x"))
    assert r.returncode == 2 and "--only" in r.stderr and not (tmp_path / "x").exists()


def test_a_mesh_finer_than_bounded_memory_allows_is_refused_before_any_work(tmp_path):
    """mesh.tolerance = 0.0001 once took more than 5.4 GB before a cap stopped it; the finest
    allowed, 0.0005, builds the APR in under 2 GB. Finer is refused by name, nothing written."""
    r = run("build", "--set", "mesh.tolerance=0.0001", "--out", str(tmp_path / "out"))
    assert r.returncode == 2, r.stderr
    assert "mesh.tolerance = 0.0001" in r.stderr and ">= 0.0005" in r.stderr
    assert not (tmp_path / "out").exists()
