"""DXF for the laser and the lathe (ezdxf, R2010, millimetres).

Laser-cut plates: closed outlines on layer CUT, round holes as true circles,
the part number on layer ENGRAVE.  Holes smaller than the plate is thick are
not laser cut: their finished circle is on layer DRILL and their centre is
marked on ENGRAVE (a pilot mark), to be drilled or reamed to size.  Turning profiles: the half-section of each
roller with the barrel as one true arc (an LWPOLYLINE bulge), the fillets as
arcs, on layer PROFILE, the axis on layer CENTER.
"""

from __future__ import annotations

import contextlib
import io
import math

import ezdxf
import numpy as np
from ezdxf import units

from ..bracket.hub import HubDesign
from ..bracket.outline import laser_cuts
from ..bracket.plate import BracketDesign
from ..rollers.solids import RollerDesign

LAYERS = {"CUT": 1, "ENGRAVE": 5, "DRILL": 4, "PROFILE": 7, "CENTER": 3, "NOTES": 8}
PILOT_MARK_MM = 1.0  # half the length of each arm of a drilled hole's centre cross


@contextlib.contextmanager
def _fixed_metadata():
    """ezdxf stamps the time and fresh GUIDs into a drawing when it creates and
    saves it, unless its fixed-metadata option is on: a rebuild of the same
    spec must give the same bytes."""
    before = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = before


def _new_doc() -> ezdxf.document.Drawing:
    doc = ezdxf.new("R2010", setup=True)
    doc.units = units.MM
    doc.header["$INSUNITS"] = units.MM
    doc.header["$MEASUREMENT"] = 1  # metric
    for name, colour in LAYERS.items():
        doc.layers.add(name, color=colour)
    return doc


def _to_bytes(doc: ezdxf.document.Drawing) -> bytes:
    """Audited DXF text.  ezdxf orders the CLASSES section by a set of names:
    registering them sorted first makes that order the same on every run."""
    auditor = doc.audit()
    if auditor.has_errors:
        raise RuntimeError(f"DXF audit found {len(auditor.errors)} errors")
    for name in sorted(doc.entitydb.dxf_types_in_use()):
        doc.classes.add_class(name)
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue().encode("utf-8")


def plate_dxf(contours: list[np.ndarray], circles: list[tuple[tuple[float, float], float]],
              label: str, label_at: tuple[float, float], label_height: float = 3.0,
              label_angle_deg: float = 0.0, thickness: float = 0.0,
              bulged: tuple[list[tuple[float, float, float]], ...] = (),
              reamed: tuple[tuple[float, float], ...] = ()) -> bytes:
    """A laser-cut plate: polygon contours, contours with true arcs ((x, y, bulge)
    vertices) and true circles on CUT (circles under `thickness` in diameter, and
    `reamed` ones at any size, on DRILL with a pilot mark), a label on ENGRAVE."""
    with _fixed_metadata():
        return _plate_dxf(contours, circles, label, label_at, label_height, label_angle_deg, thickness, bulged,
                          reamed)


def _plate_dxf(contours, circles, label, label_at, label_height, label_angle_deg, thickness, bulged,
               reamed=()) -> bytes:
    doc = _new_doc()
    msp = doc.modelspace()
    for c in contours:
        msp.add_lwpolyline([(float(x), float(y)) for x, y in c], close=True, dxfattribs={"layer": "CUT"})
    for c in bulged:
        msp.add_lwpolyline(c, format="xyb", close=True, dxfattribs={"layer": "CUT"})
    for (x, y), r in circles:
        x, y, r = float(x), float(y), float(r)
        if laser_cuts(2 * r, thickness) and not any(math.hypot(x - a, y - b) < 1e-9 for a, b in reamed):
            msp.add_circle((x, y), r, dxfattribs={"layer": "CUT"})
        else:
            msp.add_circle((x, y), r, dxfattribs={"layer": "DRILL"})
            m = PILOT_MARK_MM
            msp.add_line((x - m, y), (x + m, y), dxfattribs={"layer": "ENGRAVE"})
            msp.add_line((x, y - m), (x, y + m), dxfattribs={"layer": "ENGRAVE"})
    msp.add_text(label, height=label_height, rotation=label_angle_deg, dxfattribs={"layer": "ENGRAVE"}).set_placement(
        label_at, align=ezdxf.enums.TextEntityAlignment.MIDDLE_CENTER)
    return _to_bytes(doc)


def bracket_dxf(design: BracketDesign, part_number: str) -> bytes:
    contours = [np.asarray(p) for p in design.plate.to_polygons()]
    circles = [(c, d / 2) for c, d in zip(design.bolt_holes, design.hole_diameters)]
    return plate_dxf(contours, circles, part_number, design.label_at, label_height=1.8,
                     label_angle_deg=design.label_angle_deg, thickness=design.thickness,
                     reamed=(tuple(design.bolt_holes[0]),))


