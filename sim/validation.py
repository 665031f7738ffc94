"""What `omniwheel simulate` reports: the runs against the paper's bounds, and
the drive model against the paper's measured step responses."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from omniwheel.sim.experiments import BOUNDS_OF, PAPER_BOUNDS, RunResult
from omniwheel.sim.model import BaseDescription
from omniwheel.sim.motor import (
    KI,
    KP,
    PAPER_OPEN_LOOP,
    PAPER_PI_RISE_S,
    PAPER_RISE_S,
    PERIOD,
    PWM_PER_RPM,
    RPM,
    Drive,
    rise_time,
    step_response,
)


def run_dict(r: RunResult) -> dict:
    p = r.plan
    return {
        "experiment": p.experiment, "name": p.name, "direction_deg": p.direction_deg,
        "twist": {"vx_m_s": p.twist[0], "vy_m_s": p.twist[1], "w_rad_s": p.twist[2]},
        "planned_distance_mm": round(p.distance_mm, 3), "planned_turn_deg": round(p.turn_deg, 4),
        "ideal_time_s": round(p.duration_s, 4),
        "planned_final_mm_deg": _pose(r.planned), "true_final_mm_deg": _pose(r.truth[-1]),
        "odometry_final_mm_deg": _pose(r.odometry[-1]),
        "position_error_mm": round(r.position_error_mm, 3),
        "odometry_error_mm": round(r.odometry_error_mm, 3),
        "heading_error_deg": round(r.heading_error_deg, 4),
        "odometry_heading_error_deg": round(r.odometry_heading_error_deg, 4),
        "largest_slip_mm_s": round(r.largest_slip_m_s * 1e3, 3),
        "largest_duty_pct": round(float(np.abs(r.duty).max()), 2),
        "seconds_to_rest": round(r.sim_seconds, 3),
        "wheel_shortfall_rad": [round(float(x), 5) for x in r.wheel_shortfall_rad],
        "paper_bounds": r.bounds,
        "within_bounds": r.within_bounds,
        "path_mm": _path(r),
    }


PATH_POINTS = 120  # each path as the page draws it (the ends are exact above)


def _path(r: RunResult) -> dict:
    """The run's path, true and by odometry, at most PATH_POINTS poses each (x, y mm)."""
    from omniwheel.sim.plots import _planned_path

    def mm(poses) -> list:
        return [[round(float(x) * 1e3, 2), round(float(y) * 1e3, 2)] for x, y in poses[:, :2]]

    keep = np.unique(np.linspace(0, len(r.t) - 1, PATH_POINTS).round().astype(int))
    return {"true": mm(r.truth[keep]), "odometry": mm(r.odometry[keep]),
            "planned": [[0.0, 0.0]] + mm(_planned_path(r, PATH_POINTS))}


def _pose(p) -> list[float]:
    return [round(float(p[0]) * 1e3, 3), round(float(p[1]) * 1e3, 3), round(math.degrees(float(p[2])), 4)]


