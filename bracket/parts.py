"""Brackets, hub plates and axles as shop parts."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..meshing import to_trimesh
from ..part import Part
from ..rollers.solids import RollerSolids
from ..wheel.layout import Layout
from .axles import AxleDesign, axle_design
from .hub import HubDesign, hub_design, hub_plate_solid
from .plate import TURN_OVER, BracketDesign, bracket_solid, design_bracket

if TYPE_CHECKING:
    from ..rollers.clearance import Prism

PART_NUMBERS = {"bracket": "OW-201", "hub_plate": "OW-202", "axle_big": "OW-301", "axle_small": "OW-302"}


@dataclass(frozen=True)
class StructureDesign:
    """The fixed parts' designs, which exporters (DXF, drilling table) read."""

    bracket: BracketDesign
    hub: HubDesign
    axles: dict[str, AxleDesign]


def design_structure(layout: Layout, rollers: dict[str, RollerSolids]) -> StructureDesign:
    return StructureDesign(bracket=design_bracket(layout, rollers, 0), hub=hub_design(layout),
                           axles={k: axle_design(layout, k, rollers[k].segments) for k in ("big", "small")})


def structure_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    s = layout.spec
    tol = s.mesh.tolerance
    al = s.materials.aluminium_density
    n = len(layout.rollers)
    bracket = to_trimesh(bracket_solid(design.bracket))
    lo, hi = bracket.bounds
    hub = to_trimesh(hub_plate_solid(design.hub, tol))
    parts = [
        Part(name="bracket", part_number=PART_NUMBERS["bracket"],
             title="roller bracket, laser cut, 2 edge holes (alternate junctions turned over)",
             material="aluminium 6082", density_g_cm3=al, quantity=n, mesh=bracket,
             exact_volume_mm3=float(bracket.volume),
             stock=f"{s.bracket.thickness:g} mm aluminium plate, blank {math.ceil(hi[0] - lo[0] + 4)} x "
                   f"{math.ceil(hi[1] - lo[1] + 4)} mm"),
        Part(name="hub_plate", part_number=PART_NUMBERS["hub_plate"],
             title=(f"hub side plate, laser cut, D{design.hub.bore_diameter:g} bore with a {design.hub.key.width:g} JS9 "
                    f"keyway {design.hub.key.hub_depth:g} deep (DIN 6885)" if design.hub.key else
                    f"hub side plate, laser cut, D{design.hub.bore_diameter:g} bore with a "
                    f"{design.hub.flat_depth:g} mm flat"), material="aluminium 6082", density_g_cm3=al, quantity=2,
             mesh=hub, exact_volume_mm3=float(hub.volume),
             stock=f"{s.hub.plate_thickness:g} mm aluminium plate, blank "
                   f"{math.ceil(2 * design.hub.plate_radius + 4)} x {math.ceil(2 * design.hub.plate_radius + 4)} mm"),
    ]
    for kind, axle in design.axles.items():
        mesh = to_trimesh(axle.solid())
        parts.append(Part(
            name=f"axle_{kind}", part_number=PART_NUMBERS[f"axle_{kind}"],
            title=f"{kind} roller axle D{axle.diameter:g} x {axle.length:.2f} mm", material="stainless steel 1.4305",
            density_g_cm3=s.materials.axle_density, quantity=s.wheel.pairs, mesh=mesh,
            exact_volume_mm3=math.pi * (axle.diameter / 2) ** 2 * axle.length,
            stock=f"stainless rod D{axle.diameter:g} h8, cut to {axle.length:.2f} mm"))
    return parts


def structure_prisms(layout: Layout, design: StructureDesign) -> dict[str, Prism]:
    """The exact shapes of the plates, by placement name, for the exact clearance:
    each bracket's designed outline and the hub plates' true circles."""
    from ..rollers.clearance import Prism

    t = layout.spec.bracket.thickness
    polygons = tuple(np.asarray(p, dtype=float) for p in design.bracket.outline.to_polygons())
    out = {}
    for j in layout.junctions:
        pose = j.pose() if j.hand > 0 else j.pose() @ TURN_OVER
        out[f"bracket_{j.index:02d}"] = Prism(polygons, (), pose, (-t / 2, t / 2))
    hub = design.hub
    circles = ((0.0, 0.0, hub.plate_radius), *((float(x), float(y), hub.bolt_diameter / 2)
                                               for x, y in hub.bolt_centres()))
    bore = (hub.bore_outline(layout.spec.mesh.tolerance),)  # far from every roller: its chords cannot matter
    pt = hub.plate_thickness
    out["hub_plate_a"] = Prism(bore, circles, np.eye(4), (t / 2, t / 2 + pt))
    out["hub_plate_b"] = Prism(bore, circles, np.eye(4), (-t / 2 - pt, -t / 2))
    return out
