"""Roller solids: the turned aluminium barrel (bore, cups) and its cover sleeve.

Both are solids of revolution about the roller's own axis (a spinning roller
must stay one), built by revolving an exact profile polygon in manifold3d.
Roller-local frame: z along the axis, the roller's middle at the origin, x the
wheel's radial direction at the roller (the layout's `RollerPlacement.pose`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omniwheel.core import csg
from omniwheel.core.meshing import circle_segments, polygon_area
from omniwheel.rollers.canal import CanalCurve
from omniwheel.rollers.profile import BarrelCurve
from omniwheel.wheel.layout import Layout
from omniwheel.wheel.rotation import rotation_design


@dataclass(frozen=True)
class RollerDesign:
    """Everything that shapes one kind of roller, read from the layout."""

    kind: str
    length: float
    metal: BarrelCurve | CanalCurve  # profile of the aluminium barrel (metal envelope)
    running: BarrelCurve | CanalCurve  # profile of the covered running surface
    cup_radius: float  # 0 when there is no cup
    cup_depth: float
    seat_x: float  # the end face the bearing seats open in (the cup floor when there is a cup)
    seat_radius: float  # the bearing's housing (a plain bore's land)
    seat_depth: float
    relief_radius: float  # the bore between the two seats
    segments: int  # facets round the axis at the spec's mesh tolerance: shared by its axle and seats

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

    def envelope_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the space no fixed part may enter: the covered
        roller with what turns inside it (bearings, the axle's run), open only
        where its cups are."""
        h = self.length / 2
        if self.cup_depth > 0:
            xf = self.seat_x
            inner = [(h, self.cup_radius), (xf, self.cup_radius), (xf, 0.0), (-xf, 0.0), (-xf, self.cup_radius),
                     (-h, self.cup_radius)]
        else:
            inner = [(h, 0.0), (-h, 0.0)]
        return np.vstack([self.running.points(tolerance), inner])

    def slab_shadow(self, offset: float, half: float, tolerance: float) -> csg.CrossSection | None:
        """The envelope's shadow on a plane parallel to the axis, of the part of it within
        `half` of that plane, the axis `offset` from it; in (x along the axis, y across).

        A point (x, y) of the plane is shadowed when some height w with |w - offset| <= half
        puts (x, sqrt(y^2 + w^2)) inside the envelope's meridian region, which at x runs from
        the cup's radius (0 outside the cups) to the running profile's: so |y| reaches
        sqrt(r^2 - dmin^2) and, in a cup, |y| of at least sqrt(Rc^2 - dmax^2) (dmin, dmax the
        slab's nearest and farthest heights from the axis): the channel a bracket's finger
        reaches the big axle's seat through.  None when the slab misses the roller."""
        dmin, dmax = max(abs(offset) - half, 0.0), abs(offset) + half
        if dmin >= self.running.max_radius:
            return None
        p = self.running.points(tolerance)
        y = np.sqrt(np.maximum(p[:, 1] ** 2 - dmin**2, 0.0))
        band = csg.CrossSection([np.vstack([np.column_stack([p[:, 0], -y]),  # counter-clockwise
                                           np.column_stack([p[::-1, 0], y[::-1]])])])
        if self.cup_depth > 0 and self.cup_radius > dmax:
            w, h = math.sqrt(self.cup_radius**2 - dmax**2), self.length / 2
            right = csg.CrossSection.square([h + 1.0 - self.seat_x, 2 * w]).translate((self.seat_x, -w))
            cut = right + right.mirror((1.0, 0.0))
            band = band - cut
        return band

    def barrel_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the running surface as a solid barrel (cups and bore
        filled): convex, the collision hull a simulator needs."""
        h = self.length / 2
        return np.vstack([self.running.points(tolerance), [(h, 0.0), (-h, 0.0)]])

    def _inner(self, h: float) -> list[tuple[float, float]]:
        return self.inner_points()

    def inner_points(self) -> list[tuple[float, float]]:
        """The metal's inside, (x, r) from the right-hand end face to the left-hand one:
        cup, bearing seat, relief bore and back."""
        h, xf, dep = self.length / 2, self.seat_x, self.seat_depth
        right = [(xf, self.seat_radius), (xf - dep, self.seat_radius), (xf - dep, self.relief_radius)]
        if self.cup_depth > 0:
            right = [(h, self.cup_radius), (xf, self.cup_radius)] + right
        return right + [(-x, r) for x, r in reversed(right)]

    def inner_radius(self, ax: np.ndarray) -> np.ndarray:
        """Radius of the metal's inside at |x| = ax (inside the roller's length)."""
        r = np.where(ax > self.seat_x - self.seat_depth, self.seat_radius, self.relief_radius)
        return np.where(ax > self.seat_x, self.cup_radius, r) if self.cup_depth > 0 else r

    def cover_outline(self, tolerance: float) -> np.ndarray:
        """Closed (x, r) polygon of the cover sleeve: running surface out, barrel back."""
        return np.vstack([self.running.points(tolerance), self.metal.points(tolerance)[::-1]])

    def metal_contour(self, tolerance: float = 1e-3) -> list[tuple[float, float, float]]:
        """The metal's half-section as it is turned: (x, r, bulge), closed, the barrel
        and fillets true arcs (or, for a barrel that is no arc, chords within `tolerance`
        whose vertices lie on it), the cups, seats and bore straight."""
        return self.metal_section(tolerance)[0]

    def metal_section(self, tolerance: float = 1e-3) -> tuple[list[tuple[float, float, float]], tuple[tuple[int, int]]]:
        """`metal_contour(tolerance)` and where the barrel's vertices lie in it (first, last index)."""
        inner = self.inner_points()
        barrel = self.metal.path(tolerance)
        return [(*inner[-1], 0.0), *barrel, *((x, r, 0.0) for x, r in inner[:-1])], ((1, len(barrel)),)

    def cover_contour(self, tolerance: float = 1e-3) -> list[tuple[float, float, float]]:
        """The cover sleeve's half-section: the running surface out, the barrel back."""
        return self.cover_section(tolerance)[0]

    def cover_section(self, tolerance: float = 1e-3
                      ) -> tuple[list[tuple[float, float, float]], tuple[tuple[int, int], tuple[int, int]]]:
        """`cover_contour(tolerance)` and where the running surface's and the barrel's vertices lie in it."""
        running, barrel = self.running.path(tolerance), self.metal.path(tolerance)
        n = len(running)
        return [*running, *reversed_path(barrel)], ((0, n - 1), (n, n + len(barrel) - 1))

    def metal_volume(self) -> float:
        """Exact volume of the aluminium part (swept profile less bore and cups)."""
        relief_len = 2 * (self.seat_x - self.seat_depth)
        return (self.metal.swept_volume() - 2 * math.pi * self.cup_radius**2 * self.cup_depth
                - 2 * math.pi * self.seat_radius**2 * self.seat_depth - math.pi * self.relief_radius**2 * relief_len)

    def cover_volume(self) -> float:
        return self.running.swept_volume() - self.metal.swept_volume()

    @property
    def sleeve_stretch(self) -> float:
        """How far a cover made as a sleeve would have to stretch round (its bore's hoop strain)
        to be slid on from an end past the barrel's largest diameter: why the covers are cast
        in place."""
        return self.metal.max_radius / self.metal.end_radius - 1


