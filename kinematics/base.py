"""Wheel speeds and body motion of a base of omni wheels, the paper's three or more.

Robot frame (REP 103): x forward, y left, z up; positive rotation is
counter-clockwise seen from above.  The paper's base has three wheels: wheel 1
front-left at +60 deg, wheel 2 front-right at -60 deg, wheel 3 at the back at
180 deg, each `radius` from the centre.  A base of n wheels (`base.wheels`) has
them evenly spaced the same way: wheel 1 at 180/n deg, the rest clockwise
(`wheel_angles_deg`), so four sit at the corners, 45, -45, -135 and 135 deg.
A wheel's speed v_i is its rim speed along the counter-clockwise tangent t_i at
its position, so that a positive rotation of the base turns every wheel
forward:

    v_i = t_i . (vx, vy) + R w,   t_i = (-sin p_i, cos p_i)

which is the paper's Eq. 2 (v_a, v_b, v_c = v cos(30 - a), v cos(150 - a),
v cos(270 - a) + wR) with its wheels a, b, c at -60, +60 and 180 deg: paper
wheel a is our wheel 2, b is wheel 1, c is wheel 3.  The paper's figures
are not in its text; this labelling is the one that puts wheel 1 front-left,
wheel 2 front-right and wheel 3 at the back as its Section 4 says.

Naming: "wheel speeds from body twist" is the paper's inverse model (Eq. 2);
"body twist from wheel speeds" is its direct model (Eq. 9-11).  Later papers
of the same group call the latter the inverse one; the function names say
which way each goes.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np


def wheel_angles_deg(n: int) -> tuple[float, ...]:
    """n wheels evenly round the centre: wheel 1 at 180/n deg, the rest clockwise, in (-180, 180]."""
    if n < 3:
        raise ValueError(f"a base of omni wheels needs three wheels or more, not {n}")
    return tuple(a + 360.0 if a <= -180.0 else a for a in (180.0 / n - 360.0 * k / n for k in range(n)))


WHEEL_ANGLES_DEG = wheel_angles_deg(3)  # the paper's: wheels 1, 2, 3 at 60, -60, 180


@dataclass(frozen=True)
class BaseGeometry:
    radius_m: float  # wheel centre to robot centre (the paper's R)
    angles_rad: tuple[float, ...] = tuple(math.radians(a) for a in WHEEL_ANGLES_DEG)

    @classmethod
    def even(cls, radius_m: float, wheels: int) -> BaseGeometry:
        return cls(radius_m, tuple(math.radians(a) for a in wheel_angles_deg(wheels)))

    @property
    def matrix(self) -> np.ndarray:
        """M with v = M @ (vx, vy, w): rows are (t_ix, t_iy, R)."""
        return np.array([[-math.sin(p), math.cos(p), self.radius_m] for p in self.angles_rad])

    @functools.cached_property
    def direct(self) -> np.ndarray:
        """(3, n): the least-squares inverse of M, (M^T M)^-1 M^T, made once per geometry (the
        odometry asks it every control period).  For n wheels evenly spaced M^T M is
        diag(n/2, n/2, n R^2), so it is diag(2/n, 2/n, 1/(n R^2)) M^T (for the paper's three,
        diag(2/3, 2/3, 1/(3 R^2)) M^T)."""
        M, R = self.matrix, self.radius_m
        n = len(M)
        if np.allclose(M.T @ M, np.diag([n / 2, n / 2, n * R * R]), rtol=0.0, atol=1e-12 * max(1.0, n * R * R)):
            return np.diag([2 / n, 2 / n, 1 / (n * R * R)]) @ M.T
        return np.linalg.solve(M.T @ M, M.T)


def wheel_speeds_from_body_twist(geometry: BaseGeometry, vx: float, vy: float, w: float) -> np.ndarray:
    """Rim speeds (m/s) of wheels 1, 2, 3 for a body twist (m/s, m/s, rad/s): Eq. 2."""
    return geometry.matrix @ np.array([vx, vy, w])


def body_twist_from_wheel_speeds(geometry: BaseGeometry, v: np.ndarray) -> np.ndarray:
    """(vx, vy, w) from rim speeds: the least-squares inverse of Eq. 2 (`BaseGeometry.direct`),
    exact where the rims agree (three wheels: the inverse itself)."""
    return geometry.direct @ np.asarray(v, dtype=float)


def paper_direct(geometry: BaseGeometry, v: np.ndarray) -> tuple[float, float, float]:
    """The paper's Eq. 9-11 in its wheel labels, alpha by atan2: (speed m/s, alpha rad, w rad/s).

    Eq. 10 as printed, alpha = 90 - atan(sqrt3 (va - vb) / (va + vb - 2 vc)), is off
    by 180 deg whenever va + vb - 2 vc = 3 v sin(alpha) < 0, i.e. for every motion with
    a rightward component (180 < alpha < 360 deg), and undefined for pure rotation and
    for straight forward or backward motion (alpha = 0, 180); atan2 is not.
    """
    v1, v2, v3 = (float(x) for x in v)
    va, vb, vc = v2, v1, v3  # paper's a, b, c
    gx = (va + vb - 2 * vc) / 3
    gy = math.sqrt(3) * (va - vb) / 3
    speed = math.hypot(gx, gy)
    # the paper's G has x along alpha = 90 deg and y along alpha = 0 (Eq. 8 with Eq. 2)
    alpha = math.atan2(gx, gy) if speed > 0 else 0.0
    w = (va + vb + vc) / (3 * geometry.radius_m)
    return speed, alpha, w


def integrate_odometry(twists: np.ndarray, dt: float, pose0=(0.0, 0.0, 0.0)) -> np.ndarray:
    """World poses (x, y, heading) from body twists held for dt each, integrated
    exactly as constant-twist arcs in the world frame."""
    x, y, th = pose0
    out = [(x, y, th)]
    for vx, vy, w in np.asarray(twists, dtype=float):
        dth = w * dt
        if abs(dth) < 1e-12:
            dx, dy = vx * dt, vy * dt
        else:  # the body-frame displacement of a constant twist over dt
            s, c = math.sin(dth), math.cos(dth)
            dx = (vx * s - vy * (1 - c)) / w
            dy = (vx * (1 - c) + vy * s) / w
        x += dx * math.cos(th) - dy * math.sin(th)
        y += dx * math.sin(th) + dy * math.cos(th)
        th += dth
        out.append((x, y, th))
    return np.array(out)
