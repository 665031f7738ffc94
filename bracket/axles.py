"""What a roller turns on: its axle (or a split axle's two pins), its bearings
and spacers, as solids in the roller's own frame (z along its axis, its
middle at the origin).  Sizes and places come from `omniwheel.wheel.rotation`;
every solid is revolved with the roller's own facets, so that a bearing and its
seat, an axle and its bore, coincide facet for facet."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omniwheel.core import csg
from omniwheel.rollers.solids import revolve
from omniwheel.wheel.layout import Layout
from omniwheel.wheel.rotation import RotationDesign, rotation_design

LEAD_CHAMFER = 0.3  # mm at 45 deg: where an axle or a pin enters a bearing's bore or a seat


def _distinct(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The half-section without the repeated points a zero chamfer leaves."""
    out = [points[0]]
    for p in points[1:]:
        if abs(p[0] - out[-1][0]) > 1e-12 or abs(p[1] - out[-1][1]) > 1e-12:
            out.append(p)
    return out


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
        return revolve(np.array(self.profile()), self.segments)

    def profile(self, chamfered: bool = True) -> list[tuple[float, float]]:
        """The (x, r) half-section `solid` is revolved from (x along its axis, in its frame):
        with its lead chamfers (LEAD_CHAMFER at 45 deg) where it enters a bore or a seat: both
        ends of a solid axle, a pin's tip, a through axle's shank behind its thread; the drawing
        states them in a note and draws the section without them."""
        r = self.rotation
        rad = self.diameter / 2
        c = LEAD_CHAMFER if chamfered else 0.0
        if r.shoulder is not None:  # in the roller's frame: the head outside tab a (+z), the thread past tab b
            from omniwheel.wheel.fasteners import MEAN_MAJOR

            sh = r.shoulder
            rh, rt, F = sh.head_diameter / 2, MEAN_MAJOR[sh.thread] / 2, sh.face
            return _distinct([(-F - sh.thread_length, 0.0), (-F - sh.thread_length, rt), (-F, rt), (-F, rad - c),
                              (-F + c, rad), (F, rad), (F, rh), (F + sh.head_length, rh), (F + sh.head_length, 0.0)])
        if r.pin is None:
            h = self.length / 2
            return _distinct([(-h, 0.0), (-h, rad - c), (-h + c, rad), (h - c, rad), (h, rad - c), (h, 0.0)])
        p = r.pin
        return _distinct([(0.0, 0.0), (0.0, p.collar_diameter / 2), (p.collar_length, p.collar_diameter / 2),
                          (p.collar_length, rad), (p.length - c, rad), (p.length, rad - c), (p.length, 0.0)])

    @property
    def volume(self) -> float:
        """The solid's exact volume, mm3: each edge of its half-section swept round the axis
        (a frustum, pi dx (r1^2 + r1 r2 + r2^2) / 3)."""
        pts = self.profile()
        return abs(sum(math.pi * (x2 - x1) * (r1 * r1 + r1 * r2 + r2 * r2) / 3
                       for (x1, r1), (x2, r2) in zip(pts, pts[1:] + pts[:1])))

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
        profile = self.bearing_probe_profile(by)
        return None if profile is None else revolve(np.array(profile), self.segments)

    def _bearing_ring(self, by: float, outside_by: float) -> csg.Manifold | None:
        profile = self.bearing_profile(by, outside_by)
        return None if profile is None else revolve(np.array(profile), self.segments)

    def bearing_profile(self, by: float = 0.0, outside_by: float = 0.0) -> list[tuple[float, float]] | None:
        """The bearing's envelope ring as an (x, r) half-section in its frame, shrunk `by` on every
        face and `outside_by` on its outside (its probe's); None: no bearing."""
        b, rings = self.rotation.bearing, self.rotation.bearing_rings
        if b is None or rings is None:
            return None
        ri, ro = rings[0] / 2 + by, rings[1] / 2 - outside_by
        return [(-b.B + by, ri), (-b.B + by, ro), (-by, ro), (-by, ri)]

    def bearing_probe_profile(self, by: float) -> list[tuple[float, float]] | None:
        """`bearing_probe`'s half-section."""
        housing = self.rotation.fits[1]
        return self.bearing_profile(by, by + max(housing.shaft_middle - housing.hole_middle, 0.0) / 2)

    def spring_solid(self) -> csg.Manifold | None:
        """A split axle's spring as its envelope, a tube from its inside to its outside over its
        working length, between the pins' collars, centred on the roller's middle (None: no spring)."""
        profile = self.spring_profile()
        return None if profile is None else revolve(np.array(profile), self.segments)

    def spring_profile(self) -> list[tuple[float, float]] | None:
        """`spring_solid`'s (x, r) half-section."""
        sp = self.rotation.spring
        if sp is None:
            return None
        ri, ro, h = sp.mean / 2 - sp.wire / 2, sp.outside / 2, sp.working / 2
        return [(-h, ri), (-h, ro), (h, ro), (h, ri)]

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
