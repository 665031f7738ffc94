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