def drive_dict(d: Drive, runs: list[RunResult]) -> dict:
    """The fitted drive beside the paper's Figs. 18 and 21, by the model and, for the
    closed loop, by MuJoCo's wheel speeds in the first run."""
    open_loop = []
    for duty, rpm in PAPER_OPEN_LOOP:
        run = step_response(d, duty=duty)
        open_loop.append({"duty_pct": duty, "paper_rpm": rpm, "model_rpm": round(float(run.rpm[-1]), 3),
                          "model_rise_80_s": round(rise_time(run.t, run.rpm), 4), "spins": run.spun})
    closed = []
    for target in (44.0, 29.0, 15.0):  # the paper's Figs. 22-24
        run = step_response(d, target_rpm=target, seconds=6.0)
        closed.append({"target_rpm": target, "model_rise_80_s": round(rise_time(run.t, run.rpm), 4),
                       "largest_duty_pct": round(float(run.duty.max()), 2), "spins": run.spun})
    mujoco_rise = []
    if runs:
        r = runs[0]
        moving = r.t < r.plan.duration_s
        for i in range(r.target_rpm.shape[1]):
            if abs(r.target_rpm[0, i]) > 1.0:
                mujoco_rise.append({"wheel": i + 1, "target_rpm": round(float(r.target_rpm[0, i]), 3),
                                    "rise_80_s": round(rise_time(r.t[moving], r.wheel_rpm[moving, i]), 4)})
    return {
        "model": "geared DC motor on PWM, T = T_s (u V / V_n - w / w_0) - T_c sgn w, at the wheel shaft",
        "stall_torque_N_m": round(d.stall_torque, 4), "free_speed_rpm": round(d.free_speed / RPM, 4),
        "friction_torque_N_m": round(d.friction_torque, 4), "inertia_kg_m2": round(d.inertia, 5),
        "friction_dead_band_rad": round(d.dead_band, 5),
        "top_speed_rpm": round(d.top_speed / RPM, 4), "traction_torque_N_m": round(d.traction_torque, 4),
        "volts": d.volts,
        "pi": {"kp": KP, "ki_per_s": KI, "pwm_pct_per_rpm": PWM_PER_RPM, "period_s": PERIOD},
        "open_loop": {"paper_rise_80_s": PAPER_RISE_S, "runs": open_loop},
        "closed_loop": {"paper_rise_80_s": f"more than {PAPER_PI_RISE_S:g}", "model": closed,
                        "mujoco_first_run": mujoco_rise},
    }


def validation_dict(d: BaseDescription, runs: list[RunResult], settings: dict, fidelity: list = (),
                    geometric_ripple_um: float | None = None, errors=None, real_runs: Sequence = ()) -> dict:
    rows = [run_dict(r) for r in runs]
    real = [run_dict(r) for r in real_runs]
    return {
        "units": "mm, deg, s; poses (x mm, y mm, heading deg) in the world frame, which the robot frame "
                 "starts on",
        "robot": d.name, "settings": settings,
        "paper_bounds": {"validation": {k: PAPER_BOUNDS[k] for k in BOUNDS_OF["validation"]},
                         "curve": {k: PAPER_BOUNDS[k] for k in BOUNDS_OF["curve"]},
                         "note": "Section 5 of the paper: straight runs of 1000 mm, planned against true "
                                 "under 60 mm, odometry against true under 30 mm, heading under 5 deg; curved "
                                 "runs, odometry against true under 30 mm and 5 deg; the rotation is not "
                                 "reported there"},
        "passed": all(r["within_bounds"] for r in rows),
        "stopping": {"dead_band_rad": round(d.drive.dead_band, 5),
                     "dead_band_rim_mm": round(d.drive.dead_band * d.wheel_radius_m * 1e3, 3),
                     "note": "the gearbox's friction holds a wheel at rest under any torque below it, and the "
                             "paper's PI (its integral the set angle less the measured one) pushes with KI' "
                             "times the angle left: a wheel comes to rest anywhere within the dead band "
                             "T_c / KI' of its set travel (each run's wheel_shortfall_rad). Three wheels "
                             "that far short end a straight run up to 4/3 of it (at the rim) from its end, "
                             "before the bend of the heading they leave"},
        "drive": drive_dict(d.drive, [r for r in runs if r.plan.experiment == "validation"]),
        "runs": rows,
        "with_robot_errors": {**errors.to_dict(), "passed": all(r["within_bounds"] for r in real), "runs": real}
        if errors is not None else None,
        "collision_models": {"note": "the base turning in place at checks.wheel_speed_rpm (chassis ripple, rolling "
                                     "radius) and running 1000 mm forward (drift), on the PI actuators of base.xml",
                             "contact_trace_ripple_um": geometric_ripple_um,
                             "models": [f.to_dict() for f in fidelity]} if fidelity else None,
    }


