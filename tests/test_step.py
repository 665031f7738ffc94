"""STEP read back by OCCT's own readers, against the exact volumes worked out
without OCCT (closed forms and quadrature)."""

import math

import numpy as np
import pytest

pytest.importorskip("OCP", reason="cadquery-ocp (OCCT) is not installed")

from OCP.BRepCheck import BRepCheck_Analyzer  # noqa: E402
from OCP.BRepGProp import BRepGProp  # noqa: E402
from OCP.collections import Sequence_TDF_Label  # noqa: E402
from OCP.GProp import GProp_GProps  # noqa: E402
from OCP.IFSelect import IFSelect_RetDone  # noqa: E402
from OCP.STEPCAFControl import STEPCAFControl_Reader  # noqa: E402
from OCP.STEPControl import STEPControl_Reader  # noqa: E402
from OCP.TCollection import TCollection_ExtendedString  # noqa: E402
from OCP.TDataStd import TDataStd_Name  # noqa: E402
from OCP.TDF import TDF_Label  # noqa: E402
from OCP.TDocStd import TDocStd_Document  # noqa: E402
from OCP.TopAbs import TopAbs_SOLID  # noqa: E402
from OCP.TopExp import TopExp_Explorer  # noqa: E402
from OCP.XCAFDoc import XCAFDoc_DocumentTool, XCAFDoc_ShapeTool  # noqa: E402

from omniwheel.core.arcs import contour_area, sample  # noqa: E402


def _read(path):
    reader = STEPControl_Reader()
    assert reader.ReadFile(str(path)) == IFSelect_RetDone
    reader.TransferRoots()
    return reader.OneShape()


def _volume(shape) -> float:
    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props)
    return props.Mass()


def _solids(shape) -> int:
    ex, n = TopExp_Explorer(shape, TopAbs_SOLID), 0
    while ex.More():
        n += 1
        ex.Next()
    return n


def _spot_face_removal(bracket) -> float:
    """The plate's volume inside each seat's spot-face cylinder (radius a, from the mouth
    back `lead` towards the roller), by quadrature: across the cylinder, at lateral
    offset u, the plate's height inside it is 2 min(t/2, sqrt(a^2 - u^2)), and its
    length is the part of the axial stretch inside the outline (the crossings of
    that stretch with the outline's edges, the arcs in chords of 10 nm)."""
    t, lead = bracket.thickness, 1.0
    poly = sample(bracket.contours[0], 1e-5)
    p, q = poly, np.roll(poly, -1, axis=0)
    total = 0.0
    for seat in bracket.seats:
        a = seat.spot_face / 2
        d = np.array(seat.direction)
        n = np.array([-d[1], d[0]])
        m = np.array(seat.mouth)
        u = (np.arange(8000) + 0.5) / 8000 * 2 * a - a  # midpoints across the cylinder
        length = np.empty_like(u)
        for k, uk in enumerate(u):
            o = m + uk * n  # the stretch o + s d, s from -lead to 0
            e = q - p
            den = d[0] * e[:, 1] - d[1] * e[:, 0]
            w = p - o
            with np.errstate(divide="ignore", invalid="ignore"):
                s = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / den
                r = (w[:, 0] * d[1] - w[:, 1] * d[0]) / den
            hit = np.sort(s[(np.abs(den) > 1e-15) & (r >= 0) & (r < 1)])
            # every other interval between the crossings is inside; each clipped to [-lead, 0]
            cuts = np.concatenate([[-np.inf], hit, [np.inf]])
            lo, hi = np.maximum(cuts[:-1], -lead), np.minimum(cuts[1:], 0.0)
            length[k] = np.clip(hi - lo, 0, None)[_parity(cuts)].sum()
        height = 2 * np.minimum(t / 2, np.sqrt(np.maximum(a * a - u * u, 0.0)))
        total += float((height * length).sum() * (2 * a / len(u)))
    return total


def _parity(cuts: np.ndarray) -> np.ndarray:
    """Which of the intervals between sorted crossings (from -inf to +inf) lie inside a closed
    outline: the first and last are outside, then they alternate."""
    return np.arange(len(cuts) - 1) % 2 == 1


