"""The shop drawings: every page read back from its DXF, its title block there and
its dimensions (real DIMENSION entities) measuring what the design says."""

import math

import ezdxf
import pytest


def _page(out, part):
    return ezdxf.readfile(out / "drawings" / f"{part.part_number}_{part.name}.dxf")


def _texts(doc) -> str:
    return "\n".join(e.dxf.text for e in doc.modelspace().query("TEXT"))


def _measures(doc) -> list[float]:
    """Every dimension's value as it reads on the page: its measurement on paper times DIMLFAC."""
    out = []
    for d in doc.modelspace().query("DIMENSION"):
        lfac = doc.dimstyles.get(d.dxf.dimstyle).dxf.dimlfac
        out.append(d.get_measurement() * lfac if not isinstance(d.get_measurement(), tuple) else None)
    return [m for m in out if m is not None]


def _has(values, want, tol=1e-6) -> bool:
    return any(abs(v - want) <= tol for v in values)


MADE = ("roller_big", "roller_small", "roller_big_cover", "roller_small_cover", "bracket", "hub_plate",
        "axle_big", "pin_small", "spacer", "boss", "boss_spacer")


def test_every_made_part_has_a_page_in_dxf_pdf_and_svg_with_its_title_block(default_out, default_build):
    from omniwheel.export.drawings import COVER_TOLERANCE, GENERAL_TOLERANCE

    for name in MADE:
        part = default_build.part(name)
        stem = default_out / "drawings" / f"{part.part_number}_{part.name}"
        assert stem.with_suffix(".pdf").read_bytes()[:5] == b"%PDF-"
        assert b"<svg" in stem.with_suffix(".svg").read_bytes()[:2000]
        doc = _page(default_out, part)
        assert not doc.audit().has_errors
        text = _texts(doc)
        rev = _revision(stem.with_suffix(".dxf").read_bytes())
        for field in (f"PART NO: {part.part_number}", f"NAME: {part.name}", f"MATERIAL: {part.material}",
                      f"QTY / WHEEL: {part.quantity}", f"MASS: {1000 * part.mass_kg:.1f} g", "UNITS: mm",
                      f"GENERAL TOL: {COVER_TOLERANCE if name.endswith('_cover') else GENERAL_TOLERANCE}",
                      f"REV: {rev}", "first angle", "SCALE: ",
                      # after ISO 7200: who drew it, the cells a checker and an approver sign and date, the sheet
                      "DRAWN: omniwheel ", "CHECKED: ", "APPROVED: ", "DATE: ", "SHEET: 1 / 1"):
            assert field in text, (name, field)


def _revision(dxf: bytes) -> str:
    """A page's revision, checked to be the SHA-256 of the page with its cell blank: a page
    keeps its revision while what it shows stays, whatever else of the spec changes."""
    import hashlib
    import re

    (rev,) = re.findall(rb"REV: ([0-9a-f]{8})", dxf)
    assert hashlib.sha256(dxf.replace(b"REV: " + rev, b"REV: ########")).hexdigest()[:8] == rev.decode()
    return rev.decode()


def test_the_revision_changes_with_the_page_and_only_with_it(default_build):
    from omniwheel.export.drawings import drawing_parts, make_page, revised

    (part, draw), *_ = drawing_parts(default_build)
    revs = {revised(make_page(default_build, part, draw)) for _ in range(2)}
    assert len(revs) == 1
    moved = revised(make_page(default_build, part, lambda page: (draw(page), page.note((30, 30), "one more note"))))
    assert _revision(moved) != _revision(revs.pop())


@pytest.mark.parametrize("kind", ["big", "small"])
def test_a_roller_page_dimensions_its_length_diameters_seats_and_fillets(default_out, default_build, kind):
    design = default_build.rollers[kind].design
    doc = _page(default_out, default_build.part(f"roller_{kind}"))
    values = _measures(doc)
    m = design.metal
    assert _has(values, design.length)  # overall length
    assert _has(values, 2 * m.max_radius)  # the barrel's largest diameter, at the middle
    assert _has(values, 2 * m.end_radius)  # the end faces' diameter
    assert _has(values, 2 * design.relief_radius)
    assert _has(values, m.fillet)  # the fillets' radius
    assert _has(values, design.length / 2 - (design.seat_x - design.seat_depth))  # seat bottom from the end
    texts = [d.dxf.text for d in doc.modelspace().query("DIMENSION")]
    rot = default_build.structure.axles[kind].rotation
    assert f"%%c{rot.bearing.D:g} N7" in texts  # the bearing seat with its fit
    assert f"R{m.envelope_radius:g}" in _texts(doc)  # the barrel, whose centre is the wheel's
    if design.cup_depth:
        assert _has(values, 2 * design.cup_radius) and _has(values, design.cup_depth)


