"""The pipeline as a small public API: spec -> layout -> parts -> assembly -> checks.

`build(spec)` makes everything in memory and writes nothing; `write(result, dir)`
writes it atomically.  The command line is a thin layer over these two.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .bracket.parts import StructureDesign, design_structure, structure_parts
from .checks.interference import InterferenceReport, check_interference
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

    @property
    def parts(self) -> tuple[Part, ...]:
        return self.assembly.parts

    def part(self, name: str) -> Part:
        return self.assembly.part(name)


def build(spec: Spec, progress: Progress | None = None) -> BuildResult:
    """Build and check the whole wheel; a `DesignError` names what cannot be built."""
    say = progress or (lambda _msg: None)
    say("layout")
    layout = compute_layout(spec)
    say("rollers")
    rollers = {kind: roller_solids(layout, kind) for kind in ("big", "small")}
    parts = roller_parts(layout, rollers)
    ring = roller_bodies(layout, rollers)
    say("interference between the rollers")
    check_interference(ring, spec.bracket.clearance).raise_if_failed()
    say("brackets, hub plates, axles")
    structure = design_structure(layout, rollers)
    parts += structure_parts(layout, structure)
    assembly = build_assembly(layout, parts, ring)
    say(f"interference over all pairs of {len(assembly.bodies)} bodies")
    report = check_interference(assembly.bodies, spec.bracket.clearance)
    report.raise_if_failed()
    return BuildResult(spec=spec, layout=layout, rollers=rollers, structure=structure,
                       assembly=assembly, interference=report)


def write(result: BuildResult, out_dir: str | Path, progress: Progress | None = None) -> Path:
    """Write every output into out_dir, replacing it only once all is written."""
    from .export.outputs import write_outputs

    return write_outputs(result, Path(out_dir), progress)
