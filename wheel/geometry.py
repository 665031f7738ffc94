"""Closed forms of the wheels' rollers.

In-plane wheels (alternating, single-row, double-row): every roller's running
surface is the wheel's envelope circle (radius R in the wheel plane) revolved
about the roller's axis, a line at distance d from the wheel centre.  In a
roller's own (x along the axis, r from the axis) half-plane the profile is
therefore an arc of radius R centred at (0, -d): the wheel centre.

Mecanum: the roller's axis leans by gamma from the wheel's axis in the tangent
plane, and its profile is the canal surface of the spheres on its axis that
touch the wheel's cylinder from inside (see `omniwheel.rollers.canal`).

These formulas are the one place that says so; the layout and the spec's
validation both read them.
"""

from __future__ import annotations

import math

import numpy as np


def axis_distance(envelope_radius: float, max_diameter: float) -> float:
    """Distance from the wheel centre to a roller's axis."""
    return envelope_radius - max_diameter / 2.0


def barrel_radius(x: float, envelope_radius: float, axis_dist: float) -> float:
    """Radius of the barrel at axial position x (sharp-edged profile)."""
    return math.sqrt(envelope_radius**2 - x**2) - axis_dist


def half_span(length: float, envelope_radius: float) -> float:
    """Half the angle (rad) a roller of this length covers on the envelope circle."""
    return math.asin(length / (2.0 * envelope_radius))


def fillet_centre(envelope_radius: float, axis_dist: float, half_length: float,
                  fillet: float) -> tuple[float, float]:
    """Centre (x, r) of the end-edge fillet: tangent to the end plane x = L/2
    and internally tangent to the barrel arc (its centre lies on the arc of
    radius R - f about the wheel centre)."""
    xc = half_length - fillet
    rc = math.sqrt((envelope_radius - fillet) ** 2 - xc**2) - axis_dist
    return xc, rc


def surface_half_angle(length: float, envelope_radius: float, fillet: float) -> float:
    """Half the angle over which a roller's surface lies on the envelope circle.

    With a fillet the surface leaves the circle at the fillet's tangent point,
    which lies on the ray from the wheel centre through the fillet centre.
    """
    return math.asin((length / 2.0 - fillet) / (envelope_radius - fillet))


def chord(angle: float, radius: float) -> float:
    """Straight distance between two points of a circle `angle` apart."""
    return 2.0 * radius * math.sin(angle / 2.0)


def canal_point(envelope_radius: float, axis_dist: float, angle: float, s):
    """(x, r) on a mecanum roller's meridian from the sphere at station s (scalar or array):
    the sphere's radius rho = R - sqrt(d^2 + s^2 sin^2 gamma), the envelope's point
    (s - rho rho', rho sqrt(1 - rho'^2))."""
    s = np.asarray(s, dtype=float)
    k = math.sin(angle) ** 2
    q = np.sqrt(axis_dist * axis_dist + k * s * s)
    rho = envelope_radius - q
    drho = -k * s / q
    return s - rho * drho, rho * np.sqrt(1.0 - drho * drho)


def canal_station(envelope_radius: float, axis_dist: float, angle: float, x: float) -> float:
    """The sphere station whose characteristic circle lies at axial x (x rises with s)."""
    lo, hi = 0.0, abs(x)
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if float(canal_point(envelope_radius, axis_dist, angle, mid)[0]) < abs(x):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def mecanum_contact_station(width: float, angle: float) -> float:
    """The station where a mecanum roller's contact reaches the wheel's side face:
    the contact on the sphere at s lies at z = s cos gamma."""
    return width / 2 / math.cos(angle)


def mecanum_reach(axis_dist: float, angle: float, station: float) -> float:
    """Half the wheel angle over which a mecanum roller touches the cylinder: the
    sphere at s lies in the wheel's direction atan(s sin gamma / d)."""
    return math.atan(station * math.sin(angle) / axis_dist)


def mecanum_count(axis_dist: float, angle: float, station: float) -> int:
    """The least roller count that keeps a roller under the wheel at every angle."""
    return math.ceil(math.pi / mecanum_reach(axis_dist, angle, station) - 1e-9)
