"""report.json and report.html: every check, readable without the code."""

from __future__ import annotations

import html
import json
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..pipeline import BuildResult

PLOTS = (("report_height.png", "Wheel-centre height h(psi)"), ("report_contact.png", "Contact trace"),
         ("report_spectrum.png", "Vibration spectrum"), ("report_tolerance.png", "Tolerance Monte Carlo"))


def report_json(result: "BuildResult") -> str:
    rep = result.report
    v = rep.vibration
    doc = {
        **rep.to_dict(),
        "transitions": [{"psi_deg": round(t.psi_rad * 180 / 3.141592653589793, 6), "rollers": list(t.rollers),
                         "height_mm": t.height_mm} for t in rep.trace.transitions],
        "harmonics": [{"order": h.order, "frequency_hz": h.frequency_hz, "amplitude_um": h.amplitude_um}
                      for h in v.harmonics],
        "spec": result.spec.to_dict(),
    }
    return json.dumps(doc, indent=2) + "\n"


def report_html(result: "BuildResult") -> str:
    rep = result.report
    rows = []
    for c in rep.checks:
        verdict = "" if c.limit is None else ("pass" if c.passed else "FAIL")
        cls = "" if c.limit is None else ("pass" if c.passed else "fail")
        rows.append(f"<tr class='{cls}'><td>{html.escape(c.name)}</td><td class='num'>{c.value:.6g}</td>"
                    f"<td>{html.escape(c.unit)}</td><td>{html.escape(c.limit or '')}</td><td>{verdict}</td>"
                    f"<td>{html.escape(c.note)}</td></tr>")
    plots = "".join(f"<h2>{html.escape(title)}</h2><img src='{name}' alt='{html.escape(title)}'>"
                    for name, title in PLOTS)
    lay = result.layout
    verdict = "all checks pass" if rep.passed else f"{len(rep.failures)} check(s) fail: " + ", ".join(
        c.name for c in rep.failures)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>omniwheel check report</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}}
table{{border-collapse:collapse;width:100%}}td,th{{border-bottom:1px solid #ddd;padding:4px 8px;text-align:left;
font-size:14px}}td.num{{text-align:right;font-family:monospace}}tr.fail{{background:#fdd}}tr.pass td:nth-child(5)
{{color:#070}}img{{max-width:100%}}</style></head><body>
<h1>omniwheel check report</h1>
<p>{2 * lay.running_radius_mm:g} mm wheel, {" + ".join(f"{lay.ring.per_kind} {k.plural}" for k in lay.ring.kinds)},
{lay.spec.wheel.cover:g} mm cover, {lay.spec.rollers.edge_fillet:g} mm edge fillets. <b>{html.escape(verdict)}</b>.</p>
<table><tr><th>check</th><th>value</th><th>unit</th><th>limit</th><th></th><th>what it is</th></tr>
{''.join(rows)}</table>
{plots}
<p>The spec it ran on is in report.json.</p>
</body></html>
"""
