"""The speed budgets' arithmetic and the floor processes they are scaled by (no timing
is asserted: speed is the benchmark's to measure, not a test's)."""

import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
import trimesh

from omniwheel.bench import (
    BUDGET_LIST,
    FLOOR_MESH,
    FLOOR_REFERENCE_S,
    FLOOR_STEP,
    GROSS,
    SLACK,
    BudgetResult,
    allowed,
    budget,
    budgets_missed,
)


def test_a_budget_scales_with_this_machine_s_floor():
    cold, fast = budget("cold"), budget("fast")
    ref = dict(FLOOR_REFERENCE_S)
    assert allowed(cold, ref) == pytest.approx(cold.limit) and allowed(fast, ref) == pytest.approx(fast.limit)
    # on a machine twice as slow, times double and rates halve
    slow = {k: 2 * v for k, v in ref.items()}
    assert allowed(cold, slow) == pytest.approx(2 * cold.limit)
    assert allowed(fast, slow) == pytest.approx(fast.limit / 2)
    assert [b.key for b in BUDGET_LIST] == ["cold", "same", "limit", "length", "shop", "interference", "fast",
                                            "screen", "monte-carlo"]


def test_check_fails_only_what_is_missed_by_more_than_its_slack():
    time_budget, rate_budget = budget("interference"), budget("fast")
    near = BudgetResult(time_budget, 1.1 * 0.5, 0.5)  # 10 % over: within the slack
    over = BudgetResult(time_budget, 1.5 * 0.5, 0.5)  # 50 % over: missed, not grossly
    slow = BudgetResult(rate_budget, rate_budget.limit / 3, rate_budget.limit)  # a third of the rate
    assert near.ratio == pytest.approx(1.1) and slow.ratio == pytest.approx(3.0)
    assert budgets_missed([near, over, slow]) == [over, slow] and SLACK < 1.5 < GROSS < 3.0
    # --quick: twice the budget, or twice the ratio recorded while the budget is missed
    recorded = rate_budget.recorded
    assert recorded > 1.0
    worse = BudgetResult(rate_budget, rate_budget.limit / (1.1 * GROSS * recorded), rate_budget.limit)
    as_before = BudgetResult(rate_budget, rate_budget.limit / (0.9 * GROSS * recorded), rate_budget.limit)
    met = budget("monte-carlo")
    assert met.recorded == 1.0
    grossly = BudgetResult(met, 300_000 / 3, 300_000)
    within = BudgetResult(met, 300_000 / 1.5, 300_000)
    assert budgets_missed([near, grossly, within, worse, as_before], quick=True) == [grossly, worse]


@pytest.mark.slow
def test_the_floor_processes_make_real_files(tmp_path):
    """The mesh floor unions 14 barrels and 14 plates (each plate overlapping its rollers)
    into one watertight solid; the STEP floor writes both rollers as solids OCCT reads back."""
    stl, step = tmp_path / "floor.stl", tmp_path / "floor.step"
    subprocess.run([sys.executable, "-c", FLOOR_MESH, str(stl), "0.004"], check=True, capture_output=True)
    mesh = trimesh.load(stl)
    assert mesh.is_watertight and mesh.volume > 7 * 60_000 and len(mesh.split(only_watertight=True)) == 1
    subprocess.run([sys.executable, "-c", FLOOR_STEP, str(step)], check=True, capture_output=True)
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    reader = STEPControl_Reader()
    reader.ReadFile(str(step))
    reader.TransferRoots()
    explorer, solids = TopExp_Explorer(reader.OneShape(), TopAbs_SOLID), 0
    while explorer.More():
        solids += 1
        explorer.Next()
    assert solids == 2


@pytest.mark.slow
def test_the_growth_exponent_and_the_scaling_family():
    """The exponent is the log-log slope (a power law is recovered exactly), and every wheel of
    the scaling family is a valid spec whose fixed parts can be designed (the fast path)."""
    from omniwheel.bench import exponent, scaling_points
    from omniwheel.checks.fast import evaluate
    from omniwheel.wheel import load_spec

    n = [1e5, 3e5, 2e6]
    assert exponent(n, [x**1.5 for x in n]) == pytest.approx(1.5) and exponent(n, [7.0] * 3) == pytest.approx(0.0)
    points = scaling_points()
    assert len(points) == 9
    for what, overrides in points[3::5]:  # 7 pairs and 12 pairs
        assert evaluate(load_spec(overrides=[*overrides, "mesh.tolerance=0.05"])).structure is not None, what


@pytest.mark.slow
def test_a_browser_session_leaves_nothing_in_the_users_home(tmp_path, monkeypatch):
    """`bench --page` and the page tests start Chromium: its profile, its settings and
    dconf's cache go to a folder of the session's own, removed when it quits."""
    from omniwheel.core import browser

    why = browser.missing()
    if why:
        pytest.skip(why + " (.ci/run installs them)")
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    for key in ("XDG_CONFIG_HOME", "XDG_CACHE_HOME", "XDG_DATA_HOME"):
        monkeypatch.delenv(key, raising=False)
    page = tmp_path / "page.html"
    page.write_text("<html><body><script>document.body.dataset.ready = 'yes';</script></body></html>")
    before = set(Path(tempfile.gettempdir()).glob("omniwheel-chromium-*"))
    driver = browser.start()
    try:
        browser.open_page(driver, page)
        assert set(Path(tempfile.gettempdir()).glob("omniwheel-chromium-*")) - before  # where it went instead
    finally:
        driver.quit()
    assert list(home.rglob("*")) == []
    assert set(Path(tempfile.gettempdir()).glob("omniwheel-chromium-*")) == before


def _cmdline(pid: int) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return b""


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_the_commands_a_benchmark_starts_die_with_it(tmp_path):
    """`bench --budgets` killed by SIGKILL (no handler runs) leaves no build running on."""
    import os
    import shutil
    import time

    from omniwheel.workload import process_tree

    exe = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
    bench = subprocess.Popen([exe, "bench", "--budgets", "--quiet"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, env={**os.environ, "TMPDIR": str(tmp_path)})
    deadline = time.monotonic() + 120

    def builds() -> set[int]:  # its first commands (the floor's) take a second; a build ten
        return {p for p in process_tree(bench.pid) if b"\0build\0--quiet\0--out\0" in _cmdline(p)}

    while not (started := builds()):
        assert time.monotonic() < deadline and bench.poll() is None, "the benchmark started no build"
        time.sleep(0.05)
    time.sleep(0.5)
    bench.kill()
    bench.wait()
    deadline = time.monotonic() + 3
    while alive := {p for p in started if Path(f"/proc/{p}").exists()
                    and Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"}:
        assert time.monotonic() < deadline, f"still running after the benchmark died: {alive}"
        time.sleep(0.05)
