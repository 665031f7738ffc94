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
SAMPLE_MM = 2.0  # first sampling step along a curve
SEGMENT_BLOCK = 1024  # points measured against all segments at once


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
        arcs_ = np.array(arcs, dtype=float).reshape(-1, 5)
        assert np.all(arcs_[:, 4] - arcs_[:, 3] < math.pi), "an arc's sweep under a half turn (`distance`)"
        return cls(design, arcs_, np.array(segs, dtype=float))

    def inside(self, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
        d = self.design
        h = d.length / 2
        ax = np.abs(x)
        inner = d.inner_radius(ax)
        return (ax <= h) & (rho >= inner) & (rho <= d.running.radius(np.minimum(ax, h)))

    def distance(self, x: np.ndarray, rho: np.ndarray) -> np.ndarray:
        """Distance from points (x, rho) to the region (0 inside it).  Squared distances are
        compared and one root taken at the end; a point is on an arc's sweep (every sweep
        is under a half turn) when it lies on the inner side of both of its end rays."""
        x, rho = np.asarray(x, dtype=float), np.asarray(rho, dtype=float)
        shape = x.shape
        x, rho = x.reshape(-1), rho.reshape(-1)
        best = np.full(x.shape, np.inf)  # squared
        for cx, cy, r, a0, a1 in self.arcs:
            vx, vy = x - cx, rho - cy
            c0, s0, c1, s1 = math.cos(a0), math.sin(a0), math.cos(a1), math.sin(a1)
            on = (c0 * vy - s0 * vx >= 0.0) & (vx * s1 - vy * c1 >= 0.0)
            radial = np.sqrt(vx * vx + vy * vy) - r
            ends = np.minimum((vx - r * c0) ** 2 + (vy - r * s0) ** 2, (vx - r * c1) ** 2 + (vy - r * s1) ** 2)
            best = np.minimum(best, np.where(on, radial * radial, ends))
        x0, y0, x1, y1 = (self.segments[:, k] for k in range(4))
        ex, ey = x1 - x0, y1 - y0
        den = ex * ex + ey * ey
        inv = np.divide(1.0, den, out=np.zeros_like(den), where=den > 0)  # a point of a segment: its start
        for i in range(0, x.size, SEGMENT_BLOCK):  # every segment at once, a block of points at a time
            dx = x[i:i + SEGMENT_BLOCK, None] - x0
            dy = rho[i:i + SEGMENT_BLOCK, None] - y0
            t = np.clip((dx * ex + dy * ey) * inv, 0.0, 1.0)
            dx -= t * ex
            dy -= t * ey
            dx *= dx
            dy *= dy
            dx += dy
            block = best[i:i + SEGMENT_BLOCK]
            np.minimum(block, dx.min(axis=1), out=block)
        out = np.sqrt(best)
        out[self.inside(x, rho)] = 0.0
        return out.reshape(shape)


@dataclass(frozen=True)
class Nearest:
    distance_mm: float
    point: np.ndarray  # on the fixed part, in the roller's own frame (mm)


def to_meridian(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, rho) of points given in the roller's own frame (z along its axis)."""
    return points[..., 2], np.hypot(points[..., 0], points[..., 1])


@dataclass(frozen=True)
class Curves:
    """Curves of constant speed in the roller's frame, each p(t) = centre + t lin +
    radius (cos u e1 + sin u e2), u = start + t sweep, t in [0, 1]: a segment has no
    radius, an arc no lin.  `group` says whose least each curve counts towards, so
    many pairs' curves are searched together."""

    centre: np.ndarray  # (n, 3)
    lin: np.ndarray  # (n, 3)
    radius: np.ndarray  # (n,)
    e1: np.ndarray  # (n, 3)
    e2: np.ndarray  # (n, 3)
    start: np.ndarray  # (n,)
    sweep: np.ndarray  # (n,)
    group: np.ndarray  # (n,) int

    @classmethod
    def segments(cls, a: np.ndarray, b: np.ndarray, group: int = 0) -> Curves:
        n = len(a)
        zero = np.zeros((n, 3))
        return cls(np.asarray(a, float), np.asarray(b, float) - a, np.zeros(n), zero, zero, np.zeros(n), np.zeros(n),
                   np.full(n, group))

    @classmethod
    def arcs(cls, centre: np.ndarray, e1: np.ndarray, e2: np.ndarray, radius: np.ndarray, start: np.ndarray,
             sweep: np.ndarray, group: int = 0) -> Curves:
        n = len(centre)
        return cls(np.asarray(centre, float), np.zeros((n, 3)), np.asarray(radius, float), np.asarray(e1, float),
                   np.asarray(e2, float), np.asarray(start, float), np.asarray(sweep, float), np.full(n, group))

    @classmethod
    def join(cls, parts: list[Curves]) -> Curves:
        return cls(*(np.concatenate([getattr(c, f) for c in parts]) for f in
                     ("centre", "lin", "radius", "e1", "e2", "start", "sweep", "group")))

    @property
    def length(self) -> np.ndarray:
        return np.linalg.norm(self.lin, axis=1) + np.abs(self.sweep) * self.radius

    def at(self, i: np.ndarray, t: np.ndarray) -> np.ndarray:
        u = self.start[i] + t * self.sweep[i]
        return (self.centre[i] + t[:, None] * self.lin[i]
                + self.radius[i][:, None] * (np.cos(u)[:, None] * self.e1[i] + np.sin(u)[:, None] * self.e2[i]))


def least_on_segments(meridian: Meridian, a: np.ndarray, b: np.ndarray) -> Nearest:
    """Global least distance from the roller to straight 3D segments a[i] -> b[i] (roller frame)."""
    return least_by_group(meridian, Curves.segments(a, b), 1)[0]


def least_by_group(meridian: Meridian, curves: Curves, groups: int) -> list[Nearest]:
    """Global minimum, per group, over curves of constant speed of the distance to the
    roller.  An interval of length l whose ends lie at distances d0 and d1 holds nothing
    nearer than (d0 + d1 - l) / 2 (distance is 1-Lipschitz); intervals that could hold
    something nearer than their group's best found are halved until they are shorter
    than the tolerance.  Each group's search is the one it would be alone: its intervals
    live or die by its own best, so searching many groups at once only shares the calls."""
    best = np.full(groups, math.inf)
    where = np.zeros((groups, 3))
    length = curves.length
    curves_live = np.flatnonzero(length > 0)
    if curves_live.size == 0:
        return [Nearest(math.inf, np.zeros(3)) for _ in range(groups)]
    group = curves.group

    def dist(i, t):
        p = curves.at(i, t)
        return meridian.distance(*to_meridian(p)), p

    def improve(d: np.ndarray, i: np.ndarray, points) -> None:
        # per group, the first of its least (as argmin takes it), where it beats the best;
        # points(rows) places those rows' points (made only for them)
        g = group[i]
        order = np.lexsort((np.arange(len(d)), d, g))
        head = order[np.r_[True, g[order][1:] != g[order][:-1]]]
        better = head[d[head] < best[g[head]]]
        if better.size:
            best[g[better]] = d[better]
            where[g[better]] = points(better)

    curves_n = np.maximum(1, np.ceil(length[curves_live] / SAMPLE_MM).astype(int))
    cur = np.repeat(curves_live, curves_n)
    k = np.arange(cur.size) - np.repeat(np.concatenate([[0], np.cumsum(curves_n)[:-1]]), curves_n)
    t0, t1 = k / np.repeat(curves_n, curves_n), (k + 1) / np.repeat(curves_n, curves_n)
    # each curve's n + 1 samples measured once: an interval's end is the next one's start
    ends = np.repeat(curves_live, curves_n + 1)
    m = np.arange(ends.size) - np.repeat(np.concatenate([[0], np.cumsum(curves_n + 1)[:-1]]), curves_n + 1)
    d, p = dist(ends, m / np.repeat(curves_n, curves_n + 1))
    first = np.arange(cur.size) + np.repeat(np.arange(len(curves_n)), curves_n)  # sample k of each curve's n + 1
    d0, p0, d1 = d[first], p[first], d[first + 1]
    improve(d0, cur, lambda rows: p0[rows])
    # the intervals' far ends, where they beat the near ones' best (as the search alone takes them)
    improve(d1, cur, lambda rows: curves.at(cur[rows], t1[rows]))
    while True:
        span = (t1 - t0) * length[cur]
        live = ((d0 + d1 - span) / 2 < best[group[cur]] - TOLERANCE_MM) & (span > TOLERANCE_MM)
        if not live.any():
            return [Nearest(float(best[i]), where[i]) for i in range(groups)]
        cur, t0, t1, d0, d1 = cur[live], t0[live], t1[live], d0[live], d1[live]
        tm = (t0 + t1) / 2
        dm, pm = dist(cur, tm)
        improve(dm, cur, lambda rows, pm=pm: pm[rows])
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
    return plate_clearances(meridian, [(roller_pose, plate)])[0]


def plate_clearances(meridian: Meridian, pairs: list[tuple[np.ndarray, Prism]]) -> list[Nearest]:
    """`plate_clearance` for many (roller pose, plate) pairs of one roller, searched together."""
    curves = Curves.join([_plate_curves(meridian, pose, plate, 2 * i) for i, (pose, plate) in enumerate(pairs)])
    found = least_by_group(meridian, curves, 2 * len(pairs))
    out = []
    for i, (pose, _) in enumerate(pairs):
        on_lines, on_arcs = found[2 * i], found[2 * i + 1]
        best = on_lines if on_lines.distance_mm <= on_arcs.distance_mm else on_arcs
        out.append(Nearest(best.distance_mm, (pose @ np.append(best.point, 1.0))[:3]))
    return out


def _plate_curves(meridian: Meridian, roller_pose: np.ndarray, plate: Prism, group: int) -> Curves:
    """The curves the plate's image in the roller's meridian half-plane is bounded by (roller
    frame): its straight edges in group `group`, its arcs and circles in the next."""
    flip = 1.0 if plate.pose[2, 2] > 0 else -1.0
    to_roller = np.linalg.inv(roller_pose) @ plate.pose
    z0, z1 = plate.z
    levels = sorted({z0, z1} | ({0.0} if z0 < 0 < z1 else set()))
    low = 0.0 if z0 < 0 < z1 else (z0 if abs(z0) < abs(z1) else z1)

    def roller_frame(xy: np.ndarray, z: np.ndarray | float) -> np.ndarray:
        w = np.broadcast_to(np.asarray(z, dtype=float) * flip, xy.shape[:1])
        p = np.column_stack([xy, w, np.ones(len(xy))])
        return (p @ to_roller.T)[:, :3]

    parts = [Curves.segments(np.zeros((0, 3)), np.zeros((0, 3)), group)]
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
        parts.append(Curves.segments(np.vstack(starts), np.vstack(ends), group))
    arcs += [((cx, cy), rad, 0.0, 2 * math.pi) for cx, cy, rad in plate.circles]
    if arcs:  # each arc at every level, arc by arc
        n, k = len(arcs), len(levels)
        centres = np.array([c for c, _, _, _ in arcs], dtype=float)
        c = np.stack([roller_frame(centres, z) for z in levels], axis=1).reshape(-1, 3)
        r, t0, sw = (np.repeat([a[i] for a in arcs], k) for i in (1, 2, 3))
        parts.append(Curves.arcs(c, np.tile(to_roller[:3, 0], (n * k, 1)), np.tile(to_roller[:3, 1], (n * k, 1)),
                                 r, t0, sw, group + 1))
    return Curves.join(parts)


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
