"""`omniwheel bench`: time every stage, check and export at three mesh tolerances.

Prints a table (triangles, wall time, peak memory) and the budgets for the APR
default.  Wall times are the best of `repeat` runs; peak memory is what
tracemalloc sees allocated by Python and numpy during one more, traced run of
the stage (manifold's and fcl's own C++ memory is not in it; the process's
peak RSS is printed at the end).  Composite stages, which run partly in
forked workers, are timed only.
"""

from __future__ import annotations

import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from omniwheel import pipeline
from omniwheel.bracket.parts import design_structure
from omniwheel.checks.clearance import exact_clearance
from omniwheel.checks.contact import mesh_trace
from omniwheel.checks.interference import Measurer, check_interference
from omniwheel.checks.manufacture import manufacturability_checks
from omniwheel.checks.report import analyse_contact, cover_points_near_floor
from omniwheel.checks.sequence import prove
from omniwheel.checks.strength import strength_checks
from omniwheel.checks.tolerance import tolerance_ripple
from omniwheel.core.parallel import dies_with_this_process
from omniwheel.wheel.contact import SupportModel, contact_trace
from omniwheel.wheel.spec import Spec

TOLERANCES = (0.01, 0.004, 0.002)


def _measure(fn: Callable[[], Any], repeat: int, memory: bool = True) -> tuple[float, float, Any]:
    """Best wall time of `repeat` untraced runs, then one run under tracemalloc for
    the peak (tracing slows Python code several times: never time it)."""
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    peak = float("nan")
    if memory:
        tracemalloc.start()
        fn()
        peak = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
    return best, peak, out


def run_bench(spec: Spec, repeat: int = 3, say: Callable[[str], None] = lambda _m: None,
              command: bool = True) -> list[tuple]:
    """Each stage at each of TOLERANCES: rows (tolerance, stage, triangles, seconds, peak MiB).
    The speed budgets are measured apart, beside their floors (`run_budgets`)."""
    rows: list[tuple] = []
    for tol in TOLERANCES:
        s = spec.replace(mesh__tolerance=tol)
        say(f"mesh.tolerance = {tol:g} mm")
        t, mem, result = _measure(lambda: pipeline.build(s), 1, memory=False)
        tris = sum(len(p.mesh.faces) for p in result.parts)
        placed = sum(len(pl.part.mesh.faces) for pl in result.assembly.placements)
        rows.append((tol, "build: parts, assembly, every check", tris, t, mem))
        bodies = result.assembly.bodies
        t_int, mem_int, _ = _measure(lambda: check_interference(bodies, s.bracket.clearance, Measurer()), repeat)
        rows.append((tol, "interference, all pairs (fresh, BVHs included)", placed, t_int, mem_int))
        model = SupportModel.from_layout(result.layout)
        t_tr, mem_tr, trace = _measure(lambda: contact_trace(model, 0.01), repeat)
        rows.append((tol, "contact trace at 0.01 deg (exact)", 0, t_tr, mem_tr))
        near = cover_points_near_floor(result.assembly, trace.h_min - 2 * tol)
        t_mt, mem_mt, _ = _measure(lambda: mesh_trace(near, trace.psi_rad), repeat)
        rows.append((tol, "contact trace on the mesh", placed, t_mt, mem_mt))
        t_mc, mem_mc, _ = _measure(lambda: tolerance_ripple(model, trace, 0.02, 0.02, 0.05, 10000, 1), repeat)
        rows.append((tol, "tolerances, 10000 samples", 0, t_mc, mem_mc))
        t_ca, mem_ca, _ = _measure(lambda: analyse_contact(result.layout), 1, memory=False)
        rows.append((tol, "contact analysis (traces, vibration, tolerances)", 0, t_ca, mem_ca))
        t_st, mem_st, _ = _measure(lambda: design_structure(result.layout, result.designs), repeat)
        rows.append((tol, "brackets and hub designed (least envelope, web search)", 0, t_st, mem_st))
        t_ex, mem_ex, _ = _measure(lambda: exact_clearance(result.layout, result.designs, result.structure), repeat)
        rows.append((tol, "running clearance, exact", 0, t_ex, mem_ex))
        t_mf, mem_mf, _ = _measure(lambda: manufacturability_checks(result.layout, result.structure, result.designs),
                                   repeat)
        rows.append((tol, "manufacturability checks", 0, t_mf, mem_mf))
        t_sg, mem_sg, _ = _measure(partial(strength_checks, result.layout, result.structure, result.designs), repeat)
        rows.append((tol, "strength checks", 0, t_sg, mem_sg))
        t_sq, mem_sq, _ = _measure(lambda: prove(result.assembly), repeat)
        rows.append((tol, "assembly sequence, every move swept (fresh)", 0, t_sq, mem_sq))
        from omniwheel.outputs import all_files

        for name, make in all_files(result):
            if name.startswith("sim/meshes") or name.endswith(".obj"):
                continue
            t_f, mem_f, _ = _measure(make, 1)
            rows.append((tol, f"export {name}", 0, t_f, mem_f))
        if tol == spec.mesh.tolerance:
            rows.append((tol, "import OCCT for STEP (fresh process, less a bare import of omniwheel)", 0,
                         occt_import_seconds(), float("nan")))
        out = Path(tempfile.mkdtemp(prefix="omniwheel-bench-"))
        try:
            t_all, mem_all, _ = _measure(lambda: pipeline.write(pipeline.build(s), out / "o"), 1, memory=False)
            rows.append((tol, "build + checks + exports (in process)", tris, t_all, mem_all))
            if tol == spec.mesh.tolerance and command:
                wall = _command(["--set", f"mesh.tolerance={tol}"], out / "c", 1)[0]
                rows.append((tol, "omniwheel build (command, wall)", tris, wall, float("nan")))
        finally:
            shutil.rmtree(out, ignore_errors=True)
    return rows


