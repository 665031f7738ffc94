"""What a build will need, known from its layout before anything is meshed: its triangles
from the rollers' facets (a closed form of the tolerance and the rollers' sizes), its memory
from those, against what this machine has.  A spec whose build would not fit is refused
before any work, naming `mesh.tolerance` and the finest that fits; `OMNIWHEEL_MEMORY_MB`
states the memory a build may take where the machine's own figure is not the one to go by.

The rollers hold nearly all of a wheel's triangles and scale like the rest of its parts:
over the APR at three tolerances, the three other wheel types and a 9-pair wheel the
triangles placed in the assembly were 3.31 to 3.96 times the rollers' facets (segments
round times profile points, two triangles each), and the build's memory, summed over its
processes by their proportional share (PSS), 1,121 MiB at 1.37 million triangles and
1,386 MiB at 2.53 million.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

from omniwheel.core.errors import SpecError

TRIANGLES_PER_FACET = 4.2  # placed triangles per roller facet: 3.31-3.96 measured, rounded up
MEMORY_BASE_MB = 900.0  # the build's memory with no triangles (imports, MuJoCo, workers), rounded up
MEMORY_PER_MILLION_MB = 250.0  # and per million placed triangles (228 measured), rounded up
MEMORY_ENV = "OMNIWHEEL_MEMORY_MB"


@dataclass(frozen=True)
class Workload:
    triangles: int  # placed in the assembly, estimated
    memory_mb: float  # the build's processes together, estimated

    def describe(self) -> str:
        return f"about {self.triangles / 1e6:.1f} million triangles and {self.memory_mb / 1024:.1f} GiB"


def roller_facets(layout) -> int:
    """Two triangles for each profile point and segment round, summed over the wheel's rollers."""
    from omniwheel.rollers.solids import roller_design

    facets = 0
    for kind in layout.kinds:
        design = roller_design(layout, kind)
        points = len(design.body_outline(layout.spec.mesh.tolerance / 2))
        count = sum(1 for r in layout.rollers if r.kind == kind)
        facets += 2 * count * design.segments * points
    return facets


def estimate(layout) -> Workload:
    triangles = int(TRIANGLES_PER_FACET * roller_facets(layout))
    return Workload(triangles, MEMORY_BASE_MB + MEMORY_PER_MILLION_MB * triangles / 1e6)


def available_mb() -> tuple[float, str]:
    """The memory a build may take here, and where that figure comes from: OMNIWHEEL_MEMORY_MB
    where set, else the lesser of the memory available now and the cgroup's limit less its use."""
    stated = os.environ.get(MEMORY_ENV)
    if stated:
        try:
            mb = float(stated)
        except ValueError:
            mb = math.nan
        if not mb > 0 or not math.isfinite(mb):
            raise SpecError(MEMORY_ENV, stated, "must be a positive number of MB")
        return mb, MEMORY_ENV
    found: list[tuple[float, str]] = []
    meminfo = _read("/proc/meminfo")
    for line in meminfo.splitlines():
        if line.startswith("MemAvailable:"):
            found.append((int(line.split()[1]) / 1024, "the memory available"))
    limit, used = _read("/sys/fs/cgroup/memory.max").strip(), _read("/sys/fs/cgroup/memory.current").strip()
    if limit.isdigit() and used.isdigit():
        found.append(((int(limit) - int(used)) / 2**20, "the cgroup's memory limit less its use"))
    # (an address-space limit, ulimit -v, bounds each process's virtual size, which is not
    # what this estimates: it is left to the process it stops)
    return min(found) if found else (math.inf, "no limit found")


def _read(path: str) -> str:
    try:
        return Path(path).read_text()
    except OSError:
        return ""


def refuse_oversized(layout) -> Workload:
    """The build's workload, or a `SpecError` naming mesh.tolerance where it would not fit here."""
    need = estimate(layout)
    have, where = available_mb()
    if need.memory_mb <= have:
        return need
    tol = layout.spec.mesh.tolerance
    finest = _finest_fitting(layout, have)
    fits = (f"mesh.tolerance >= {finest:.2g} fits" if finest is not None else
            "no mesh.tolerance up to 0.1 fits: a smaller wheel, or fewer rollers, does")
    raise SpecError("mesh.tolerance", tol, f"the build would need {need.describe()}, where this machine has "
                    f"{have / 1024:.1f} GiB ({where}); {fits}, or set {MEMORY_ENV} to the MB it may take")


def _finest_fitting(layout, have_mb: float, coarsest: float = 0.1) -> float | None:
    """The finest tolerance whose estimate fits (to 2 digits), by bisection on its logarithm."""
    from omniwheel.wheel.layout import compute_layout

    def fits(t: float) -> bool:
        return estimate(compute_layout(layout.spec.replace(mesh__tolerance=t))).memory_mb <= have_mb

    lo, hi = math.log(layout.spec.mesh.tolerance), math.log(coarsest)
    if not fits(coarsest):
        return None
    for _ in range(24):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if fits(math.exp(mid)) else (mid, hi)
    step = 10 ** (math.floor(math.log10(math.exp(hi))) - 1)  # rounded up to 2 digits: coarser, so it fits
    rounded = math.ceil(math.exp(hi) / step - 1e-9) * step
    return float(f"{rounded:.2g}") if fits(float(f"{rounded:.2g}")) else math.exp(hi)


def process_tree(pid: int) -> list[int]:
    """The process and every process under it, from /proc (Linux)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(stat.read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(ppid, []).append(int(stat.parent.name))
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo += children.get(p, [])
    return out


def tree_memory_mb(pid: int) -> tuple[float, float]:
    """(the processes' memory together, each by its proportional share, PSS: pages forked
    workers share counted once; the largest one's resident set), MiB, as they stand now."""
    pss, largest = 0.0, 0.0
    for p in process_tree(pid):
        fields = {}
        for name in ("smaps_rollup", "status"):
            try:
                for line in Path(f"/proc/{p}/{name}").read_text().splitlines():
                    key, _, rest = line.partition(":")
                    if key in ("Pss", "VmRSS"):
                        fields[key] = int(rest.split()[0]) / 1024
            except (OSError, ValueError, IndexError):
                pass
        pss += fields.get("Pss", 0.0)
        largest = max(largest, fields.get("VmRSS", 0.0))
    return pss, largest