def _exact_volumes(build) -> dict[str, float]:
    """Each made part's volume from its design, without OCCT."""
    st, parts = build.structure, {p.name: p for p in build.parts}
    out = {n: parts[n].exact_volume_mm3 for n in ("roller_big", "roller_small", "roller_big_cover",
                                                   "roller_small_cover", "spacer")}
    # the axle and the pins with their 0.3 x 45 deg lead chamfers (both ends; the tip): a cylinder less a
    # ring of triangle section each, pi c (r^2 - (r^2 + r (r - c) + (r - c)^2) / 3)
    c = 0.3

    def chamfer(r: float) -> float:
        return math.pi * c * (r * r - (r * r + r * (r - c) + (r - c) ** 2) / 3)

    axle = st.axles["big"]
    r = _middle("5", "g6") / 2
    out["axle_big"] = math.pi * r * r * axle.rotation.axle_length - 2 * chamfer(r)
    pin = st.axles["small"].rotation.pin
    r = _middle("5", "f6") / 2
    out["pin_small"] = (math.pi * (pin.collar_diameter / 2) ** 2 * pin.collar_length
                        + math.pi * r * r * (pin.length - pin.collar_length) - chamfer(r))
    hub = st.hub
    windows = sum(abs(contour_area(c)) for c in __import__("omniwheel.bracket.hub", fromlist=["x"])
                  .window_contours(hub))
    holes = sum(math.pi * (d / 2) ** 2 for _, _, d in hub.all_holes())
    out["hub_plate"] = hub.plate_thickness * (math.pi * hub.plate_radius**2 - hub.bore_area() - windows - holes)
    b = st.bracket
    out["bracket"] = (abs(contour_area(b.contours[0])) * b.thickness
                      - sum(math.pi * (d / 2) ** 2 * b.thickness for d in b.hole_diameters)
                      - sum(math.pi * (s.bore / 2) ** 2 * s.depth for s in b.seats) - _spot_face_removal(b))
    boss = hub.boss
    rf, rs, rb = boss.flange_diameter / 2, boss.sleeve_diameter / 2, boss.bolt_diameter / 2
    # the set screw's radial tapped hole (its 3.3 mm tap drill) from the keyway's flat top out through
    # the sleeve's cylinder, by quadrature across its width
    from scipy.integrate import quad

    a, top = 3.3 / 2, hub.bore_diameter / 2 + hub.key.hub_depth
    tapped = quad(lambda x: 2 * math.sqrt(a * a - x * x) * (math.sqrt(rs * rs - x * x) - top), -a, a,
                  epsabs=1e-12, epsrel=1e-12)[0]
    out["boss"] = (math.pi * rf**2 * boss.flange + math.pi * rs**2 * (boss.length - boss.flange)
                   - hub.bore_area() * boss.length - len(boss.bolt_centres()) * math.pi * rb**2 * boss.flange
                   - tapped)
    out["boss_spacer"] = math.pi * ((boss.spacer_outside / 2) ** 2 - rb**2) * boss.spacer_length
    return out


def test_every_made_part_is_one_valid_solid_of_its_exact_volume(default_out, default_build):
    exact = _exact_volumes(default_build)
    files = sorted(p.stem for p in (default_out / "step").glob("*.step"))
    assert files == sorted([*exact, "assembly"])
    for name, volume in exact.items():
        shape = _read(default_out / "step" / f"{name}.step")
        assert _solids(shape) == 1, name
        assert BRepCheck_Analyzer(shape).IsValid(), name
        # closed forms, and the bracket's spot faces by quadrature
        assert _volume(shape) == pytest.approx(volume, rel=1e-6), name
    # the big roller's fillets are tori, its barrel the revolution of one circle of the envelope radius
    # (a spindle torus, which STEP's TOROIDAL_SURFACE cannot hold), its cups, seats and bore cylinders
    import re

    text = (default_out / "step" / "roller_big.step").read_text()
    f = default_build.spec.rollers.edge_fillet
    tori = [float(m) for m in re.findall(r"TOROIDAL_SURFACE\('',#\d+,[-\d.eE+]+,([-\d.eE+]+)\)", text)]
    assert tori == [pytest.approx(f)] * 2
    assert text.count("SURFACE_OF_REVOLUTION") == 1 and text.count("CYLINDRICAL_SURFACE") >= 3
    R = default_build.rollers["big"].design.metal.envelope_radius
    circles = [float(m) for m in re.findall(r"CIRCLE\('',#\d+,([-\d.eE+]+)\)", text)]
    assert any(abs(c - R) < 1e-9 for c in circles)
    assert "AUTOMOTIVE_DESIGN" in text  # AP214