def reversed_path(path: list[tuple[float, float, float]]) -> list[tuple[float, float, float]]:
    """An open (x, r, bulge) path run backwards: each edge's bulge moves to its
    other end and changes sign; the new last vertex's bulge is 0."""
    pts = [(x, r) for x, r, _ in path][::-1]
    bulges = [-b for _, _, b in path[:-1]][::-1] + [0.0]
    return [(x, r, b) for (x, r), b in zip(pts, bulges)]


def barrel_curves(layout: Layout, kind: str) -> tuple[BarrelCurve, BarrelCurve]:
    """An in-plane roller's metal and running profiles: arcs of the two envelope circles."""
    placement = layout.roller(kind)
    h, d, f = placement.length_mm / 2, placement.axis_distance_mm, layout.spec.rollers.edge_fillet
    return BarrelCurve(layout.metal_radius_mm, d, h, f), BarrelCurve(layout.running_radius_mm, d, h, f)


def canal_curves(layout: Layout, kind: str) -> tuple[CanalCurve, CanalCurve]:
    """A leaning roller's: the canal surfaces of the metal and the running cylinders."""
    placement = layout.roller(kind)
    h, d = placement.length_mm / 2, placement.axis_distance_mm
    lean = math.radians(layout.kind(kind).lean_deg)
    metal, running = (CanalCurve(R, d, lean, h) for R in (layout.metal_radius_mm, layout.running_radius_mm))
    return metal, running