def test_the_bracket_page_locates_its_holes_from_the_datums(default_out, default_build):
    b = default_build.structure.bracket
    doc = _page(default_out, default_build.part("bracket"))
    values = _measures(doc)
    spacing = math.dist(*b.bolt_holes)
    assert _has(values, spacing)  # the bolt hole from datum A along B
    assert _has(values, b.seats[0].depth) and _has(values, b.seats[1].depth)
    # the seats' angle to datum B: their axes' angle to the base's line, measured independently
    u = (b.bolt_holes[1][0] - b.bolt_holes[0][0], b.bolt_holes[1][1] - b.bolt_holes[0][1])
    angles = [d.get_measurement() for d in doc.modelspace().query("DIMENSION") if d.dimtype in (2, 5, 8)]
    for seat in b.seats:
        cos = -(seat.direction[0] * u[0] + seat.direction[1] * u[1]) / math.hypot(*u)
        want = math.acos(cos)
        assert any(abs(abs(a) - want) < 1e-6 or abs(abs(a) - math.degrees(want)) < 1e-6 for a in angles)
    text = _texts(doc)
    assert "%%c4 H7 (dowel)" in text and f"{spacing:.3f}" in text
    assert f"{b.thickness:g} mm plate" in text


def test_the_hub_page_dimensions_its_rim_bolt_circles_bore_and_keyway(default_out, default_build):
    hub = default_build.structure.hub
    doc = _page(default_out, default_build.part("hub_plate"))
    values = _measures(doc)
    assert _has(values, 2 * hub.plate_radius)
    assert _has(values, 2 * hub.bolt_radii[0]) and _has(values, 2 * hub.bolt_radii[1])
    assert _has(values, hub.bore_diameter)
    assert _has(values, hub.key.width) and _has(values, hub.bore_diameter + hub.key.hub_depth)
    inner, outer, n, width = hub.windows
    assert _has(values, inner) and _has(values, outer)
    assert f"{n} windows" in _texts(doc)


def test_the_axle_page_says_its_fit(default_out, default_build):
    doc = _page(default_out, default_build.part("axle_big"))
    s = default_build.spec
    texts = [d.dxf.text for d in doc.modelspace().query("DIMENSION")]
    assert f"%%c{s.axle.diameter:g} g6" in texts
    assert _has(_measures(doc), default_build.structure.axles["big"].length)
    # the split pins slide under their spring: f6, a clearance fit in the bearing's bore
    pin = [d.dxf.text for d in _page(default_out, default_build.part("pin_small")).modelspace().query("DIMENSION")]
    assert f"%%c{s.axle.diameter:g} f6" in pin and f"%%c{s.axle.diameter:g} g6" not in pin


def _text_boxes(doc):
    """(text, x0, y0, x1, y1) on paper of every note and every dimension's text: a note by
    its glyphs' outlines (ezdxf's bounding box), a dimension's one-line text by the font's
    width of it at its height, turned with it about its middle (where it is attached)."""
    from ezdxf import bbox
    from ezdxf.fonts import fonts

    out = []
    for e in doc.modelspace():
        if e.dxftype() == "TEXT" and e.dxf.text.strip():
            b = bbox.extents([e], fast=False)
            out.append((e.dxf.text, b.extmin.x, b.extmin.y, b.extmax.x, b.extmax.y))
        elif e.dxftype() == "DIMENSION":
            for v in e.virtual_entities():
                if v.dxftype() != "MTEXT":
                    continue
                assert v.dxf.get("attachment_point", 5) == 5  # middle centre
                text = v.plain_text().replace("%%p", "±").replace("%%c", "Ø")
                h = v.dxf.char_height
                w = fonts.make_font("DejaVuSans.ttf", h).text_width(text)
                a = math.radians(v.dxf.get("rotation", 0.0))
                c = v.dxf.insert
                xs = [c.x + sx * w / 2 * math.cos(a) - sy * h / 2 * math.sin(a) for sx in (-1, 1) for sy in (-1, 1)]
                ys = [c.y + sx * w / 2 * math.sin(a) + sy * h / 2 * math.cos(a) for sx in (-1, 1) for sy in (-1, 1)]
                out.append((text, min(xs), min(ys), max(xs), max(ys)))
    return out


