"""Solids of revolution on one axis, measured in their meridian plane.

Points of two solids of revolution about one axis, at azimuths f1 and f2, are
(z1 - z2)^2 + r1^2 + r2^2 - 2 r1 r2 cos(f1 - f2) apart squared, least where
f1 = f2: the solids are as far apart as their half-sections in one half-plane
through the axis, and share volume exactly where those overlap.  Each body's
half-section is the one its mesh is revolved from (`Part.profile`), so the
meshes' vertices lie on these solids and their facets within the chordal
tolerance inside.  The interference check and the assembly sequence take this
answer for every pair of such bodies on one axis (an axle in its roller, a pin
sliding through a bearing) where fcl, on nested cylinders of thousands of
facets, took milliseconds a question.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from omniwheel.core import csg
from omniwheel.core.meshing import inside_loops, polygon_area
from omniwheel.core.part import FIT_PROBE_MM

AXIS_TOL = 1e-9  # mm and radians: how close to one axis two bodies' axes must lie

Section = tuple[tuple[float, float], ...]


def on_one_axis(a, b, rel: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Both bodies' half-sections as (z, r) rows in a's frame, b at `rel` there, when both are
    solids of revolution and b's axis is a's; None otherwise."""
    if a.profile is None or b.profile is None:
        return None
    return _placed(a.profile, b.profile, rel)


def _placed(pa: Section, pb: Section, rel: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    R, t = rel[:3, :3], rel[:3, 3]
    if abs(abs(R[2, 2]) - 1.0) > AXIS_TOL or math.hypot(t[0], t[1]) > AXIS_TOL:
        return None
    b = np.asarray(pb, dtype=float)
    return np.asarray(pa, dtype=float), np.column_stack([t[2] + math.copysign(1.0, R[2, 2]) * b[:, 0], b[:, 1]])


def _segments(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return p, np.roll(p, -1, axis=0) - p


def _point_segment(q: np.ndarray, start: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(len(q), len(start)) squared distances from each point to each segment, and the nearest points."""
    rel = q[:, None, :] - start[None, :, :]
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    t = np.clip(np.einsum("kij,ij->ki", rel, d) / dd, 0.0, 1.0)
    near = start[None, :, :] + t[:, :, None] * d[None, :, :]
    diff = q[:, None, :] - near
    return np.einsum("kij,kij->ki", diff, diff), near


def _crossing(p: np.ndarray, q: np.ndarray) -> bool:
    """Whether an edge of p properly crosses an edge of q."""
    ps, pd = _segments(p)
    qs, qd = _segments(q)

    def orient(o, d, pts):  # sign of d x (pts - o), each segment o + t d against each point set
        rel = pts - o
        return d[..., 0] * rel[..., 1] - d[..., 1] * rel[..., 0]

    a0 = orient(ps[:, None], pd[:, None], qs[None, :])
    a1 = orient(ps[:, None], pd[:, None], (qs + qd)[None, :])
    b0 = orient(qs[None, :], qd[None, :], ps[:, None])
    b1 = orient(qs[None, :], qd[None, :], (ps + pd)[:, None])
    return bool(np.any((a0 * a1 < 0) & (b0 * b1 < 0)))


def section_distance(p: np.ndarray, q: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Least distance between two polygon regions (0 where they touch or overlap) and a
    nearest point of each, (z, r)."""
    if _crossing(p, q) or inside_loops(q[:1], polygons=[p])[0] or inside_loops(p[:1], polygons=[q])[0]:
        return 0.0, p.mean(axis=0), p.mean(axis=0)
    best, near_p, near_q = math.inf, p[0], q[0]
    for pts, poly, flip in ((q, p, False), (p, q, True)):
        start, d = _segments(poly)
        sq, near = _point_segment(pts, start, d)
        k, j = np.unravel_index(int(np.argmin(sq)), sq.shape)
        if sq[k, j] < best:
            best = float(sq[k, j])
            near_p, near_q = (pts[k], near[k, j]) if flip else (near[k, j], pts[k])
    return math.sqrt(best), near_p, near_q


def distance(a, b, rel: np.ndarray) -> tuple[float, np.ndarray, np.ndarray] | None:
    """(distance, nearest point on a, on b), a's frame, for two bodies on one axis; else None."""
    placed = on_one_axis(a, b, rel)
    if placed is None:
        return None
    d, pa, pb = section_distance(*placed)
    return d, np.array([pa[1], 0.0, pa[0]]), np.array([pb[1], 0.0, pb[0]])


@functools.lru_cache(maxsize=256)
def shrunk(section: Section, by: float = FIT_PROBE_MM) -> tuple[Section, ...]:
    """The half-section shrunk `by` all round (its round offset): a probe's, as loops."""
    plane = np.ascontiguousarray(np.asarray(section, dtype=float)[:, ::-1])  # (r, z), as manifold offsets it
    if polygon_area(plane) < 0:
        plane = plane[::-1].copy()
    loops = csg.offset_round(csg.CrossSection([plane]), -by, 64).to_polygons()  # type: ignore[attr-defined]
    return tuple(tuple((float(z), float(r)) for r, z in loop) for loop in loops)


def probe_touches(probe_body, other, rel: np.ndarray) -> bool | None:
    """Whether `probe_body`'s probe (its `probe_profile`, else its half-section shrunk by
    FIT_PROBE_MM) meets `other`, at `rel` in probe_body's frame; None: not both on one axis."""
    if probe_body.profile is None or other.profile is None:
        return None
    loops = (probe_body.probe_profile,) if probe_body.probe_profile is not None else shrunk(probe_body.profile)
    for loop in loops:
        placed = _placed(loop, other.profile, rel)
        if placed is None:
            return None
        if section_distance(*placed)[0] <= 0.0:
            return True
    return False