def hub_dxf(hub: HubDesign, part_number: str) -> bytes:
    circles = [((0.0, 0.0), hub.plate_radius)]
    circles += [((cx, cy), d / 2) for cx, cy, d in hub.all_holes()]
    label_at = (0.0, hub.bore_diameter / 2 + 8.0)
    dowels = tuple((float(cx), float(cy)) for cx, cy in hub.bolt_centres()[0::2])  # every base's first hole
    return plate_dxf([], circles, part_number, label_at, label_height=5.0, thickness=hub.plate_thickness,
                     bulged=(bore_vertices(hub),), reamed=dowels)


def bore_vertices(hub: HubDesign) -> list[tuple[float, float, float]]:
    """The keyed (or flat) bore as (x, y, bulge): one true arc round the bottom, straight sides."""
    r = hub.bore_diameter / 2
    a0, a1, straight = hub.bore_arc()
    start, end = (r * math.cos(a0), r * math.sin(a0)), (r * math.cos(a1), r * math.sin(a1))
    return [(start[0], start[1], math.tan((a1 - a0) / 4)), (end[0], end[1], 0.0)] + [(x, y, 0.0) for x, y in straight]


def _bulge(centre: tuple[float, float], a: tuple[float, float], b: tuple[float, float], ccw: bool) -> float:
    """Bulge of the arc from a to b about centre: tan(theta / 4), negative when clockwise."""
    t0 = math.atan2(a[1] - centre[1], a[0] - centre[0])
    t1 = math.atan2(b[1] - centre[1], b[0] - centre[0])
    sweep = (t1 - t0) % (2 * math.pi)
    if not ccw:
        sweep = sweep - 2 * math.pi
    return math.tan(sweep / 4)


def profile_vertices(design: RollerDesign) -> list[tuple[float, float, float]]:
    """(x, r, bulge) of the metal half-section, closed, barrel as one arc.

    x runs along the roller's axis from its middle, r from the axis.  The
    barrel arc has radius R (the metal envelope) about (0, -d): the lathe
    turns it with the tool's centre on that circle.
    """
    m = design.metal
    h, f = design.length / 2, m.fillet
    R, d = m.envelope_radius, m.axis_distance
    xc, rc = m.fillet_centre
    xt = m.tangent_x
    rt = math.sqrt(R * R - xt * xt) - d
    barrel = _bulge((0.0, -d), (-xt, rt), (xt, rt), ccw=False)
    inner = design.inner_points()
    v: list[tuple[float, float, float]] = [(*inner[-1], 0.0)]
    if f > 0:
        v.append((-h, rc, _bulge((-xc, rc), (-h, rc), (-xt, rt), ccw=False)))
        v.append((-xt, rt, barrel))
        v.append((xt, rt, _bulge((xc, rc), (xt, rt), (h, rc), ccw=False)))
        v.append((h, rc, 0.0))
    else:
        v.append((-h, rt, barrel))
        v.append((h, rt, 0.0))
    v += [(x, r, 0.0) for x, r in inner[:-1]]
    return v


def turning_profile_dxf(design: RollerDesign, part_number: str) -> bytes:
    with _fixed_metadata():
        return _turning_profile_dxf(design, part_number)


def _turning_profile_dxf(design: RollerDesign, part_number: str) -> bytes:
    doc = _new_doc()
    msp = doc.modelspace()
    msp.add_lwpolyline(profile_vertices(design), format="xyb", close=True, dxfattribs={"layer": "PROFILE"})
    h = design.length / 2
    msp.add_line((-h - 5, 0.0), (h + 5, 0.0), dxfattribs={"layer": "CENTER"})
    m = design.metal
    notes = [f"{part_number} {design.kind} roller, turned aluminium, half-section (x along the axis, r radial)",
             f"barrel: one arc R{m.envelope_radius:g} centred {m.axis_distance:.3f} below the axis, "
             f"max D{2 * m.max_radius:.2f}",
             f"end fillets R{m.fillet:g}; length {design.length:g}; relief bore D{2 * design.relief_radius:g}",
             f"bearing seats: D{2 * design.seat_radius:g} x {design.seat_depth:g} deep at both "
             f"{'cup floors' if design.cup_depth > 0 else 'end faces'}"]
    if design.cup_depth > 0:
        notes.append(f"cups at both ends: D{2 * design.cup_radius:g} x {design.cup_depth:g} deep, flat bottom")
    for i, text in enumerate(notes):
        msp.add_text(text, height=1.5, dxfattribs={"layer": "NOTES"}).set_placement(
            (-h, -6.0 - 2.5 * i))
    return _to_bytes(doc)
