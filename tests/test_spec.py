"""The spec: defaults from the paper, every kind of refusal, TOML round trip."""

import dataclasses
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from omniwheel import SpecError
from omniwheel.wheel import Spec, load_spec, spec_from_dict, spec_to_toml
from omniwheel.wheel.spec import read_toml


def test_defaults_are_the_papers():
    s = load_spec()
    assert (s.wheel.diameter, s.wheel.width, s.wheel.cover, s.wheel.pairs) == (300, 46, 0.8, 7)
    assert (s.rollers.big.diameter, s.rollers.big.length) == (44.48, 67.5)
    assert (s.rollers.small.diameter, s.rollers.small.length) == (26.52, 60.5)
    assert s.bracket.thickness == 8
    assert s.mesh.tolerance <= 0.01
    assert s.rollers.big.cup_depth > 0 and s.rollers.big.cup_radius > 0


def test_spec_is_frozen():
    s = load_spec()
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.wheel.diameter = 10  # type: ignore[misc]


def test_overrides_dotted_and_repeatable():
    s = load_spec(overrides=["rollers.big.length=66", "wheel.cover = 0.5", "rollers.big.length=65"])
    assert s.rollers.big.length == 65.0 and isinstance(s.rollers.big.length, float)
    assert s.wheel.cover == 0.5


def test_toml_file_and_overrides(tmp_path):
    f = tmp_path / "w.toml"
    f.write_text("[wheel]\npairs = 8\n[rollers.big]\nlength = 58\n[rollers.small]\nlength = 52\n")
    s = load_spec(f, ["rollers.small.length=50"])
    assert (s.wheel.pairs, s.rollers.big.length, s.rollers.small.length) == (8, 58.0, 50.0)


@pytest.mark.parametrize("overrides, key, words", [
    (["wheel.diameter=abc"], "wheel.diameter", "number"),
    (["wheel.diameter=true"], "wheel.diameter", "number"),
    (["wheel.pairs=7.5"], "wheel.pairs", "whole number"),
    (["wheel.pairs=2"], "wheel.pairs", ">= 3"),
    (["wheel.diameter=-300"], "wheel.diameter", ">= 10"),
    (["rollers.big.length=0"], "rollers.big.length", ">= 1"),
    (["wheel.cover=1e-9"], "wheel.cover", "0 or >= 0.05"),
    (["axle.diameter=1e-300"], "axle.diameter", ">= 1"),
    (["hub.plate_thickness=1e-100"], "hub.plate_thickness", ">= 0.05"),
    (["wheel.diameter=" + "9" * 400], "wheel.diameter", "at most 40 digits"),
    (["wheel.diameter=" + "9" * 39], "wheel.diameter", "<= 10000"),
    (["wheel.pairs=" + "9" * 39], "wheel.pairs", "<= 60"),
    (["wheel.diameter=nan"], "wheel.diameter", "finite"),
    (["wheel.diameter=inf"], "wheel.diameter", "finite"),
    (["wheel.diameter=1e300"], "wheel.diameter", "<="),
    (["rollers.big.length=80"], "rollers.big.length", "share of the circle"),
    (["rollers.small.length=130"], "rollers.small.length", "pitch"),
    (["rollers.big.diameter=47"], "rollers.big.diameter", "wheel width"),
    (["rollers.small.diameter=1"], "rollers.small.diameter", "end face"),
    (["rollers.big.cup_radius=18"], "rollers.big.cup_radius", "end face"),
    (["rollers.big.cup_depth=40"], "rollers.big.cup_depth", "must not meet"),
    (["rollers.big.cup_radius=2"], "rollers.big.cup_radius", "bore radius"),
    (["axle.diameter=30"], "axle.diameter", "end face"),
    (["rollers.edge_fillet=5"], "rollers.edge_fillet", "flat end face"),
    (["wheel=3"], "wheel", "table"),
    (["wheel.diameter.x=3"], "wheel.diameter", "must be a number"),
    (["wheel.diameter=3", "wheel.diameter.x=3"], "wheel.diameter", "not a table"),
    (["nonsense"], "--set", "KEY=VALUE"),
])
def test_each_refusal_names_key_value_and_what_is_allowed(overrides, key, words):
    with pytest.raises(SpecError) as e:
        load_spec(overrides=overrides)
    assert e.value.key == key
    msg = str(e.value)
    assert msg.startswith(f"spec error: {key} = ")
    assert words in msg


