"""Monte Carlo of the ripple over manufacturing tolerances, vectorised.

Each roller's running surface is displaced radially by
delta = dD/2 + d_axis + d_cover (its turned diameter, the position of its axis
seats, its cover thickness), each drawn normal with the spec's tolerance as
3 sigma.  A radial translation changes a convex body's support by
delta cos(alpha), so each sampled wheel's h(psi) is the nominal rollers'
supports plus that term.  Its highest point is on a roller's crown
(R + delta, or near the barrel's end when delta < 0), its lowest at a
crossing of neighbours, in closed form for all samples at once while both
rollers carry it on their fillets (bisected where not).  The samples are drawn
in fixed chunks, each from its own stream of the seed, so that a study split
across workers draws the same wheels as one process.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from omniwheel.wheel.contact import ContactTrace, SupportModel

CHUNK = 10_000  # samples drawn from one seeded stream: the unit a worker takes


@dataclass(frozen=True)
class ToleranceResult:
    samples: int
    seed: int
    sigma_um: float  # of each roller's radial displacement
    ripple_um: np.ndarray  # peak-to-peak per sample

    def percentile(self, q: float) -> float:
        return float(np.percentile(self.ripple_um, q))


def chunks(samples: int) -> list[tuple[int, int]]:
    """(index, size) of the seeded chunks `samples` are drawn in: fixed by the count
    alone, so that the samples are the same however many workers share them."""
    return [(c, min(CHUNK, samples - c * CHUNK)) for c in range(-(-samples // CHUNK))]


def chunk_ripple(model: SupportModel, trace: ContactTrace, sigmas: tuple[float, float, float], seed: int,
                 index: int, size: int) -> np.ndarray:
    """Ripple (um) of the `size` wheels of chunk `index`: its own stream of the seed
    (numpy's SeedSequence spawn key), three normal offsets per roller, summed."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))
    delta = rng.normal(0.0, 1.0, (size, len(model.theta), 3)) @ np.asarray(sigmas, dtype=float)
    return ripple_for_offsets(model, trace, delta) * 1000


def _chunk(model: SupportModel, trace: ContactTrace, sigmas: tuple[float, float, float], seed: int,
           chunk: tuple[int, int]) -> np.ndarray:
    return chunk_ripple(model, trace, sigmas, seed, *chunk)


def tolerance_ripple(model: SupportModel, trace: ContactTrace, roller_diameter: float, axis_position: float,
                     cover_thickness: float, samples: int, seed: int, map_chunks=map) -> ToleranceResult:
    """`map_chunks(fn, chunks)` runs the chunks: the builtin map here, a distributed one
    (`omniwheel.distributed.dask_map`) across workers, with the same samples either way."""
    sigmas = (roller_diameter / 6, axis_position / 3, cover_thickness / 3)
    sigma = math.sqrt(sum(x * x for x in sigmas))
    parts = list(map_chunks(functools.partial(_chunk, model, trace, sigmas, seed), chunks(samples)))
    ripple = np.concatenate(parts) if parts else np.empty(0)
    return ToleranceResult(samples=samples, seed=seed, sigma_um=sigma * 1000, ripple_um=ripple)


def ripple_for_offsets(model: SupportModel, trace: ContactTrace, delta: np.ndarray) -> np.ndarray:
    """Peak-to-peak ripple (mm) of wheels whose rollers are displaced radially by
    delta (m wheels x n rollers, mm).

    A displaced roller's support is a sinusoid of the floor direction psi on each
    part of its surface: C + P cos psi + Q sin psi, with C = R on the barrel
    (R + delta cos a) and C = f on an edge fillet (xc |sin a| + (rc + d + delta)
    cos a + f).  So two neighbours cross, on whichever parts carry them there, in
    closed form: each of the four pairings has its two roots, and the crossing is
    the root nearest the nominal one whose parts are the ones assumed.  Where
    none is (never seen), that crossing is bisected on the whole support."""
    delta = np.atleast_2d(delta)
    pairs = np.array([t.rollers for t in trace.transitions])  # (k, 2)
    centres = np.array([t.psi_rad for t in trace.transitions])
    crown = model.R + np.maximum(delta, delta * np.cos(model.beta))
    low_crown = model.R + np.minimum(delta, delta * np.cos(model.beta))
    i, j = pairs[:, 0], pairs[:, 1]
    span = math.radians(2.0)

    # in each crossing's own frame (psi = centre + u, so that the roots need no wrapping) a
    # support is h = C + (P0 + delta Pd) cos u + (Q0 + delta Qd) sin u, with per crossing:
    ti, tj = model.theta[i], model.theta[j]
    const = {
        "Pdi": np.cos(ti - centres), "Qdi": np.sin(ti - centres),
        "Pdj": np.cos(tj - centres), "Qdj": np.sin(tj - centres),
        "offi": _wrap(centres - ti), "offj": _wrap(centres - tj), "bi": model.beta[i], "bj": model.beta[j],
    }
    for key, r, side in (("i", i, +1.0), ("j", j, -1.0)):  # a fillet: (rc + d) and xc turned by t - centre
        k0, x = model.rc[r] + model.d[r], side * model.xc[r]
        pd, qd = const[f"Pd{key}"], const[f"Qd{key}"]
        const[f"P0{key}"], const[f"Q0{key}"] = k0 * pd - x * qd, x * pd + k0 * qd

    def crossings(di, dj, at, on_i: bool, on_j: bool):
        """Heights of the crossings with i on its barrel (on_i) or fillet and j likewise; NaN
        where the root is not on those parts.  `at` picks the per-crossing constants."""
        g = {name: at(v) for name, v in const.items()}
        ci, cj = (model.R if on_i else model.f), (model.R if on_j else model.f)
        pi_, qi = di * g["Pdi"], di * g["Qdi"]
        if not on_i:
            pi_, qi = pi_ + g["P0i"], qi + g["Q0i"]
        pj, qj = dj * g["Pdj"], dj * g["Qdj"]
        if not on_j:
            pj, qj = pj + g["P0j"], qj + g["Q0j"]
        a, b, c = pi_ - pj, qi - qj, ci - cj  # c + a cos u + b sin u = 0
        amp = np.hypot(a, b)
        with np.errstate(invalid="ignore", divide="ignore"):
            spread = np.arccos(np.clip(-c / amp, -1.0, 1.0))
        phase = np.arctan2(b, a)
        best = np.full(np.shape(a), np.nan)
        for u in (phase + spread, phase - spread):
            u = np.where(u > math.pi, u - 2 * math.pi, np.where(u < -math.pi, u + 2 * math.pi, u))
            ok = ((np.abs(c) <= amp) & (np.abs(u) < span) & ~(np.abs(u) >= np.abs(best))
                  & ((np.abs(u + g["offi"]) <= g["bi"]) == on_i) & ((np.abs(u + g["offj"]) <= g["bj"]) == on_j))
            best = np.where(ok, u, best)
        return ci + pi_ * np.cos(best) + qi * np.sin(best)

    di, dj = delta[:, i], delta[:, j]
    # both on their fillets, as the nominal crossings are; the other pairings only where that fails
    first, *rest = model.pairings
    dip = crossings(di, dj, lambda v: v, *first)
    for on_i, on_j in rest:
        rows, col = np.nonzero(np.isnan(dip))
        if not len(rows):
            break
        dip[rows, col] = crossings(di[rows, col], dj[rows, col], lambda v: v[col], on_i, on_j)
    lost = np.isnan(dip).any(axis=1)
    if lost.any():
        dip[lost] = _dips_by_bisection(model, trace, delta[lost])
    return crown.max(axis=1) - np.minimum(dip.min(axis=1), low_crown.min(axis=1))


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _dips_by_bisection(model: SupportModel, trace: ContactTrace, delta: np.ndarray) -> np.ndarray:
    """The height at each crossing of neighbours (m x k, mm), bisected on the whole
    support: a crossing moves by about delta / slope, far less than the 2 degrees
    bracketed."""
    m = len(delta)
    pairs = np.array([t.rollers for t in trace.transitions])
    centres = np.array([t.psi_rad for t in trace.transitions])
    span = math.radians(2.0)
    lo = np.broadcast_to(centres - span, (m, len(centres))).copy()
    hi = np.broadcast_to(centres + span, (m, len(centres))).copy()
    i, j = pairs[:, 0], pairs[:, 1]
    di, dj = delta[:, i], delta[:, j]
    for _ in range(32):  # 4 deg / 2^32: the crossing to 1e-11 rad, its height to 1e-8 mm
        mid = 0.5 * (lo + hi)
        ai = _wrap(mid - model.theta[i])
        aj = _wrap(mid - model.theta[j])
        ahead = _support(model, ai, i) + di * np.cos(ai) >= _support(model, aj, j) + dj * np.cos(aj)
        lo = np.where(ahead, mid, lo)  # still on roller i: the crossing lies further on
        hi = np.where(ahead, hi, mid)
    psi = 0.5 * (lo + hi)
    ai = _wrap(psi - model.theta[i])
    return _support(model, ai, i) + di * np.cos(ai)


def _support(model: SupportModel, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
    return model.support_of(alpha, roller)
