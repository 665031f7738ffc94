"""Random and hostile input: a build, or one clear refusal naming what is wrong."""

import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from omniwheel import DesignError, SpecError
from omniwheel.pipeline import build
from omniwheel.wheel import spec_from_dict

SCRIPT = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-1e4, 1e4),
    st.integers(-10**30, 10**30),
    st.booleans(),
    st.text(max_size=5),
    st.lists(st.integers(), max_size=2),
)
KEYS = ["wheel.diameter", "wheel.width", "wheel.cover", "wheel.pairs", "rollers.big.diameter",
        "rollers.big.length", "rollers.small.diameter", "rollers.small.length", "rollers.big.cup_radius",
        "rollers.big.cup_depth", "rollers.edge_fillet", "axle.diameter", "bracket.thickness", "bracket.clearance",
        "mesh.tolerance", "checks.max_rim_gap", "tolerances.samples", "base.radius", "sim.max_hull_vertices",
        "nonsense.key", "wheel.nonsense", "rollers.big.colour"]


def _keys(obj, prefix=""):
    import dataclasses

    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            yield from _keys(value, f"{prefix}{f.name}.")
        else:
            yield prefix + f.name


SPEC_KEYS = set(_keys(spec_from_dict({})))


def _nested(flat: dict) -> dict:
    out: dict = {}
    for key, value in flat.items():
        node = out
        *head, last = key.split(".")
        for name in head:
            node = node.setdefault(name, {})
        node[last] = value
    return out


@settings(max_examples=400, deadline=None)
@given(st.dictionaries(st.sampled_from(KEYS), NUMBERS, max_size=4))
def test_any_spec_values_load_or_name_the_key(flat):
    try:
        spec_from_dict(_nested(flat))
    except SpecError as e:
        # an unknown key is named without its value (it may be a secret of a file given by mistake)
        assert str(e).startswith(f"spec error: {e.key} = " if e.key in SPEC_KEYS else
                                 f"spec error: {e.key} (its value not shown): unknown key")
        # the key named is a real key of the spec, or one the input gave
        assert e.key in SPEC_KEYS or any(k == e.key or k.startswith(e.key + ".") for k in flat)


# near and beyond the valid region, around the APR wheel, coarse meshes to keep each build short
NEAR = {
    "wheel.diameter": st.floats(180, 420), "wheel.pairs": st.integers(4, 10), "wheel.cover": st.floats(0, 2),
    "rollers.big.diameter": st.floats(20, 60), "rollers.big.length": st.floats(30, 90),
    "rollers.small.diameter": st.floats(12, 40), "rollers.small.length": st.floats(25, 80),
    "rollers.big.cup_radius": st.floats(5, 22), "rollers.big.cup_depth": st.floats(0, 25),
    "rollers.edge_fillet": st.floats(0, 1.5), "axle.diameter": st.floats(2, 8),
    "bracket.thickness": st.floats(4, 12), "bracket.clearance": st.floats(0.1, 1.5),
}


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.fixed_dictionaries({}, optional=NEAR))
@pytest.mark.slow
def test_random_wheels_build_and_check_or_fail_with_a_named_constraint(flat):
    flat = {**flat, "mesh.tolerance": 0.05, "tolerances.samples": 200, "checks.trace_step_deg": 0.05}
    try:
        spec = spec_from_dict(_nested(flat))
    except SpecError as e:
        # an unknown key is named without its value (it may be a secret of a file given by mistake)
        assert str(e).startswith(f"spec error: {e.key} = " if e.key in SPEC_KEYS else
                                 f"spec error: {e.key} (its value not shown): unknown key")
        event(f"spec error: {e.key}")
        return
    try:
        result = build(spec, strict=False, simulated=False)
    except DesignError as e:
        event(f"design error: {e.constraint}")
        assert e.constraint and e.detail
        assert "mm" in e.detail or "kg" in e.detail or "pairs" in e.detail or "vertices" in e.detail
        return
    event("built and checked")
    assert result.report.checks  # every check ran
    assert all(math.isfinite(c.value) for c in result.report.checks)
    assert all(p.mesh.is_watertight for p in result.parts)


