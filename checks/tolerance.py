"""Monte Carlo of the ripple over manufacturing tolerances, vectorised.

Each roller's running surface is displaced radially by
delta = dD/2 + d_axis + d_cover (its turned diameter, the position of its axis
seats, its cover thickness), each drawn normal with the spec's tolerance as
3 sigma.  A radial translation changes a convex body's support by
delta cos(alpha), so each sampled wheel's h(psi) is the nominal rollers'
supports plus that term.  Its highest point is on a roller's crown
(R + delta, or near the barrel's end when delta < 0), its lowest at a
crossing of neighbours, found for all samples at once by bisection.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .contact import ContactTrace, SupportModel


@dataclass(frozen=True)
class ToleranceResult:
    samples: int
    seed: int
    sigma_um: float  # of each roller's radial displacement
    ripple_um: np.ndarray  # peak-to-peak per sample

    def percentile(self, q: float) -> float:
        return float(np.percentile(self.ripple_um, q))


def tolerance_ripple(model: SupportModel, trace: ContactTrace, roller_diameter: float, axis_position: float,
                     cover_thickness: float, samples: int, seed: int, chunk: int = 2000) -> ToleranceResult:
    rng = np.random.default_rng(seed)
    n = len(model.theta)
    sigma = math.sqrt((roller_diameter / 6) ** 2 + (axis_position / 3) ** 2 + (cover_thickness / 3) ** 2)
    ripple = np.empty(samples)
    for start in range(0, samples, chunk):
        m = min(chunk, samples - start)
        delta = (rng.normal(0, roller_diameter / 6, (m, n)) + rng.normal(0, axis_position / 3, (m, n))
                 + rng.normal(0, cover_thickness / 3, (m, n)))
        ripple[start:start + m] = ripple_for_offsets(model, trace, delta) * 1000
    return ToleranceResult(samples=samples, seed=seed, sigma_um=sigma * 1000, ripple_um=ripple)


def ripple_for_offsets(model: SupportModel, trace: ContactTrace, delta: np.ndarray) -> np.ndarray:
    """Peak-to-peak ripple (mm) of wheels whose rollers are displaced radially by
    delta (m wheels x n rollers, mm)."""
    delta = np.atleast_2d(delta)
    m = len(delta)
    pairs = np.array([t.rollers for t in trace.transitions])  # (k, 2)
    centres = np.array([t.psi_rad for t in trace.transitions])
    crown = model.R + np.maximum(delta, delta * np.cos(model.beta))
    low_crown = model.R + np.minimum(delta, delta * np.cos(model.beta))
    # bracket each crossing: it moves by about delta / slope, far less than the 2 degrees allowed
    span = math.radians(2.0)
    lo = np.broadcast_to(centres - span, (m, len(centres))).copy()
    hi = np.broadcast_to(centres + span, (m, len(centres))).copy()
    i, j = pairs[:, 0], pairs[:, 1]
    di, dj = delta[:, i], delta[:, j]
    for _ in range(32):  # 4 deg / 2^32: the crossing to 1e-11 rad, its height to 1e-8 mm
        mid = 0.5 * (lo + hi)
        ai = (mid - model.theta[i] + math.pi) % (2 * math.pi) - math.pi
        aj = (mid - model.theta[j] + math.pi) % (2 * math.pi) - math.pi
        ahead = _support(model, ai, i) + di * np.cos(ai) >= _support(model, aj, j) + dj * np.cos(aj)
        lo = np.where(ahead, mid, lo)  # still on roller i: the crossing lies further on
        hi = np.where(ahead, hi, mid)
    psi = 0.5 * (lo + hi)
    ai = (psi - model.theta[i] + math.pi) % (2 * math.pi) - math.pi
    dip = _support(model, ai, i) + di * np.cos(ai)
    return crown.max(axis=1) - np.minimum(dip.min(axis=1), low_crown.min(axis=1))


def _support(model: SupportModel, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
    s, c = np.abs(np.sin(alpha)), np.cos(alpha)
    edge = model.xc[roller] * s + (model.rc[roller] + model.d[roller]) * c + model.f
    return np.where(np.abs(alpha) <= model.beta[roller], model.R, edge)
