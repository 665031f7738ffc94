"""Roller axles: each runs through its roller's bore and ends in a seat of the
bracket at either end, `bracket.engagement` deep past the clearance gap."""

from __future__ import annotations

from dataclasses import dataclass

import manifold3d as m3

from ..wheel.layout import Layout
from .plate import design_clearance


@dataclass(frozen=True)
class AxleDesign:
    kind: str
    diameter: float
    length: float  # tip to tip
    segments: int  # facets round it: the same as its roller's bore, so the two meshes coincide

    def solid(self) -> m3.Manifold:
        """Along local z, centred on the roller's middle (the roller's own frame)."""
        r = self.diameter / 2
        return m3.Manifold.cylinder(self.length, r, r, self.segments, center=True)


def axle_design(layout: Layout, kind: str, segments: int) -> AxleDesign:
    s = layout.spec
    r = layout.roller(kind)
    face = r.length_mm / 2 - (s.rollers.big.cup_depth if kind == "big" else 0.0)
    reach = face + design_clearance(layout) + s.bracket.engagement
    return AxleDesign(kind=kind, diameter=s.axle.diameter, length=2 * reach, segments=segments)
