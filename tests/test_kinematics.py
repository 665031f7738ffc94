"""The base's kinematics against the paper's equations."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from omniwheel.kinematics import (
    BaseGeometry,
    body_twist_from_wheel_speeds,
    integrate_odometry,
    paper_direct,
    wheel_speeds_from_body_twist,
)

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


def printed_eq10(a, b, c):
    """Eq. 10 as printed: alpha = 90 - atan(sqrt3 (va - vb) / (va + vb - 2 vc)), in degrees."""
    return 90 - math.degrees(math.atan(math.sqrt(3) * (a - b) / (a + b - 2 * c)))


@pytest.mark.parametrize("alpha", [-179.0, -135.0, -90.0, -45.0, -1.0, 1.0, 45.0, 90.0, 135.0, 179.0])
def test_eq10_as_printed_is_off_by_180_for_every_motion_with_a_rightward_component(alpha):
    """By Eq. 2, va + vb - 2 vc = 3 v sin(alpha): the printed atan gives alpha for
    motions with a leftward component (0 < alpha < 180 deg, +y left) and alpha + 180
    for those with a rightward one (180 < alpha < 360); paper_direct is right for both."""
    a, b, c = paper_eq2(0.3, alpha, 0.2)  # a rotation too: it cancels in both sums
    assert a + b - 2 * c == pytest.approx(3 * 0.3 * math.sin(math.radians(alpha)), abs=1e-12)
    _, ours, _ = paper_direct(G, [b, a, c])
    assert (math.degrees(ours) - alpha + 180) % 360 - 180 == pytest.approx(0, abs=1e-9)
    off = (printed_eq10(a, b, c) - alpha) % 360
    if alpha > 0:
        assert min(off, 360 - off) < 1e-9
    else:
        assert off == pytest.approx(180, abs=1e-9)


def test_odometry_integrates_the_exact_arc():
    twists = np.tile([0.3, 0.1, 0.4], (100, 1))
    exact = integrate_odometry(twists, 0.05)[-1]
    fine = integrate_odometry(np.tile([0.3, 0.1, 0.4], (100000, 1)), 0.05 / 1000)[-1]
    assert exact == pytest.approx(fine, abs=1e-6)
    # a closed circle: 2 pi / w seconds of constant twist returns home
    T = 2 * math.pi / 0.4
    home = integrate_odometry([[0.3, 0.1, 0.4]], T)[-1]
    assert home[:2] == pytest.approx([0, 0], abs=1e-12)


@pytest.mark.parametrize("n", range(3, 13))
def test_a_base_of_n_wheels_is_evenly_spaced_and_its_direct_model_inverts_its_inverse(n):
    """Wheel 1 at 180/n deg, the rest clockwise 360/n apart; the direct model, diag(2/n, 2/n,
    1/(n R^2)) M^T, gives back any twist, as numpy's pseudo-inverse of M does; and rims that
    disagree by a slip on one wheel give pinv's least-squares twist."""
    from omniwheel.kinematics.base import wheel_angles_deg

    angles = wheel_angles_deg(n)
    assert angles[0] == pytest.approx(180 / n) and all(-180 < a <= 180 for a in angles)
    steps = [(angles[k] - angles[k + 1]) % 360 for k in range(n - 1)]
    assert steps == pytest.approx([360 / n] * (n - 1))
    g = BaseGeometry.even(0.3, n)
    M = g.matrix
    assert M.shape == (n, 3) and np.allclose(M[:, 2], 0.3)
    for twist in ([0.3, -0.2, 0.7], [0.0, 0.5, 0.0], [-0.4, 0.1, -1.2]):
        v = wheel_speeds_from_body_twist(g, *twist)
        assert body_twist_from_wheel_speeds(g, v) == pytest.approx(twist, abs=1e-12)
        v[0] += 0.05  # one wheel slips
        assert body_twist_from_wheel_speeds(g, v) == pytest.approx(np.linalg.pinv(M) @ v, abs=1e-12)


def test_uneven_wheels_take_the_least_squares_inverse():
    g = BaseGeometry(0.25, tuple(math.radians(a) for a in (90.0, -20.0, -160.0, 170.0)))
    v = np.array([0.3, -0.1, 0.25, 0.05])
    assert body_twist_from_wheel_speeds(g, v) == pytest.approx(np.linalg.pinv(g.matrix) @ v, abs=1e-12)


def test_the_paper_s_three_wheels_are_wheel_angles_of_three():
    from omniwheel.kinematics.base import WHEEL_ANGLES_DEG, wheel_angles_deg

    assert WHEEL_ANGLES_DEG == (60.0, -60.0, 180.0) == wheel_angles_deg(3)
    with pytest.raises(ValueError):
        wheel_angles_deg(2)
