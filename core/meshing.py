"""Tessellation to a chordal tolerance, and the plane kernels the outlines are measured with.

Every curved edge is cut into chords whose sagitta (the largest distance
between a chord and its arc) keeps the surface within the spec's
`mesh.tolerance` of the exact one.  Triangles grow as 1/tolerance (1/sqrt of it
in each direction); a coarser mesh shows as facets in the contact trace and as
a smaller volume, since vertices lie on the exact surface (inscribed).
"""

from __future__ import annotations

import math

import numpy as np


def chord_step(radius: float, tolerance: float) -> float:
    """Largest angle (rad) whose chord on a circle of `radius` deviates <= tolerance."""
    if tolerance >= radius:
        return math.pi / 2
    return 2.0 * math.acos(1.0 - tolerance / radius)


def circle_segments(radius: float, tolerance: float, multiple: int = 4) -> int:
    """Segments of a full circle for the tolerance, rounded up to a multiple of 4
    so that the tessellation keeps the quarter symmetry of the part."""
    n = math.ceil(2 * math.pi / chord_step(radius, tolerance))
    return max(multiple * math.ceil(n / multiple), 8)


def arc_points(centre: tuple[float, float], radius: float, a0: float, a1: float,
               tolerance: float, include_start: bool = True) -> np.ndarray:
    """Points on an arc from angle a0 to a1 (either direction), chords within tolerance."""
    n = max(1, math.ceil(abs(a1 - a0) / chord_step(radius, tolerance)))
    t = np.linspace(a0, a1, n + 1)
    if not include_start:
        t = t[1:]
    return np.column_stack([centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)])


def segment_distances(x: np.ndarray, a: np.ndarray, b: np.ndarray, floor: float = 1e-300,
                      block: int = 256) -> np.ndarray:
    """Least distance from each point x (n, 2) to the segments a[i] -> b[i] (m, 2), with
    the same floating-point operations for every (point, segment) as the broadcast form
    |x - (a + clip(((x - a) . e) / max(e . e, floor), 0, 1) e)|, e = b - a.

    Points are measured a block of near neighbours at a time, and only against the
    segments that can be nearest to one of them: a segment is left out when its box
    lies farther from the block's box than every point of the block lies from the
    nearest of a few probed segments.  The least of a set that holds its least is that
    least, so the answer is the same to the bit as measuring every pair."""
    x = np.asarray(x, dtype=float)
    ax, ay = a[:, 0], a[:, 1]
    ex, ey = (b - a)[:, 0], (b - a)[:, 1]
    den = np.maximum(ex * ex + ey * ey, floor)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    out = np.empty(len(x))

    def measure(px, py, k):
        t = np.clip(((px - ax[k]) * ex[k] + (py - ay[k]) * ey[k]) / den[k], 0.0, 1.0)
        dx, dy = px - (ax[k] + t * ex[k]), py - (ay[k] + t * ey[k])
        return np.sqrt(dx * dx + dy * dy).min(axis=1)

    order = _near_first(x, block)
    every = np.arange(len(a))
    for i in range(0, len(x), block):
        rows = order[i:i + block]
        px, py = x[rows, 0][:, None], x[rows, 1][:, None]
        k = every
        if len(a) > 4 * PROBE_SEGMENTS:
            box_lo, box_hi = x[rows].min(axis=0), x[rows].max(axis=0)
            gap = np.maximum(np.maximum(lo - box_hi, box_lo - hi), 0.0)
            bound = np.hypot(gap[:, 0], gap[:, 1])  # no point of the block is nearer a segment than this
            probe = np.argpartition(bound, PROBE_SEGMENTS)[:PROBE_SEGMENTS]
            reach = float(measure(px, py, probe).max())  # every point of the block has a segment this near
            k = np.flatnonzero(bound <= reach * (1 + 1e-9) + 1e-12)
        out[rows] = measure(px, py, k)
    return out


PROBE_SEGMENTS = 8  # segments measured first, for each block of points, to bound which can be nearest


def _near_first(x: np.ndarray, block: int) -> np.ndarray:
    """An order of the points in which each run of `block` lies close together: strips
    about as wide as a block is tall, each read along y."""
    if len(x) <= block:
        return np.arange(len(x))
    lo, hi = x.min(axis=0), x.max(axis=0)
    width = max(float(np.sqrt((hi - lo).prod() * block / len(x))), 1e-9)
    strip = np.floor((x[:, 0] - lo[0]) / width)
    return np.lexsort((x[:, 1], strip))


def inside_loops(points: np.ndarray, polygons=(), circles=()) -> np.ndarray:
    """Which of the points (n, 2) lie inside a region bounded by closed polygons
    ((k, 2), last point not repeated) and circles ((cx, cy, r)): the even-odd rule,
    so loops inside loops are holes.

    A point's crossings are counted only against the edges that span its height
    (the others never cross its ray), a band of points at a time."""
    x = np.atleast_2d(np.asarray(points, dtype=float))
    n = np.zeros(len(x), dtype=int)
    order = np.argsort(x[:, 1], kind="stable") if len(x) > BAND_POINTS else np.arange(len(x))
    for p in polygons:
        q = np.roll(p, -1, axis=0)
        low, high = np.minimum(p[:, 1], q[:, 1]), np.maximum(p[:, 1], q[:, 1])
        for i in range(0, len(x), BAND_POINTS):
            rows = order[i:i + BAND_POINTS]
            y = x[rows, 1]
            k = np.flatnonzero((low <= y.max()) & (high > y.min()))  # edges that may straddle a point's height
            if k.size == 0:
                continue
            pk, qk, pts = p[k], q[k], x[rows]
            straddle = (pk[None, :, 1] > pts[:, None, 1]) != (qk[None, :, 1] > pts[:, None, 1])
            with np.errstate(divide="ignore", invalid="ignore"):
                xs = pk[None, :, 0] + (pts[:, None, 1] - pk[None, :, 1]) * (qk[None, :, 0] - pk[None, :, 0]) / (
                    qk[None, :, 1] - pk[None, :, 1])
            n[rows] += np.count_nonzero(straddle & (xs > pts[:, None, 0]), axis=1)
    for cx, cy, r in circles:
        n += ((x[:, 0] - cx) ** 2 + (x[:, 1] - cy) ** 2 < r * r).astype(int)
    return n % 2 == 1


BAND_POINTS = 512  # points counted at once, sorted by height


def polygon_area(points: np.ndarray) -> float:
    """Signed area (shoelace): positive when counter-clockwise."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
