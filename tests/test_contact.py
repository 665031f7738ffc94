"""Contact trace, vibration and tolerances against closed forms."""

import json
import math

import numpy as np
import pytest
from reference import OTHER_SPECS

from omniwheel.checks.tolerance import ripple_for_offsets, tolerance_ripple
from omniwheel.checks.vibration import vibration
from omniwheel.wheel import compute_layout, load_spec
from omniwheel.wheel.contact import SupportModel, contact_trace

CASES = {"default": [], "w250_p6": OTHER_SPECS["w250_p6"], "w300_p8_sharp": OTHER_SPECS["w300_p8_sharp"],
         "w200_p5": OTHER_SPECS["w200_p5"]}


def _gap_angle(spec, f):
    """Angle between the two fillet centres (f = 0: the sharp edges) seen from the wheel centre."""
    R = spec.wheel.diameter / 2
    halves = [math.asin((getattr(spec.rollers, k).length / 2 - f) / (R - f)) for k in ("big", "small")]
    return math.pi / spec.wheel.pairs - sum(halves)


@pytest.fixture(params=list(CASES), scope="module")
def layout(request):
    return compute_layout(load_spec(overrides=CASES[request.param]))


def test_sharp_edge_dip_is_the_closed_form(layout):
    tr = contact_trace(SupportModel.from_layout(layout, fillet=0.0), 0.01)
    R = layout.spec.wheel.diameter / 2
    g = _gap_angle(layout.spec, 0.0)
    closed = R * (1 - math.cos(g / 2))
    assert tr.ripple_mm == pytest.approx(closed, rel=1e-2)
    assert tr.ripple_mm == pytest.approx(closed, rel=1e-6)  # the dip is found exactly, not on the grid


def test_filleted_dip_is_the_closed_form(layout):
    """Near a gap each roller is a circle of radius f whose centre is R - f from the
    wheel centre: the two cross at (R - f) cos(G/2) + f."""
    f = layout.spec.rollers.edge_fillet
    tr = contact_trace(SupportModel.from_layout(layout), 0.01)
    R = layout.spec.wheel.diameter / 2
    G = _gap_angle(layout.spec, f)
    assert tr.ripple_mm == pytest.approx(R - (R - f) * math.cos(G / 2) - f, rel=1e-6)


def test_the_support_model_s_closed_ripple_is_the_trace_s(layout):
    """`design` screens by the support model's closed form: it is the test's own and the trace's."""
    f = layout.spec.rollers.edge_fillet
    R = layout.spec.wheel.diameter / 2
    model = SupportModel.from_layout(layout)
    assert model.closed_ripple_mm() == pytest.approx(R - (R - f) * math.cos(_gap_angle(layout.spec, f) / 2) - f,
                                                     rel=1e-12, abs=1e-15)
    assert model.closed_ripple_mm() == pytest.approx(contact_trace(model, 0.01).ripple_mm, rel=1e-6, abs=1e-12)


@pytest.mark.parametrize("kind", ["single-row", "double-row", "mecanum"])
def test_the_closed_ripple_of_the_other_types(kind):
    """Rows of rollers in the wheel's planes have the closed form (the double row's spans overlap: none);
    a mecanum roller's end is no circle in the floor's plane, and has none."""
    model = SupportModel.from_layout(compute_layout(load_spec(overrides=[f"wheel.type={kind}"])))
    closed = model.closed_ripple_mm()
    if kind == "mecanum":
        assert closed is None
    else:
        assert closed == pytest.approx(contact_trace(model, 0.01).ripple_mm, rel=1e-6, abs=1e-9)


def test_transitions_and_contact_positions(layout):
    tr = contact_trace(SupportModel.from_layout(layout), 0.01)
    n = 2 * layout.spec.wheel.pairs
    assert len(tr.transitions) == n
    assert sorted(t.rollers for t in tr.transitions) == sorted((i, (i + 1) % n) for i in range(n))
    # the contact never leaves the rollers' length, and each roller carries it end to end
    for r in layout.rollers:
        on = tr.roller == r.index
        assert on.any()
        x = tr.contact_x_mm[on]
        assert np.all(np.abs(x) <= r.length_mm / 2 + 1e-9)
        assert x.max() - x.min() > 0.95 * r.length_mm
    assert np.all(tr.lateral_mm == 0)
    # heights never above the running circle, and equal to it on every barrel
    R = layout.running_radius_mm
    assert tr.height_mm.max() == pytest.approx(R, abs=1e-12)
    assert np.all(tr.height_mm <= R + 1e-12)


