"""Independent computations the tests compare the code against.

Nothing here imports omniwheel: each quantity is derived a second way (vector
constructions, root finding, numerical quadrature) from the paper's geometry.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import integrate, optimize

# three specs beside the default: (overrides, description)
OTHER_SPECS = {
    "w250_p6": ["wheel.diameter=250", "wheel.pairs=6", "wheel.width=40",
                "rollers.big.diameter=38", "rollers.big.length=60", "rollers.big.cup_radius=14",
                "rollers.big.cup_depth=12", "rollers.small.diameter=22", "rollers.small.length=50"],
    "w300_p8_sharp": ["wheel.pairs=8", "wheel.cover=1.2", "rollers.edge_fillet=0",
                      "rollers.big.length=58", "rollers.small.length=52"],
    "w200_p5": ["wheel.diameter=200", "wheel.pairs=5", "wheel.width=36", "axle.diameter=4",
                "rollers.big.diameter=34", "rollers.big.length=58", "rollers.big.cup_radius=11",
                "rollers.big.cup_depth=11", "rollers.small.diameter=20", "rollers.small.length=50",
                "rollers.edge_fillet=0.3"],
}


def end_edge_point(metal_radius: float, diameter: float, length: float, theta: float, side: int) -> np.ndarray:
    """Wheel-plane point of a roller's sharp end edge, by construction: walk
    along the tangent axis to the end plane, then out by the end radius."""
    d = metal_radius - diameter / 2
    u = np.array([math.cos(theta), math.sin(theta)])
    t = np.array([-math.sin(theta), math.cos(theta)])
    end_on_axis = d * u + side * (length / 2) * t
    # end radius: the circle of radius Rm through the end plane, measured from the axis
    end_r = math.sqrt(metal_radius**2 - (length / 2) ** 2) - d
    return end_on_axis + end_r * u


def fillet_centre(R: float, d: float, h: float, f: float) -> tuple[float, float]:
    """Fillet centre by root finding: on x = h - f, at distance R - f from (0, -d)."""
    xc = h - f
    rc = optimize.brentq(lambda rc: math.hypot(xc, rc + d) - (R - f), -d, R)
    return xc, rc


def profile(R: float, d: float, h: float, f: float):
    """r(x) of the filleted barrel and the axial position of the fillet tangent points."""
    if f == 0:
        return (lambda x: math.sqrt(R * R - x * x) - d), h
    xc, rc = fillet_centre(R, d, h, f)
    scale = R / (R - f)
    xt = xc * scale  # tangent point is on the ray from (0, -d) through the centre

    def r(x: float) -> float:
        x = abs(x)
        if x <= xt:
            return math.sqrt(R * R - x * x) - d
        return rc + math.sqrt(max(f * f - (x - xc) ** 2, 0.0))

    return r, xt


def surface_leave_angle(R: float, d: float, h: float, f: float) -> float:
    """Half-angle over which the surface lies on the circle of radius R."""
    _, xt = profile(R, d, h, f)
    r = math.sqrt(R * R - xt * xt) - d
    return math.atan2(xt, r + d)


def swept_volume(R: float, d: float, h: float, f: float) -> float:
    r, xt = profile(R, d, h, f)
    pts = [-xt, xt] if f > 0 else None
    v, _ = integrate.quad(lambda x: math.pi * r(x) ** 2, -h, h, points=pts, epsabs=1e-9, epsrel=1e-12, limit=200)
    return v


def mecanum_radius(R: float, d: float, gamma: float, x: float) -> float:
    """A mecanum roller's radius at x along its axis, as the largest circle about the axis at x
    inside the cylinder x^2 + y^2 = R^2 (the wheel's axis z; the roller's axis through (d, 0, 0),
    gamma from z in the plane tangent there): in the plane square to the axis, the least distance
    from the axis to where the plane meets the cylinder, a quadratic along each direction, on a
    grid of 20,000 directions refined round the least."""
    u = np.array([0.0, math.sin(gamma), math.cos(gamma)])
    e1 = np.array([1.0, 0.0, 0.0])
    e2 = np.cross(u, e1)
    c = np.array([d, 0.0, 0.0]) + x * u

    def reach(theta: np.ndarray) -> np.ndarray:
        v = np.cos(theta)[:, None] * e1 + np.sin(theta)[:, None] * e2
        a = v[:, 0] ** 2 + v[:, 1] ** 2
        b = 2 * (c[0] * v[:, 0] + c[1] * v[:, 1])
        k = c[0] ** 2 + c[1] ** 2 - R * R
        return (-b + np.sqrt(b * b - 4 * a * k)) / (2 * a)

    theta = np.linspace(0, 2 * math.pi, 20_000)
    t0 = theta[np.argmin(reach(theta))]
    return float(reach(np.linspace(t0 - 1e-3, t0 + 1e-3, 20_001)).min())


def mecanum_swept_volume(R: float, d: float, gamma: float, half: float) -> float:
    """pi times the integral of `mecanum_radius` squared over the length (Gauss-Legendre, 48 nodes a half)."""
    nodes, weights = np.polynomial.legendre.leggauss(48)
    xs = half / 2 * (nodes + 1)
    return float(2 * math.pi * half / 2 * sum(w * mecanum_radius(R, d, gamma, x) ** 2 for x, w in zip(xs, weights)))


def winding_number(vertices: np.ndarray, faces: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Generalised winding number (Jacobson et al.): 1 inside a closed mesh, 0 outside."""
    out = []
    for p in np.atleast_2d(points):
        a, b, c = (vertices[faces[:, k]] - p for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
        det = np.einsum("ij,ij->i", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc
               + np.einsum("ij,ij->i", b, c) * la + np.einsum("ij,ij->i", c, a) * lb)
        out.append(np.arctan2(det, den).sum() * 2 / (4 * math.pi))
    return np.array(out)
