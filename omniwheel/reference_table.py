"""The reference table: every check's value and verdict on reference builds, and how
far each value may move when the code or a library changes while the design does not.

Byte-identical files are the rule for a refactor.  A new release of a library may
triangulate, offset or simulate differently (manifold3d 4 triangulates faces and
places round-offset vertices differently from 3.5; MuJoCo's contacts change between
releases), and speed work may change how a value is computed; then the files change,
and what must hold is this table: every verdict equal, every value within the one
tolerance its kind of quantity is given below.  The table is written only on purpose
(`omniwheel build`, then `python -m omniwheel.reference_table write FILE out/report.json`,
the reason in the commit), and is
compared by `python -m omniwheel.reference_table compare FILE report.json...`.

Beside the default build's table, a table of designs round it (`designs FILE`): each a
list of spec overrides on coarse settings, built without MuJoCo, so that the checks of
the other wheel types and of failing designs are held too (tests/test_fast.py).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class Tolerance:
    absolute: float = 0.0  # in the check's unit
    relative: float = 0.0
    why: str = ""

    def allows(self, reference: float, value: float) -> bool:
        return abs(value - reference) <= self.absolute + self.relative * abs(reference)


# Every tolerance, stated once.  The moves seen beside them are the largest between the
# default builds on the lock (manifold3d 4.0.0, MuJoCo 4.2.0), the lowest declared
# versions (manifold3d 3.5.0, MuJoCo 3.13.0 until MuJoCo's floor rose to 4.0.0) and
# manifold3d 3.5.5 with MuJoCo 4.1.0.
EXACT_MM = Tolerance(absolute=0.5e-3, why="lengths and clearances from the exact geometry: 0.5 um "
                                          "(seen: 7e-9 mm)")
MESH_MM = Tolerance(absolute=2e-3, why="lengths read off meshes whose vertices lie on the exact surface: half the "
                                       "default 4 um chordal tolerance (seen: 0.33 um)")
TRACE_UM = Tolerance(absolute=0.05, why="heights of the contact trace and its statistics, um (seen: 0)")
MASS = Tolerance(relative=1e-5, why="masses from mesh volumes, relative (seen: 1.2e-6)")
FACTOR = Tolerance(relative=1e-4, why="safety factors and stresses in closed form, relative (seen: 0)")
GRID_FACTOR = Tolerance(relative=5e-3, why="the bracket finger's stress, integrated on a 0.25 mm grid over an "
                                           "outline whose vertices move by a few um, relative (seen: 1.2e-3)")
OUTLINE_MM = Tolerance(absolute=5e-3, why="the cut outline's shortest segment, refitted as lines and arcs to "
                                          "vertices that move by a few um (seen: 2.3 um)")
SLOT_MM = Tolerance(absolute=0.25, why="the bracket's least slot counts a pair of outline points only when they "
                                       "lie more than pi x 4 mm apart along it, a threshold a few-um move of a "
                                       "vertex crosses: ill-conditioned, to be replaced (seen: 0.166 mm)")
SIMULATED = Tolerance(relative=0.25, why="values measured in MuJoCo on the collision hulls: the hulls' facets "
                                         "and MuJoCo's contacts on them differ between releases, relative "
                                         "(seen: 14.7 %, sim_ripple 11.61 against 13.32 um); the check's own "
                                         "limit holds each run as well")
COUNT = Tolerance(why="counts and exact integers: equal")

BY_NAME = {
    "contact_margin": MESH_MM,
    "roller_neighbour_clearance": MESH_MM,
    "running_clearance_mesh": TRACE_UM,
    "wheel_mass": MASS,
    "bracket_least_slot": SLOT_MM,
    "laser_least_segment": OUTLINE_MM,
    "bracket_finger_static": GRID_FACTOR,
    "bracket_finger_fatigue": GRID_FACTOR,
}
BY_PREFIX = {"sim_": SIMULATED}
BY_UNIT = {"mm": EXACT_MM, "um": TRACE_UM, "kg": MASS, "pairs": COUNT, "": FACTOR, "d": FACTOR}
OTHERWISE = FACTOR


def tolerance(name: str, unit: str) -> Tolerance:
    """The one tolerance a check's value is held to."""
    if name in BY_NAME:
        return BY_NAME[name]
    for prefix, tol in BY_PREFIX.items():
        if name.startswith(prefix):
            return tol
    return BY_UNIT.get(unit, OTHERWISE)


