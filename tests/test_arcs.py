"""Outlines as lines and true arcs (omniwheel.core.arcs), against closed forms."""

import math

import numpy as np
import pytest

from omniwheel.core.arcs import arc_geometry, contour_area, edge_lengths, fit_arcs, sample


def _rounded_rectangle(w: float, h: float, r: float, chords: int) -> np.ndarray:
    """A w x h rectangle with corners rounded to r, each corner in `chords` chords, vertices on the arcs."""
    pts = []
    for cx, cy, a0 in ((w / 2 - r, h / 2 - r, 0.0), (-w / 2 + r, h / 2 - r, 90.0),
                       (-w / 2 + r, -h / 2 + r, 180.0), (w / 2 - r, -h / 2 + r, 270.0)):
        for t in np.radians(a0 + np.linspace(0, 90, chords + 1)):
            pts.append((cx + r * math.cos(t), cy + r * math.sin(t)))
    return np.array(pts)


def test_a_rounded_rectangle_becomes_four_lines_and_four_arcs_of_its_radius():
    w, h, r = 40.0, 25.0, 3.0
    contour = fit_arcs(_rounded_rectangle(w, h, r, 24), tol=1e-6, chord_tol=0.01)
    assert len(contour) == 8
    arcs = [(a, b, k) for a, b, k in zip(contour, contour[1:] + contour[:1], [v[2] for v in contour]) if k]
    assert len(arcs) == 4
    for a, b, k in arcs:
        centre, radius, _, sweep = arc_geometry(a[:2], b[:2], k)
        assert radius == pytest.approx(r, abs=1e-9) and sweep == pytest.approx(math.pi / 2, abs=1e-9)
    # closed forms: the area and the perimeter of a rounded rectangle
    assert contour_area(contour) == pytest.approx(w * h - (4 - math.pi) * r * r, rel=1e-12)
    assert edge_lengths(contour).sum() == pytest.approx(2 * (w + h) - 8 * r + 2 * math.pi * r, rel=1e-12)


def test_a_clockwise_loop_has_negative_area_and_the_same_arcs():
    w, h, r = 30.0, 20.0, 5.0
    contour = fit_arcs(_rounded_rectangle(w, h, r, 16)[::-1], tol=1e-6, chord_tol=0.01)
    assert contour_area(contour) == pytest.approx(-(w * h - (4 - math.pi) * r * r), rel=1e-12)


def test_chords_too_far_from_an_arc_stay_lines():
    # a square's corner and two of its sides: three points always lie on a circle,
    # but its arc would stray from the chords far more than allowed
    square = np.array([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)])
    contour = fit_arcs(square, tol=1e-6, chord_tol=0.01)
    assert [v[2] for v in contour] == [0.0] * 4
    assert contour_area(contour) == pytest.approx(100.0)


def test_sample_keeps_its_chords_within_the_sagitta():
    r = 7.0
    circle = [(r, 0.0, math.tan(math.pi / 4)), (-r, 0.0, math.tan(math.pi / 4))]  # two half circles
    for sagitta in (0.1, 0.01, 0.001):
        pts = sample(circle, sagitta)
        assert np.hypot(pts[:, 0], pts[:, 1]) == pytest.approx(r, abs=1e-12)  # vertices on the arc
        chords = np.linalg.norm(np.roll(pts, -1, axis=0) - pts, axis=1)
        assert (r - np.sqrt(r * r - chords**2 / 4)).max() <= sagitta
