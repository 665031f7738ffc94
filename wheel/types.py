"""The four omni-wheel types of the paper's Fig. 1 as running surfaces, for the
three-dimensional contact trace (`omniwheel.checks.trace3d`).

Every type is a set of rollers, each a solid of revolution: a centre and an axis
in the wheel frame (z the wheel's axis, the mid-plane z = 0) and a convex
profile r(s) along its axis.  All four are the wheels the pipeline builds, read
from their layouts (`wheel.type` and its table): alternating (the APR, d),
single-row (a), double-row (c) and mecanum (b), whose rollers lean from the
wheel's axis and whose profile is exact for a circular silhouette
(`omniwheel.rollers.canal`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RollerSurface:
    centre: np.ndarray  # (3,) mm, wheel frame
    axis: np.ndarray  # (3,) unit
    profile: np.ndarray  # (m, 2): (s, r) along the axis from the centre, s increasing; r concave


@dataclass(frozen=True)
class WheelSurfaces:
    type: str
    running_radius_mm: float
    width_mm: float
    rollers: tuple[RollerSurface, ...]
    largest_gap_mm: float  # the widest gap of the running surface a row shows the floor
    roller_angle_deg: float = 90.0  # of the roller axes from the wheel's axis (omni 90, mecanum its angle)
    note: str = ""
    rows: int = 1  # rows side by side, each of len(rollers) / rows


PROFILE_TOLERANCE_MM = 1e-6  # a built roller's profile as vertices on it, chords this close: uniform samples
# across its 0.5 mm fillets let the trace's refinement overshoot the true support by 40 nm


def ring_surfaces(layout, designs: dict) -> WheelSurfaces:
    """The rollers of a wheel the pipeline builds from its layout and roller designs
    (`omniwheel.rollers.solids.RollerDesign`)."""
    out = []
    for r in layout.rollers:
        curve = designs[r.kind].running
        out.append(RollerSurface(centre=np.array(r.centre_mm, dtype=float), axis=np.array(r.axis, dtype=float),
                                 profile=curve.points(PROFILE_TOLERANCE_MM)))
    ring = layout.ring
    return WheelSurfaces(ring.type, layout.running_radius_mm, layout.width_mm, tuple(out),
                         largest_gap_mm=max(layout.running_gap_mm, 0.0), roller_angle_deg=ring.module.lean_deg or 90.0,
                         note=layout.wheel_type.surface_note(layout), rows=ring.rows)