def occt_import_seconds(repeat: int = 3) -> float:
    """What importing OCCT costs a run that writes STEP: the best of `repeat` fresh
    processes importing it, less the best of as many importing omniwheel alone."""
    def best(code: str) -> float:
        times = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-c", code], check=True, preexec_fn=dies_with_this_process())
            times.append(time.perf_counter() - t0)
        return min(times)

    return best("import omniwheel.export.occ") - best("import omniwheel")


def growth(rows: list[tuple]) -> float:
    """Exponent b of time ~ triangles^b for the full in-process build, across the tolerances."""
    pts = [(r[2], r[3]) for r in rows if r[1] == "build + checks + exports (in process)"]
    (n0, t0), (n1, t1) = pts[0], pts[-1]
    return math.log(t1 / t0) / math.log(n1 / n0)


def format_tables(rows: list[tuple]) -> str:
    lines = ["| tolerance mm | stage | triangles | seconds | peak MiB (Python) |", "| --- | --- | --- | --- | --- |"]
    for tol, stage, tris, t, mem in rows:
        lines.append(f"| {tol:g} | {stage} | {tris if tris else ''} | {t:.3f} | "
                     f"{'' if math.isnan(mem) else f'{mem:.1f}'} |")
    lines.append("")
    lines.append("the speed budgets, beside their floors: omniwheel bench --budgets")
    lines.append(f"time grows as triangles^{growth(rows):.2f} across the tolerances (full build)")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    lines.append(f"peak RSS of the benchmark process: {rss:.0f} MiB")
    return "\n".join(lines)


# the APR's neighbours: cups, small rollers and brackets round the paper's sizes (passing and failing)
NEIGHBOURS = ("rollers.big.cup_radius=16.55:16.95:0.1", "rollers.small.length=60.1:60.9:0.2", "bracket.thickness=7,8,9")


def fast_throughput(spec_path: str | None, overrides: tuple[str, ...], designs: int = 40,
                    workers: tuple[int, ...] = (1, 2), say: Callable[[str], None] = lambda _m: None) -> list[tuple]:
    """Designs per second on the fast path (`omniwheel.checks.fast`): in this process, then on a local
    Dask cluster of each size in `workers`, its start and each worker's first import left out
    (a warm-up task per worker).  Rows (where, workers, designs, seconds, designs/s, per core)."""
    import functools

    from omniwheel.sweep import evaluate, parse_grid

    points = parse_grid(list(NEIGHBOURS)).points(designs, seed=1)
    base = (spec_path, tuple(overrides))
    task = functools.partial(evaluate, base)
    # every design made, none taken from the rows an earlier sweep or run kept (here and in the workers)
    was = os.environ.get("OMNIWHEEL_NO_CACHE")
    os.environ["OMNIWHEEL_NO_CACHE"] = "1"
    try:
        return _throughput(task, points, workers, say)
    finally:
        if was is None:
            del os.environ["OMNIWHEEL_NO_CACHE"]
        else:
            os.environ["OMNIWHEEL_NO_CACHE"] = was


