"""Design sweeps: the grid, the Pareto front, and a sweep on a real Dask LocalCluster
that gives the same table on one worker and on two, with the fast path's verdicts."""

import csv
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from browser import check_page

from omniwheel.core.errors import SpecError
from omniwheel.export.sweep_page import pareto, sweep_csv
from omniwheel.sweep import parse_grid, run_sweep

GRID = ["bracket.thickness=1,8", "rollers.small.length=60.5,80"]
BASE = (None, ("mesh.tolerance=0.05", "tolerances.samples=200"))


def test_a_grid_of_ranges_and_lists():
    g = parse_grid(["wheel.pairs=5:8:1", "rollers.big.length=60,62.5", "hub.drive=key,flat"])
    assert g.values == ((5, 6, 7, 8), (60, 62.5), ("key", "flat")) and g.size == 16
    assert g.points()[:3] == [{"wheel.pairs": 5, "rollers.big.length": 60, "hub.drive": "key"},
                              {"wheel.pairs": 5, "rollers.big.length": 60, "hub.drive": "flat"},
                              {"wheel.pairs": 5, "rollers.big.length": 62.5, "hub.drive": "key"}]
    some = g.points(samples=5, seed=3)
    assert len(some) == 5 and some == g.points(samples=5, seed=3) and all(p in g.points() for p in some)
    assert parse_grid(["rollers.big.length=60:61:0.25"]).values == ((60.0, 60.25, 60.5, 60.75, 61.0),)


@pytest.mark.parametrize("item, says", [("wheel.colour=1,2", "not a key"), ("wheel.pairs=5:8:0", "positive STEP"),
                                        ("wheel.pairs=5:8:0.5", "whole"), ("rollers.big.length=1:9:x", "numbers"),
                                        # a value no key takes, or a range past a float's reach, before any work
                                        ("wheel.diameter=nan", "finite"), ("wheel.diameter=300,inf", "finite"),
                                        ("wheel.diameter=[300.0, nan]", "finite"),
                                        ("wheel.diameter=0:1e308:1e-308", "at most 100000"),
                                        ("wheel.diameter=300:310:1e-300", "at most 100000")])
def test_a_bad_grid_names_itself(item, says):
    with pytest.raises(SpecError) as e:
        parse_grid([item])
    assert e.value.key == "--grid" and says in str(e.value)


def test_the_pareto_front_of_a_known_set():
    pts = np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [2.0, 2.0, 0.0], [3.0, 3.0, 0.0], [1.0, 2.0, 0.0]])
    assert pareto(pts).tolist() == [True, True, False, False, True]