def _clashes(out) -> list[tuple[str, str, str]]:
    import itertools

    from ezdxf import bbox

    from omniwheel.export.drawings import MARGIN, SHEET

    found = []
    for path in sorted((out / "drawings").glob("*.dxf")):
        boxes = _text_boxes(ezdxf.readfile(path))
        for a, b in itertools.combinations(boxes, 2):
            if min(a[3], b[3]) - max(a[1], b[1]) > 0.2 and min(a[4], b[4]) - max(a[2], b[2]) > 0.2:
                found.append((path.stem, a[0], b[0]))
        found += [(path.stem, t[0], "the frame") for t in boxes
                  if t[1] < MARGIN or t[2] < MARGIN or t[3] > SHEET[0] - MARGIN or t[4] > SHEET[1] - MARGIN]
        # the header's extents (the frame, as written) hold everything drawn, each text by its glyphs
        doc = ezdxf.readfile(path)
        drawn = bbox.extents(doc.modelspace(), fast=False)
        lo, hi = doc.header["$EXTMIN"], doc.header["$EXTMAX"]
        if not (lo[0] <= drawn.extmin.x + 1e-9 and lo[1] <= drawn.extmin.y + 1e-9
                and drawn.extmax.x <= hi[0] + 1e-9 and drawn.extmax.y <= hi[1] + 1e-9):
            found.append((path.stem, f"drawn {drawn.extmin}..{drawn.extmax}", f"extents {lo}..{hi}"))
    return found


@pytest.mark.slow
@pytest.mark.parametrize("wheel_type", ["alternating", "single-row", "double-row", "mecanum"])
def test_no_text_on_a_page_overlaps_another_or_leaves_the_frame(default_out, tmp_path, wheel_type):
    """Every page of every wheel type: each note, title-block entry and dimension text clear of
    every other by 0.2 mm of paper, inside the frame (the covers' two barrel radii once
    shared their leader's place; the hub plate's diameters ran through its notes)."""
    if wheel_type == "alternating":
        out = default_out
    else:
        from omniwheel.pipeline import build, write
        from omniwheel.wheel.spec import load_spec

        out = write(build(load_spec(overrides=[f"wheel.type='{wheel_type}'"]), strict=False), tmp_path / "out")
    assert _clashes(out) == []
    # ISO 129-1: every text reads from the bottom or the right of the sheet (the seats' depths once
    # stood at 257 and 103 deg on the bracket's page)
    turned = []
    for path in sorted((out / "drawings").glob("*.dxf")):
        for e in ezdxf.readfile(path).modelspace():
            texts = [v for v in e.virtual_entities() if v.dxftype() == "MTEXT"] if e.dxftype() == "DIMENSION" else \
                [e] if e.dxftype() == "TEXT" else []
            turned += [(path.stem, t.dxf.get("rotation", 0.0)) for t in texts
                       if 90.0 + 1e-6 < t.dxf.get("rotation", 0.0) % 360.0 < 270.0 - 1e-6]
    assert turned == []
    # and the laser files' engraved part numbers clear of every cut (the hub plate's once 3 um from
    # a boss hole, the single-row bracket's 0.77 mm from its dowel hole)
    from test_exports import _engraving_clashes

    assert _engraving_clashes(out) == []


@pytest.mark.slow
def test_the_mecanum_roller_page_states_its_true_profile(tmp_path):
    """The mecanum roller's page stated the APR's one-arc barrel, up to 1.9 mm off its real profile,
    and did not dimension it.  It now says the barrel is no arc and tabulates its radius; each
    tabulated radius is worked out again here as the largest circle about the roller's axis, at
    that station, inside the cylinder its spheres touch: in the plane square to the axis, the least
    distance from the axis to where that plane meets the cylinder (a quadratic along each of 20,000
    directions, refined round the least)."""
    import re

    from omniwheel.export.drawings import drawing_parts, make_page, revised
    from omniwheel.pipeline import build
    from omniwheel.wheel.spec import load_spec

    result = build(load_spec(overrides=["wheel.type='mecanum'"]), strict=False, simulated=False)
    curve = result.rollers["mecanum"].design.metal
    (part, draw), = [(p, d) for p, d in drawing_parts(result) if p.name == "roller_mecanum"]
    path = tmp_path / "roller.dxf"
    path.write_bytes(revised(make_page(result, part, draw)))
    text = " ".join(e.dxf.text for e in ezdxf.readfile(path).modelspace().query("TEXT"))
    assert "no arc" in text and f"R{curve.envelope_radius:g} centred" not in text
    table = [(float(x), float(r)) for x, r in re.findall(r"x (\d+\.\d+): r (\d+\.\d+)", text)]
    assert len(table) == 9 and table[0][0] == 0.0 and table[-1][0] == pytest.approx(curve.half_length, abs=1e-3)
    from reference import mecanum_radius

    R, d, g = curve.envelope_radius, curve.axis_distance, curve.angle
    for x, r in table:
        assert r == pytest.approx(mecanum_radius(R, d, g, x), abs=1e-4), (x, r)
