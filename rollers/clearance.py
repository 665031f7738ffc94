"""Exact distance from the fixed parts to a spinning roller, free of any mesh.

A spinning roller occupies a solid of revolution.  In its meridian half-plane
(x along the axis from its middle, rho from the axis) that solid is a region
bounded by the exact profile: the barrel arc, the fillet arcs, the end faces,
the cups and the bore.  The distance from a point P to the solid is the plane
distance from (x(P), rho(P)) to that region, computed in closed form against
each arc and segment.

A fixed part here is a prism: an outline in a plane perpendicular to the
wheel's axis, between two heights (a bracket, a hub plate).  Every roller axis
lies in the mid-plane, so along any vertical line of the prism x is fixed and
rho grows with |z|.  The part's image in the half-plane is therefore bounded by
the images of a few curves: its outline at the lowest and highest |z|, its
vertical edges, and the trace of the roller's axis across its faces.  The
least distance over each curve is found by a Lipschitz branch and bound
(distance to a set changes no faster than the point moves), so the result is
the global minimum within `TOLERANCE_MM`, whatever the tessellation.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from omniwheel.core.arcs import arc_geometry, sample
from omniwheel.core.meshing import inside_loops
from omniwheel.rollers.profile import BarrelCurve
from omniwheel.rollers.solids import RollerDesign

TOLERANCE_MM = 1e-5  # the minimum found is within this (10 nm) of the true one
SAMPLE_MM = 0.5  # first sampling step along a curve
SEGMENT_BLOCK = 4096  # points measured against all segments at once


@dataclass(frozen=True)
class Meridian:
    """A roller's meridian region as arcs and segments in the (x, rho) half-plane."""

    design: RollerDesign
    arcs: np.ndarray  # (n, 5): cx, cy, r, a0, a1 with a0 <= a1 (radians, no wrap)
    segments: np.ndarray  # (m, 4): x0, y0, x1, y1

    @classmethod
    def of(cls, design: RollerDesign) -> Meridian:
        run = design.running
        h = design.length / 2
        R, d, f = run.envelope_radius, run.axis_distance, run.fillet
        arcs, segs = [], []
        if not isinstance(run, BarrelCurve):  # a mecanum roller's canal profile: chords within a tenth of the answer's
            p = run.points(TOLERANCE_MM / 10)
            segs += [(x0, r0, x1, r1) for (x0, r0), (x1, r1) in zip(p, p[1:])]
            end_r = run.end_radius
        elif f > 0:
            xc, rc = run.fillet_centre
            right = math.atan2(rc + d, xc)
            arcs += [(0.0, -d, R, right, math.pi - right), (xc, rc, f, 0.0, right), (-xc, rc, f, math.pi - right, math.pi)]
            end_r = rc
        else:
            end_r = run.end_radius
            right = math.atan2(end_r + d, h)
            arcs.append((0.0, -d, R, right, math.pi - right))
        inner = design.inner_points()
        for s in (1.0, -1.0):
            segs.append((s * h, inner[0][1], s * h, end_r))  # the end face's flat ring
        segs += [(x0, r0, x1, r1) for (x0, r0), (x1, r1) in zip(inner, inner[1:])]
        return cls(design, np.array(arcs, dtype=float).reshape(-1, 5), np.array(segs, dtype=float))

    def inside(self, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
        d = self.design
        h = d.length / 2
        ax = np.abs(x)
        inner = d.inner_radius(ax)
        return (ax <= h) & (rho >= inner) & (rho <= d.running.radius(np.minimum(ax, h)))

    def distance(self, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """Distance from points (x, rho) to the region (0 inside it)."""
        x, rho = np.asarray(x, dtype=float), np.asarray(rho, dtype=float)
        best = np.full(x.shape, np.inf)
        for cx, cy, r, a0, a1 in self.arcs:
            vx, vy = x - cx, rho - cy
            ang = np.arctan2(vy, vx)
            on = (ang >= a0) & (ang <= a1)
            radial = np.abs(np.hypot(vx, vy) - r)
            ends = np.minimum(np.hypot(vx - r * math.cos(a0), vy - r * math.sin(a0)),
                              np.hypot(vx - r * math.cos(a1), vy - r * math.sin(a1)))
            best = np.minimum(best, np.where(on, radial, ends))
        x0, y0, x1, y1 = (self.segments[:, k] for k in range(4))
        ex, ey = x1 - x0, y1 - y0
        den = ex * ex + ey * ey
        for i in range(0, x.size, SEGMENT_BLOCK):  # every segment at once, a block of points at a time
            dx = x.reshape(-1)[i:i + SEGMENT_BLOCK, None] - x0
            dy = rho.reshape(-1)[i:i + SEGMENT_BLOCK, None] - y0
            t = np.clip((dx * ex + dy * ey) / den, 0.0, 1.0)
            near = np.hypot(dx - t * ex, dy - t * ey).min(axis=1)
            flat = best.reshape(-1)
            flat[i:i + SEGMENT_BLOCK] = np.minimum(flat[i:i + SEGMENT_BLOCK], near)
        return np.where(self.inside(x, rho), 0.0, best)


@dataclass(frozen=True)
class Nearest:
    distance_mm: float
    point: np.ndarray  # on the fixed part, in the roller's own frame (mm)


def to_meridian(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, rho) of points given in the roller's own frame (z along its axis)."""
    return points[..., 2], np.hypot(points[..., 0], points[..., 1])


def least_on_segments(meridian: Meridian, a: np.ndarray, b: np.ndarray) -> Nearest:
    """Global least distance from the roller to straight 3D segments a[i] -> b[i] (roller frame)."""
    length = np.linalg.norm(b - a, axis=1)

    def at(i: np.ndarray, t: np.ndarray) -> np.ndarray:
        return a[i] + t[:, None] * (b[i] - a[i])

    return _branch_and_bound(meridian, at, length)


def least_on_arcs(meridian: Meridian, centre: np.ndarray, e1: np.ndarray, e2: np.ndarray, radius: np.ndarray,
                  start: np.ndarray, sweep: np.ndarray) -> Nearest:
    """Global least distance to circular arcs centre + r (cos u e1 + sin u e2), u from start over sweep."""
    length = np.abs(sweep) * radius

    def at(i: np.ndarray, t: np.ndarray) -> np.ndarray:
        u = start[i] + t * sweep[i]
        return centre[i] + radius[i][:, None] * (np.cos(u)[:, None] * e1[i] + np.sin(u)[:, None] * e2[i])

    return _branch_and_bound(meridian, at, length)


def _branch_and_bound(meridian: Meridian, at, length: np.ndarray) -> Nearest:
    """Global minimum over curves of constant speed (length[i] per unit of t) of the
    distance to the roller.  An interval of length l whose ends lie at distances
    d0 and d1 holds nothing nearer than (d0 + d1 - l) / 2 (distance is
    1-Lipschitz); intervals that could hold something nearer than the best found
    are halved until they are shorter than the tolerance."""
    curves = np.flatnonzero(length > 0)
    if curves.size == 0:
        return Nearest(math.inf, np.zeros(3))
    n = np.maximum(1, np.ceil(length[curves] / SAMPLE_MM).astype(int))
    cur = np.repeat(curves, n)
    k = np.arange(cur.size) - np.repeat(np.concatenate([[0], np.cumsum(n)[:-1]]), n)
    t0, t1 = k / np.repeat(n, n), (k + 1) / np.repeat(n, n)

    def dist(i, t):
        p = at(i, t)
        return meridian.distance(*to_meridian(p)), p

    # each curve's n + 1 samples measured once: an interval's end is the next one's start
    ends = np.repeat(curves, n + 1)
    m = np.arange(ends.size) - np.repeat(np.concatenate([[0], np.cumsum(n + 1)[:-1]]), n + 1)
    d, p = dist(ends, m / np.repeat(n, n + 1))
    first = np.arange(cur.size) + np.repeat(np.arange(len(n)), n)  # sample k of each curve's n + 1
    d0, p0, d1 = d[first], p[first], d[first + 1]
    j = int(np.argmin(d0))
    best, where = float(d0[j]), p0[j]
    j = int(np.argmin(d1))
    if d1[j] < best:
        best, where = float(d1[j]), at(cur[j:j + 1], t1[j:j + 1])[0]
    while True:
        span = (t1 - t0) * length[cur]
        live = ((d0 + d1 - span) / 2 < best - TOLERANCE_MM) & (span > TOLERANCE_MM)
        if not live.any():
            return Nearest(best, where)
        cur, t0, t1, d0, d1 = cur[live], t0[live], t1[live], d0[live], d1[live]
        tm = (t0 + t1) / 2
        dm, pm = dist(cur, tm)
        j = int(np.argmin(dm))
        if dm[j] < best:
            best, where = float(dm[j]), pm[j]
        cur = np.concatenate([cur, cur])
        t0, t1 = np.concatenate([t0, tm]), np.concatenate([tm, t1])
        d0, d1 = np.concatenate([d0, dm]), np.concatenate([dm, d1])


@dataclass(frozen=True)
class Prism:
    """A plate: closed outlines in its own plane between two heights of the wheel frame.

    `pose` maps the plate's frame (x, y in its plane, z = +-the wheel's z, origin
    in the mid-plane) to the wheel frame; `z` is the plate's extent in wheel z.
    Loops are closed (the last point is not repeated), as (x, y) polygons or as
    (x, y, bulge) contours of lines and true arcs (`omniwheel.core.arcs`); circles
    are (cx, cy, r).  Holes are loops inside loops (the even-odd rule)."""

    loops: tuple[np.ndarray, ...]
    circles: tuple[tuple[float, float, float], ...]
    pose: np.ndarray
    z: tuple[float, float]

    def __post_init__(self):
        loops = tuple(np.column_stack([lp, np.zeros(len(lp))]) if np.shape(lp)[1] == 2 else np.asarray(lp, float)
                      for lp in self.loops)
        object.__setattr__(self, "loops", loops)

    @functools.cached_property
    def polygons(self) -> tuple[np.ndarray, ...]:
        """The loops as polygons inscribed in their arcs to a nanometre (for inside tests and bounds)."""
        return tuple(lp[:, :2] if not lp[:, 2].any() else sample([tuple(v) for v in lp], 1e-6)
                     for lp in self.loops)

    @functools.cached_property
    def boxes(self) -> tuple[np.ndarray, ...]:
        """Each loop's box in the plate's plane ((2, 2): least and most x, y), of its polygon."""
        return tuple(np.array([p.min(axis=0), p.max(axis=0)]) for p in self.polygons)


def plate_clearance(meridian: Meridian, roller_pose: np.ndarray, plate: Prism) -> Nearest:
    """Least distance between a spinning roller (its pose: roller frame -> wheel frame) and a plate;
    the nearest point is returned in the wheel frame."""
    flip = 1.0 if plate.pose[2, 2] > 0 else -1.0
    to_roller = np.linalg.inv(roller_pose) @ plate.pose
    z0, z1 = plate.z
    levels = sorted({z0, z1} | ({0.0} if z0 < 0 < z1 else set()))
    low = 0.0 if z0 < 0 < z1 else (z0 if abs(z0) < abs(z1) else z1)

    def roller_frame(xy: np.ndarray, z: np.ndarray | float) -> np.ndarray:
        w = np.broadcast_to(np.asarray(z, dtype=float) * flip, xy.shape[:1])
        p = np.column_stack([xy, w, np.ones(len(xy))])
        return (p @ to_roller.T)[:, :3]

    found: list[Nearest] = []
    starts, ends = [], []
    arcs = []  # (centre, radius, start, sweep) in the plate's plane
    for contour in plate.loops:
        loop, bulge = contour[:, :2], contour[:, 2]
        nxt = np.roll(loop, -1, axis=0)
        line = bulge == 0.0
        for z in levels:
            starts.append(roller_frame(loop[line], z))
            ends.append(roller_frame(nxt[line], z))
        for z in (z0, z1):  # vertical edges, from the least |z| to each face
            if z != low:
                starts.append(roller_frame(loop, low))
                ends.append(roller_frame(loop, z))
        arcs += [arc_geometry(a, b, k) for a, b, k in zip(loop[~line], nxt[~line], bulge[~line])]
    # the roller's axis traced across each face: there rho is least for its x
    axis_2d = _axis_in_plate(roller_pose, plate.pose)
    for z in (z0, z1):
        for lo, hi in _inside_intervals(plate, *axis_2d, meridian.design.length):
            a2, u2 = axis_2d
            starts.append(roller_frame(np.array([a2 + lo * u2]), z))
            ends.append(roller_frame(np.array([a2 + hi * u2]), z))
    if starts:
        found.append(least_on_segments(meridian, np.vstack(starts), np.vstack(ends)))
    arcs += [((cx, cy), rad, 0.0, 2 * math.pi) for cx, cy, rad in plate.circles]
    if arcs:
        c, e1, e2, r, t0, sw = [], [], [], [], [], []
        for (cx, cy), rad, start, sweep in arcs:
            for z in levels:
                c.append(roller_frame(np.array([[cx, cy]]), z)[0])
                e1.append(to_roller[:3, 0])
                e2.append(to_roller[:3, 1])
                r.append(rad)
                t0.append(start)
                sw.append(sweep)
        found.append(least_on_arcs(meridian, np.array(c), np.array(e1), np.array(e2), np.array(r),
                                   np.array(t0), np.array(sw)))
    best = min(found, key=lambda f: f.distance_mm)
    wheel = roller_pose @ np.append(best.point, 1.0)
    return Nearest(best.distance_mm, wheel[:3])


def _axis_in_plate(roller_pose: np.ndarray, plate_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The roller's axis as a point and a unit direction in the plate's plane (x is the axial coordinate)."""
    to_plate = np.linalg.inv(plate_pose) @ roller_pose
    return to_plate[:2, 3].copy(), to_plate[:2, 2].copy()


def _inside_intervals(plate: Prism, a: np.ndarray, u: np.ndarray, roller_length: float) -> list[tuple[float, float]]:
    """Stretches of the line a + x u (|x| within reach of the roller) that lie inside the plate's outline."""
    reach = roller_length  # beyond this far past the roller's end nothing can be nearest
    cuts = [-reach, reach]
    for loop in plate.polygons:  # arcs to a nanometre
        p, q = loop, np.roll(loop, -1, axis=0)
        e = q - p
        den = u[0] * e[:, 1] - u[1] * e[:, 0]
        ok = np.abs(den) > 1e-15
        w = p - a
        x = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0])
        s = (w[:, 0] * u[1] - w[:, 1] * u[0])
        with np.errstate(divide="ignore", invalid="ignore"):
            x, s = x / den, s / den
        hit = ok & (s >= 0) & (s <= 1) & (np.abs(x) < reach)
        cuts += list(x[hit])
    for cx, cy, r in plate.circles:
        w = a - (cx, cy)
        b, c = float(w @ u), float(w @ w - r * r)
        disc = b * b - c
        if disc > 0:
            cuts += [x for x in (-b - math.sqrt(disc), -b + math.sqrt(disc)) if abs(x) < reach]
    cuts = sorted(cuts)
    spans = [(lo, hi) for lo, hi in zip(cuts[:-1], cuts[1:]) if hi - lo > 1e-12]
    if not spans:
        return []
    middles = np.array([a + (lo + hi) / 2 * u for lo, hi in spans])
    return [span for span, inside in zip(spans, inside_loops(middles, plate.polygons, plate.circles)) if inside]