def _throughput(task, points: list, workers: tuple[int, ...], say: Callable[[str], None]) -> list[tuple]:
    from omniwheel.distributed import dask_map

    task(points[0])  # imports and first-use costs out of the timing
    say(f"fast path: {len(points)} designs in this process")
    t0 = time.perf_counter()
    rows = [task(p) for p in points]
    serial = time.perf_counter() - t0
    passed = sum(bool(r["passed"]) for r in rows)
    out = [("this process", 1, len(points), serial, len(points) / serial, len(points) / serial, passed)]
    for n in workers:
        say(f"fast path: {len(points)} designs on Dask, {n} worker(s)")
        with dask_map(f"local:{n}", what="warm-up") as mapper:
            mapper(task, points[:n])
            t0 = time.perf_counter()
            got = mapper(task, points)
            wall = time.perf_counter() - t0
        if got != rows:
            raise RuntimeError("a design's row differs between this process and the Dask workers")
        out.append(("Dask LocalCluster", n, len(points), wall, len(points) / wall, len(points) / wall / n, passed))
    return out


def format_throughput(rows: list[tuple]) -> str:
    lines = ["| where | workers | designs (passing) | seconds | designs/s | designs/s per core | speed-up |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    one = next((r[4] for r in rows if r[1] == 1 and r[0] != "this process"), rows[0][4])
    for where, n, count, t, rate, per, passed in rows:
        lines.append(f"| {where} | {n} | {count} ({passed}) | {t:.2f} | {rate:.2f} | {per:.2f} | "
                     f"{'' if where == 'this process' else f'{rate / one:.2f}'} |")
    return "\n".join(lines)


# The floor: what the kernels the build uses cost at the least, in a bare process that
# imports only them.  Budgets are ratios to it, since absolute times vary between machines.
FLOOR_MESH = r'''
import math, sys, time
t0 = time.perf_counter()
import manifold3d as m3, numpy as np, trimesh
R, tol, n = 149.2, float(sys.argv[2]), 7  # the APR's metal circle, the build's chord tolerance, pairs
segs = lambda r: max(8, math.ceil(math.pi / math.acos(1 - tol / r)))
def barrel(D, L):
    d = R - D / 2  # the roller's axis from the wheel's centre
    x = np.linspace(-L / 2, L / 2, segs(R) // 8)
    r = np.sqrt(R * R - x * x) - d
    pts = np.vstack([np.column_stack([r, x]), [[0.0, L / 2], [0.0, -L / 2]]])
    area = np.dot(pts[:, 0], np.roll(pts[:, 1], -1)) - np.dot(pts[:, 1], np.roll(pts[:, 0], -1))
    return m3.CrossSection([pts if area > 0 else pts[::-1]]).revolve(segs(D / 2))
big, small = barrel(44.48, 67.5), barrel(26.52, 60.5)
plate = m3.CrossSection.square([40.0, 30.0], center=True).extrude(8.0).translate([0, 0, -4.0])
parts = []
for k in range(2 * n):
    a = 2 * math.pi * k / (2 * n)
    c, s = math.cos(a), math.sin(a)
    place = lambda m, r: m.transform(np.array([[0, -s, c, r * c], [0, c, s, r * s], [-1, 0, 0, 0.0]]))
    parts.append(place(big if k % 2 == 0 else small, 120.0))
    parts.append(plate.rotate([0, 0, math.degrees(a + math.pi / (2 * n))]).translate([110 * math.cos(a + math.pi / (2 * n)), 110 * math.sin(a + math.pi / (2 * n)), 0]))
union = m3.Manifold.batch_boolean(parts, m3.OpType.Add)
mesh = union.to_mesh()
tm = trimesh.Trimesh(vertices=np.asarray(mesh.vert_properties[:, :3]), faces=np.asarray(mesh.tri_verts), process=False)
tm.export(sys.argv[1])
print(time.perf_counter() - t0, len(tm.faces))
'''

FLOOR_STEP = r'''
import sys, time
t0 = time.perf_counter()
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakeWire
from OCP.BRepPrimAPI import BRepPrimAPI_MakeRevol
from OCP.GC import GC_MakeArcOfCircle
from OCP.STEPControl import STEPControl_AsIs, STEPControl_Writer
from OCP.gp import gp_Ax1, gp_Dir, gp_Pnt
R = 149.2
writer = STEPControl_Writer()
for D, L in ((44.48, 67.5), (26.52, 60.5)):
    d = R - D / 2
    h = L / 2
    r = lambda x: (R * R - x * x) ** 0.5 - d
    p = [gp_Pnt(-h, 0, 0), gp_Pnt(-h, r(h), 0), gp_Pnt(0, D / 2, 0), gp_Pnt(h, r(h), 0), gp_Pnt(h, 0, 0)]
    w = BRepBuilderAPI_MakeWire()
    w.Add(BRepBuilderAPI_MakeEdge(p[0], p[1]).Edge())
    w.Add(BRepBuilderAPI_MakeEdge(GC_MakeArcOfCircle(p[1], p[2], p[3]).Value()).Edge())
    w.Add(BRepBuilderAPI_MakeEdge(p[3], p[4]).Edge())
    w.Add(BRepBuilderAPI_MakeEdge(p[4], p[0]).Edge())
    face = BRepBuilderAPI_MakeFace(w.Wire()).Face()
    writer.Transfer(BRepPrimAPI_MakeRevol(face, gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(1, 0, 0))).Shape(), STEPControl_AsIs)
writer.Write(sys.argv[1])
print(time.perf_counter() - t0)
'''


def floor_seconds(code: str, repeat: int = 3, suffix: str = "stl", args: tuple[str, ...] = ()) -> float:
    """The best wall time of `repeat` fresh processes running a floor script (interpreter
    start included, as in the command it is set beside)."""
    best = math.inf
    with tempfile.TemporaryDirectory(prefix="omniwheel-floor-") as d:
        for k in range(repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-c", code, str(Path(d) / f"floor_{k}.{suffix}"), *args], check=True,
                           capture_output=True, preexec_fn=dies_with_this_process())
            best = min(best, time.perf_counter() - t0)
    return best


@dataclass(frozen=True)
class Budget:
    """A speed budget, as stated for the reference machine and scaled to this one by its floor."""

    key: str
    name: str
    limit: float  # seconds (at most) or a rate (at least), on the reference machine
    unit: str  # "s" or "/s"
    floor: str  # the floor it scales with: "mesh" or "step"
    stretch: float | None = None  # the better figure aimed at beyond the limit
    # while a budget is missed: its ratio as last recorded on the reference machine, so that the
    # CI's quick check still catches a gross regression (twice this) rather than failing every run
    recorded: float = 1.0


# The speed issue's budgets, on the 2-core reference machine whose floors are FLOOR_REFERENCE_S
BUDGET_LIST = (
    Budget("cold", "omniwheel build, every file and check, nothing kept (command, wall)", 6.0, "s", "mesh",
           stretch=5.0, recorded=1.1),
    Budget("same", "the same spec again, its results kept (command, wall)", 1.0, "s", "mesh"),
    Budget("limit", "one check's limit changed, results kept (command, wall)", 1.5, "s", "mesh", recorded=1.1),
    Budget("length", "a small roller's length changed, results kept (command, wall)", 4.0, "s", "mesh",
           recorded=1.7),
    Budget("shop", "the shop's files alone, nothing kept (command, wall)", 3.0, "s", "mesh", recorded=1.4),
    Budget("interference", "interference over all pairs, with the exact clearance", 0.5, "s", "mesh",
           recorded=1.4),
    Budget("fast", "fast path, designs per second per core", 5.0, "/s", "mesh", stretch=10.0, recorded=1.1),
    Budget("screen", "design's closed-form screening, designs per second per core", 1000.0, "/s", "mesh"),
    Budget("monte-carlo", "tolerance Monte Carlo, samples per second per core", 300_000.0, "/s", "mesh"),
)
FLOOR_REFERENCE_S = {"mesh": 0.73, "step": 0.61}  # the floors on the reference machine (omniwheel bench --budgets)
SLACK = 1.2  # `bench --check` fails a budget missed by more than this
GROSS = 2.0  # `bench --check --quick` (CI) fails only a budget missed by more than this


def budget(key: str) -> Budget:
    return next(b for b in BUDGET_LIST if b.key == key)


@dataclass(frozen=True)
class BudgetResult:
    budget: Budget
    measured: float
    allowed: float  # the limit scaled to this machine's floor
    cpu: float | None = None  # seconds of CPU, the command's processes together (commands only)

    @property
    def ratio(self) -> float:
        """How far over the budget: measured / allowed for times, allowed / measured for rates."""
        return self.measured / self.allowed if self.budget.unit == "s" else self.allowed / self.measured


def allowed(budget: Budget, floors: dict[str, float]) -> float:
    scale = floors[budget.floor] / FLOOR_REFERENCE_S[budget.floor]
    return budget.limit * scale if budget.unit == "s" else budget.limit / scale


def _command(args: list[str], out: Path, repeat: int, cache: Path | None = None) -> tuple[float, float]:
    """Best wall time of `omniwheel build`, and the CPU seconds of that run (its forked workers
    included); with `cache`, taking kept results from that folder (else with none: `bench`
    itself turns the cache off, and its commands inherit that)."""
    exe = shutil.which("omniwheel") or sys.argv[0]
    env = dict(os.environ)
    if cache is not None:
        env.pop("OMNIWHEEL_NO_CACHE", None)
        env["OMNIWHEEL_CACHE_DIR"] = str(cache)
    best = (math.inf, math.nan)
    for k in range(repeat):
        r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        subprocess.run([exe, "build", "--quiet", "--out", str(out / f"b{k}"), *args], check=True, env=env,
                       preexec_fn=dies_with_this_process())
        wall, r1 = time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        best = min(best, (wall, cpu))
    return best


def screening_rate(spec_path: str | None, overrides: tuple[str, ...], samples: int = 512) -> float:
    """Designs per second through `omniwheel design`'s first stage (`omniwheel.design.sample`:
    the closed forms every candidate is screened by before any is meshed), in this process."""
    from omniwheel.design import sample, stated_keys
    from omniwheel.wheel.spec import load_spec

    base = load_spec(spec_path, list(overrides), geometry=False)
    stated = stated_keys(spec_path, list(overrides))
    sample(base, stated, "ripple", 8)  # imports and first-use costs out of the timing (8: a power of 2, as Sobol wants)
    t0 = time.perf_counter()
    sample(base, stated, "ripple", samples)
    return samples / (time.perf_counter() - t0)


def run_budgets(spec_path: str | None, overrides: tuple[str, ...], repeat: int = 2,
                say: Callable[[str], None] = lambda _m: None) -> tuple[dict[str, float], list[BudgetResult]]:
    """Every budget measured in one run, beside the floor processes (best of `repeat` each)."""
    from omniwheel.wheel.spec import load_spec

    spec = load_spec(spec_path, list(overrides))
    given = [a for o in overrides for a in ("--set", o)] + (["--spec", spec_path] if spec_path else [])
    say(f"floor: manifold3d and trimesh, 14 barrels and 14 plates at {spec.mesh.tolerance:g} mm, unioned, one STL")
    floors = {"mesh": floor_seconds(FLOOR_MESH, repeat, args=(repr(spec.mesh.tolerance),)),
              "step": floor_seconds(FLOOR_STEP, repeat, "step")}
    out = Path(tempfile.mkdtemp(prefix="omniwheel-budgets-"))
    measured: dict[str, tuple[float, float | None]] = {}
    try:
        say("omniwheel build, nothing kept")
        measured["cold"] = _command(given, out / "cold", repeat)
        say("omniwheel build again, its results kept; then with a check's limit changed")
        _command(given, out / "fill", 1, cache=out / "cache")
        measured["same"] = _command(given, out / "again", repeat, cache=out / "cache")
        # a new limit each time: the same changed spec again would be the row above
        limits = [spec.checks.max_rim_gap + 0.01 * (k + 1) for k in range(repeat)]
        measured["limit"] = min(_command([*given, "--set", f"checks.max_rim_gap={v!r}"], out / f"limit{k}", 1,
                                         cache=out / "cache") for k, v in enumerate(limits))
        say("with a small roller's length changed, results kept; the shop's files alone, none kept")
        lengths = [spec.rollers.small.length + 0.01 * (k + 1) for k in range(repeat)]  # the APR has little room
        measured["length"] = min(_command([*given, "--set", f"rollers.small.length={v!r}"], out / f"len{k}", 1,
                                          cache=out / "cache") for k, v in enumerate(lengths))
        measured["shop"] = _command([*given, "--only", "shop"], out / "shop", repeat)
    finally:
        shutil.rmtree(out, ignore_errors=True)
    say("interference and the exact clearance, in process")
    result = pipeline.build(spec, simulated=False)
    t_int, _, _ = _measure(lambda: (check_interference(result.assembly.bodies, spec.bracket.clearance, Measurer()),
                                    exact_clearance(result.layout, result.designs, result.structure)),
                           repeat, memory=False)
    measured["interference"] = (t_int, None)
    say("fast path, in process")
    measured["fast"] = (fast_throughput(spec_path, overrides, designs=10, workers=(), say=say)[0][4], None)
    say("design's screening, in process")
    measured["screen"] = (screening_rate(spec_path, overrides), None)
    model = SupportModel.from_layout(result.layout)
    trace = contact_trace(model, spec.checks.trace_step_deg)
    samples = 100_000
    t_mc, _, _ = _measure(lambda: tolerance_ripple(model, trace, 0.02, 0.02, 0.05, samples, 1), repeat, memory=False)
    measured["monte-carlo"] = (samples / t_mc, None)
    return floors, [BudgetResult(b, measured[b.key][0], allowed(b, floors), measured[b.key][1]) for b in BUDGET_LIST]


def format_budgets(floors: dict[str, float], results: list[BudgetResult]) -> str:
    lines = [f"floor processes here: mesh {floors['mesh']:.3f} s, STEP {floors['step']:.3f} s "
             f"(reference machine: {FLOOR_REFERENCE_S['mesh']:g} s, {FLOOR_REFERENCE_S['step']:g} s)", "",
             "| budget | measured | CPU | allowed here | limit (reference) | ratio | |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in results:
        b = r.budget
        fmt = (lambda v: f"{v:.3f} s") if b.unit == "s" else (lambda v: f"{v:,.1f}/s")
        limit = ("at most " if b.unit == "s" else "at least ") + fmt(b.limit) + (
            f" (stretch {fmt(b.stretch)})" if b.stretch else "")
        verdict = "met" if r.ratio <= 1.0 else f"missed, {r.ratio:.1f} x"
        cpu = f"{r.cpu:.2f} s" if r.cpu is not None else ""
        lines.append(f"| {b.name} | {fmt(r.measured)} | {cpu} | {fmt(r.allowed)} | {limit} | {r.ratio:.2f} | "
                     f"{verdict} |")
    return "\n".join(lines)


def budgets_missed(results: list[BudgetResult], quick: bool = False) -> list[BudgetResult]:
    """The budgets missed by more than the slack `bench --check` allows; with --quick (CI), the
    ones missed twice over, or, for a budget not yet met, twice as far as last recorded."""
    return [r for r in results if r.ratio > (GROSS * max(1.0, r.budget.recorded) if quick else SLACK)]


# How the build grows: the APR at three tolerances, and wheels of 7 to 12 pairs of the APR's
# rollers (the diameter grown with the pairs, so that the rollers stay the paper's; with 5 or 6
# pairs no bracket fits the APR's rollers on the smaller wheel)
SCALING_PAIRS = range(7, 13)
SCALING_RUN = r'''
import json, sys, time
from omniwheel import pipeline
from omniwheel.wheel.spec import load_spec
spec = load_spec(None, json.loads(sys.argv[2]))
t0 = time.perf_counter()
result = pipeline.build(spec, strict=False, simulated=False)
t_build = time.perf_counter() - t0
pipeline.write(result, sys.argv[1])
seconds = time.perf_counter() - t0
placed = sum(len(pl.part.mesh.faces) for pl in result.assembly.placements)
print(json.dumps({"triangles": placed, "build": t_build, "seconds": seconds, "passed": result.report.passed}))
'''


def scaling_points() -> list[tuple[str, list[str]]]:
    points = [(f"APR, mesh.tolerance {t:g}", [f"mesh.tolerance={t}"]) for t in TOLERANCES]
    for n in SCALING_PAIRS:
        d = round(300 * n / 7, 2)
        points.append((f"{n} pairs, D{d:g}", [f"wheel.pairs={n}", f"wheel.diameter={d}",
                                               f"base.radius={max(220, round(d / 2 + 30))}"]))
    return points


def run_scaling(say: Callable[[str], None] = lambda _m: None) -> list[tuple]:
    """(what, triangles placed, build s, build and write s, peak memory MiB of all its processes
    by their proportional share, peak resident MiB of the largest, passes) per point, each
    measured in a fresh process, its forked workers sampled with it every 20 ms."""
    import json

    from omniwheel.workload import tree_memory_mb

    rows = []
    with tempfile.TemporaryDirectory(prefix="omniwheel-scaling-") as d:
        for k, (what, overrides) in enumerate(scaling_points()):
            say(f"scaling: {what}")
            proc = subprocess.Popen([sys.executable, "-c", SCALING_RUN, str(Path(d) / f"o{k}"), json.dumps(overrides)],
                                    stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                                    preexec_fn=dies_with_this_process())
            together = largest = 0.0
            while proc.poll() is None:
                now = tree_memory_mb(proc.pid)
                together, largest = max(together, now[0]), max(largest, now[1])
                time.sleep(0.02)
            out = proc.stdout.read() if proc.stdout else ""
            if proc.returncode:
                raise subprocess.CalledProcessError(proc.returncode, "scaling run")
            r = json.loads(out.strip().splitlines()[-1])
            rows.append((what, r["triangles"], r["build"], r["seconds"], together, largest, r["passed"]))
    return rows


def exponent(n: list[float], y: list[float]) -> float:
    """b of y ~ n^b, least squares on the logarithms."""
    return float(np.polyfit(np.log(n), np.log(y), 1)[0])


def format_scaling(rows: list[tuple]) -> str:
    lines = ["| wheel | triangles placed | build s | build and write s | memory MiB, all processes (PSS) | "
             "largest process MiB (RSS) | all checks pass |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for what, tris, b, s, together, largest, ok in rows:
        lines.append(f"| {what} | {tris:,} | {b:.2f} | {s:.2f} | {together:.0f} | {largest:.0f} | "
                     f"{'yes' if ok else 'no'} |")
    for label, sel in (("the tolerances", rows[:len(TOLERANCES)]), ("the pairs", rows[len(TOLERANCES):])):
        n = [r[1] for r in sel]
        lines.append(f"\nover {label}: time ~ triangles^{exponent(n, [r[3] for r in sel]):.2f}, "
                     f"memory ~ triangles^{exponent(n, [r[4] for r in sel]):.2f}")
    return "\n".join(lines)


def page_open_seconds(path: Path | None, repeat: int = 5, say: Callable[[str], None] = lambda _m: None
                      ) -> tuple[Path, int, list[float], list[float]]:
    """Seconds from asking headless Chromium for DIR/report.html (a default build's when no
    folder is given) until the page has drawn the wheel and every chart, `repeat` times in
    one browser, and until its first paint (the browser's own first-contentful-paint, from
    the same request); with the page's size in bytes."""
    from omniwheel.core import browser

    why = browser.missing()
    if why:
        raise OSError(why)
    made = None
    if path is None:
        made = Path(tempfile.mkdtemp(prefix="omniwheel-page-"))
        say("building the default wheel")
        _command([], made, 1)
        path = made / "b0"
    page = path / "report.html"
    if not page.is_file():
        raise FileNotFoundError(f"no report.html in {path}")
    driver = browser.start()
    try:
        times, painted = [], []
        for _ in range(repeat):
            times.append(browser.open_page(driver, page))
            painted.append(driver.execute_script(
                "const p = performance.getEntriesByName('first-contentful-paint')[0]; return p ? p.startTime : null")
                / 1000)
        size = page.stat().st_size
    finally:
        driver.quit()
        if made is not None:
            shutil.rmtree(made, ignore_errors=True)
    return page, size, times, painted
