"""The measured numbers the documentation shows, written from their source, never by hand.

A page holds each generated block between two marker lines,

    <!-- generated: NAME (python tests/docs_blocks.py): do not edit by hand -->
    ...
    <!-- end: NAME -->

and `python tests/docs_blocks.py` rewrites every block of every page under docs/
from what it names: `checks`, the default build's reference table (the values every
build is held to, `omniwheel.reference_table`), and `types`, the four wheel types'
contact traces at the defaults (`omniwheel.checks.compare`).  The tests hold each page
to its sources, so a number in a block cannot drift from the code.
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent  # the repository: this tool is its, not the package's
REFERENCE = ROOT / "tests" / "data" / "reference_checks.json"
_BLOCK = re.compile(r"(<!-- generated: (\w+) \(python tests/docs_blocks\.py\): do not edit by hand -->\n)"
                    r"(.*?)(<!-- end: \2 -->)", re.S)
_UNITS = {"um": "µm", "m/s2": "m/s²", "mm2": "mm²"}
_SIGNS = (("<=", "≤"), (">=", "≥"))


def checks_table(reference: dict[str, dict[str, Any]]) -> str:
    """The reference table as a Markdown table: check, value, limit, what it measured."""
    lines = ["| check | value | limit | what it measured |", "| --- | --- | --- | --- |"]
    for name, row in reference.items():
        value = row["value"]
        shown = f"{value:,.0f}" if float(value).is_integer() else f"{value:.7g}"
        unit = _UNITS.get(row["unit"], row["unit"])
        limit = row.get("limit") or ""
        for a, b in _SIGNS:
            limit = limit.replace(a, b)
        note = (row.get("note") or "").replace("|", "/")
        lines.append(f"| `{name}` | {shown} {unit} | {limit} | {note} |".replace("  ", " "))
    return "\n".join(lines)


def _checks() -> str:
    return checks_table(json.loads(REFERENCE.read_text())["checks"])


def _types() -> str:
    from omniwheel.checks.compare import compare_table, compare_types
    from omniwheel.wheel import load_spec

    rows = compare_table(compare_types(load_spec())).splitlines()
    # the traces' columns: the parts, mass and MuJoCo ones need builds and simulations
    return "\n".join("|".join(row.split("|")[:-5]) + "|" for row in rows)


SOURCES: dict[str, Callable[[], str]] = {"checks": _checks, "types": _types}


def blocks(text: str) -> list[tuple[str, str]]:
    """(name, content) of every generated block in a page."""
    return [(m.group(2), m.group(3)) for m in _BLOCK.finditer(text)]


def rewritten(text: str, made: dict[str, str]) -> str:
    """The page with each block whose name is in `made` rewritten to it."""
    return _BLOCK.sub(lambda m: m.group(1) + made[m.group(2)] + "\n" + m.group(4) if m.group(2) in made
                      else m.group(0), text)


def main() -> int:
    made: dict[str, str] = {}
    for page in sorted((ROOT / "docs").glob("*.md")):
        text = page.read_text()
        for name, _ in blocks(text):
            if name not in made:
                made[name] = SOURCES[name]()
        new = rewritten(text, made)
        if new != text:
            page.write_text(new)
            print(f"{page.relative_to(ROOT)}: rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main())
