"""The contact trace in three dimensions, for any set of rollers (`omniwheel.wheel.types`).

With the floor direction u = (cos psi, sin psi, 0) in the wheel frame, a
roller (centre c, unit axis a, convex profile r(s)) reaches furthest along u at

    h = c.u + max_s [ s (a.u) + r(s) sqrt(1 - (a.u)^2) ],

at the point c + s* a + r(s*) w, w the unit part of u across the axis.  The
wheel centre's height is the largest roller's h; the contact point's z is its
lateral offset from the mid-plane.  The profile's maximum is found on its
samples and refined by the parabola through the best three (error of the third
order in the sample spacing).  Each roller is evaluated only for the floor
directions within `window` of its own direction, where it can carry the wheel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omniwheel.wheel.types import WheelSurfaces


@dataclass(frozen=True)
class Trace3D:
    psi_rad: np.ndarray
    height_mm: np.ndarray  # wheel-centre height above the floor
    lateral_mm: np.ndarray  # the contact point's offset from the mid-plane (wheel z)
    along_mm: np.ndarray  # the contact's station along its roller's axis, from the roller's centre
    roller: np.ndarray  # which roller carries the wheel

    @property
    def ripple_mm(self) -> float:
        return float(self.height_mm.max() - self.height_mm.min())

    @property
    def lateral_excursion_mm(self) -> float:
        return float(self.lateral_mm.max() - self.lateral_mm.min())

    @property
    def transitions_per_rev(self) -> int:
        return int(np.count_nonzero(self.roller != np.roll(self.roller, 1)))

    def spectrum(self) -> tuple[np.ndarray, np.ndarray]:
        """One-sided amplitude (mm) of the height at each order per revolution."""
        n = len(self.height_mm)
        amp = np.abs(np.fft.rfft(self.height_mm - self.height_mm.mean())) * 2 / n
        return np.arange(len(amp)), amp


def _support(profile: np.ndarray, au: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per direction: max over the profile of s au + r q, and the (s, r) where it is reached."""
    s, r = profile[:, 0], profile[:, 1]
    f = au[:, None] * s[None, :] + q[:, None] * r[None, :]
    k = np.clip(np.argmax(f, axis=1), 1, len(s) - 2)
    rows = np.arange(len(au))
    f0, f1, f2 = f[rows, k - 1], f[rows, k], f[rows, k + 1]
    den = f0 - 2 * f1 + f2
    t = np.where(np.abs(den) > 1e-300, 0.5 * (f0 - f2) / np.where(den == 0, 1, den), 0.0)
    t = np.clip(t, -1.0, 1.0)
    top = np.maximum(f1 - 0.25 * (f0 - f2) * t, f.max(axis=1))  # never below a sample
    si = np.interp(k + t, np.arange(len(s)), s)
    ri = np.interp(k + t, np.arange(len(r)), r)
    return top, si, ri


TIE_MM = 1e-9  # two rollers this close in height share the contact: it stays where it was


def trace3d(wheel: WheelSurfaces, step_deg: float = 0.01, window_deg: float | None = None) -> Trace3D:
    n = int(round(360.0 / step_deg))
    psi = np.arange(n) * (2 * math.pi / n)
    u = np.column_stack([np.cos(psi), np.sin(psi), np.zeros(n)])
    m = len(wheel.rollers)
    heights = np.full((n, m), -np.inf)
    laterals = np.zeros((n, m))
    alongs = np.zeros((n, m))
    # a roller can only carry the wheel near its own direction
    per_row = m // wheel.rows
    window = math.radians(window_deg) if window_deg else 2 * math.pi / per_row
    for i, r in enumerate(wheel.rollers):
        theta = math.atan2(r.centre[1], r.centre[0])
        idx = np.nonzero(np.abs((psi - theta + math.pi) % (2 * math.pi) - math.pi) <= window)[0]
        uu = u[idx]
        au = uu @ r.axis
        q = np.sqrt(np.maximum(1 - au * au, 0.0))
        top, s_star, r_star = _support(r.profile, au, q)
        across = uu - au[:, None] * r.axis
        norm = np.linalg.norm(across, axis=1)
        w = across / np.where(norm > 0, norm, 1)[:, None]
        heights[idx, i] = uu @ r.centre + top
        laterals[idx, i] = r.centre[2] + s_star * r.axis[2] + r_star * w[:, 2]
        alongs[idx, i] = s_star
    # the carrying roller: the highest, but a tie keeps the one that carried before
    best = np.argmax(heights, axis=1)
    roller = best.copy()
    top = heights[np.arange(n), best]
    current = int(best[0])
    for k in range(n):
        if heights[k, current] < top[k] - TIE_MM:
            current = int(best[k])
        roller[k] = current
    rows = np.arange(n)
    return Trace3D(psi_rad=psi, height_mm=top, lateral_mm=laterals[rows, roller], along_mm=alongs[rows, roller],
                   roller=roller)
