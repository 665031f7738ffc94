"""What the contact trace means for a wheel rolling at a given speed.

The wheel centre's height h(psi) is also the instantaneous rolling radius
(the contact point is the instantaneous centre of rotation), so the distance
travelled per revolution is the integral of h: its mean is the radius a
simulator or a controller must be given.  Between transitions the centre
either runs level (on the barrel) or pivots about a fillet's centre, which
accelerates it downward by omega^2 (R - f); at each transition its vertical
velocity jumps by omega |dh/dpsi| (the wheel lands on the next roller).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omniwheel.wheel.contact import ContactTrace, SupportModel


@dataclass(frozen=True)
class Harmonic:
    order: int  # cycles per wheel revolution
    frequency_hz: float
    amplitude_um: float


@dataclass(frozen=True)
class Vibration:
    speed_rpm: float
    ground_speed_m_s: float
    ripple_pp_um: float
    ripple_rms_um: float
    transitions_per_rev: int
    fundamental_hz: float
    harmonics: tuple[Harmonic, ...]
    velocity_jump_mm_s: float  # largest vertical velocity step at a transition
    pivot_acceleration_m_s2: float  # downward, while the contact is on a fillet or an edge
    rolling_radius_min_mm: float
    rolling_radius_max_mm: float
    rolling_radius_mean_mm: float
    spectrum_order: np.ndarray
    spectrum_um: np.ndarray


def _slope(model: SupportModel, psi: float, roller: int, eps: float = 1e-7) -> float:
    a = model.alpha(np.array([psi - eps, psi + eps]))
    h = model.roller_support(a)[:, roller]
    return float((h[1] - h[0]) / (2 * eps))


def vibration(model: SupportModel, trace: ContactTrace, speed_rpm: float, n_harmonics: int = 5) -> Vibration:
    omega = speed_rpm * 2 * math.pi / 60
    h = trace.height_mm
    n = len(h)
    spectrum = np.abs(np.fft.rfft(h - h.mean())) * 2 / n * 1000  # um
    k0 = len(trace.transitions)
    orders = [k0 * m for m in range(1, n_harmonics + 1) if k0 * m < len(spectrum)]
    harmonics = tuple(Harmonic(k, k * speed_rpm / 60, float(spectrum[k])) for k in orders)
    jumps = [abs(_slope(model, t.psi_rad, t.rollers[1]) - _slope(model, t.psi_rad, t.rollers[0]))
             for t in trace.transitions]
    mean = float(h.mean())
    return Vibration(
        speed_rpm=speed_rpm, ground_speed_m_s=omega * mean * 1e-3,
        ripple_pp_um=trace.ripple_mm * 1000, ripple_rms_um=float(np.std(h)) * 1000,
        transitions_per_rev=k0, fundamental_hz=k0 * speed_rpm / 60, harmonics=harmonics,
        velocity_jump_mm_s=omega * max(jumps, default=0.0),
        pivot_acceleration_m_s2=omega**2 * (model.R - model.f) * 1e-3,
        rolling_radius_min_mm=trace.h_min, rolling_radius_max_mm=trace.h_max, rolling_radius_mean_mm=mean,
        spectrum_order=np.arange(len(spectrum)), spectrum_um=spectrum)


def rpm_for_ground_speed(speed_m_s: float, rolling_radius_mm: float) -> float:
    return speed_m_s / (rolling_radius_mm * 1e-3) * 60 / (2 * math.pi)
