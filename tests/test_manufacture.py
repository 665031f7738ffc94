"""Manufacturability rules against shapes measured by hand, and on the default wheel."""

import math

import manifold3d as m3
import numpy as np
import pytest

from omniwheel import DesignError
from omniwheel.bracket.outline import least_slot, least_web


def _rect(x0, y0, x1, y1):
    return m3.CrossSection.square([x1 - x0, y1 - y0]).translate((x0, y0))


def test_the_web_of_a_dumbbell_is_its_neck():
    shape = _rect(0, 0, 20, 20) + _rect(20, 8.5, 30, 11.5) + _rect(30, 0, 50, 20)  # a 3 mm neck, 10 long
    assert least_web(shape, 2.0) == pytest.approx(3.0, abs=1e-9)


def test_the_web_beside_a_hole():
    plate = _rect(0, 0, 40, 20) - m3.CrossSection.circle(3, 256).translate((10, 10))
    # the hole's polygon is inscribed in its circle: its nearest vertex to the edge is at radius 3
    assert least_web(plate, 2.0) == pytest.approx(10 - 3, abs=1e-6)


def test_a_corner_is_not_a_web():
    assert least_web(_rect(0, 0, 30, 10), 2.0) == pytest.approx(10.0)
    assert least_slot(_rect(0, 0, 30, 10), 2.0) == pytest.approx(math.hypot(30, 10))  # nothing to cut


def test_the_slot_of_a_fork():
    fork = _rect(0, 0, 30, 20) - _rect(10, 9, 30, 11)  # a 2 mm slot, 20 deep
    assert least_slot(fork, 2.0) == pytest.approx(2.0, abs=1e-9)
    assert least_web(fork, 2.0) == pytest.approx(9.0, abs=1e-9)


def test_the_default_wheel_passes_every_rule(default_build):
    r = default_build
    names = ["bracket_least_web", "bracket_least_slot", "bolt_edge_distance", "laser_least_segment",
             "roller_least_wall"]
    for n in names:
        assert r.report.check(n).passed, r.report.check(n)
    # by hand: the dowels sit 1.5 of their diameters inside the plates' rim, the bolts 1.5 of theirs
    # from the bases' inner ends
    hub = r.structure.hub
    assert (hub.plate_radius - hub.bolt_radii[0]) / hub.dowel_diameter == pytest.approx(1.5)
    assert (hub.bolt_radii[1] - (hub.plate_radius - 28.0)) / hub.bolt_diameter == pytest.approx(1.5)
    # the big roller's end face keeps the ring between its cup and its fillet
    big = r.rollers["big"].design
    assert r.report.check("roller_least_wall").value <= big.metal.end_radius - big.cup_radius + 1e-12


def test_no_knife_edge_at_the_finger_tip(default_build):
    """The plate is opened by half its least web: no sliver is left anywhere."""
    b = default_build.structure.bracket
    need = max(1.0, b.thickness / 2)
    assert least_web(b.plate, need) >= need - 1e-9


@pytest.mark.parametrize("drive", ["key", "flat"])
def test_the_hub_plate_is_its_disc_less_its_holes_and_its_driven_bore(drive):
    from omniwheel.bracket.hub import hub_design, hub_plate_solid
    from omniwheel.core.csg import to_trimesh
    from omniwheel.wheel import compute_layout, load_spec

    lay = compute_layout(load_spec(overrides=[f"hub.drive={drive}", "mesh.tolerance=0.001", "hub.spokes=0"]))
    hub = hub_design(lay)
    # the bore cut at the middle of 12 H7 (0 / +18 um); the keyway's depth and the flat from the nominal bore
    r, r0, b = 6.0045, hub.bore_diameter / 2, 2.0
    if drive == "key":  # DIN 6885: a 12 mm shaft takes a 4 x 4 key, the hub's keyway 1.8 deep
        # as long as the boss needs it: 2 T / (d (h - t1) p) at T = mu 2.5 (35 kg g / 3) 150 mm and p = 0.9 x 355
        # MPa / 1.5, the next DIN length up
        T = 1.0 * 2.5 * 35 * 9.81 / 3 * 150.0
        need = 2 * T / (12 * (4 - 2.5) * 0.9 * 355 / 1.5)
        assert 22 < need < 25
        assert (hub.key.width, hub.key.height, hub.key.hub_depth, hub.key.length) == (4, 4, 1.8, 25)
        bore = math.pi * r * r + 2 * b * (r0 + 1.8) - (b * math.sqrt(r * r - b * b) + r * r * math.asin(b / r))
    else:  # a 1 mm flat: the circle less its cap
        y = r0 - hub.flat_depth
        bore = math.pi * r * r - (r * r * math.acos(y / r) - y * math.sqrt(r * r - y * y))
    # per bracket base a 4 H7 dowel hole and a 6.6 H13 bolt hole (0 / +12 and 0 / +220 um: cut at their
    # middles); the boss's 4 bolts
    bolts, dowel, bolt = 4, 4.006 / 2, 6.71 / 2
    area = math.pi * hub.plate_radius**2 - 14 * math.pi * (dowel**2 + bolt**2) - bolts * math.pi * bolt**2 - bore
    mesh = to_trimesh(hub_plate_solid(hub, 0.001))
    # the mesh's circles are inscribed polygons within the tolerance: a little more plate, never less
    assert mesh.volume / hub.plate_thickness == pytest.approx(area, rel=2e-5)