def _run_table(runs: list[dict]) -> list[str]:
    lines = ["| run | planned | true - planned | odometry - true | heading true - planned | odometry heading "
             "- true | bounds | within |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        bounds = ", ".join(f"{k} < {v:g}" for k, v in r["paper_bounds"].items()) or "none stated"
        planned = (f"{r['planned_distance_mm']:.0f} mm" if r["planned_distance_mm"] else "") + \
                  (f" {r['planned_turn_deg']:.0f} deg" if abs(r["planned_turn_deg"]) > 0.5 else "")
        lines.append(f"| {r['name']} | {planned.strip()} | {r['position_error_mm']:.1f} mm | "
                     f"{r['odometry_error_mm']:.1f} mm | {r['heading_error_deg']:+.2f} deg | "
                     f"{r['odometry_heading_error_deg']:+.2f} deg | {bounds} | "
                     f"{'yes' if r['within_bounds'] else 'NO'} |")
    return lines


def validation_md(doc: dict) -> str:
    lines = [f"# {doc['robot']}: the paper's experiments in MuJoCo", "",
             "Made by `omniwheel simulate`: each run drives the MuJoCo model of `../sim` through the "
             "paper's firmware (3-pulse encoders, PI loops every "
             f"{doc['drive']['pi']['period_s'] * 1000:g} ms, PWM); odometry from the encoders, truth "
             "from the simulator. Numbers in `validation.json`, pictures beside this file.", "",
             f"All runs within the paper's bounds: **{'yes' if doc['passed'] else 'NO'}**.", "",
             *_run_table(doc["runs"])]
    real = doc.get("with_robot_errors")
    if real:
        lines += ["", "## With a real robot's errors", "",
                  f"The straight and curved runs again, as a built robot would run them: each encoder pulse timed "
                  f"+-{real['encoder_jitter_3sigma_us']:g} us (3 sigma) off, the wheels' rolling radii off their "
                  f"{real['nominal_rolling_radius_mm']:g} mm by "
                  + ", ".join(f"{e:+.3f}" for e in real["rolling_radius_error_mm"])
                  + " mm (the tolerances' worst; the odometry assumes the nominal), on a floor of "
                  f"{real['floor_roughness_rms_mm']:g} mm RMS every {real['floor_cell_mm']:g} mm "
                  "(`sim.encoder_jitter_us`, `tolerances.*`, `sim.floor_roughness`, `sim.floor_cell`).", "",
                  f"All within the paper's bounds: **{'yes' if real['passed'] else 'NO'}**.", "",
                  *_run_table(real["runs"])]
    dr = doc["drive"]
    lines += ["", "## The drive against the paper", "",
              f"Stall torque {dr['stall_torque_N_m']:.1f} N m and free speed {dr['free_speed_rpm']:.1f} rpm at "
              f"the wheel, gearbox friction {dr['friction_torque_N_m']:.2f} N m, {dr['inertia_kg_m2']:.3f} kg m^2 "
              f"per wheel; the floor takes {dr['traction_torque_N_m']:.1f} N m.", "",
              "| open loop | paper | model | rise to 80 % (paper 0.1 s) |", "| --- | --- | --- | --- |"]
    lines += [f"| {o['duty_pct']:g} % | {o['paper_rpm']:g} rpm | {o['model_rpm']:.1f} rpm | "
              f"{o['model_rise_80_s']:.3f} s |" for o in dr["open_loop"]["runs"]]
    lines += ["", "| PI, target | rise to 80 %, model | (paper: more than 1 s) |", "| --- | --- | --- |"]
    lines += [f"| {c['target_rpm']:g} rpm | {c['model_rise_80_s']:.2f} s | |" for c in dr["closed_loop"]["model"]]
    lines += [f"| MuJoCo, wheel {m['wheel']} at {m['target_rpm']:.1f} rpm | {m['rise_80_s']:.2f} s | |"
              for m in dr["closed_loop"]["mujoco_first_run"]]
    cm = doc.get("collision_models")
    if cm:
        from omniwheel.sim.fidelity import Fidelity, fidelity_md

        lines += ["", "## Collision models (`sim.collision`)", "",
                  "What each model costs and gives, " + cm["note"] + ":", "",
                  fidelity_md([Fidelity(**m) for m in cm["models"]], cm["contact_trace_ripple_um"]).rstrip()]
    return "\n".join(lines) + "\n"
