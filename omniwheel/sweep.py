"""Design sweeps (`omniwheel sweep`): every design of a grid, or a seeded sample of
it, evaluated on Dask workers, one row per design.

A design is the base spec with one value per grid key.  Its row holds the
inputs, whether the spec is valid and the wheel buildable, every check's value,
pass or fail, and the active constraint: the first failing check, the
constraint that made the parts impossible, or the key a spec refused.  A
failing design is a row, never a crash; a worker that dies loses only its task,
which Dask runs again elsewhere.

Each design is evaluated by the fast path (`omniwheel.checks.fast`: every check that
needs no mesh, with the build's own names, values and verdicts), or by the whole
build (`method="build"`: `omniwheel.pipeline.build`, strict=False, without the
MuJoCo ripple), which adds the checks on meshes (interference, the assembly
sequence).  Rows come back in the grid's order, so a sweep gives the same table
on any number of workers.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from omniwheel.core.errors import DesignError, SpecError

MAX_DESIGNS = 100_000


@dataclass(frozen=True)
class Grid:
    keys: tuple[str, ...]
    values: tuple[tuple[Any, ...], ...]  # per key

    @property
    def size(self) -> int:
        return math.prod(len(v) for v in self.values)

    def points(self, samples: int | None = None, seed: int = 1) -> list[dict[str, Any]]:
        """Every design, or `samples` of them drawn without replacement (seeded), in grid order."""
        n = self.size
        picked = range(n) if not samples or samples >= n else sorted(
            np.random.default_rng(seed).choice(n, size=samples, replace=False).tolist())
        out = []
        for flat in picked:
            point, rest = {}, flat
            for key, vals in zip(reversed(self.keys), reversed(self.values)):
                rest, k = divmod(rest, len(vals))
                point[key] = vals[k]
            out.append({k: point[k] for k in self.keys})
        return out


def parse_grid(items: list[str]) -> Grid:
    """`KEY=START:STOP:STEP` (STOP included when the steps reach it) or `KEY=a,b,c`."""
    from omniwheel.wheel.spec import Spec, parse_override

    if not items:
        raise SpecError("--grid", "", "give at least one, e.g. --grid wheel.pairs=6,7,8")
    keys, values = [], []
    spec = Spec()
    for item in items:
        key, raw = parse_override(item)
        try:
            default = spec.get(key)
        except AttributeError:
            raise SpecError("--grid", item, f"{key} is not a key of the spec (see omniwheel spec)") from None
        text = item.partition("=")[2].strip()
        if isinstance(raw, str) and text.count(":") == 2 and "," not in text:
            try:
                start, stop, step = (float(x) for x in text.split(":"))
            except ValueError:
                raise SpecError("--grid", item, "must be KEY=START:STOP:STEP with numbers, or KEY=a,b,c") from None
            if not (math.isfinite(start) and math.isfinite(stop) and math.isfinite(step)) or step <= 0 or stop < start:
                raise SpecError("--grid", item, "needs a positive STEP and STOP >= START")
            steps = (stop - start) / step  # inf where the range overflows a float
            if not steps < MAX_DESIGNS:
                raise SpecError("--grid", item, f"gives more than {MAX_DESIGNS} values; a sweep has at most "
                                                f"{MAX_DESIGNS} designs")
            count = math.floor(steps + 1e-9) + 1
            vals = [round(start + k * step, 12) for k in range(count)]
            if isinstance(default, int) and not isinstance(default, bool):
                if any(v != int(v) for v in vals):
                    raise SpecError("--grid", item, f"{key} is a whole number: START and STEP must be whole")
                vals = [int(v) for v in vals]
        elif isinstance(raw, str) and "," in text:  # a,b,c: each a value as --set reads it
            vals = [parse_override(f"{key}={part}")[1] for part in text.split(",")]
        else:  # one value, or a TOML array of them
            vals = list(raw) if isinstance(raw, list) else [raw]
        if any(isinstance(v, float) and not math.isfinite(v) for v in vals):  # no spec key takes one
            raise SpecError("--grid", item, "every value must be a finite number")
        if key in keys:
            raise SpecError("--grid", item, f"{key} is swept twice")
        keys.append(key)
        values.append(tuple(vals))
    grid = Grid(tuple(keys), tuple(values))
    if grid.size > MAX_DESIGNS:
        raise SpecError("--grid", " ".join(items), f"gives {grid.size} designs; at most {MAX_DESIGNS} (or --samples N)")
    return grid


METHODS = ("fast", "build")


def evaluate(base: tuple[str | None, tuple[str, ...]], point: dict[str, Any], method: str = "fast") -> dict[str, Any]:
    """One design's row (run on a worker, or here): the fast path's verdicts, or the whole
    build's (`method="build"`, without the MuJoCo ripple)."""
    os.environ.setdefault("OMNIWHEEL_SERIAL", "1")  # no forking inside a worker's threads
    row: dict[str, Any] = dict(point)
    try:
        spec = _spec_of(base, point)
    except SpecError as exc:
        return row | {"status": "invalid spec", "method": method, "passed": False, "active": exc.key,
                      "reason": str(exc)}
    # kept by the design's content: a sweep run again after an interruption takes the rows it finished
    from omniwheel.core.memo import remember

    return row | remember(ROW_KIND, (spec, method), lambda: _row(spec, method))