def test_a_bore_no_din_key_fits_is_refused():
    from omniwheel import SpecError
    from omniwheel.wheel import load_spec

    with pytest.raises(SpecError, match="DIN 6885"):
        load_spec(overrides=["hub.bore_diameter=40"])
    load_spec(overrides=["hub.bore_diameter=40", "hub.drive=flat"])


def test_the_hub_plate_windows_leave_the_spokes():
    from omniwheel.bracket.hub import hub_design, window_outline
    from omniwheel.wheel import compute_layout, load_spec

    hub = hub_design(compute_layout(load_spec(overrides=["mesh.tolerance=0.001"])))
    inner, outer, n, width = hub.windows
    assert n == 7 and width == 8.0
    # the annulus less n straight spokes (each the width times the annulus' depth, less the sliver its ends
    # leave off the circles), less the rounding of every window's four corners (3 mm radius)
    spoke = width * (outer - inner) + width**3 / 24 * (1 / inner - 1 / outer)  # ends: chords off arcs
    corners = 4 * n * (1 - math.pi / 4) * 3.0**2
    by_hand = math.pi * (outer**2 - inner**2) - n * spoke - corners
    assert window_outline(hub, 0.001).area() == pytest.approx(by_hand, rel=2e-3)
    # clear of the boss's bolts and of the bracket bases by a web each
    assert inner >= hub.boss.bolt_circle + 1.5 * hub.boss.bolt_diameter
    assert outer <= hub.plate_radius - load_spec().bracket.base_length


def _apr_rollers():
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel.layout import compute_layout
    from omniwheel.wheel.spec import load_spec

    layout = compute_layout(load_spec(None))
    return layout, {k: roller_design(layout, k) for k in layout.kinds}


def test_a_printed_sleeve_stretches_as_its_barrel_says():
    """The hoop strain a sleeve takes to pass the barrel's middle from its end, in closed form:
    the barrel r(x) = sqrt(Rm^2 - x^2) - d meets the end plane x = L/2 through a fillet f
    tangent to both, so the end face's radius is its centre's, sqrt((Rm - f)^2 - (L/2 - f)^2) - d."""
    from omniwheel.checks.manufacture import cover_checks

    layout, rollers = _apr_rollers()
    s = layout.spec
    Rm, f = s.wheel.diameter / 2 - s.wheel.cover, s.rollers.edge_fillet
    by_hand = {}
    for kind, (D, L) in {"big": (s.rollers.big.diameter, s.rollers.big.length),
                         "small": (s.rollers.small.diameter, s.rollers.small.length)}.items():
        d = Rm - D / 2
        by_hand[kind] = (D / 2) / (math.sqrt((Rm - f) ** 2 - (L / 2 - f) ** 2) - d) - 1
    (check,) = cover_checks(layout, rollers)
    assert check.name == "cover_sleeve_stretch" and check.passed
    assert check.value == pytest.approx(100 * max(by_hand.values()), rel=1e-6)
    assert f"{100 * by_hand['big']:.1f} % (big roller)" in check.note
    assert check.limit == "<= 100"  # the seal makers' 100 %: TPU breaks at 400 % along its layers


