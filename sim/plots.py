"""The pictures of `omniwheel simulate`, drawn as the paper's Figs. 18-28 are."""

from __future__ import annotations

import math

import numpy as np

from omniwheel.export.plots import _png
from omniwheel.export.render import pyplot
from omniwheel.kinematics.base import integrate_odometry
from omniwheel.sim.experiments import PAPER_BOUNDS, RunResult
from omniwheel.sim.motor import PAPER_OPEN_LOOP, Drive, step_response


def _planned_path(r: RunResult, n: int = 200) -> np.ndarray:
    return integrate_odometry(np.repeat([r.plan.twist], n, axis=0), r.plan.duration_s / n)


def _tick(ax, pose, colour, length=0.05):
    x, y, th = pose
    ax.plot([x, x + length * math.cos(th)], [y, y + length * math.sin(th)], color=colour, lw=1.2)


def trajectories_png(runs: list[RunResult]) -> bytes:
    """Figs. 25 and 28: every run's path, planned, true (MuJoCo) and by odometry; a
    circle marks the true end, a cross the odometry's, a tick each heading."""
    groups = [(e, [r for r in runs if r.plan.experiment == e]) for e in ("validation", "curve", "rotation")]
    groups = [(e, rs) for e, rs in groups if rs]
    fig, axes = pyplot().subplots(1, len(groups), figsize=(6.2 * len(groups), 6.2), squeeze=False)
    titles = {"validation": "straight runs, heading held (Fig. 25)", "curve": "curved runs (Fig. 28)",
              "rotation": "rotation in place"}
    for ax, (e, rs) in zip(axes[0], groups):
        for r in rs:
            p = _planned_path(r)
            ax.plot(p[:, 0], p[:, 1], color="0.7", lw=0.8, ls="--")
            ax.plot(r.truth[:, 0], r.truth[:, 1], color="tab:blue", lw=1.0)
            ax.plot(r.odometry[:, 0], r.odometry[:, 1], color="tab:orange", lw=0.8, ls=":")
            ax.plot(*r.truth[-1, :2], "o", mfc="none", color="tab:blue", ms=7)
            ax.plot(*r.odometry[-1, :2], "x", color="tab:orange", ms=7)
            _tick(ax, r.truth[-1], "tab:blue")
            _tick(ax, r.odometry[-1], "tab:orange")
            _tick(ax, r.planned, "0.5")
        ax.plot([], [], color="0.7", ls="--", label="planned")
        ax.plot([], [], "o-", mfc="none", color="tab:blue", label="true (simulator)")
        ax.plot([], [], "x:", color="tab:orange", label="odometry (encoders)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(lw=0.3)
        ax.set_xlabel("x  [m]")
        ax.set_ylabel("y  [m]")
        ax.set_title(titles[e])
        ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return _png(fig)


def errors_png(runs: list[RunResult]) -> bytes:
    """Figs. 26 and 27: each run's end against the plan and the odometry against the
    truth, with the paper's bounds."""
    names = [r.plan.name.replace("validation ", "").replace("curve ", "curve\n") for r in runs]
    x = np.arange(len(runs))
    fig, (a, b) = pyplot().subplots(2, 1, figsize=(max(8.0, 0.6 * len(runs) + 2), 7), sharex=True)
    a.bar(x - 0.2, [r.position_error_mm for r in runs], 0.4, label="true - planned")
    a.bar(x + 0.2, [r.odometry_error_mm for r in runs], 0.4, label="odometry - true")
    a.axhline(PAPER_BOUNDS["position_mm"], color="tab:blue", lw=0.8, ls="--", label="paper: 60 mm")
    a.axhline(PAPER_BOUNDS["odometry_mm"], color="tab:orange", lw=0.8, ls="--", label="paper: 30 mm")
    a.set_ylabel("position error  [mm]")
    a.legend(fontsize=8, ncol=2)
    b.bar(x - 0.2, [r.heading_error_deg for r in runs], 0.4, label="true - planned")
    b.bar(x + 0.2, [r.odometry_heading_error_deg for r in runs], 0.4, label="odometry - true")
    for s in (1, -1):
        b.axhline(s * PAPER_BOUNDS["heading_deg"], color="0.4", lw=0.8, ls="--")
    b.set_ylabel("heading error  [deg]")
    b.legend(fontsize=8)
    b.set_xticks(x, names, fontsize=8)
    for ax in (a, b):
        ax.grid(lw=0.3, axis="y")
    a.set_title("Final errors of every run (the paper's Figs. 26-27 and its bounds, dashed)")
    fig.tight_layout()
    return _png(fig)


def wheels_png(run: RunResult) -> bytes:
    """Figs. 22-24: each wheel's setpoint, true and measured speed, and its duty, in one run."""
    fig, axes = pyplot().subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(run.t, run.target_rpm[:, i], color="0.5", ls="--", lw=1, label="setpoint")
        ax.plot(run.t, run.wheel_rpm[:, i], color="tab:blue", lw=1, label="true speed")
        ax.step(run.t, run.measured_rpm[:, i], color="tab:green", lw=0.7, where="post", label="encoder estimate")
        ax.set_ylabel(f"wheel {i + 1}  [rpm]")
        ax.grid(lw=0.3)
        twin = ax.twinx()
        twin.plot(run.t, run.duty[:, i], color="tab:red", lw=0.8, label="PWM")
        twin.set_ylabel("PWM  [%]", color="tab:red")
        twin.set_ylim(min(run.duty[:, i].min(), 0.0) - 1, max(run.duty[:, i].max(), 0.0) + 1)
        if i == 0:
            ax.legend(loc="upper right", fontsize=8)
    axes[0].set_title(f"Wheel speeds and PWM in MuJoCo, {run.plan.name} (the paper's Figs. 22-24)")
    axes[-1].set_xlabel("time  [s]")
    fig.tight_layout()
    return _png(fig)


def drive_png(drive: Drive) -> bytes:
    """Figs. 18 and 21: the fitted drive's open-loop and PI step responses beside the
    paper's speeds."""
    fig, (a, b) = pyplot().subplots(1, 2, figsize=(11, 4.2))
    for duty, rpm in PAPER_OPEN_LOOP:
        run = step_response(drive, duty=duty)
        line, = a.plot(run.t, run.rpm, lw=1, label=f"{duty:g} % PWM")
        a.axhline(rpm, color=line.get_color(), ls="--", lw=0.7)
    a.axvline(0.1, color="0.5", lw=0.7, ls=":")
    a.set_title("open loop: model (solid), paper's speeds (dashed), 0.1 s (dotted)")
    for target in (44.0, 29.0, 15.0):
        run = step_response(drive, target_rpm=target, seconds=4.0)
        b.plot(run.t, run.rpm, lw=1, label=f"target {target:g} rpm")
    b.axvline(1.0, color="0.5", lw=0.7, ls=":")
    b.set_title("PI loop (KP 0.01, KI 1.50, 1.42 %/rpm)")
    for ax in (a, b):
        ax.set_xlabel("time  [s]")
        ax.set_ylabel("wheel speed  [rpm]")
        ax.grid(lw=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return _png(fig)
