"""The assembly instructions a person follows: the proved steps as JSON and as a
numbered Markdown page with tools, torques, fits and where the covers are
bonded, and the exploded offsets the pictures draw."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np

from ..checks.sequence import bolt_torque

if TYPE_CHECKING:
    from ..pipeline import BuildResult


def steps_json(result: "BuildResult") -> str:
    return json.dumps(result.sequence.to_dict(), indent=1) + "\n"


def exploded_offsets(result: "BuildResult", scale: float = 1.0) -> dict[str, np.ndarray]:
    """Per body, where the sequence brings it from: the sum of its moves, backwards."""
    out: dict[str, np.ndarray] = {}
    for step in result.sequence.steps:
        m = step.move
        for name in m.moving:
            out[name] = out.get(name, np.zeros(3)) - scale * m.travel * np.asarray(m.direction)
    return out


def assembly_md(result: "BuildResult") -> str:
    s = result.spec
    seq = result.sequence
    parts = {p.name: p for p in result.parts}
    rot = {k: a.rotation for k, a in result.structure.axles.items()}
    lines = ["# Assembling the wheel", "",
             f"How the ring closes: {seq.design}.", "",
             f"Every step below is a straight move that `omniwheel` swept against everything already in place "
             f"(python-fcl, conservative advancement on the {s.mesh.tolerance:g} mm meshes): "
             f"{'all ' + str(len(seq.steps)) + ' are proved' if seq.passed else 'NOT all can be done'}. "
             "Moves that slide along a fit (a bearing into its seat, an axle into its bore or seat, a bolt through "
             "its holes) leave that one pair out over the stretch they name; the fits are listed below.", "",
             "## Parts", ""]
    for p in result.parts:
        lines.append(f"- {p.quantity} x {p.part_number} {p.title}")
    lines += ["", "## Fits", "", "| joint | fit | kind | clearance (mm) |", "|---|---|---|---|"]
    seen = set()
    for r in rot.values():
        for f in r.fits:
            if f.what in seen:
                continue
            seen.add(f.what)
            lines.append(f"| {f.what} | {f.designation} | {f.kind} | {f.min_clearance:+.3f} to {f.max_clearance:+.3f} |")
    lines += ["", "## Axial play", ""]
    for kind, r in rot.items():
        lines.append(f"- {kind} roller: spacers {r.spacer.thickness:.2f} mm; play {r.play.nominal:.3f} mm nominal, "
                     f"{r.play.least:.3f} to {r.play.most:.3f} mm at the worst case")
    if "roller_big_cover" in parts:
        lines += ["", "## Before you start: the covers", "",
                  f"Bond each {s.wheel.cover:g} mm polyurethane cover (OW-111, OW-112) to its turned barrel over the "
                  "barrel only, never on the end faces or in the cups and seats: cast it on, or bond a sleeve with a "
                  "polyurethane adhesive, and let it cure before the bearings are pressed in."]
    group = None
    pictures = {g: k for k, g in enumerate(dict.fromkeys(st.move.group for st in seq.steps), start=1)}
    lines += ["", "![The wheel exploded along its assembly moves](exploded.png)"]
    for st in seq.steps:
        m = st.move
        if m.group != group:
            group = m.group
            lines += ["", f"## {group}", "", f"![{group}](step_{pictures[group]}.png)", ""]
        d = ", ".join(f"{c:+.3f}" for c in m.direction)
        if not st.passed:
            verdict = f"CANNOT BE DONE: meets {st.nearest} with {st.at_travel_mm:.2f} mm to go"
        elif st.nearest:
            verdict = f"least clearance {st.least_mm:.3f} mm proved ({st.closest_mm:.3f} measured) to {st.nearest}"
        else:
            verdict = "nothing in its way"
        tools = f"; {m.tools}" if m.tools else ""
        lines.append(f"{st.number}. {m.action}: {m.travel:.1f} mm along ({d}); {verdict}{tools}")
    lines += ["", "## Finally", "",
              f"Tighten the {len(result.layout.junctions)} bolts crosswise to {bolt_torque(s.hub.bolt_diameter):.1f} "
              "N m, turn every roller by hand (it must spin freely, with a little end play) and fit the key "
              "into the motor shaft before the wheel goes on.", ""]
    return "\n".join(lines)
