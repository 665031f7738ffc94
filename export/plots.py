"""The report's plots (matplotlib, PNG bytes)."""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

if TYPE_CHECKING:
    from ..pipeline import BuildResult


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def height_png(result: "BuildResult") -> bytes:
    rep = result.report
    R = result.layout.running_radius_mm
    deg = np.degrees(rep.trace.psi_rad)
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 7))
    for ax in (a, b):
        ax.plot(deg, (rep.trace.height_mm - R) * 1000, lw=1.2, label="exact, fillets")
        ax.plot(deg, (rep.mesh_height_mm - R) * 1000, lw=0.8, ls="--", label="exported mesh")
        ax.plot(deg, (rep.sharp.height_mm - R) * 1000, lw=0.8, ls=":", label="sharp edges (reference)")
        ax.set_ylabel("wheel centre height - R  [um]")
        ax.grid(lw=0.3)
    a.set_title(f"Wheel-centre height over one revolution: ripple {rep.trace.ripple_mm * 1000:.2f} um, "
                f"{len(rep.trace.transitions)} transitions")
    a.set_xlim(0, 360)
    a.legend(loc="lower right", fontsize=8)
    t = rep.trace.transitions[0]
    c = math.degrees(t.psi_rad)
    b.set_xlim(c - 1.5, c + 1.5)
    b.set_xlabel("floor direction in the wheel frame  [deg]")
    b.set_title(f"zoom on the transition from roller {t.rollers[0]} to roller {t.rollers[1]}")
    fig.tight_layout()
    return _png(fig)


def contact_png(result: "BuildResult") -> bytes:
    tr = result.report.trace
    kinds = np.array([r.kind for r in result.layout.rollers])[tr.roller]
    deg = np.degrees(tr.psi_rad)
    fig, ax = plt.subplots(figsize=(10, 4))
    for kind, colour in (("big", "tab:blue"), ("small", "tab:orange")):
        m = kinds == kind
        ax.scatter(deg[m], tr.contact_x_mm[m], s=0.3, c=colour, label=f"{kind} roller")
    ax.set_xlim(0, 360)
    ax.set_xlabel("floor direction in the wheel frame  [deg]")
    ax.set_ylabel("contact along the roller  [mm]")
    ax.set_title("Contact trace: where along which roller the floor touches (lateral offset 0 throughout)")
    ax.legend(markerscale=20, fontsize=8)
    ax.grid(lw=0.3)
    fig.tight_layout()
    return _png(fig)


def spectrum_png(result: "BuildResult") -> bytes:
    v = result.report.vibration
    k0 = v.transitions_per_rev
    top = min(len(v.spectrum_um) - 1, 12 * k0)
    order = v.spectrum_order[1:top + 1]
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.vlines(order * v.speed_rpm / 60, 0, v.spectrum_um[1:top + 1], lw=1.0)
    ax.set_xlabel(f"frequency at {v.speed_rpm:g} rpm ({v.ground_speed_m_s:.2f} m/s)  [Hz]")
    ax.set_ylabel("amplitude  [um]")
    ax.set_title(f"Spectrum of the wheel-centre height: fundamental {v.fundamental_hz:.2f} Hz "
                 f"({k0} per revolution) and its harmonics")
    ax.grid(lw=0.3)
    fig.tight_layout()
    return _png(fig)


def tolerance_png(result: "BuildResult") -> bytes:
    tol = result.report.tolerance
    limit = result.spec.checks.max_ripple_p99_um
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.hist(tol.ripple_um, bins=80, color="tab:gray")
    for q, style in ((50, "-"), (95, "--"), (99, ":")):
        v = tol.percentile(q)
        ax.axvline(v, color="k", ls=style, lw=1, label=f"p{q} = {v:.1f} um")
    ax.axvline(limit, color="tab:red", lw=1.5, label=f"limit on p99 = {limit:g} um")
    ax.axvline(result.report.trace.ripple_mm * 1000, color="tab:blue", lw=1.5,
               label=f"nominal = {result.report.trace.ripple_mm * 1000:.1f} um")
    ax.set_xlabel("peak-to-peak ripple  [um]")
    ax.set_ylabel("samples")
    ax.set_title(f"Ripple over the tolerances: {tol.samples} wheels, seed {tol.seed}")
    ax.legend(fontsize=8)
    ax.grid(lw=0.3)
    fig.tight_layout()
    return _png(fig)
