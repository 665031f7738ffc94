"""Roller solids: the turned aluminium barrel (bore, cups) and its cover sleeve.

Both are solids of revolution about the roller's own axis (a spinning roller
must stay one), built by revolving an exact profile polygon in manifold3d.
Roller-local frame: z along the axis, the roller's middle at the origin, x the
wheel's radial direction at the roller (the layout's `RollerPlacement.pose`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d as m3
import numpy as np

from ..meshing import circle_segments, polygon_area
from ..wheel.layout import Layout
from .profile import BarrelCurve


@dataclass(frozen=True)
class RollerDesign:
    """Everything that shapes one kind of roller, read from the layout."""

    kind: str
    length: float
    metal: BarrelCurve  # profile of the aluminium barrel (metal envelope)
    running: BarrelCurve  # profile of the covered running surface
    bore_radius: float
    cup_radius: float  # 0 when there is no cup
    cup_depth: float

    @property
    def has_cover(self) -> bool:
        return self.running.envelope_radius > self.metal.envelope_radius

    def metal_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the metal's half-section: barrel, end faces, cups, bore."""
        return np.vstack([self.metal.points(tolerance), self._inner(self.length / 2)])

    def body_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the whole covered roller (metal and cover as
        one body): the space it occupies however it spins."""
        h = self.length / 2
        return np.vstack([self.running.points(tolerance), self._inner(h)])

    def barrel_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the running surface as a solid barrel (cups and bore
        filled): convex, the collision hull a simulator needs."""
        h = self.length / 2
        return np.vstack([self.running.points(tolerance), [(h, 0.0), (-h, 0.0)]])

    def _inner(self, h: float) -> list[tuple[float, float]]:
        if self.cup_depth > 0:
            return [(h, self.cup_radius), (h - self.cup_depth, self.cup_radius),
                    (h - self.cup_depth, self.bore_radius), (-h + self.cup_depth, self.bore_radius),
                    (-h + self.cup_depth, self.cup_radius), (-h, self.cup_radius)]
        return [(h, self.bore_radius), (-h, self.bore_radius)]

    def cover_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the cover sleeve: running surface out, barrel back."""
        return np.vstack([self.running.points(tolerance), self.metal.points(tolerance)[::-1]])

    def metal_volume(self) -> float:
        """Exact volume of the aluminium part (swept profile less bore and cups)."""
        bore_len = self.length - 2 * self.cup_depth
        return (self.metal.swept_volume() - math.pi * self.bore_radius**2 * bore_len
                - 2 * math.pi * self.cup_radius**2 * self.cup_depth)

    def cover_volume(self) -> float:
        return self.running.swept_volume() - self.metal.swept_volume()


def roller_design(layout: Layout, kind: str) -> RollerDesign:
    spec = layout.spec
    placement = layout.roller(kind)
    h = placement.length_mm / 2
    f = spec.rollers.edge_fillet
    d = placement.axis_distance_mm
    big = spec.rollers.big
    has_cup = kind == "big" and big.cup_depth > 0
    return RollerDesign(
        kind=kind, length=placement.length_mm,
        metal=BarrelCurve(layout.metal_radius_mm, d, h, f),
        running=BarrelCurve(layout.running_radius_mm, d, h, f),
        bore_radius=spec.axle.diameter / 2,
        cup_radius=big.cup_radius if has_cup else 0.0,
        cup_depth=big.cup_depth if has_cup else 0.0,
    )


def revolve(outline_xr: np.ndarray, segments: int) -> m3.Manifold:
    """Revolve an (x, r) half-section about the x axis into a solid along local z."""
    pts = np.ascontiguousarray(outline_xr[:, ::-1])  # manifold revolves (X=r, Y=axis)
    if polygon_area(pts) < 0:
        pts = pts[::-1].copy()
    return m3.CrossSection([pts]).revolve(circular_segments=segments)


@dataclass(frozen=True)
class RollerSolids:
    design: RollerDesign
    metal: m3.Manifold
    cover: m3.Manifold | None
    body: m3.Manifold  # metal and cover as one: what the spinning roller occupies
    segments: int  # facets around the axis


def roller_solids(layout: Layout, kind: str) -> RollerSolids:
    design = roller_design(layout, kind)
    # inside a facet the profile's sagitta and the revolution's add up: give each half
    tol = layout.spec.mesh.tolerance / 2
    segments = circle_segments(design.running.max_radius, tol)
    metal = revolve(design.metal_outline(tol), segments)
    cover = revolve(design.cover_outline(tol), segments) if design.has_cover else None
    body = revolve(design.body_outline(tol), segments)
    return RollerSolids(design=design, metal=metal, cover=cover, body=body, segments=segments)
