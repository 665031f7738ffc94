"""The pipeline as a small public API: spec -> layout -> parts -> assembly -> checks.

`build(spec)` makes everything in memory and writes nothing; `write(result, dir)`
writes it atomically.  The command line is a thin layer over these two.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .bracket.parts import StructureDesign, design_structure, structure_parts
from .checks.interference import InterferenceReport, Measurer, check_interference
from .checks.report import CheckReport, analyse_contact, run_checks
from .parallel import beside
from .part import Part
from .rollers.parts import roller_parts
from .rollers.solids import RollerSolids, roller_solids
from .wheel.assembly import Assembly, build_assembly, roller_bodies
from .wheel.layout import Layout, compute_layout
from .wheel.spec import Spec

Progress = Callable[[str], None]


@dataclass(frozen=True)
class BuildResult:
    spec: Spec
    layout: Layout
    rollers: dict[str, RollerSolids]
    structure: StructureDesign
    assembly: Assembly
    interference: InterferenceReport
    report: CheckReport

    @property
    def parts(self) -> tuple[Part, ...]:
        return self.assembly.parts

    def part(self, name: str) -> Part:
        return self.assembly.part(name)


def build(spec: Spec, progress: Progress | None = None, strict: bool = True) -> BuildResult:
    """Build and check the whole wheel; a `DesignError` names what cannot be built.

    With strict=False an interference between the assembled parts is reported
    as a failing check instead of raised (rollers that interpenetrate each
    other leave no bracket to design and are always raised)."""
    say = progress or (lambda _msg: None)
    say("layout")
    layout = compute_layout(spec)
    # the contact trace, vibration and tolerance analysis need the layout alone
    contact = beside(analyse_contact, layout)
    say("rollers")
    rollers = {kind: roller_solids(layout, kind) for kind in ("big", "small")}
    parts = roller_parts(layout, rollers)
    ring = roller_bodies(layout, rollers)
    say("interference between the rollers")
    measurer = Measurer()  # the ring's answers serve the whole assembly's check again
    check_interference(ring, spec.bracket.clearance, measurer).raise_if_failed()
    say("brackets, hub plates, axles")
    structure = design_structure(layout, rollers)
    parts += structure_parts(layout, structure)
    assembly = build_assembly(layout, parts, ring)
    say(f"interference over all pairs of {len(assembly.bodies)} bodies")
    interference = check_interference(assembly.bodies, spec.bracket.clearance, measurer)
    if strict:
        interference.raise_if_failed()
    say(f"contact trace at {spec.checks.trace_step_deg:g} deg, vibration, {spec.tolerances.samples} tolerance samples")
    report = run_checks(layout, assembly, interference, contact.result(), progress=say)
    return BuildResult(spec=spec, layout=layout, rollers=rollers, structure=structure,
                       assembly=assembly, interference=interference, report=report)


def write(result: BuildResult, out_dir: str | Path, progress: Progress | None = None) -> Path:
    """Write every output into out_dir, replacing it only once all is written."""
    from .export.outputs import write_outputs

    return write_outputs(result, Path(out_dir), progress)


def write_report(result: BuildResult, out_dir: str | Path, progress: Progress | None = None) -> Path:
    """Write the check report alone (report.json, report.html, its plots)."""
    from .export.outputs import REPORT_FILES, write_outputs

    return write_outputs(result, Path(out_dir), progress, only=REPORT_FILES)


def write_sim(result: BuildResult, out_dir: str | Path, progress: Progress | None = None) -> Path:
    """Write the simulator descriptions alone into out_dir/sim, replacing that
    folder only and leaving the rest of out_dir as it is."""
    from .export.outputs import SIM_FOLDER, write_outputs

    return write_outputs(result, Path(out_dir) / SIM_FOLDER.rstrip("/"), progress, subfolder=SIM_FOLDER)
