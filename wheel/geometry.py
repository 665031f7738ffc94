"""Closed forms of the single-plane alternating-roller wheel.

Every roller's running surface is the wheel's envelope circle (radius R in the
wheel plane) revolved about the roller's axis, a line at distance d from the
wheel centre.  In a roller's own (x along the axis, r from the axis)
half-plane the profile is therefore an arc of radius R centred at (0, -d): the
wheel centre.  These formulas are the one place that says so; the layout and
the spec's validation both read them.
"""

from __future__ import annotations

import math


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
