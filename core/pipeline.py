"""The pipeline as a small public API: spec -> layout -> parts -> files.

`build(spec)` makes everything in memory and writes nothing; `write(result, dir)`
writes it atomically.  The command line is a thin layer over these two.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .part import Part
from .rollers.parts import roller_parts
from .wheel.layout import Layout, compute_layout
from .wheel.spec import Spec

Progress = Callable[[str], None]


@dataclass(frozen=True)
class BuildResult:
    spec: Spec
    layout: Layout
    parts: tuple[Part, ...]

    def part(self, name: str) -> Part:
        return next(p for p in self.parts if p.name == name)


def build(spec: Spec, progress: Progress | None = None) -> BuildResult:
    say = progress or (lambda _msg: None)
    say("layout")
    layout = compute_layout(spec)
    say("rollers")
    parts = roller_parts(layout)
    return BuildResult(spec=spec, layout=layout, parts=tuple(parts))


def write(result: BuildResult, out_dir: str | Path, progress: Progress | None = None) -> Path:
    """Write every output into out_dir, replacing it only once all is written."""
    from .export.outputs import write_outputs

    return write_outputs(result, Path(out_dir), progress)
