"""The wheel-type protocol from the outside: a fifth type, registered by a test, that
no shared module knows of, laid out, checked and built through every stage."""

import csv
import io
import json
import math

import pytest
from example_type import TYPE

from omniwheel.core.errors import SpecError
from omniwheel.wheel import load_spec
from omniwheel.wheel.layout import compute_layout
from omniwheel.wheel.registry import WHEEL_TYPES, register, unregister, wheel_type


@pytest.fixture
def spaced():
    register("spaced-row", TYPE)
    yield "spaced-row"
    unregister("spaced-row")


def _expected_count(spec) -> int:
    """Counting up: the largest even n whose rim gap still holds a roller's diameter."""
    n = 2
    while _rim_gap(spec, n + 2) >= spec.single_row.diameter:
        n += 2
    return n


def _rim_gap(spec, n: int) -> float:
    Rm = spec.wheel.diameter / 2 - spec.wheel.cover
    return 2 * Rm * math.sin((2 * math.pi / n - 2 * math.asin(spec.single_row.length / (2 * Rm))) / 2)


def test_a_registered_type_is_a_spec_value_and_lays_out_by_its_own_rule(spaced):
    assert spaced in WHEEL_TYPES and wheel_type(spaced) is TYPE
    for length, diameter in ((50.0, 40.0), (40.0, 40.0), (30.0, 20.0)):
        spec = load_spec(overrides=[f"wheel.type={spaced}", f"single_row.length={length}",
                                    f"single_row.diameter={diameter}"])
        layout = compute_layout(spec)
        n = _expected_count(spec)
        assert len(layout.rollers) == n and layout.ring.type == spaced
        assert layout.rim_gap_mm == pytest.approx(_rim_gap(spec, n), rel=1e-12)
        assert layout.rim_gap_mm >= spec.single_row.diameter > _rim_gap(spec, n + 2)


def test_an_unregistered_type_is_refused_naming_the_key(spaced):
    unregister(spaced)
    try:
        with pytest.raises(SpecError) as e:
            load_spec(overrides=[f"wheel.type={spaced}"])
        assert e.value.key == "wheel.type" and "alternating" in str(e.value)
    finally:
        register(spaced, TYPE)
    with pytest.raises(ValueError):
        register(spaced, TYPE)  # once only
    with pytest.raises(ValueError):
        unregister("alternating")  # the built-in types stay


@pytest.mark.slow
def test_the_fifth_type_builds_through_every_stage(spaced, tmp_path):
    from omniwheel.pipeline import build, write

    spec = load_spec(overrides=[f"wheel.type={spaced}"])
    result = build(spec, strict=False)
    out = write(result, tmp_path / "out")
    n = _expected_count(spec)
    assert len(result.layout.rollers) == n
    checks = {c["name"]: c for c in json.loads((out / "report.json").read_text())["checks"]}
    # every stage ran: the exact clearance, strength, the assembly sequence, the trace, MuJoCo
    for name in ("rim_gap", "running_clearance", "bracket_finger_static", "assembly_sequence",
                 "transitions_per_rev", "sim_ripple", "interference"):
        assert name in checks, name
    assert checks["rim_gap"]["value"] == pytest.approx(_rim_gap(spec, n), rel=1e-9)
    assert checks["transitions_per_rev"]["value"] == n
    layout = json.loads((out / "layout.json").read_text())
    assert len(layout["layout"]["rollers"]) == n
    for pattern in ("step/bracket.step", "step/assembly.step", "drawings/*_bracket.pdf", "laser/*_bracket_*.dxf",
                    "laser/bracket_drilling.csv", "views/bracket.png", "assembly/steps.json", "sim/scene.xml"):
        assert list(out.glob(pattern)), pattern
    parts = {row["name"]: row for row in csv.DictReader(io.StringIO((out / "parts.csv").read_text()))}
    assert parts["bracket"]["quantity"] == str(n)  # one bracket per junction