def test_vibration_closed_forms(layout):
    model = SupportModel.from_layout(layout)
    tr = contact_trace(model, 0.01)
    rpm = 60.0
    v = vibration(model, tr, rpm)
    omega = 2 * math.pi
    f = layout.spec.rollers.edge_fillet
    R = layout.running_radius_mm
    n = 2 * layout.spec.wheel.pairs
    assert v.transitions_per_rev == n and v.fundamental_hz == pytest.approx(n)
    assert v.pivot_acceleration_m_s2 == pytest.approx(omega**2 * (R - f) * 1e-3)
    G = _gap_angle(layout.spec, f)
    # at the crossing the two circles' slopes are +-(R - f) sin(G/2)
    assert v.velocity_jump_mm_s == pytest.approx(2 * omega * (R - f) * math.sin(G / 2), rel=1e-4)
    assert v.rolling_radius_mean_mm == pytest.approx(np.mean(tr.height_mm))
    assert v.rolling_radius_min_mm == pytest.approx(R - tr.ripple_mm)
    assert v.ground_speed_m_s == pytest.approx(omega * v.rolling_radius_mean_mm * 1e-3)
    assert [h.order for h in v.harmonics[:3]] == [n, 2 * n, 3 * n]


def _dip_with_offsets(spec, d_big, d_small):
    """Wheel-centre height at the first gap when the big and small rollers are moved
    radially by d_big, d_small: each roller's edge is a circle of radius f whose centre
    moves with it, and the two circles' common support is f plus the distance from
    the wheel centre to the line through their centres."""
    R, f = spec.wheel.diameter / 2, spec.rollers.edge_fillet
    bb = math.asin((spec.rollers.big.length / 2 - f) / (R - f))
    bs = math.asin((spec.rollers.small.length / 2 - f) / (R - f))
    pitch = math.pi / spec.wheel.pairs
    cb = (R - f) * np.array([math.cos(bb), math.sin(bb)]) + d_big * np.array([1.0, 0.0])
    cs = (R - f) * np.array([math.cos(pitch - bs), math.sin(pitch - bs)]) + d_small * np.array(
        [math.cos(pitch), math.sin(pitch)])
    return f + abs(cb[0] * cs[1] - cb[1] * cs[0]) / np.linalg.norm(cb - cs)


def test_one_roller_type_undersize_gives_about_its_undersize():
    layout = compute_layout(load_spec())
    model = SupportModel.from_layout(layout)
    tr = contact_trace(model, 0.01)
    R = layout.running_radius_mm
    delta = np.array([0.0 if r.kind == "big" else -0.025 for r in layout.rollers])
    expected = max(R - _dip_with_offsets(layout.spec, 0.0, -0.025), 0.025)
    assert ripple_for_offsets(model, tr, delta)[0] == pytest.approx(expected, rel=1e-3)
    assert 0.025 < expected < 0.03  # the dip, not the low crowns, sets it: about 26.6 um
    # every roller moved out 50 um: crowns rise 50 um, the edges less
    expected = R + 0.05 - _dip_with_offsets(layout.spec, 0.05, 0.05)
    assert ripple_for_offsets(model, tr, np.full(14, 0.05))[0] == pytest.approx(expected, rel=1e-3)


def test_monte_carlo_is_seeded_and_reduces_to_nominal():
    layout = compute_layout(load_spec())
    model = SupportModel.from_layout(layout)
    tr = contact_trace(model, 0.01)
    a = tolerance_ripple(model, tr, 0.02, 0.02, 0.05, 2000, seed=7)
    b = tolerance_ripple(model, tr, 0.02, 0.02, 0.05, 2000, seed=7)
    c = tolerance_ripple(model, tr, 0.02, 0.02, 0.05, 2000, seed=8)
    assert np.array_equal(a.ripple_um, b.ripple_um) and not np.array_equal(a.ripple_um, c.ripple_um)
    zero = tolerance_ripple(model, tr, 0.0, 0.0, 0.0, 50, seed=1)
    assert np.allclose(zero.ripple_um, tr.ripple_mm * 1000)
    assert a.percentile(50) > tr.ripple_mm * 1000
    # the crowns alone: the expected range of 14 normal offsets (sigma ~ 18 um) is about 3.4 sigma
    assert 2.5 * a.sigma_um < a.percentile(50) < 5 * a.sigma_um


def test_report_on_the_default_wheel(default_build, tmp_path):
    from omniwheel.pipeline import write_report

    rep = default_build.report
    assert rep.passed, [c.name for c in rep.failures]
    assert rep.check("rim_gap").value <= 2.5 and rep.check("rim_gap").limit == "<= 2.5"
    assert rep.check("transitions_per_rev").value == 14
    assert rep.check("contact_margin").value > 0
    assert rep.check("lateral_offset").value == 0
    mesh = rep.check("ripple_mesh").value
    assert abs(mesh - rep.check("ripple").value) <= 2 * default_build.spec.mesh.tolerance * 1000
    out = write_report(default_build, tmp_path / "r")
    doc = json.loads((out / "report.json").read_text())
    assert {"checks", "spec", "passed"} <= set(doc)
    assert all(set(c) >= {"name", "value", "unit", "limit", "passed"} for c in doc["checks"])
    page = (out / "report.html").read_text()
    assert 'id="omniwheel-data"' in page and 'id="omniwheel-glb"' in page  # the page: tests/test_page.py
    for png in ("report_height.png", "report_contact.png", "report_spectrum.png", "report_tolerance.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"
