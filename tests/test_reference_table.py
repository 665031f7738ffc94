"""The default build against the reference table: every verdict equal, every value within
the one tolerance its kind is given (omniwheel.reference_table), whatever releases the
declared ranges install."""

import json
from pathlib import Path

import pytest

from omniwheel import reference_table as rt

TABLE = Path(__file__).parent / "data" / "reference_checks.json"


def _checks(rows):
    return [{"name": n, "value": r["value"], "unit": r["unit"], "passed": r["passed"] if r["passed"] is not None
             else True, "limit": None if r["passed"] is None else 1.0} for n, r in rows.items()]


def test_default_build_holds_to_the_reference_table(default_build):
    reference = json.loads(TABLE.read_text())["checks"]
    assert len(reference) >= 40
    assert rt.differences(reference, default_build.report.to_dict()["checks"]) == []


def test_a_changed_verdict_a_moved_value_and_a_lost_check_are_each_reported():
    reference = json.loads(TABLE.read_text())["checks"]
    rows = {n: dict(r) for n, r in reference.items()}
    assert rt.differences(reference, _checks(rows)) == []
    verdict = next(n for n, r in rows.items() if r["passed"])
    rows[verdict]["passed"] = False
    rows["running_clearance"]["value"] += 1e-3  # mm, twice EXACT_MM
    rows["wheel_mass"]["value"] *= 1 + 1e-6  # inside MASS
    lost = "sim_ripple"
    del rows[lost]
    diffs = rt.differences(reference, _checks(rows))
    assert any(d.startswith(f"{verdict}: verdict False") for d in diffs)
    assert any(d.startswith("running_clearance:") and "allowed 0.0005" in d for d in diffs)
    assert not any(d.startswith("wheel_mass") for d in diffs)
    assert f"{lost}: in the table, not in the report" in diffs
    assert len(diffs) == 3


@pytest.mark.parametrize(("name", "unit", "expected"), [
    ("running_clearance", "mm", rt.EXACT_MM), ("sim_ripple", "um", rt.SIMULATED),
    ("bracket_least_slot", "mm", rt.SLOT_MM), ("wheel_mass", "kg", rt.MASS), ("interference", "pairs", rt.COUNT)])
def test_each_check_has_the_tolerance_of_its_kind(name, unit, expected):
    assert rt.tolerance(name, unit) is expected


def test_a_tolerance_is_absolute_plus_relative():
    t = rt.Tolerance(absolute=0.1, relative=0.01)
    assert t.allows(10.0, 10.19) and not t.allows(10.0, 10.21)
    assert rt.COUNT.allows(3, 3) and not rt.COUNT.allows(3, 4)

