"""Tessellation to a chordal tolerance, and the bridge from manifold3d to trimesh.

Every curved edge is cut into chords whose sagitta (the largest distance
between a chord and its arc) keeps the surface within the spec's
`mesh.tolerance` of the exact one.  Triangles grow as 1/tolerance (1/sqrt of it
in each direction); a coarser mesh shows as facets in the contact trace and as
a smaller volume, since vertices lie on the exact surface (inscribed).
"""

from __future__ import annotations

import math

import manifold3d as m3
import numpy as np
import trimesh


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


def to_trimesh(solid: m3.Manifold) -> trimesh.Trimesh:
    """A trimesh view of a manifold, vertices merged as manifold keeps them."""
    mesh = solid.to_mesh()
    return trimesh.Trimesh(vertices=np.asarray(mesh.vert_properties[:, :3], dtype=np.float64),
                           faces=np.asarray(mesh.tri_verts, dtype=np.int64), process=False)


def segment_distances(x: np.ndarray, a: np.ndarray, b: np.ndarray, floor: float = 1e-300,
                      block: int = 256) -> np.ndarray:
    """Least distance from each point x (n, 2) to the segments a[i] -> b[i] (m, 2), in
    blocks of points and per coordinate (numpy's reductions over a length-2 axis are slow),
    with the same floating-point operations as the broadcast form:
    |x - (a + clip(((x - a) . e) / max(e . e, floor), 0, 1) e)|, e = b - a."""
    ax, ay = a[:, 0][None], a[:, 1][None]
    ex, ey = (b - a)[:, 0][None], (b - a)[:, 1][None]
    den = np.maximum(ex * ex + ey * ey, floor)
    out = np.empty(len(x))
    for i in range(0, len(x), block):
        px, py = x[i:i + block, 0][:, None], x[i:i + block, 1][:, None]
        t = np.clip(((px - ax) * ex + (py - ay) * ey) / den, 0.0, 1.0)
        dx, dy = px - (ax + t * ex), py - (ay + t * ey)
        out[i:i + block] = np.sqrt(dx * dx + dy * dy).min(axis=1)
    return out


def inside_loops(points: np.ndarray, polygons=(), circles=()) -> np.ndarray:
    """Which of the points (n, 2) lie inside a region bounded by closed polygons
    ((k, 2), last point not repeated) and circles ((cx, cy, r)): the even-odd rule,
    so loops inside loops are holes."""
    x = np.atleast_2d(np.asarray(points, dtype=float))
    n = np.zeros(len(x), dtype=int)
    for p in polygons:
        q = np.roll(p, -1, axis=0)
        straddle = (p[None, :, 1] > x[:, None, 1]) != (q[None, :, 1] > x[:, None, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            xs = p[None, :, 0] + (x[:, None, 1] - p[None, :, 1]) * (q[None, :, 0] - p[None, :, 0]) / (
                q[None, :, 1] - p[None, :, 1])
        n += np.count_nonzero(straddle & (xs > x[:, None, 0]), axis=1)
    for cx, cy, r in circles:
        n += ((x[:, 0] - cx) ** 2 + (x[:, 1] - cy) ** 2 < r * r).astype(int)
    return n % 2 == 1


def polygon_area(points: np.ndarray) -> float:
    """Signed area (shoelace): positive when counter-clockwise."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
