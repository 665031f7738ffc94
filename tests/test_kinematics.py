"""The base's kinematics against the paper's equations."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from omniwheel.kinematics import (BaseGeometry, body_twist_from_wheel_speeds, integrate_odometry, paper_direct,
                                  wheel_speeds_from_body_twist)

G = BaseGeometry(0.22)


def paper_eq2(v, alpha_deg, w, R=0.22):
    """Eq. 2 as printed, in the paper's wheel labels a, b, c."""
    return [v * math.cos(math.radians(30 - alpha_deg)) + w * R, v * math.cos(math.radians(150 - alpha_deg)) + w * R,
            v * math.cos(math.radians(270 - alpha_deg)) + w * R]


@pytest.mark.parametrize("alpha", range(0, 360, 45))
def test_inverse_model_is_the_paper_s_eq2(alpha):
    v, w = 0.4, 0.3
    a, b, c = paper_eq2(v, alpha, w)
    ours = wheel_speeds_from_body_twist(G, v * math.cos(math.radians(alpha)), v * math.sin(math.radians(alpha)), w)
    assert ours == pytest.approx([b, a, c], abs=1e-12)  # wheel 1 = paper b, wheel 2 = paper a, wheel 3 = c


@settings(max_examples=100, deadline=None)
@given(st.floats(-2, 2), st.floats(-2, 2), st.floats(-3, 3))
def test_direct_model_inverts_the_inverse(vx, vy, w):
    v = wheel_speeds_from_body_twist(G, vx, vy, w)
    assert body_twist_from_wheel_speeds(G, v) == pytest.approx([vx, vy, w], abs=1e-9)
    speed, alpha, w2 = paper_direct(G, v)
    assert speed == pytest.approx(math.hypot(vx, vy), abs=1e-9)
    assert w2 == pytest.approx(w, abs=1e-9)
    if speed > 1e-6:
        assert math.cos(alpha) * speed == pytest.approx(vx, abs=1e-7)
        assert math.sin(alpha) * speed == pytest.approx(vy, abs=1e-7)


def test_eq10_as_printed_is_off_by_180_where_the_design_notes_say():
    a, b, c = paper_eq2(0.3, 180, 0.0)  # moving backwards: va + vb - 2 vc < 0
    printed = 90 - math.degrees(math.atan(math.sqrt(3) * (a - b) / (a + b - 2 * c)))
    _, alpha, _ = paper_direct(G, [b, a, c])
    assert abs(((printed - math.degrees(alpha)) % 360) - 180) < 1e-9


def test_odometry_integrates_the_exact_arc():
    twists = np.tile([0.3, 0.1, 0.4], (100, 1))
    exact = integrate_odometry(twists, 0.05)[-1]
    fine = integrate_odometry(np.tile([0.3, 0.1, 0.4], (100000, 1)), 0.05 / 1000)[-1]
    assert exact == pytest.approx(fine, abs=1e-6)
    # a closed circle: 2 pi / w seconds of constant twist returns home
    T = 2 * math.pi / 0.4
    home = integrate_odometry([[0.3, 0.1, 0.4]], T)[-1]
    assert home[:2] == pytest.approx([0, 0], abs=1e-12)
