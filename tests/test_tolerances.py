"""One set of numbers: the limits the drawings state are the ones the axial chains stack.

Each chain's worst case is worked out here again from the drawings alone -- every
dimension's own limit where it states one (DXF's %%p), ISO 2768-m's for its size where
it does not -- with the bought bearings' ISO 492 widths and the fits' ISO 286 clearances,
and must be the value the report gives.  A drawing that left a chain's length to the
general tolerance (67.5 +/-0.3 on the roller) would put the play some 0.6 mm under it.
"""

import re

import ezdxf
import pytest

# ISO 2768-1 class m, linear sizes (mm): over, up to, +/-
ISO_2768_M = ((0.5, 3, 0.1), (3, 6, 0.1), (6, 30, 0.2), (30, 120, 0.3), (120, 400, 0.5), (400, 1000, 0.8))
ISO_492_WIDTH = 0.12  # normal class, bore up to 10 mm: a ring's width 0 / -0.12


def _general(size: float) -> float:
    return next(t for lo, hi, t in ISO_2768_M if lo < size <= hi)


def _page(out, build, name):
    part = build.part(name)
    return ezdxf.readfile(out / "drawings" / f"{part.part_number}_{part.name}.dxf")


def _limit(doc, value: float) -> float:
    """The limit the page states for the dimension that reads `value` (its own, or the general one)."""
    for d in doc.modelspace().query("DIMENSION"):
        m = d.get_measurement()
        if isinstance(m, tuple):
            continue
        if abs(m * doc.dimstyles.get(d.dxf.dimstyle).dxf.dimlfac - value) < 1e-6:
            own = re.search(r"%%p([0-9.]+)", d.dxf.text or "")
            return float(own.group(1)) if own else _general(value)
    raise AssertionError(f"no dimension reads {value:g}")


def _note_limit(doc, pattern: str) -> float:
    texts = "\n".join(e.dxf.text for e in doc.modelspace().query("TEXT"))
    found = re.search(pattern, texts)
    assert found, pattern
    return float(found.group(1))


def _table_limit(doc, row: str) -> float:
    """The DEPTH cell of a bracket hole table's row: its limit, or the general one."""
    texts = [e.dxf.text for e in doc.modelspace().query("TEXT")]
    cell = next(texts[i + 5] for i, t in enumerate(texts) if t == row and i + 5 < len(texts) and "H7" in texts[i + 4])
    own = re.search(r"%%p([0-9.]+)", cell)
    return float(own.group(1)) if own else _general(float(cell.split()[0]))


def _fit_play(f) -> float:
    """Half the largest clearance of an ISO 286 fit: how far a part may sit off centre in it."""
    return max(f.max_clearance, 0.0) / 2


@pytest.mark.parametrize("kind", ["big", "small"])
def test_the_axial_chains_worked_from_the_drawings_are_the_reports(default_out, default_build, kind):
    b = default_build
    rot = b.structure.axles[kind].rotation
    design = b.rollers[kind].design
    roller, bracket, hub, spacer = (_page(default_out, b, n) for n in (f"roller_{kind}", "bracket", "hub_plate",
                                                                        "spacer"))
    h = design.length / 2
    shoulder = rot.face_x - rot.seat_depth  # the bearing seat's shoulder, from the roller's middle
    length = _limit(roller, design.length)
    shoulders = _limit(roller, h - shoulder)  # each seat's shoulder from its own end face
    seat = _limit(roller, rot.seat_depth)  # the seat's depth from the face the bearing is flush with
    seat_face = _note_limit(bracket, r"spot-faced .* at the mouth, %%p([0-9.]+) to A")
    dowel = _note_limit(hub, r"each centre %%p([0-9.]+)")
    thickness = _limit(spacer, rot.spacer.thickness)
    shaft, dowel_fit = rot.fits[0], next(f for f in rot.fits if "dowel" in f.what)
    off_centre = _fit_play(shaft) + _fit_play(dowel_fit)

    # the play: the brackets' seat faces apart, less the roller's seat shoulders apart, less both
    # bearings' widths (which only narrow) and both spacers
    faces_apart = 2 * (rot.face_x + rot.face_gap)
    nominal = faces_apart - 2 * shoulder - 2 * rot.seat_depth - 2 * rot.spacer.thickness
    least = nominal - 2 * seat_face - 2 * dowel - 2 * off_centre - length - 2 * shoulders - 2 * thickness
    report = b.report.check(f"axial_play_{kind}")
    assert least == pytest.approx(report.value, abs=1e-9)
    assert rot.play.nominal == pytest.approx(nominal, abs=1e-9)
    most = nominal + 2 * seat_face + 2 * dowel + 2 * off_centre + length + 2 * shoulders + 2 * thickness \
        + 2 * ISO_492_WIDTH
    assert rot.play.most == pytest.approx(most, abs=1e-9)

    # the end face's least gap to its bracket: the spacer, and the inner ring standing out of the
    # face by its width less the seat's depth (0 nominal), less the bearing's own play where the
    # pins' spring does not take it up
    internal = 0.0 if rot.pin is not None else 0.10
    face = rot.spacer.thickness - thickness - seat - ISO_492_WIDTH - internal
    assert rot.face_clearance.least == pytest.approx(face, abs=1e-9)

    if rot.pin is None:  # a solid axle: its free length between the blind seats' bottoms
        axle = _page(default_out, b, f"axle_{kind}")
        depth = _table_limit(bracket, "E1")
        ends = _limit(axle, rot.axle_length)
        free = 2 * (rot.seat_mouth + rot.seat_depth_bracket) - rot.axle_length \
            - 2 * (seat_face + dowel + off_centre) - 2 * depth - ends
        assert b.report.check(f"axle_float_{kind}").value == pytest.approx(free, abs=1e-9)
    else:  # a split one: each pin's depth in its seat with the roller floated away
        pin = _page(default_out, b, f"pin_{kind}")
        p = rot.pin
        collar_to_tip = _limit(pin, p.length - p.collar_length)
        depth = (p.tip - rot.seat_mouth) - rot.play.most / 2 - collar_to_tip - ISO_492_WIDTH
        assert b.report.check(f"pin_engagement_{kind}").value == pytest.approx(depth, abs=1e-9)


def test_the_tolerance_analysis_reads_the_limits_the_drawings_state(default_out, default_build):
    """The ripple's Monte Carlo takes the barrel's turned diameter, the seats' place and the
    cover's thickness as 3 sigma: the numbers the roller, bracket and cover drawings state."""
    b = default_build
    t = b.spec.tolerances
    for kind in b.layout.kinds:
        d = b.rollers[kind].design
        assert _limit(_page(default_out, b, f"roller_{kind}"), 2 * d.metal.max_radius) == t.roller_diameter
        cover = _page(default_out, b, f"roller_{kind}_cover")
        assert _note_limit(cover, r"%%p([0-9.]+) mm polyurethane") == t.cover_thickness
        assert "GENERAL TOL: ISO 3302-1" in "\n".join(e.dxf.text for e in cover.modelspace().query("TEXT"))
    assert _note_limit(_page(default_out, b, "bracket"), r"each mouth's place from A %%p([0-9.]+)") \
        == t.axis_position