@pytest.mark.parametrize("text, key", [
    ('password = "hunter2-secret"\n', "password"),
    ('[aws]\nsecret_access_key = "hunter2-secret"\n', "aws"),
    ('[rollers.big]\ntoken = "hunter2-secret"\n', "rollers.big.token"),
])
def test_an_unknown_key_is_named_without_its_value(tmp_path, text, key):
    """A file given as the spec by mistake (a credentials file) must not have its secrets
    echoed: an unknown key's value is not shown."""
    f = tmp_path / "credentials.toml"
    f.write_text(text)
    with pytest.raises(SpecError) as e:
        load_spec(str(f))
    assert e.value.key == key
    assert str(e.value).startswith(f"spec error: {key} (its value not shown): unknown key")
    assert "hunter2" not in str(e.value)
    with pytest.raises(SpecError) as e:
        load_spec(overrides=["rollers.big.colour='hunter2-secret'"])
    assert "hunter2" not in str(e.value) and "unknown key" in str(e.value)


def test_longest_allowed_big_roller_is_the_closed_form():
    """Just under the limit builds, just over is refused: the limit is where the gap closes."""
    Rm, n = 149.2, 14
    limit = 2 * Rm * math.sin(2 * math.pi / n - math.asin(30.25 / Rm))
    load_spec(overrides=[f"rollers.big.length={limit - 1e-6}", "rollers.big.cup_depth=10"])
    with pytest.raises(SpecError):
        load_spec(overrides=[f"rollers.big.length={limit + 1e-6}"])


def test_bad_toml_files(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[wheel\ndiameter = 3")
    with pytest.raises(SpecError, match="not valid TOML"):
        read_toml(bad)
    with pytest.raises(SpecError, match="cannot be read"):
        read_toml(tmp_path / "missing.toml")
    binary = tmp_path / "bin.toml"
    binary.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(SpecError, match="not UTF-8"):
        read_toml(binary)
    deep = tmp_path / "deep.toml"
    deep.write_text("[wheel.a.b.c.d.e.f]\nx = 1\n")
    with pytest.raises(SpecError) as e:
        load_spec(deep)
    assert e.value.key == "wheel.a"


def test_printed_toml_loads_back_to_the_same_spec():
    s = load_spec(overrides=["wheel.pairs=8", "rollers.big.length=58", "rollers.small.length=51.25",
                             "mesh.tolerance=0.0035"])
    import tomllib

    again = spec_from_dict(tomllib.loads(spec_to_toml(s)))
    assert again == s


@settings(max_examples=60, deadline=None)
@given(cover=st.floats(0.0, 2.0), big_len=st.floats(40.0, 68.0), small_len=st.floats(30.0, 60.0),
       tol=st.floats(5e-4, 1.0), fillet=st.floats(0.0, 0.9))
def test_round_trip_of_random_valid_specs(cover, big_len, small_len, tol, fillet):
    import tomllib

    try:
        s = spec_from_dict({"wheel": {"cover": cover}, "rollers": {
            "edge_fillet": fillet, "big": {"length": big_len}, "small": {"length": small_len}},
            "mesh": {"tolerance": tol}})
    except SpecError:
        return
    assert spec_from_dict(tomllib.loads(spec_to_toml(s))) == s


def test_get_and_replace():
    s = Spec()
    assert s.get("rollers.big.diameter") == 44.48
    t = s.replace(rollers__big__length=60.0)
    assert t.rollers.big.length == 60.0 and s.rollers.big.length == 67.5
    with pytest.raises(SpecError):
        s.replace(rollers__big__length=-1.0)


def test_the_prescan_reads_keys_as_toml_does_and_lets_dots_in_values_strings_and_comments_be():
    """Every valid spec TOML reads the same as before the scan; dots count only in keys."""
    import tomllib

    from omniwheel.wheel.spec import _prescan

    valid = ('[wheel]\ndiameter = 1.5e2 # a.b.c.d.e.f.g.h.i\npairs = 7\nx = [1.5, 2.5,\n 3.5, 4.5]\n'
             'a = """\nmany.dots.in.a.multi.line.string.x.y.z\n"""\nk = "a.b.c.d.e.f.g.h.i.j"\n'
             "p = {a.b = 1, c = 2.5}\n[rollers.big]\nlength = 67.5\n")
    tomllib.loads(valid)  # it is TOML
    _prescan(valid, "x")
    for bad in (".".join(["1"] * 9) + " = 1\n", '"\\"".' + ".".join(["a"] * 9) + " = 1\n",
                "x = {" + ".".join(["b"] * 9) + " = 1}\n", "[" + ".".join(["c"] * 9) + "]\n"):
        with pytest.raises(SpecError, match="at most 8 dotted parts"):
            _prescan(bad, "x")
