"""Roller axles: each runs through its roller's bore and ends in a seat of the
bracket at either end, `bracket.engagement` deep past the clearance gap."""

from __future__ import annotations

from dataclasses import dataclass

import manifold3d as m3

from ..meshing import circle_segments
from ..wheel.layout import Layout
from .plate import design_clearance


@dataclass(frozen=True)
class AxleDesign:
    kind: str
    diameter: float
    length: float  # tip to tip

    def solid(self, tolerance: float) -> m3.Manifold:
        """Along local z, centred on the roller's middle (the roller's own frame)."""
        r = self.diameter / 2
        return m3.Manifold.cylinder(self.length, r, r, circle_segments(r, tolerance / 2), center=True)


def axle_design(layout: Layout, kind: str) -> AxleDesign:
    s = layout.spec
    r = layout.roller(kind)
    face = r.length_mm / 2 - (s.rollers.big.cup_depth if kind == "big" else 0.0)
    reach = face + design_clearance(layout) + s.bracket.engagement
    return AxleDesign(kind=kind, diameter=s.axle.diameter, length=2 * reach)
