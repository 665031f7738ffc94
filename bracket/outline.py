"""A laser-cut plate's rules and the measures of its outline that the design and
the manufacturability checks share: its narrowest web and its narrowest slot,
exact on its segments."""

from __future__ import annotations

import math

import numpy as np

from omniwheel.core import csg
from omniwheel.core.meshing import inside_loops, polygon_area, segment_distances


def least_feature(thickness: float) -> float:
    """Least web and least slot a laser cuts cleanly in a plate this thick: half the
    thickness, and never under 1 mm."""
    return max(1.0, thickness / 2)


def laser_cuts(diameter: float, thickness: float) -> bool:
    """A laser cuts a round hole cleanly only when it is at least as wide as the plate is thick."""
    return diameter >= thickness


def least_web(cs: csg.CrossSection, reach: float) -> float:
    """The narrowest web of the plate: the least distance between two points of
    its outline whose midpoint lies inside it, on different loops (a hole and an
    edge) or far apart along one loop (more than pi * reach, so that the two
    sides of an ordinary corner do not count)."""
    return _least_across(cs, reach, inside=True, outer_only=False)


def least_slot(cs: csg.CrossSection, reach: float) -> float:
    """The narrowest slot: the same across the outside of the outer outline."""
    return _least_across(cs, reach, inside=False, outer_only=True)


def _least_across(cs: csg.CrossSection, reach: float, inside: bool, outer_only: bool) -> float:
    """Exact on the outline's segments: for every pair of segments on different
    loops, or far apart along one, the least distance between them (in the plane
    two segments that do not cross are nearest at an end of one of them), kept
    when the midpoint of their nearest points lies inside (a web) or outside (a
    slot) the plate.  A plate with neither reports its largest extent."""
    polys = [np.asarray(p, dtype=float) for p in cs.to_polygons()]
    outer = max(polys, key=lambda p: abs(polygon_area(p)))
    loops = [outer] if outer_only else polys
    a = np.vstack(loops)
    b = np.vstack([np.roll(p, -1, axis=0) for p in loops])
    loop = np.concatenate([np.full(len(p), k) for k, p in enumerate(loops)])
    length = np.linalg.norm(b - a, axis=1)
    start = np.concatenate([np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.roll(p, -1, axis=0) - p,
                                                                          axis=1))[:-1]]) for p in loops])
    total = np.concatenate([np.full(len(p), np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1).sum())
                            for p in loops])
    mid_s = start + length / 2
    centre = (a + b) / 2
    lo, hi = outer.min(axis=0), outer.max(axis=0)
    best = float(np.linalg.norm(hi - lo))
    n = len(a)
    for i0 in range(0, n, 256):
        i = np.arange(i0, min(n, i0 + 256))[:, None]
        j = np.arange(n)[None, :]
        sep = np.abs(mid_s[i] - mid_s[j])
        sep = np.minimum(sep, total[i] - sep) - (length[i] + length[j]) / 2
        far = (loop[i] != loop[j]) | (sep > math.pi * reach)
        ii, jj = np.nonzero(far)
        ii = ii + i0
        # no two points of a pair lie nearer than the segments' centres less half of each
        # length: pairs are measured in the order of that bound, until it passes the best
        apart = centre[ii] - centre[jj]
        bound = np.hypot(apart[:, 0], apart[:, 1]) - (length[ii] + length[jj]) / 2
        by_bound = np.argsort(bound, kind="stable")
        for chunk in range(0, len(by_bound), PAIR_CHUNK):
            c = by_bound[chunk:chunk + PAIR_CHUNK]
            c = c[bound[c] < best * (1 + 1e-9) + 1e-12]
            if c.size == 0:
                break
            best = _least_counted(a, b, polys, inside, ii[c], jj[c], best)
    return best


PAIR_CHUNK = 2048  # pairs of segments measured at once


def _least_counted(a, b, polys, inside: bool, ii: np.ndarray, jj: np.ndarray, best: float) -> float:
    """The least distance under `best` between segments ii and jj whose nearest points'
    midpoint lies inside the plate (or outside), or `best`."""
    d, p, q = _segment_distance(a[ii], b[ii], a[jj], b[jj])
    keep = d < best
    if not keep.any():
        return best
    d, p, q = d[keep], p[keep], q[keep]
    order = np.argsort(d, kind="stable")
    for batch in range(0, len(order), 4096):  # nearest first: the first that counts is the least
        k = order[batch:batch + 4096]
        mid = (p[k] + q[k]) / 2
        off = _off_boundary(a, b, mid)  # a midpoint on the outline itself is neither
        hit = np.flatnonzero((inside_loops(mid, polys) == inside) & off)
        if hit.size:
            return min(best, float(d[k[hit[0]]]))
    return best


def _off_boundary(a: np.ndarray, b: np.ndarray, x: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """Which points lie farther than eps from every segment a[i] -> b[i]."""
    return segment_distances(x, a, b) > eps


def _segment_distance(a1, b1, a2, b2):
    """Least distance between 2D segments that do not cross, and the nearest points on each."""
    def to_segment(x, a, b):
        e = b - a
        t = np.clip(((x - a) * e).sum(axis=1) / np.maximum((e * e).sum(axis=1), 1e-300), 0.0, 1.0)
        y = a + t[:, None] * e
        return np.linalg.norm(x - y, axis=1), y

    cands = []
    for x, a, b, first in ((a1, a2, b2, True), (b1, a2, b2, True), (a2, a1, b1, False), (b2, a1, b1, False)):
        d, y = to_segment(x, a, b)
        cands.append((d, x, y) if first else (d, y, x))
    d = np.stack([c[0] for c in cands])
    k = np.argmin(d, axis=0)
    rows = np.arange(len(k))
    p = np.stack([c[1] for c in cands])[k, rows]
    q = np.stack([c[2] for c in cands])[k, rows]
    # parallel segments side by side are nearest all along their overlap: witness its middle,
    # not a corner (whose midpoint would lie on the outline)
    e1, e2 = b1 - a1, b2 - a2
    n1 = np.maximum((e1 * e1).sum(axis=1), 1e-300)
    cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    t2a = ((a2 - a1) * e1).sum(axis=1) / n1
    t2b = ((b2 - a1) * e1).sum(axis=1) / n1
    t0 = np.clip(np.minimum(t2a, t2b), 0, 1)
    t1 = np.clip(np.maximum(t2a, t2b), 0, 1)
    par = (np.abs(cross) <= 1e-12 * np.sqrt(n1 * (e2 * e2).sum(axis=1))) & (t1 > t0)
    if par.any():
        pm = a1[par] + ((t0[par] + t1[par]) / 2)[:, None] * e1[par]
        _, qm = to_segment(pm, a2[par], b2[par])
        p[par], q[par] = pm, qm
    return d[k, rows], p, q
