"""What a roller turns on: its axle (or a split axle's two pins), its bearings
and spacers, as solids in the roller's own frame (z along its axis, its
middle at the origin).  Sizes and places come from `omniwheel.wheel.rotation`;
every solid is revolved with the roller's own facets, so that a bearing and its
seat, an axle and its bore, coincide facet for facet."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from omniwheel.core import csg
from omniwheel.rollers.solids import revolve
from omniwheel.wheel.layout import Layout
from omniwheel.wheel.rotation import RotationDesign, rotation_design


@dataclass(frozen=True)
class AxleDesign:
    kind: str
    rotation: RotationDesign
    segments: int  # facets round it: the same as its roller's, so that the meshes coincide

    @property
    def diameter(self) -> float:
        return self.rotation.axle_diameter

    @property
    def split(self) -> bool:
        return self.rotation.split

    @property
    def length(self) -> float:
        """A solid axle tip to tip, or one pin collar to tip."""
        r = self.rotation
        if r.shoulder is not None:
            return r.shoulder.length
        return r.pin.length if r.pin else r.axle_length

    def solid(self) -> csg.Manifold:
        """A solid axle centred on its frame, or a pin in its own frame: the
        collar's inner face at z = 0, the tip at +length."""
        r = self.rotation
        rad = self.diameter / 2
        if r.pin is None and r.shoulder is None:
            return csg.Manifold.cylinder(self.length, rad, rad, self.segments, center=True)
        return revolve(np.array(self.profile()), self.segments)

    def profile(self) -> list[tuple[float, float]]:
        """The (x, r) half-section `solid` is revolved from (x along its axis, in its frame)."""
        r = self.rotation
        rad = self.diameter / 2
        if r.shoulder is not None:  # in the roller's frame: the head outside tab a (+z), the thread past tab b
            from omniwheel.wheel.fasteners import MEAN_MAJOR

            sh = r.shoulder
            rh, rt, F = sh.head_diameter / 2, MEAN_MAJOR[sh.thread] / 2, sh.face
            return [(-F - sh.thread_length, 0.0), (-F - sh.thread_length, rt), (-F, rt), (-F, rad), (F, rad), (F, rh),
                    (F + sh.head_length, rh), (F + sh.head_length, 0.0)]
        if r.pin is None:
            h = self.length / 2
            return [(-h, 0.0), (-h, rad), (h, rad), (h, 0.0)]
        p = r.pin
        return [(0.0, 0.0), (0.0, p.collar_diameter / 2), (p.collar_length, p.collar_diameter / 2),
                (p.collar_length, rad), (p.length, rad), (p.length, 0.0)]

    def pin_placements(self) -> tuple[tuple[float, int], ...]:
        """(roller-local z of the pin's frame origin, +1 or -1 along the roller's axis) of both pins."""
        p = self.rotation.pin
        start = p.inner - p.collar_length
        return ((start, 1), (-start, -1))

    def spacer_profile(self) -> list[tuple[float, float]]:
        """The spacer's (x, r) half-section in its own frame: its face against the inner ring at x = 0."""
        sp = self.rotation.spacer
        return [(0.0, sp.bore / 2), (0.0, sp.outside / 2), (sp.thickness, sp.outside / 2), (sp.thickness, sp.bore / 2)]

    def spacer_solid(self) -> csg.Manifold:
        """A spacer in its own frame: its face against the inner ring at z = 0, the rest in z > 0."""
        return revolve(np.array(self.spacer_profile()), self.segments)

    def bearing_solid(self) -> csg.Manifold | None:
        """A bearing as its envelope ring, in its own frame: its outer face at z = 0, the rest in z < 0."""
        return self._bearing_ring(0.0, 0.0)

    def bearing_probe(self, by: float) -> csg.Manifold | None:
        """The bearing shrunk `by` on every face, and its outside by its interference in the
        seat as well (both modelled at their middles): touching nothing, it proves its fits."""
        housing = self.rotation.fits[1]
        interference = max(housing.shaft_middle - housing.hole_middle, 0.0) / 2
        return self._bearing_ring(by, by + interference)

    def _bearing_ring(self, by: float, outside_by: float) -> csg.Manifold | None:
        b, rings = self.rotation.bearing, self.rotation.bearing_rings
        if b is None or rings is None:
            return None
        ri, ro = rings[0] / 2 + by, rings[1] / 2 - outside_by
        return revolve(np.array([(-b.B + by, ri), (-b.B + by, ro), (-by, ro), (-by, ri)]), self.segments)

    def end_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Roller-local frames of the two ends: origin on the end face the bearing
        sits in, z pointing out of the roller (the left end turned over)."""
        x = self.rotation.face_x
        right = np.eye(4)
        right[2, 3] = x
        left = np.diag([1.0, -1.0, -1.0, 1.0])
        left[2, 3] = -x
        return right, left


def axle_design(layout: Layout, kind: str, segments: int) -> AxleDesign:
    return AxleDesign(kind=kind, rotation=rotation_design(layout, kind), segments=segments)