def _name(label) -> str | None:
    attr = TDataStd_Name()
    return attr.Get().ToExtString() if label.FindAttribute(TDataStd_Name.GetID_s(), attr) else None


def test_the_assembly_has_a_named_placed_instance_of_every_made_part(default_out, default_build):
    reader = STEPCAFControl_Reader()
    reader.SetNameMode(True)
    assert reader.ReadFile(str(default_out / "step" / "assembly.step")) == IFSelect_RetDone
    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    assert reader.Transfer(doc)
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    free = Sequence_TDF_Label()
    tool.GetFreeShapes(free)
    assert free.Length() == 1
    top = free.Value(1)
    comps = Sequence_TDF_Label()
    assert XCAFDoc_ShapeTool.GetComponents_s(top, comps)
    made = {p.stem for p in (default_out / "step").glob("*.step")} - {"assembly"}
    placements = {pl.name: pl for pl in default_build.assembly.placements if pl.part.name in made}
    seen = {}
    for i in range(1, comps.Length() + 1):
        c = comps.Value(i)
        ref = TDF_Label()
        assert XCAFDoc_ShapeTool.GetReferredShape_s(c, ref)
        seen[_name(c)] = (_name(ref), XCAFDoc_ShapeTool.GetLocation_s(c).Transformation())
    assert set(seen) == set(placements)
    for name, (shape_name, trsf) in seen.items():
        pl = placements[name]
        assert shape_name == f"{pl.part.part_number} {pl.part.name}"
        moved = trsf.TranslationPart()
        assert np.allclose([moved.X(), moved.Y(), moved.Z()], pl.pose[:3, 3], atol=1e-6), name


# ISO 286-2 limits (um) of the fitted sizes the default wheel uses, from the standard's tables: each
# is modelled at the middle of its limits (the size CAM cuts to), and its drawing states the class
ISO_286 = {("19", "N7"): (-7, -28), ("16", "N7"): (-5, -23), ("5", "g6"): (-4, -12), ("5", "f6"): (-10, -18),
           ("5", "H7"): (12, 0), ("4", "H7"): (12, 0), ("12", "H7"): (18, 0)}


def _middle(size: str, cls: str) -> float:
    up, lo = ISO_286[size, cls]
    return float(size) + (up + lo) / 2000


def _cylinders(path) -> list[float]:
    import re

    return [2 * float(m) for m in re.findall(r"CYLINDRICAL_SURFACE\('',#\d+,([-\d.eE+]+)\)", path.read_text())]


@pytest.mark.parametrize("part, fitted", [
    ("roller_big", [("19", "N7")]), ("roller_small", [("16", "N7")]), ("axle_big", [("5", "g6")]),
    ("pin_small", [("5", "f6")]), ("bracket", [("5", "H7"), ("4", "H7")]), ("hub_plate", [("4", "H7")]),
    ("boss", [("12", "H7")])])
def test_every_fitted_size_is_modelled_at_the_middle_of_its_limits(default_out, part, fitted):
    diameters = _cylinders(default_out / "step" / f"{part}.step")
    for size, cls in fitted:
        assert any(abs(d - _middle(size, cls)) < 1e-9 for d in diameters), (part, size, cls, sorted(set(diameters)))
        if part != "bracket":  # whose outline's rounded corners are cylinders of any radius, 2 mm among them
            assert not any(abs(d - float(size)) < 1e-9 for d in diameters), (part, size, "at its nominal size")


