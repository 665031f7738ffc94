"""The report's plots (matplotlib, PNG bytes)."""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

import numpy as np

from omniwheel.export.render import pyplot
from omniwheel.export.report import envelope

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, metadata={"Software": None})
    pyplot().close(fig)
    return buf.getvalue()


def height_png(result: BuildResult) -> bytes:
    rep = result.report
    R = result.layout.running_radius_mm
    deg = np.degrees(rep.trace.psi_rad)
    t = rep.trace.transitions[0]
    c = math.degrees(t.psi_rad)
    zoom = np.abs(deg - c) <= 1.5
    fig, (a, b) = pyplot().subplots(2, 1, figsize=(10, 7))
    series = (("exact, fillets", rep.trace.height_mm, "-", 1.2), ("exported mesh", rep.mesh_height_mm, "--", 0.8),
              ("sharp edges (reference)", rep.sharp.height_mm, ":", 0.8))
    for label, h, ls, lw in series:
        mid, lo, hi = envelope(deg, (h - R) * 1000, 2000)  # a revolution has more samples than pixels
        a.fill_between(mid, lo, hi, lw=lw, ls=ls, label=label, alpha=0.6)
        b.plot(deg[zoom], (h[zoom] - R) * 1000, lw=lw, ls=ls, label=label)
    for ax in (a, b):
        ax.set_ylabel("wheel centre height - R  [um]")
        ax.grid(lw=0.3)
    a.set_title(f"Wheel-centre height over one revolution: ripple {rep.trace.ripple_mm * 1000:.2f} um, "
                f"{len(rep.trace.transitions)} transitions")
    a.set_xlim(0, 360)
    a.legend(loc="lower right", fontsize=8)
    b.set_xlim(c - 1.5, c + 1.5)
    b.set_xlabel("floor direction in the wheel frame  [deg]")
    b.set_title(f"zoom on the transition from roller {t.rollers[0]} to roller {t.rollers[1]}")
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.9, hspace=0.35)
    return _png(fig)


def contact_png(result: BuildResult) -> bytes:
    tr = result.report.trace
    kinds = np.array([r.kind for r in result.layout.rollers])[tr.roller]
    deg = np.degrees(tr.psi_rad)
    fig, ax = pyplot().subplots(figsize=(10, 4))
    starts = np.r_[0, np.nonzero(tr.roller[1:] != tr.roller[:-1])[0] + 1, len(deg)]
    labelled = set()
    for s0, s1 in zip(starts[:-1], starts[1:]):  # one line per stretch on one roller
        kind = kinds[s0]
        ax.plot(deg[s0:s1], tr.contact_x_mm[s0:s1], lw=1.5, color="tab:blue" if kind == result.layout.kinds[0] else "tab:orange",
                label=None if kind in labelled else result.layout.kind(kind).title)
        labelled.add(kind)
    ax.set_xlim(0, 360)
    ax.set_xlabel("floor direction in the wheel frame  [deg]")
    ax.set_ylabel("contact along the roller  [mm]")
    ax.set_title("Contact trace: where along which roller the floor touches (lateral offset 0 throughout)")
    ax.legend(fontsize=8)
    ax.grid(lw=0.3)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.9, hspace=0.35)
    return _png(fig)


def spectrum_png(result: BuildResult) -> bytes:
    v = result.report.vibration
    k0 = v.transitions_per_rev
    top = min(len(v.spectrum_um) - 1, 12 * k0)
    order = v.spectrum_order[1:top + 1]
    fig, ax = pyplot().subplots(figsize=(10, 4))
    ax.vlines(order * v.speed_rpm / 60, 0, v.spectrum_um[1:top + 1], lw=1.0)
    ax.set_xlabel(f"frequency at {v.speed_rpm:g} rpm ({v.ground_speed_m_s:.2f} m/s)  [Hz]")
    ax.set_ylabel("amplitude  [um]")
    ax.set_title(f"Spectrum of the wheel-centre height: fundamental {v.fundamental_hz:.2f} Hz "
                 f"({k0} per revolution) and its harmonics")
    ax.grid(lw=0.3)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.9, hspace=0.35)
    return _png(fig)


def tolerance_png(result: BuildResult) -> bytes:
    tol = result.report.tolerance
    limit = result.spec.checks.max_ripple_p99_um
    fig, ax = pyplot().subplots(figsize=(10, 4))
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
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.9, hspace=0.35)
    return _png(fig)


def wheel_types_png(traces: dict) -> bytes:
    """The paper's Fig. 1 in numbers: each type's contact trace drawn on the floor
    (lateral offset against the distance rolled), its wheel-centre height and that
    height's spectrum."""
    fig, axes = pyplot().subplots(len(traces), 3, figsize=(15, 2.3 * len(traces)), squeeze=False,
                                  gridspec_kw={"width_ratios": [3, 2, 2]})
    for (name, (wheel, tr)), (a, b, c) in zip(traces.items(), axes):
        order, amp = tr.spectrum()
        top = min(len(order), 4 * max(tr.transitions_per_rev, 1) + 1)
        c.bar(order[1:top], amp[1:top] * 1000, width=0.8)
        c.set_yscale("symlog", linthresh=0.01)
        c.set_ylim(0, max(2 * float(amp[1:top].max(initial=0)) * 1000, 1.0))  # a flat trace's rounding noise unseen
        c.set_ylabel("amplitude [um]")
        c.grid(lw=0.3)
        rolled = tr.psi_rad * wheel.running_radius_mm  # the floor under the wheel, one revolution
        a.plot(rolled, tr.lateral_mm, lw=0.8)
        a.axhline(0, color="0.6", lw=0.5)
        a.set_ylim(-0.6 * max(wheel.width_mm, 10), 0.6 * max(wheel.width_mm, 10))
        a.set_ylabel(f"{name}\nlateral [mm]")
        dh = (tr.height_mm - wheel.running_radius_mm) * 1000
        b.plot(np.degrees(tr.psi_rad), dh, lw=0.8)
        b.set_ylim(min(dh.min(), -1.0) * 1.1, 1.0)  # a flat trace drawn flat, not its rounding noise
        b.set_ylabel("height - R [um]")
        b.set_title(f"ripple {tr.ripple_mm * 1000:.1f} um, lateral {tr.lateral_excursion_mm:.1f} mm, "
                    f"{tr.transitions_per_rev} transitions", fontsize=9)
        for ax in (a, b):
            ax.grid(lw=0.3)
    axes[0][0].set_title("contact trace on the floor over one revolution")
    axes[-1][0].set_xlabel("distance rolled [mm]")
    axes[-1][1].set_xlabel("wheel angle [deg]")
    axes[0][2].set_title("height spectrum")
    axes[-1][2].set_xlabel("order [per revolution]")
    fig.tight_layout()
    return _png(fig)
