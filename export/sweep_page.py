"""The sweep's page (DIR/sweep.html), the report page's template with the sweep's
sections: a feasibility map over the first two swept keys, what stops the
designs that fail, and the Pareto front of those that pass."""

from __future__ import annotations

import numpy as np

STATUSES = ("passed", "fails a check", "cannot be built", "invalid spec")  # the page's counts


def _status(row: dict) -> str:
    if row.get("passed"):
        return "passed"
    return "fails a check" if row.get("status") == "checked" else row.get("status", "")


def pareto(points: np.ndarray) -> np.ndarray:
    """Mask of the points no other point beats in every column (all minimised)."""
    keep = np.ones(len(points), dtype=bool)
    for k, p in enumerate(points):
        others = np.delete(points, k, axis=0)
        keep[k] = not np.any(np.all(others <= p, axis=1) & np.any(others < p, axis=1))
    return keep


def _method(rows: list[dict]) -> str:
    from omniwheel.checks.fast import FULL_ONLY

    if any(r.get("method") == "build" for r in rows):
        return "Each design was built whole (omniwheel sweep --full): every check but the MuJoCo ripple."
    return ("Each design was judged by the fast path: every check that needs no mesh, with the build's own values "
            f"and verdicts; {', '.join(c for c in FULL_ONLY if c != 'sim_ripple')} need the meshes and are left to "
            "omniwheel build, or to omniwheel sweep --full.")


SHOWN = ("check.ripple", "check.wheel_mass", "check.rim_gap")  # what the page's charts draw of each row
TABLE_ROWS = 500


def sweep_data(rows: list[dict], keys: tuple[str, ...], scheduler: str) -> dict:
    """The page's numbers: every row's inputs, verdict and the values its charts draw
    (every value of every check is in sweep.csv), and which passing rows are on the front."""
    ok = [k for k, r in enumerate(rows) if r.get("passed") and all(n in r for n in SHOWN)]
    front = set()
    if ok:
        mask = pareto(np.array([[rows[k][n] for n in SHOWN] for k in ok], dtype=float))
        front = {k for k, m in zip(ok, mask) if m}
    fields = ("design", *keys, "status", "passed", "active", "reason", *SHOWN)
    return {"keys": list(keys), "scheduler": scheduler, "method": _method(rows),
            "counts": {s: sum(_status(r) == s for r in rows) for s in STATUSES},
            "table_rows": TABLE_ROWS,
            "rows": [{**{f: r.get(f) for f in fields if f in r}, "front": k in front} for k, r in enumerate(rows)]}


def sweep_html(rows: list[dict], keys: tuple[str, ...], scheduler: str) -> str:
    from omniwheel.export.page import page_html

    data = sweep_data(rows, keys, scheduler)
    counts = ", ".join(f"{n} {s}" for s, n in data["counts"].items() if n)
    return page_html("omniwheel sweep", data, f"{len(rows)} designs over {', '.join(keys)}, on Dask ({scheduler}): "
                     f"{counts}. Every value of every check is in sweep.csv. {data['method']}")


def columns(rows: list[dict]) -> list[str]:
    """Every row's keys, in the order they first appear (inputs, verdict, then the checks)."""
    seen: dict[str, None] = {}
    for row in rows:
        for key in row:
            seen.setdefault(key, None)
    return list(seen)


def sweep_csv(rows: list[dict]) -> str:
    import csv
    import io

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns(rows), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()
