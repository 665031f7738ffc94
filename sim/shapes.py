"""What a roller collides by (`sim.collision`), once for every format: its convex hull, a
capsule on its axis, or a row of spheres on it.  MJCF, URDF, SDF and USD each write these
shapes in their own words (URDF has no capsule: a cylinder and a sphere at each end)."""

from __future__ import annotations

from dataclasses import dataclass

from omniwheel.sim.model import BaseDescription

COLLISIONS = ("hull", "capsule", "spheres")


@dataclass(frozen=True)
class Shape:
    kind: str  # "hull", "capsule" or "sphere"
    radius_m: float = 0.0
    half_length_m: float = 0.0  # a capsule's cylinder, half of it
    z_m: float = 0.0  # its centre on the roller's axis


def collision_shapes(d: BaseDescription, kind: str) -> tuple[Shape, ...]:
    """The shapes a roller of this kind collides by, in its own frame (z its axis)."""
    c = d.collision.rollers[kind]
    if d.roller_geoms == "hull":
        return (Shape("hull"),)
    if d.roller_geoms == "capsule":
        return (Shape("capsule", c.capsule["radius_m"], max(c.capsule["half_length_m"], 1e-6)),)
    if d.roller_geoms == "spheres":
        return tuple(Shape("sphere", r, 0.0, z) for z, r in c.spheres)
    raise ValueError(f"sim.collision must be one of {COLLISIONS}, not {d.roller_geoms!r}")
