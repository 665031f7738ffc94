"""The four omni-wheel types of the paper's Fig. 1 as running surfaces, for the
three-dimensional contact trace (`omniwheel.checks.trace3d`).

Every type is a set of rollers, each a solid of revolution: a centre and an axis
in the wheel frame (z the wheel's axis, the mid-plane z = 0) and a convex
profile r(s) along its axis.  The shapes follow from a few numbers each, at the
diameter of the wheel they are compared with:

- alternating (the APR, d), single-row (a) and double-row (c): the rollers the
  pipeline builds, read from the layout (`wheel.type`, `single_row.*`,
  `double_row.*`);
- mecanum (b): n rollers whose axes lean by `angle` from the wheel's axis in the
  tangent plane, at axis distance d = R - r0 (30 mm rollers: the fattest that
  keep clear of their neighbours at the APR's width).  Their profile is exact for a
  circular silhouette: the envelope of the spheres centred on the axis that
  touch the wheel's cylinder of radius R from inside (radius
  rho(s) = R - sqrt(d^2 + s^2 sin^2 angle)), i.e. the canal surface with profile
  (s - rho rho', rho sqrt(1 - rho'^2)).  The count is the least that keeps a
  roller under the wheel at every angle: a roller touches the cylinder over the
  wheel angles |phi| <= atan(s_e sin(angle) / d), s_e the axis station where its
  contact reaches the wheel's side face (s_e cos(angle) = width / 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TYPES = ("alternating", "single-row", "double-row", "mecanum")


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


@dataclass(frozen=True)
class Mecanum:
    angle_deg: float = 45.0  # of the roller axes from the wheel's axis
    diameter: float = 30.0  # mm, the rollers' largest diameter, 2 (R - d): at 46 mm wide and 300 mm, 19
    # rollers 2.5 mm apart; 34 mm ones would run into each other
    rollers: int = 0  # 0: the least count for continuous contact

    def geometry(self, diameter: float, width: float) -> tuple[float, float, float, int]:
        """(R, d, s_e, n): radius, axis distance, end station of the contact, roller count."""
        R = diameter / 2
        d = R - self.diameter / 2
        g = math.radians(self.angle_deg)
        s_e = width / 2 / math.cos(g)
        phi_e = math.atan(s_e * math.sin(g) / d)
        n = self.rollers or math.ceil(math.pi / phi_e - 1e-9)
        return R, d, s_e, n

    def profile(self, R: float, d: float, s_e: float, m: int = 4001) -> np.ndarray:
        """The canal surface's (axial position, radius) from the spheres at stations |s| <= s_e."""
        g = math.radians(self.angle_deg)
        s = np.linspace(-s_e, s_e, m)
        q = np.sqrt(d * d + (s * math.sin(g)) ** 2)
        rho = R - q
        drho = -s * math.sin(g) ** 2 / q
        return np.column_stack([s - rho * drho, rho * np.sqrt(1 - drho**2)])

    def surfaces(self, diameter: float, width: float) -> WheelSurfaces:
        R, d, s_e, n = self.geometry(diameter, width)
        g = math.radians(self.angle_deg)
        prof = self.profile(R, d, s_e)
        out = []
        for i in range(n):
            th = 2 * math.pi * i / n
            radial = np.array([math.cos(th), math.sin(th), 0.0])
            tangent = np.array([-math.sin(th), math.cos(th), 0.0])
            axis = math.cos(g) * np.array([0.0, 0.0, 1.0]) + math.sin(g) * tangent
            out.append(RollerSurface(centre=radial * d, axis=axis, profile=prof))
        return WheelSurfaces("mecanum", R, width, tuple(out), largest_gap_mm=0.0, roller_angle_deg=self.angle_deg,
                             note=f"{n} rollers at {self.angle_deg:g} deg, the least count for continuous contact")


PROFILE_TOLERANCE_MM = 1e-6  # a built roller's profile as vertices on it, chords this close: uniform samples
# across its 0.5 mm fillets let the trace's refinement overshoot the true support by 40 nm


def ring_surfaces(layout, designs: dict) -> WheelSurfaces:
    """The rollers of a wheel the pipeline builds (alternating, single-row, double-row)
    from its layout and roller designs (`omniwheel.rollers.solids.RollerDesign`)."""
    out = []
    for r in layout.rollers:
        curve = designs[r.kind].running
        out.append(RollerSurface(centre=np.array(r.centre_mm, dtype=float), axis=np.array(r.axis, dtype=float),
                                 profile=curve.points(PROFILE_TOLERANCE_MM)))
    ring = layout.ring
    key = "single_row" if ring.type == "single-row" else "double_row"
    note = "" if ring.type == "alternating" else (
        f"{ring.count} rollers {ring.module.length:g} mm long, {ring.module.diameter:g} mm across ({key}.*)")
    if ring.rows > 1:
        note = (f"two rows of {note.removeprefix(f'{ring.count} ')}, {ring.spacing:g} mm apart; each row's gaps fall "
                "on the other row's barrels")
    return WheelSurfaces(ring.type, layout.running_radius_mm, layout.width_mm, tuple(out),
                         largest_gap_mm=max(layout.running_gap_mm, 0.0), note=note)