@pytest.mark.dask
def test_a_sweep_on_one_and_two_dask_workers_gives_the_fast_path_s_own_table(tmp_path):
    """Four designs: one passes, one cannot be built (a 1 mm bracket), two are refused by
    the spec; a row each, the same bytes on one worker here and on two through the command."""
    pytest.importorskip("dask.distributed")
    from omniwheel.checks.fast import evaluate
    from omniwheel.wheel import load_spec

    rows = run_sweep(parse_grid(GRID), BASE, "local:1")
    assert [r["status"] for r in rows] == ["checked", "invalid spec", "checked", "invalid spec"]
    assert [r["passed"] for r in rows] == [False, False, True, False]
    assert rows[0]["active"] == "structure" and "plate faces" in rows[0]["reason"]
    assert rows[1]["active"] == "rollers.big.length"
    direct = evaluate(load_spec(overrides=[*BASE[1], "bracket.thickness=8", "rollers.small.length=60.5"]))
    assert {k[6:]: v for k, v in rows[2].items() if k.startswith("check.")} == {
        c.name: float(c.value) for c in direct.checks}
    exe = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
    out = tmp_path / "s"
    run = subprocess.run([exe, "sweep", *(a for g in GRID for a in ("--grid", g)), *(a for s in BASE[1] for a in
                          ("--set", s)), "--scheduler", "local:2", "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "designs: 4/4 done" in run.stderr and "2 workers" in run.stderr
    assert (out / "sweep.csv").read_text() == sweep_csv(rows)
    page = (out / "sweep.html").read_text()
    data = json.loads(re.search(r'id="omniwheel-data">(.*?)</script>', page, re.DOTALL).group(1))
    assert [r["design"] for r in data["rows"]] == [r["design"] for r in rows] and "1 passed" in page
    assert [r["passed"] for r in data["rows"]] == [r["passed"] for r in rows]
    drawn = check_page(out / "sweep.html", {"feasibility", "stops", "pareto"})
    assert drawn["feasibility"] == 4 and drawn["stops"] == 3 and drawn["pareto"] == 1
    table = list(csv.DictReader(io.StringIO((out / "sweep.csv").read_text())))
    assert len(table) == 4 and table[2]["passed"] == "True"


@pytest.mark.slow
def test_a_bad_sweep_is_refused_before_any_work(tmp_path):
    exe = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
    for args, key in ((["--grid", "wheel.pairs=x:y:z"], "--grid"), ([], "--grid"),
                      (["--grid", "wheel.pairs=6,7", "--samples", "0"], "--samples"),
                      (["--grid", "wheel.pairs=6,7", "--scheduler", "nowhere"], "--scheduler")):
        run = subprocess.run([exe, "sweep", *args, "--out", str(tmp_path / "s")], capture_output=True, text=True)
        assert run.returncode == 2 and key in run.stderr, (args, run.stderr)
        assert not (tmp_path / "s").exists()


@pytest.mark.dask
def test_a_sweep_runs_on_a_cluster_started_apart_from_it(tmp_path):
    """A scheduler and a worker started as their own processes with Dask's command line,
    as on other machines; the sweep reaches them by address and gives the local table."""
    import socket
    import time

    dask_cli = shutil.which("dask", path=str(Path(sys.executable).parent))
    if dask_cli is None:
        pytest.skip("the dask command line is not installed beside this interpreter")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    scheduler = subprocess.Popen([dask_cli, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        time.sleep(2)
        worker = subprocess.Popen([dask_cli, "worker", address, "--nworkers", "1", "--nthreads", "1",
                                   "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        from dask.distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(1, timeout=60)
        exe = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
        out = tmp_path / "s"
        run = subprocess.run([exe, "sweep", "--grid", "wheel.pairs=6,7", *(a for s in BASE[1] for a in ("--set", s)),
                              "--scheduler", address, "--out", str(out)], capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        assert f"1 workers at {address}" in run.stderr
        local = run_sweep(parse_grid(["wheel.pairs=6,7"]), BASE, "local:1")
        assert (out / "sweep.csv").read_text() == sweep_csv(local)
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
                p.wait(timeout=30)


def test_a_sweep_run_again_takes_the_rows_an_earlier_run_finished(tmp_path, monkeypatch):
    """Each design's row is kept by its content: after a sweep (or one stopped part way), the same
    sweep says how many rows it takes from the earlier run and gives the same table (the grid's two
    1 mm brackets are invalid specs, refused at once and never kept); a design changed in any key is
    made again."""
    monkeypatch.setenv("OMNIWHEEL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("OMNIWHEEL_NO_CACHE", raising=False)
    said: list[str] = []
    grid = parse_grid(GRID)
    first = run_sweep(grid, BASE, "local:1", progress=said.append)
    assert not any("kept from an earlier sweep" in m for m in said)
    said.clear()
    again = run_sweep(grid, BASE, "local:1", progress=said.append)
    assert again == first
    assert "2 of the 4 designs' rows kept from an earlier sweep (omniwheel cache info)" in said
    assert sum(r["status"] == "invalid spec" for r in again) == 2
    said.clear()
    moved = (BASE[0], (*BASE[1], "rollers.edge_fillet=0.4"))
    run_sweep(grid, moved, "local:1", progress=said.append)
    assert not any("kept from an earlier sweep" in m for m in said)


@pytest.mark.slow
def test_quiet_silences_dasks_own_log_lines_here_and_in_its_workers(tmp_path):
    """A worker's memory warning, forced by a spill threshold no process can keep under,
    is printed by the worker's own logger: --quiet leaves stderr empty all the same."""
    import os

    exe = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__MEMORY__SPILL": "0.001",
           "DASK_DISTRIBUTED__WORKER__MEMORY__TARGET": "0.0005",
           # the monitor looks every 100 ms by default: a quick sweep could end before it had warned
           "DASK_DISTRIBUTED__WORKER__MEMORY__MONITOR_INTERVAL": "5ms"}
    args = [exe, "sweep", "--no-cache", "--grid", "wheel.pairs=6,7,8", "--set", BASE[1][0], "--set", BASE[1][1]]
    loud = subprocess.run([*args, "--out", str(tmp_path / "loud")], capture_output=True, text=True, env=env)
    assert loud.returncode == 0 and "distributed.worker.memory - WARNING" in loud.stderr  # the test can fail
    quiet = subprocess.run([*args, "--quiet", "--out", str(tmp_path / "quiet")], capture_output=True, text=True,
                           env=env)
    assert quiet.returncode == 0 and quiet.stderr == "" and quiet.stdout == ""
