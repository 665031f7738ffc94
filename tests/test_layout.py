"""Spans, gaps and frames of the layout against independent constructions."""

import math

import numpy as np
import pytest
from reference import OTHER_SPECS, end_edge_point, surface_leave_angle

from omniwheel.wheel import compute_layout, load_spec

CASES = {"default": [], **OTHER_SPECS}


@pytest.fixture(params=list(CASES), scope="module")
def layout(request):
    return compute_layout(load_spec(overrides=CASES[request.param]))


def test_default_rim_gap_is_the_papers():
    lay = compute_layout(load_spec())
    # closed form: gap angle = 2pi/14 - asin(67.5/(2*149.2)) - asin(60.5/(2*149.2)), chord on 149.2
    Rm = 149.2
    gamma = 2 * math.pi / 14 - math.asin(33.75 / Rm) - math.asin(30.25 / Rm)
    assert lay.rim_gap_mm == pytest.approx(2 * Rm * math.sin(gamma / 2), abs=0.01)
    assert lay.rim_gap_mm == pytest.approx(2.455, abs=0.001)
    assert lay.rim_gap_mm <= 2.5


def test_rim_gap_matches_the_end_edge_points(layout):
    s = layout.spec
    Rm = s.wheel.diameter / 2 - s.wheel.cover
    n = 2 * s.wheel.pairs
    for i in range(n):
        a, b = layout.rollers[i], layout.rollers[(i + 1) % n]
        ra = s.rollers.big if a.kind == "big" else s.rollers.small
        rb = s.rollers.big if b.kind == "big" else s.rollers.small
        pa = end_edge_point(Rm, ra.diameter, ra.length, 2 * math.pi * i / n, +1)
        pb = end_edge_point(Rm, rb.diameter, rb.length, 2 * math.pi * (i + 1) / n, -1)
        # the end edges lie on the metal envelope
        assert np.linalg.norm(pa) == pytest.approx(Rm, abs=1e-9)
        assert np.linalg.norm(pb) == pytest.approx(Rm, abs=1e-9)
        assert layout.rim_gap_mm == pytest.approx(np.linalg.norm(pb - pa), abs=1e-9)


def test_spans_and_kinds(layout):
    s = layout.spec
    Rm = s.wheel.diameter / 2 - s.wheel.cover
    n = 2 * s.wheel.pairs
    assert len(layout.rollers) == n
    for r in layout.rollers:
        spec_r = s.rollers.big if r.index % 2 == 0 else s.rollers.small
        assert r.kind == ("big" if r.index % 2 == 0 else "small")
        p0 = end_edge_point(Rm, spec_r.diameter, spec_r.length, r.angle_rad, -1)
        p1 = end_edge_point(Rm, spec_r.diameter, spec_r.length, r.angle_rad, +1)
        span = math.atan2(p0[0] * p1[1] - p0[1] * p1[0], p0 @ p1)
        assert 2 * r.half_span_rad == pytest.approx(span, abs=1e-12)
        assert r.angle_rad == pytest.approx(2 * math.pi * r.index / n)
        assert r.axis_distance_mm == pytest.approx(Rm - spec_r.diameter / 2)
        # the axis is tangent: perpendicular to the centre's direction
        assert np.dot(r.axis, r.centre_mm) == pytest.approx(0, abs=1e-9)
        assert np.linalg.norm(r.centre_mm) == pytest.approx(r.axis_distance_mm)


def test_running_gap_includes_cover_and_fillets(layout):
    s = layout.spec
    R = s.wheel.diameter / 2
    f = s.rollers.edge_fillet
    halves = []
    for kind in ("big", "small"):
        r = getattr(s.rollers, kind)
        d = R - s.wheel.cover - r.diameter / 2
        halves.append(surface_leave_angle(R, d, r.length / 2, f))
    gamma = math.pi / s.wheel.pairs - sum(halves)
    assert layout.running_gap_mm == pytest.approx(2 * R * math.sin(gamma / 2), abs=1e-9)
    assert layout.running_gap_mm > layout.rim_gap_mm


def test_default_running_gap_without_fillet_is_design_notes_value():
    lay = compute_layout(load_spec(overrides=["rollers.edge_fillet=0"]))
    assert lay.running_gap_mm == pytest.approx(2.82, abs=0.005)


def test_junction_frames(layout):
    for j in layout.junctions:
        a, b = (layout.rollers[i] for i in j.rollers)
        o = np.array(j.origin_mm)
        # the origin lies on both roller axes
        for r in (a, b):
            assert np.cross(np.subtract(o, r.centre_mm), r.axis) == pytest.approx(np.zeros(3), abs=1e-9)
        R = np.column_stack([j.x_axis, j.y_axis, j.z_axis])
        assert R.T @ R == pytest.approx(np.eye(3), abs=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        # x radial through the origin, hand alternates with the kinds
        assert np.cross(j.x_axis, o) == pytest.approx(np.zeros(3), abs=1e-9)
        assert j.hand == (1 if a.kind == "big" else -1)


def test_alternate_junctions_are_mirror_images(layout):
    """In its junction's frame, each roller kind sits at the same place up to y -> -y."""
    seen = {}
    for j in layout.junctions:
        T = np.linalg.inv(j.pose())
        for i in j.rollers:
            r = layout.rollers[i]
            c = (T @ [*r.centre_mm, 1.0])[:3]
            mirrored = c * [1, j.hand, 1]
            if r.kind in seen:
                assert mirrored == pytest.approx(seen[r.kind], abs=1e-9)
            else:
                seen[r.kind] = mirrored
