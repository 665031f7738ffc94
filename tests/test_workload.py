"""A build's workload, estimated from its layout before anything is meshed, against the
meshes the build then makes and the memory its processes then take; and a spec that
would not fit refused before any work, naming mesh.tolerance."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

from omniwheel.core.errors import SpecError
from omniwheel.wheel.layout import compute_layout
from omniwheel.wheel.spec import load_spec
from omniwheel.workload import MEMORY_ENV, available_mb, estimate, refuse_oversized, tree_memory_mb

SCRIPT = str(Path(sys.executable).parent / "omniwheel")


@pytest.mark.slow
@pytest.mark.parametrize("sets", [
    ["mesh.tolerance=0.01"],
    ["mesh.tolerance=0.01", "wheel.type=mecanum"],
    ["mesh.tolerance=0.01", "wheel.type=single-row"],
    ["mesh.tolerance=0.02", "wheel.type=double-row"],
    ["mesh.tolerance=0.01", "wheel.pairs=9", "wheel.diameter=385.71", "base.radius=223"],
], ids=lambda s: ",".join(s))
def test_the_estimate_bounds_the_triangles_the_build_places(sets):
    """Never fewer than the build places (it is a bound a refusal rests on), and not
    three tenths more."""
    from omniwheel import pipeline

    spec = load_spec(None, sets)
    guess = estimate(compute_layout(spec)).triangles
    result = pipeline.build(spec, strict=False, simulated=False, swept=False)
    placed = sum(len(pl.part.mesh.faces) for pl in result.assembly.placements)
    assert placed <= guess <= 1.3 * placed, (placed, guess)


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/smaps_rollup").exists(), reason="needs Linux's /proc/PID/smaps_rollup")
def test_a_default_build_takes_no_more_memory_than_estimated(tmp_path):
    """The build's processes, each by its proportional share of what it maps (PSS: pages a
    forked worker shares are counted once), sampled every 20 ms over a whole build."""
    guess = estimate(compute_layout(load_spec(None, []))).memory_mb
    proc = subprocess.Popen([SCRIPT, "build", "--quiet", "--no-cache", "--out", str(tmp_path / "o")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    peak = 0.0
    while proc.poll() is None:
        peak = max(peak, tree_memory_mb(proc.pid)[0])
        time.sleep(0.02)
    assert proc.returncode == 0, proc.stderr.read()
    assert 0 < peak <= guess, (peak, guess)


def test_a_build_that_would_not_fit_is_refused_before_any_work(tmp_path):
    out = tmp_path / "o"
    run = subprocess.run([SCRIPT, "build", "--out", str(out)], capture_output=True, text=True,
                         env={**__import__("os").environ, MEMORY_ENV: "1000"})
    assert run.returncode == 2, run.stderr
    last = run.stderr.strip().splitlines()[-1]
    assert last.startswith("omniwheel: spec error: mesh.tolerance = 0.004: the build would need about "), last
    assert "1.0 GiB (OMNIWHEEL_MEMORY_MB); mesh.tolerance >= " in last and ".. rollers" not in run.stderr
    assert not out.exists()


def test_the_tolerance_a_refusal_offers_fits_and_a_finer_one_does_not(monkeypatch):
    monkeypatch.setenv(MEMORY_ENV, "1100")
    layout = compute_layout(load_spec(None, []))
    with pytest.raises(SpecError) as e:
        refuse_oversized(layout)
    offered = float(str(e.value).split("mesh.tolerance >= ")[1].split()[0])
    assert offered > 0.004
    assert estimate(compute_layout(load_spec(None, [f"mesh.tolerance={offered}"]))).memory_mb <= 1100
    finer = offered * 0.9
    assert estimate(compute_layout(load_spec(None, [f"mesh.tolerance={finer}"]))).memory_mb > 1100
    refuse_oversized(compute_layout(load_spec(None, [f"mesh.tolerance={offered}"])))  # taken


@pytest.mark.parametrize("value", ["lots", "-1", "0", "nan", "inf"])
def test_a_stated_memory_that_is_not_a_positive_number_is_named(monkeypatch, value):
    monkeypatch.setenv(MEMORY_ENV, value)
    with pytest.raises(SpecError) as e:
        available_mb()
    assert e.value.key == MEMORY_ENV
