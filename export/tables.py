"""The shop's tables: the bill of materials and the bracket's drilling table (CSV)."""

from __future__ import annotations

import csv
import io
import math
from typing import TYPE_CHECKING

from ..bracket.outline import laser_cuts

if TYPE_CHECKING:
    from ..pipeline import BuildResult


def _csv(rows: list[list]) -> bytes:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue().encode("utf-8")


def bom_csv(result: "BuildResult") -> bytes:
    s = result.spec
    rows = [["part_number", "name", "description", "quantity", "material", "stock", "mass_each_g", "mass_total_g"]]
    for p in result.parts:
        rows.append([p.part_number, p.name, p.title, p.quantity, p.material, p.stock,
                     f"{1000 * p.mass_kg:.1f}", f"{1000 * p.mass_kg * p.quantity:.1f}"])
    n_bolts = 2 * len(result.layout.junctions)
    grip = 2 * s.hub.plate_thickness + s.bracket.thickness
    length = 5 * math.ceil((grip + 0.8 * s.hub.bolt_diameter + 2) / 5)
    size = f"M{math.floor(s.hub.bolt_diameter)}"
    rows.append(["OW-901", "bolt", f"socket head cap screw {size} x {length}, ISO 4762, with nut ISO 4032",
                 n_bolts, "steel 8.8", "purchased", "", ""])
    key = result.structure.hub.key
    if key is not None:
        rows.append(["OW-902", "key", f"parallel key {key.designation}, for the D{s.hub.bore_diameter:g} motor shaft "
                     f"(shaft keyway {key.shaft_depth:g} deep, hub keyway {key.hub_depth:g})", 1, "steel C45+C",
                     "purchased", "", ""])  # purchased, like the bolts: not in the modelled mass
    return _csv(rows)


def drilling_csv(result: "BuildResult") -> bytes:
    """Every hole of the bracket in its own frame (the frame of its DXF): the two
    edge holes along the roller axes, whose axes both pass through the origin,
    and the bolt holes through the plate."""
    d = result.structure.bracket
    rows = [["hole", "holds", "x_mm", "y_mm", "z_mm", "dir_x", "dir_y", "dir_z", "angle_deg",
             "diameter_mm", "depth_mm", "kind"]]
    for i, seat in enumerate(d.seats, start=1):
        ang = math.degrees(math.atan2(seat.direction[1], seat.direction[0]))
        rows.append([f"E{i}", f"{seat.kind} roller axle", f"{seat.mouth[0]:.3f}", f"{seat.mouth[1]:.3f}", "0.000",
                     f"{seat.direction[0]:.6f}", f"{seat.direction[1]:.6f}", "0.000000", f"{ang:.3f}",
                     f"{seat.diameter:g}", f"{seat.depth:g}", "blind, into the plate edge, flat bottom"])
    cut = "through (laser cut)" if laser_cuts(d.bolt_diameter, d.thickness) else \
        "through: laser pilot, drill/ream to size (under the plate thickness)"
    for i, (x, y) in enumerate(d.bolt_holes, start=1):
        rows.append([f"B{i}", "hub bolt", f"{x:.3f}", f"{y:.3f}", f"{d.thickness / 2:.3f}", "0", "0", "-1", "",
                     f"{d.bolt_diameter:g}", f"{d.thickness:g}", cut])
    return _csv(rows)