def test_the_hub_plates_bore_and_the_bearings_are_modelled_at_their_middles(default_out, default_build):
    """The hub plate's keyed bore is cut in arcs (a circle of the H7 middle's radius in the laser
    DXF); a bearing, bought, is its ISO 492 rings' mean bore and outside (0 / -8 and 0 / -9 um):
    the meshes' vertices lie on those circles."""
    import ezdxf
    import trimesh

    doc = ezdxf.readfile(next((default_out / "laser").glob("OW-202_hub_plate_*.dxf")))
    arcs = [2 * e.dxf.radius for e in doc.modelspace().query("ARC")]
    bulges = []
    for pl in doc.modelspace().query("LWPOLYLINE"):
        pts = list(pl.get_points("xyb"))
        for (x, y, b), (nx, ny, _) in zip(pts, pts[1:] + pts[:1]):
            if b:
                chord = math.hypot(nx - x, ny - y)
                bulges.append(chord * (1 + b * b) / (2 * abs(b)))  # the arc's diameter from its chord and bulge
    assert any(abs(d - _middle("12", "H7")) < 1e-6 for d in arcs + bulges), sorted(set(arcs + bulges))
    for kind, (D, bore_lo, out_lo) in {"big": (19, -8, -9), "small": (16, -8, -8)}.items():
        name = "bearing_" + kind
        mesh = trimesh.load(default_out / "parts" / f"{name}.stl")
        r = np.round(np.hypot(mesh.vertices[:, 0], mesh.vertices[:, 1]), 5)
        assert {round((5 + bore_lo / 2000) / 2, 5), round((D + out_lo / 2000) / 2, 5)} <= set(r), (name, sorted(set(r)))


def test_the_axle_and_the_pins_have_lead_chamfers(default_out, default_build):
    """The pins had no lead chamfer into the bearings' bores and the seats: a 45 deg cone at both
    ends of the solid axle and at a pin's tip, in the STEP as in the mesh, stated on the drawings."""
    import re

    import ezdxf

    for name, cones, cls in (("axle_big", 2, "g6"), ("pin_small", 1, "f6")):
        text = (default_out / "step" / f"{name}.step").read_text()
        angles = [float(m) for m in re.findall(r"CONICAL_SURFACE\('',#\d+,[-\d.eE+]+,([-\d.eE+]+)\)", text)]
        assert len(angles) == cones and all(abs(a - math.pi / 4) < 1e-9 for a in angles), (name, angles)
        mesh = default_build.part(name).mesh
        r = np.linalg.norm(mesh.vertices[:, :2], axis=1)
        z = mesh.vertices[:, 2]
        ends = [z.min(), z.max()] if cones == 2 else [z.max()]
        for e in ends:  # the end face's rim is 0.3 mm inside the shank's radius (the middle of its class)
            assert r[np.abs(z - e) < 1e-9].max() == pytest.approx(_middle("5", cls) / 2 - 0.3, abs=1e-6), (name, e)
        page = next((default_out / "drawings").glob(f"*_{name}.dxf"))
        notes = " ".join(t.dxf.text for t in ezdxf.readfile(page).modelspace().query("TEXT"))
        assert "lead chamfer 0.3 x 45%%d" in notes, name


@pytest.mark.slow
def test_the_mecanum_roller_s_step_is_its_true_barrel(tmp_path):
    """The mecanum rollers' STEP were chords of their barrel, 1.4e-4 of the volume off. Now one
    spline through points on it: the solid's volume (OCCT) against the barrel's worked out again
    by quadrature of the largest inscribed circle, less the straight bores, to 1e-8."""
    from reference import mecanum_swept_volume

    from omniwheel.export.step import step_files
    from omniwheel.pipeline import build
    from omniwheel.wheel.spec import load_spec

    result = build(load_spec(overrides=["wheel.type='mecanum'"]), strict=False, simulated=False)
    files = dict(step_files(result))
    path = tmp_path / "roller.step"
    path.write_bytes(files["step/roller_mecanum.step"]())
    shape = _read(path)
    assert _solids(shape) == 1 and BRepCheck_Analyzer(shape).IsValid()
    assert "B_SPLINE_CURVE" in path.read_text() or "B_SPLINE_SURFACE" in path.read_text()
    d = result.rollers["mecanum"].design
    c = d.metal
    barrel = mecanum_swept_volume(c.envelope_radius, c.axis_distance, c.angle, c.half_length)
    # the cups, seats and relief bore: cylinders of the design's sizes
    bores = (2 * math.pi * d.cup_radius**2 * d.cup_depth + 2 * math.pi * d.seat_radius**2 * d.seat_depth
             + math.pi * d.relief_radius**2 * 2 * (d.seat_x - d.seat_depth))
    assert _volume(shape) == pytest.approx(barrel - bores, rel=1e-8)