def roller_design(layout: Layout, kind: str) -> RollerDesign:
    """A roller's exact design: its profiles as its wheel's type shapes them, its seats."""
    spec = layout.spec
    placement = layout.roller(kind)
    k = layout.kind(kind)
    rotation = rotation_design(layout, kind)
    # inside a facet the profile's sagitta and the revolution's add up: give each half
    tol = spec.mesh.tolerance / 2
    metal, running = layout.wheel_type.roller_curves(layout, kind)
    return RollerDesign(
        kind=kind, length=placement.length_mm, metal=metal, running=running,
        segments=circle_segments(running.max_radius, tol),
        cup_radius=k.cup_radius if k.has_cup else 0.0,
        cup_depth=k.cup_depth,
        seat_x=rotation.face_x, seat_radius=rotation.seat_radius, seat_depth=rotation.seat_depth,
        relief_radius=rotation.relief_radius,
    )


def _revolving_plane(outline_xr: np.ndarray) -> np.ndarray:
    """An (x, r) half-section as manifold revolves it: (r, x) points (X = r, Y = the axis),
    anticlockwise."""
    pts = np.ascontiguousarray(np.asarray(outline_xr, dtype=float)[:, ::-1])
    return pts[::-1].copy() if polygon_area(pts) < 0 else pts


def revolve(outline_xr: np.ndarray, segments: int) -> csg.Manifold:
    """Revolve an (x, r) half-section about the x axis into a solid along local z."""
    return csg.revolve(csg.CrossSection([_revolving_plane(outline_xr)]), segments)


@dataclass(frozen=True)
class RollerSolids:
    design: RollerDesign
    metal: csg.Manifold
    cover: csg.Manifold | None
    body: csg.Manifold  # metal and cover as one: what the spinning roller occupies
    envelope: csg.Manifold  # the body with its bore filled: where no bracket may go
    body_profile: tuple[tuple[float, float], ...]  # the (x, r) half-section `body` is revolved from

    @property
    def segments(self) -> int:
        return self.design.segments


def swept_section(outline_xr: np.ndarray, reach: float) -> csg.CrossSection:
    """An (x, r) half-section swept `reach` both ways along the axis, in manifold's (r, x)
    plane: its copies at -reach and +reach and every edge's parallelogram, read by the
    positive rule (their union).  That is the whole Minkowski sum: a point whose segment
    of +-reach meets the section either has an end in it or crosses an edge."""
    pts = _revolving_plane(outline_xr)
    shift = np.array([0.0, reach])
    loops = [pts - shift, pts + shift]
    for p, q in zip(pts, np.roll(pts, -1, axis=0)):
        if abs(q[0] - p[0]) > 1e-12:  # an edge along the axis sweeps no area
            quad = np.array([p - shift, q - shift, q + shift, p + shift])
            loops.append(quad if polygon_area(quad) > 0 else quad[::-1])
    return csg.positive([np.ascontiguousarray(loop) for loop in loops])


def swept_body(layout: Layout, design: RollerDesign, reach: float,
               along: tuple[float, float] | None = None) -> csg.Manifold:
    """The covered body wherever along its axis it may float (+-`reach`): two neighbours'
    swept bodies are apart exactly when the rollers are, however each floats.  `along`
    keeps only the stretch of the axis between those two x (the same facets there)."""
    section = swept_section(design.body_outline(layout.spec.mesh.tolerance / 2), reach)
    if along is not None:
        lo, hi = along
        section = section ^ csg.CrossSection([np.array([[0.0, lo], [1e4, lo], [1e4, hi], [0.0, hi]])])
    return csg.revolve(section, design.segments)


def swept_extent(layout: Layout, design: RollerDesign, reach: float) -> tuple[float, float, float]:
    """The swept body's least and most x along its axis and its largest radius."""
    pts = np.vstack(swept_section(design.body_outline(layout.spec.mesh.tolerance / 2), reach).to_polygons())
    return float(pts[:, 1].min()), float(pts[:, 1].max()), float(pts[:, 0].max())


def body_solid(layout: Layout, design: RollerDesign) -> csg.Manifold:
    """A roller's covered body alone, revolved as `roller_solids` revolves it: what the
    checks that need no barrel or cover of their own measure (the neighbours' clearance)."""
    return revolve(design.body_outline(layout.spec.mesh.tolerance / 2), design.segments)


def roller_solids(layout: Layout, kind: str) -> RollerSolids:
    design = roller_design(layout, kind)
    tol = layout.spec.mesh.tolerance / 2  # as `roller_design` shares it between profile and revolution
    segments = design.segments
    metal = revolve(design.metal_outline(tol), segments)
    cover = revolve(design.cover_outline(tol), segments) if design.has_cover else None
    outline = design.body_outline(tol)
    body = revolve(outline, segments)
    envelope = revolve(design.envelope_outline(tol), segments)
    return RollerSolids(design=design, metal=metal, cover=cover, body=body, envelope=envelope,
                        body_profile=tuple((float(x), float(r)) for x, r in outline))