def table(checks: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """A report's checks as a table row each: value, unit, verdict (None where there is no limit);
    the limit and the note ride along for the documentation's table (tests/docs_blocks.py), unchecked."""
    return {c["name"]: {"value": c["value"], "unit": c["unit"],
                        "passed": c["passed"] if c.get("limit") is not None else None,
                        "limit": c.get("limit"), "note": c.get("note", "")} for c in checks}


def differences(reference: dict[str, dict[str, Any]], checks: list[dict[str, Any]]) -> list[str]:
    """Every way a report departs from the table: a check missing or new, a verdict
    changed, a value outside its tolerance.  Empty when the report holds to it."""
    got = table(checks)
    out = [f"{n}: in the table, not in the report" for n in reference if n not in got]
    out += [f"{n}: in the report, not in the table" for n in got if n not in reference]
    for name, ref in reference.items():
        if name not in got:
            continue
        row = got[name]
        if row["passed"] != ref["passed"]:
            out.append(f"{name}: verdict {row['passed']} against the table's {ref['passed']}")
        tol = tolerance(name, ref["unit"])
        if not tol.allows(float(ref["value"]), float(row["value"])):
            out.append(f"{name}: {row['value']!r} {ref['unit']} against the table's {ref['value']!r} "
                       f"(allowed {tol.absolute:g} + {tol.relative:g} x |value|: {tol.why})")
    return out


def _write_designs(file: Path) -> int:
    from omniwheel.core.versions import versions
    from omniwheel.pipeline import build
    from omniwheel.wheel import load_spec

    data = json.loads(file.read_text())
    for design in data["designs"]:
        spec = load_spec(overrides=data["settings"] + design["overrides"])
        report = build(spec, strict=False, simulated=False).report.to_dict()
        design["checks"] = table(report["checks"])
        print(f"{','.join(design['overrides']) or 'apr'}: {len(design['checks'])} checks")
    data["versions"] = versions()
    file.write_text(json.dumps(data, indent=1) + "\n")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m omniwheel.reference_table", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    w = sub.add_parser("write", help="write the table of a default build's report.json to FILE (on purpose only)")
    w.add_argument("file", type=Path)
    w.add_argument("report", type=Path)
    c = sub.add_parser("compare", help="hold each report.json to the table in FILE; exit 1 on any difference")
    c.add_argument("file", type=Path)
    c.add_argument("reports", type=Path, nargs="+")
    g = sub.add_parser("designs", help="build each design listed in FILE and write its table there (on purpose only)")
    g.add_argument("file", type=Path)
    args = ap.parse_args(argv)
    if args.command == "designs":
        return _write_designs(args.file)
    if args.command == "write":
        report = json.loads(args.report.read_text())
        rows = table(report["checks"])
        args.file.write_text(json.dumps({"spec": "APR defaults", "versions": report["versions"], "checks": rows},
                                        indent=1) + "\n")
        print(f"{len(rows)} checks written to {args.file}")
        return 0
    reference = json.loads(args.file.read_text())["checks"]
    failed = 0
    for report in args.reports:
        diffs = differences(reference, json.loads(report.read_text())["checks"])
        print(f"{report}: {'holds to the table' if not diffs else f'{len(diffs)} difference(s)'}")
        for d in diffs:
            print(f"  {d}")
        failed += bool(diffs)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
