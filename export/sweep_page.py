"""The sweep's page (DIR/sweep.html): a self-contained HTML file with its pictures
inline, a feasibility map over the first two swept keys and the Pareto front of
the designs that pass."""

from __future__ import annotations

import base64
import html

import numpy as np

from .plots import _png
from .render import pyplot

STATUS_COLOURS = {"passed": "tab:green", "fails a check": "tab:orange", "cannot be built": "tab:red",
                  "invalid spec": "0.6"}  # the page's counts


def _status(row: dict) -> str:
    if row.get("passed"):
        return "passed"
    return "fails a check" if row.get("status") == "checked" else row.get("status", "")


def feasibility_png(rows: list[dict], keys: tuple[str, ...]) -> bytes:
    """The designs over their first two inputs (the first alone if one key): each cell
    coloured by the share of its designs that pass (further keys put several in a cell),
    and beside it what stops the others: each active constraint's count."""
    import collections

    plt = pyplot()
    fig, (ax, bars) = plt.subplots(1, 2, figsize=(13, 6), gridspec_kw={"width_ratios": [1.6, 1]})
    x_key = keys[0]
    y_key = keys[1] if len(keys) > 1 else None
    cells: dict[tuple, list[dict]] = collections.defaultdict(list)
    for r in rows:
        cells[(r[x_key], r[y_key] if y_key else 0.0)].append(r)
    xy = np.array(list(cells), dtype=float)
    share = np.array([sum(bool(r.get("passed")) for r in g) / len(g) for g in cells.values()])
    sc = ax.scatter(xy[:, 0], xy[:, 1], c=share, cmap="RdYlGn", vmin=0.0, vmax=1.0, s=160, marker="s",
                    edgecolors="black", linewidths=0.4)
    fig.colorbar(sc, ax=ax, label="share of the cell's designs that pass")
    several = any(len(g) > 1 for g in cells.values())
    if len(cells) <= 400:
        for (x, y), group in cells.items():
            ok = sum(bool(r.get("passed")) for r in group)
            label = f"{ok}/{len(group)}" if several else ("" if ok else str(group[0].get("active", "")))
            ax.annotate(label, (x, y), fontsize=6, ha="center" if several else "left", va="center",
                        xytext=(0, 0) if several else (7, 0), textcoords="offset points")
    rest = keys[2:]
    ax.set_xlabel(x_key)
    ax.set_ylabel(y_key or "")
    ax.set_title("feasibility" + (f": passing / designs over {', '.join(rest)}" if rest else ""), fontsize=10)
    ax.grid(lw=0.3)
    stops = collections.Counter(f"{r['active']} ({_status(r)})" if r.get("active") else _status(r)
                                for r in rows if not r.get("passed"))
    names = [n for n, _ in stops.most_common(12)][::-1]
    bars.barh(names, [stops[n] for n in names], color="tab:orange", edgecolor="black", linewidth=0.4)
    bars.set_xlabel("designs it stops")
    bars.set_title(f"what stops the {sum(stops.values())} that fail (the first failing check)", fontsize=10)
    bars.tick_params(axis="y", labelsize=7)
    bars.grid(axis="x", lw=0.3)
    fig.tight_layout()
    return _png(fig)


def pareto(points: np.ndarray) -> np.ndarray:
    """Mask of the points no other point beats in every column (all minimised)."""
    keep = np.ones(len(points), dtype=bool)
    for k, p in enumerate(points):
        others = np.delete(points, k, axis=0)
        keep[k] = not np.any(np.all(others <= p, axis=1) & np.any(others < p, axis=1))
    return keep


def pareto_png(rows: list[dict]) -> bytes | None:
    """Ripple against mass over the designs that pass, coloured by their rim gap; the front ringed."""
    need = ("check.ripple", "check.wheel_mass", "check.rim_gap")
    ok = [r for r in rows if r.get("passed") and all(k in r for k in need)]
    if not ok:
        return None
    pts = np.array([[r[k] for k in need] for r in ok], dtype=float)
    front = pareto(pts)
    fig, ax = pyplot().subplots(figsize=(8, 6))
    sc = ax.scatter(pts[:, 1], pts[:, 0], c=pts[:, 2], cmap="viridis", s=50, edgecolors="black", linewidths=0.3)
    ax.scatter(pts[front, 1], pts[front, 0], s=160, facecolors="none", edgecolors="tab:red", linewidths=1.2,
               label="Pareto front (ripple, mass, rim gap)")
    fig.colorbar(sc, ax=ax, label="rim gap [mm]")
    ax.set_xlabel("wheel mass [kg]")
    ax.set_ylabel("ripple [um]")
    ax.set_title("the designs that pass: ripple against mass")
    ax.legend(fontsize=8)
    ax.grid(lw=0.3)
    return _png(fig)


def _method(rows: list[dict]) -> str:
    from ..fast import FULL_ONLY

    if any(r.get("method") == "build" for r in rows):
        return "Each design was built whole (omniwheel sweep --full): every check but the MuJoCo ripple."
    return ("Each design was judged by the fast path: every check that needs no mesh, with the build's own values "
            f"and verdicts; {', '.join(c for c in FULL_ONLY if c != 'sim_ripple')} need the meshes and are left to "
            "omniwheel build, or to omniwheel sweep --full.")


def sweep_html(rows: list[dict], keys: tuple[str, ...], scheduler: str) -> str:
    def img(png: bytes | None, alt: str) -> str:
        if png is None:
            return f"<p>{html.escape(alt)}: no design passes, so there is no front.</p>"
        return f"<img alt='{html.escape(alt)}' src='data:image/png;base64,{base64.b64encode(png).decode()}'>"

    counts = {s: sum(_status(r) == s for r in rows) for s in STATUS_COLOURS}
    head = ["design", *keys, "status", "passed", "active", "reason"]
    body = "".join("<tr class='{}'>{}</tr>".format(
        "pass" if r.get("passed") else "fail",
        "".join(f"<td>{html.escape(str(r.get(k, '')))}</td>" for k in head)) for r in rows[:500])
    more = f"<p>{len(rows) - 500} more rows in sweep.csv.</p>" if len(rows) > 500 else ""
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>omniwheel sweep</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}}table{{border-collapse:collapse}}
td,th{{border-bottom:1px solid #ddd;padding:3px 8px;font-size:13px;text-align:left}}tr.fail{{background:#fdd}}
img{{max-width:100%}}</style></head><body>
<h1>omniwheel sweep</h1>
<p>{len(rows)} designs over {html.escape(', '.join(keys))}, on Dask ({html.escape(scheduler)}):
{', '.join(f'{n} {s}' for s, n in counts.items() if n)}. Every value of every check is in sweep.csv.</p>
<p>{html.escape(_method(rows))}</p>
{img(feasibility_png(rows, keys), 'feasibility map')}
{img(pareto_png(rows), 'Pareto front')}
<table><tr>{''.join(f'<th>{html.escape(h)}</th>' for h in head)}</tr>{body}</table>{more}
</body></html>
"""