def test_a_tread_that_breaks_sooner_fails_its_stretch():
    from omniwheel.checks.manufacture import cover_checks
    from omniwheel.wheel.materials import Elastomer, sleeve_stretch_allowed

    stiff = Elastomer("a stiff tread", 60.0, 20.0)
    assert sleeve_stretch_allowed(stiff) == pytest.approx(0.30)  # half of what breaks it
    layout, rollers = _apr_rollers()
    (check,) = cover_checks(layout, rollers, stiff)
    assert not check.passed and check.value > 30.0  # the small roller's 35.9 %


def test_no_cover_no_stretch():
    from omniwheel.checks.manufacture import cover_checks
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel.layout import compute_layout
    from omniwheel.wheel.spec import load_spec

    layout = compute_layout(load_spec(None, ["wheel.cover=0"]))
    assert cover_checks(layout, {k: roller_design(layout, k) for k in layout.kinds}) == []


def _segment_distance(p: np.ndarray, loop: np.ndarray) -> float:
    """Least distance from a point to a closed polygon's edges."""
    a, b = loop, np.roll(loop, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    return float(np.linalg.norm(a + t[:, None] * ab - p, axis=1).min())


def test_a_base_wider_than_its_sector_is_cut_to_it_and_keeps_its_holes_edge_distance():
    """The APR's bracket with a 40 mm base: at its inner end (radius ~76 mm) the 14 junctions'
    sectors are 2 * 76 * tan(pi / 14) = 34.7 mm wide, so the rectangle reaches past the lines
    halfway to the neighbours. The plate is cut to its sector, half the clearance in from each
    line, and each hole keeps 1.5 diameters (nominal) to every edge, both measured here on the
    outline in the wheel's frame."""
    from omniwheel.bracket.hub import EDGE_DISTANCE
    from omniwheel.bracket.parts import design_structure
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel import compute_layout, load_spec

    spec = load_spec(None, ["bracket.base_width=40"])
    layout = compute_layout(spec)
    structure = design_structure(layout, {k: roller_design(layout, k) for k in layout.kinds})
    b, hub = structure.bracket, structure.hub
    T = np.linalg.inv(b.junction.pose())  # wheel frame in the junction's
    w = T[:2, 3]
    bis = hub.bracket_angle(0)
    u = T[:2, :2] @ [math.cos(bis), math.sin(bis)]
    half = math.pi / layout.ring.count
    r_in = hub.plate_radius - spec.bracket.base_length
    assert 40 / 2 > r_in * math.tan(half)  # the rectangle would reach past its sector
    for loop in (np.asarray(p, dtype=float) for p in b.plate.to_polygons()):
        rel = loop - w
        along = rel @ u
        across = rel @ [-u[1], u[0]]
        # distance to each sector line (through w at +-half from the bisector), inside it positive
        inside = np.minimum(along * math.sin(half) - across * math.cos(half),
                            along * math.sin(half) + across * math.cos(half))
        assert inside.min() >= spec.bracket.clearance / 2 - 1e-6
    loops = [np.asarray(p, dtype=float) for p in b.plate.to_polygons()]
    for centre, fitted in zip(b.bolt_holes, hub.hole_fits):
        edge = min(_segment_distance(np.asarray(centre), loop) for loop in loops)
        assert edge >= EDGE_DISTANCE * fitted.nominal - 1e-6, (centre, edge)


def test_a_base_whose_holes_lack_room_in_their_sector_names_the_roller_count():
    """A 75 mm base puts the APR's bolt hole at radius 104 - 75 + 1.5 * 6.6 = 38.9 mm or so, where
    the sector's side is 38.9 * sin(pi / 14) - 0.25 = 8.4 mm away: less than 1.5 * 6.6 = 9.9."""
    from omniwheel.bracket.parts import design_structure
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel import compute_layout, load_spec

    layout = compute_layout(load_spec(None, ["bracket.base_length=75"]))
    with pytest.raises(DesignError) as err:
        design_structure(layout, {k: roller_design(layout, k) for k in layout.kinds})
    assert "from the line halfway to the next junction" in str(err.value)
    assert "wheel.pairs" in err.value.keys