HOSTILE = [
    "[wheel]\ndiameter = nan\n",
    "[wheel]\ndiameter = inf\n",
    "[wheel]\ndiameter = -inf\n",
    "[wheel]\npairs = 99999999999999999999\n",
    "[wheel]\ndiameter = 1e309\n",
    "[wheel]\ndiameter = '300'\n",
    "[wheel]\ndiameter = [300]\n",
    "[wheel]\ndiameter = {value = 300}\n",
    "[wheel]\ndiameter = 1979-05-27\n",
    "wheel = 3\n",
    "[wheel.diameter]\nvalue = 3\n",
    "[a.b.c.d.e.f.g.h.i.j]\nk = 1\n",
    "x = " + "[" * 2000 + "]" * 2000 + "\n",
    "[wheel]\ndiameter = 300\n[wheel]\nwidth = 46\n",  # a table defined twice
    "[rollers.big]\nlength = 1e-300\n",
    "\x00\x01\x02",
]


@pytest.mark.parametrize("text", HOSTILE)
def test_hostile_toml_gets_one_line_and_exit_2(tmp_path, text):
    f = tmp_path / "s.toml"
    f.write_text(text)
    out = tmp_path / "out"
    r = subprocess.run([SCRIPT, "build", "--spec", str(f), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert r.stderr.startswith("omniwheel: spec error: ")
    assert not out.exists()


def test_unreadable_spec_paths(tmp_path):
    for path in (tmp_path, tmp_path / "missing.toml"):
        r = subprocess.run([SCRIPT, "spec", "--spec", str(path)], capture_output=True, text=True)
        assert r.returncode == 2 and "--spec" in r.stderr and "Traceback" not in r.stderr


def test_output_path_that_is_a_file(tmp_path):
    f = tmp_path / "taken"
    f.write_text("x")
    r = subprocess.run([SCRIPT, "build", "--out", str(f)], capture_output=True, text=True)
    assert r.returncode == 2 and "--out" in r.stderr
    assert f.read_text() == "x"


@pytest.mark.slow
def test_parallel_and_serial_builds_write_the_same_bytes(tmp_path):
    import os

    env = dict(os.environ)
    runs = []
    for name, serial in (("par", False), ("ser", True)):
        e = dict(env)
        if serial:
            e["OMNIWHEEL_SERIAL"] = "1"
        out = tmp_path / name
        subprocess.run([SCRIPT, "build", "--quiet", "--out", str(out), "--set", "mesh.tolerance=0.02"],
                       check=True, env=e)
        runs.append(out)
    files = sorted(p.relative_to(runs[0]) for p in runs[0].rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(runs[1]) for p in runs[1].rglob("*") if p.is_file())
    for f in files:
        assert (runs[0] / f).read_bytes() == (runs[1] / f).read_bytes(), f


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.fixed_dictionaries({
    "wheel.diameter": st.floats(290, 310), "rollers.big.length": st.floats(64, 68),
    "rollers.small.length": st.floats(57, 61), "rollers.big.cup_radius": st.floats(16.5, 17.2),
    "rollers.big.cup_depth": st.floats(15.2, 16.5), "rollers.edge_fillet": st.floats(0, 0.6),
    "wheel.cover": st.floats(0, 1.0)}))
@pytest.mark.slow
def test_wheels_near_the_apr_default_mostly_build(flat):
    test_random_wheels_build_and_check_or_fail_with_a_named_constraint.hypothesis.inner_test(flat)


def test_tasks_are_each_taken_once_by_whichever_process_asks():
    """The task list the build's workers share: every number once, across forked processes,
    then None for all; a list too long for a pipe is refused rather than left to hang."""
    import os

    from omniwheel.core.parallel import Tasks

    tasks = Tasks(500)
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child takes what tasks it can and reports them
        os.close(read)
        taken = []
        while (k := tasks.take()) is not None:
            taken.append(k)
        os.write(write, (",".join(map(str, taken)) + "\n").encode())
        os._exit(0)
    os.close(write)
    mine = []
    while (k := tasks.take()) is not None:
        mine.append(k)
    os.waitpid(pid, 0)
    with os.fdopen(read) as f:
        theirs = [int(x) for x in f.read().strip().split(",") if x]
    tasks.close()
    assert sorted(mine + theirs) == list(range(500))
    with pytest.raises(ValueError):
        Tasks(Tasks.MOST + 1)


def test_every_refusal_crosses_a_process_with_its_fields():
    """A worker's refusal comes back through pickle: with its own fields, not only its message
    (an exception whose constructor takes more than the message would not unpickle at all)."""
    import pickle

    from omniwheel.core.errors import DesignError, OutputError, SpecError

    for e in (DesignError("small-axle seat", "needs 0.8 mm wall, has 0.58 mm", ("bracket.wall",), 0.275),
              SpecError("wheel.pairs", 0, "must be at least 2"), OutputError("out", "is a file", "--out")):
        back = pickle.loads(pickle.dumps(e))
        assert type(back) is type(e) and str(back) == str(e) and vars(back) == vars(e)