ROW_KIND = "sweep-row"


def _spec_of(base: tuple[str | None, tuple[str, ...]], point: dict[str, Any]):
    """The spec of a grid point: the base spec (file, overrides) with the point's values set."""
    from omniwheel.wheel.spec import _toml_value, load_spec

    path, overrides = base
    return load_spec(path, [*overrides, *(f"{k}={_toml_value(v)}" for k, v in point.items())])


def row_kept(base: tuple[str | None, tuple[str, ...]], point: dict[str, Any], method: str = "fast") -> bool:
    """Whether a design's row is kept from an earlier sweep (an invalid spec: made again, at once)."""
    from omniwheel.core.memo import entry_path

    try:
        spec = _spec_of(base, point)
    except SpecError:
        return False
    kept = entry_path(ROW_KIND, (spec, method))
    return kept is not None and kept.exists()


def _row(spec, method: str) -> dict[str, Any]:
    """A valid design's verdicts, without its grid point."""
    try:
        if method == "build":
            from omniwheel.pipeline import build

            checks = build(spec, strict=False, simulated=False).report.checks
        else:
            from omniwheel.checks.fast import evaluate as fast

            checks = fast(spec).checks
    except DesignError as exc:
        return {"status": "cannot be built", "method": method, "passed": False, "active": exc.constraint,
                "reason": exc.detail}
    failing = [c for c in checks if not c.passed]
    row = {"status": "checked", "method": method, "passed": not failing,
           "active": failing[0].name if failing else "",
           "reason": "; ".join(c.note if c.name == "structure" else f"{c.name} = {c.value:.6g} {c.unit} ({c.limit})"
                               + (f": {c.note}" if c.note and c.name != "structure" else "") for c in failing)}
    return row | {f"check.{c.name}": float(c.value) for c in checks}


def run_sweep(grid: Grid, base: tuple[str | None, tuple[str, ...]], scheduler: str = "local",
              samples: int | None = None, seed: int = 1, progress: Callable[[str], None] | None = None,
              method: str = "fast") -> list[dict]:
    from omniwheel.distributed import dask_map

    points = grid.points(samples, seed)
    say = progress or (lambda _m: None)
    how = "the fast path" if method == "fast" else "whole builds"
    say(f"{len(points)} designs of {grid.size} by {how} on Dask ({scheduler})")
    kept = sum(row_kept(base, p, method) for p in points)
    if kept:
        say(f"{kept} of the {len(points)} designs' rows kept from an earlier sweep (omniwheel cache info)")
    with dask_map(scheduler, say, what="designs") as mapper:
        rows = mapper(functools.partial(evaluate, base, method=method), points)
    return [{"design": k, **row} for k, row in enumerate(rows)]
