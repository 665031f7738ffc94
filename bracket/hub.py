"""The hub: two side plates clamping the bracket bases, and where the brackets sit.

The plates lie outside the brackets' slab (|z| > t/2).  A spinning roller's
surface at height z = t/2 comes closest to the wheel axis at the roller's
middle, at d - sqrt(r0^2 - (t/2)^2) (d its axis distance, r0 its largest
covered radius): the plates stop the clearance short of the nearest of those.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import manifold3d as m3
import numpy as np

from ..errors import DesignError
from ..meshing import circle_segments
from ..wheel.layout import Layout

EDGE_DISTANCE = 1.5  # a bolt hole's centre keeps this many hole diameters from every edge


@dataclass(frozen=True)
class HubDesign:
    plate_radius: float  # mm, rounded down to 0.1 mm
    plate_thickness: float
    bore_diameter: float
    bolt_diameter: float
    bolt_radii: tuple[float, float]  # radii of the two bolts of every bracket base
    bracket_angles: tuple[float, ...]  # rad, the bisector of each junction's rollers
    z_faces: tuple[float, float]  # inner faces of the two plates (the brackets' faces)
    nearest_roller_mm: float  # in-plane radius of the nearest roller point at a plate face

    def bracket_angle(self, junction: int) -> float:
        return self.bracket_angles[junction]

    def bolt_centres(self) -> np.ndarray:
        """(n, 2) centres of every bolt hole in the wheel frame."""
        return np.array([(r * math.cos(a), r * math.sin(a)) for a in self.bracket_angles for r in self.bolt_radii])


def hub_design(layout: Layout) -> HubDesign:
    s = layout.spec
    half = s.bracket.thickness / 2
    nearest = min(r.axis_distance_mm - math.sqrt((r.running_diameter_mm / 2) ** 2 - half**2)
                  for r in layout.rollers[:2])
    radius = math.floor((nearest - s.bracket.clearance - s.mesh.tolerance) * 10) / 10
    base = s.bracket.base_length
    edge = EDGE_DISTANCE * s.hub.bolt_diameter  # from each end of the base, and from the plates' rim
    bolts = (radius - edge, radius - base + edge)
    least = s.hub.bolt_diameter + max(1.0, s.bracket.thickness / 2)  # centre to centre: a hole and a web
    if bolts[0] - bolts[1] < least - 1e-9:
        raise DesignError("bracket base", f"two {s.hub.bolt_diameter:g} mm bolts {EDGE_DISTANCE:g} diameters from "
                          f"its ends need bracket.base_length >= {2 * edge + least:.2f} mm, it is {base:g} mm")
    inner = bolts[1] - s.hub.bolt_diameter / 2 - s.bracket.wall
    if inner <= s.hub.bore_diameter / 2 + s.bracket.wall:
        raise DesignError("hub plate", f"the plates must stay inside radius {radius:.1f} mm to clear the rollers, "
                          f"which leaves no room for a {base:g} mm bracket base round a "
                          f"{s.hub.bore_diameter:g} mm bore")
    n = len(layout.rollers)
    angles = tuple((2 * j + 1) * math.pi / n for j in range(n))
    return HubDesign(plate_radius=radius, plate_thickness=s.hub.plate_thickness,
                     bore_diameter=s.hub.bore_diameter, bolt_diameter=s.hub.bolt_diameter,
                     bolt_radii=bolts, bracket_angles=angles, z_faces=(half, -half),
                     nearest_roller_mm=nearest)


def hub_outline(hub: HubDesign, tolerance: float) -> m3.CrossSection:
    """The plate's outline with its bore and bolt holes, wheel frame."""
    disc = m3.CrossSection.circle(hub.plate_radius, circle_segments(hub.plate_radius, tolerance))
    holes = [m3.CrossSection.circle(hub.bore_diameter / 2, circle_segments(hub.bore_diameter / 2, tolerance))]
    segs = circle_segments(hub.bolt_diameter / 2, tolerance)
    holes += [m3.CrossSection.circle(hub.bolt_diameter / 2, segs).translate(tuple(c)) for c in hub.bolt_centres()]
    return disc - m3.CrossSection.batch_boolean(holes, m3.OpType.Add)


def hub_plate_solid(hub: HubDesign, tolerance: float) -> m3.Manifold:
    """One plate, its inner face on z = 0 and its body in z > 0 (the part's own frame)."""
    return hub_outline(hub, tolerance).extrude(hub.plate_thickness)
