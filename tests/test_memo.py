"""Results kept by the content that made them (omniwheel.core.memo): the fingerprint tells
any change of content, a kept result is used only for the same content, a missing input
in a key is found by the verify mode, and the cache deletes nothing it did not write."""

import dataclasses
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from omniwheel.core import memo
from omniwheel.wheel.spec import JUDGING, Spec


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("OMNIWHEEL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("OMNIWHEEL_NO_CACHE", raising=False)
    monkeypatch.delenv("OMNIWHEEL_CACHE", raising=False)
    return tmp_path / "cache"


@dataclasses.dataclass(frozen=True)
class Thing:
    name: str
    size: float
    points: np.ndarray


def test_the_fingerprint_tells_every_change_of_content():
    box = trimesh.creation.box()
    base = (Thing("a", 1.0, np.arange(6.0).reshape(2, 3)), {"x": 1, "y": (2, 3)}, box, [1.5, "s"])
    again = (Thing("a", 1.0, np.arange(6.0).reshape(2, 3)), {"y": (2, 3), "x": 1}, box.copy(), [1.5, "s"])
    assert memo.fingerprint(*base) == memo.fingerprint(*again)  # equal content, other objects, dict order
    moved = box.copy()
    moved.vertices[0, 0] += 1e-12
    changes = [
        (Thing("a", np.nextafter(1.0, 2.0), base[0].points), *base[1:]),  # one float's last bit
        (Thing("a", 1.0, np.arange(6.0).reshape(3, 2)), *base[1:]),  # an array's shape
        (Thing("a", 1.0, np.arange(6, dtype=np.float32).reshape(2, 3)), *base[1:]),  # its type
        (Thing("b", 1.0, base[0].points), *base[1:]),  # a field
        (base[0], {"x": 1, "y": (3, 2)}, box, base[3]),  # a value in a dict
        (base[0], base[1], moved, base[3]),  # one vertex of a mesh
        (base[0], base[1], box, [1.5, "t"]),
        (base[0], base[1], box, [1, "s"]),  # 1 is not 1.0
    ]
    prints = {memo.fingerprint(*c) for c in changes}
    assert len(prints) == len(changes) and memo.fingerprint(*base) not in prints
    with pytest.raises(TypeError):
        memo.fingerprint(object())


def test_objects_made_during_the_walk_are_told_apart():
    """A manifold or a region is read through meshes and loops made for the walk and dropped
    after; another made later may get the same id, and must not be taken for the first."""
    from omniwheel.core import csg

    one, two = csg.CrossSection.square([1.0, 1.0]), csg.CrossSection.square([1.0, 2.0])
    cube, box = csg.Manifold.cube([1.0, 1.0, 1.0]), csg.Manifold.cube([1.0, 1.0, 2.0])
    assert memo.fingerprint((one, two)) != memo.fingerprint((one, one))
    assert memo.fingerprint((cube, box)) != memo.fingerprint((cube, cube))
    assert memo.fingerprint((one, two, cube, box)) == memo.fingerprint((one, two, cube, box))


def test_a_kept_result_comes_back_for_the_same_content_only(cache):
    made = []

    def make(v):
        made.append(v)
        return {"v": v, "array": np.full(3, v)}

    a = memo.remember("test", (1.0,), lambda: make(1.0))
    b = memo.remember("test", (1.0,), lambda: make(1.0))
    c = memo.remember("test", (2.0,), lambda: make(2.0))
    assert made == [1.0, 2.0] and b["v"] == 1.0 and np.array_equal(b["array"], a["array"]) and c["v"] == 2.0
    assert (cache / memo.TAG).read_text().startswith("Signature: 8a477f597d28d172789f06886806bc55")
    os.environ["OMNIWHEEL_NO_CACHE"] = "1"
    try:
        memo.remember("test", (1.0,), lambda: make(1.0))
    finally:
        del os.environ["OMNIWHEEL_NO_CACHE"]
    assert made == [1.0, 2.0, 1.0]  # off: made every time


def test_verify_finds_a_key_that_misses_an_input(cache, monkeypatch):
    hidden = {"value": 1}
    memo.remember("test", ("k",), lambda: hidden["value"])
    monkeypatch.setenv("OMNIWHEEL_CACHE", "verify")
    assert memo.remember("test", ("k",), lambda: hidden["value"]) == 1  # the same: fine
    hidden["value"] = 2  # an input the key does not hold
    with pytest.raises(memo.StaleResult):
        memo.remember("test", ("k",), lambda: hidden["value"])
    # the message names where the two differ
    memo.remember("thing", ("t",), lambda: Thing("a", 1.0, np.zeros(2)))
    with pytest.raises(memo.StaleResult, match=r"at result\.size \('2\.0' against '1\.0'\)"):
        memo.remember("thing", ("t",), lambda: Thing("a", 2.0, np.zeros(2)))


def test_a_damaged_entry_is_made_again_and_clear_deletes_only_the_results(cache):
    memo.remember("test", ("x",), lambda: 1)
    (entry,) = memo.entries()
    entry.write_bytes(b"not a pickle")
    assert memo.remember("test", ("x",), lambda: 5) == 5
    mine = cache / "test" / "notes.txt"  # a user's file in the cache folder
    mine.write_text("keep me")
    (cache / "elsewhere.omniwheel-result").write_text("not in a kind's folder")
    n, _ = memo.clear()
    assert n == 1 and memo.entries() == [] and mine.read_text() == "keep me"
    assert (cache / "elsewhere.omniwheel-result").exists()


def test_the_cache_is_trimmed_to_its_size_oldest_first(cache, monkeypatch):
    monkeypatch.setenv("OMNIWHEEL_CACHE_MB", "0.003")  # 3 kB
    monkeypatch.setattr(memo, "TRIM_EVERY", 1)
    for k in range(6):
        memo.remember("test", (k,), lambda: b"x" * 1000)
        newest = max(memo.entries(), key=lambda p: p.stat().st_mtime_ns)
        os.utime(newest, ns=(10**18 + k, 10**18 + k))  # each entry its own age, the last the youngest
    left = memo.entries()
    assert sum(p.stat().st_size for p in left) <= 3000 and len(left) == 2
    assert newest in left  # the oldest went first


def _omniwheel() -> str:
    return shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"


def test_bad_cache_settings_are_refused_naming_them(tmp_path):
    for name, value in (("OMNIWHEEL_CACHE_MB", "lots"), ("OMNIWHEEL_CACHE", "sometimes")):
        env = {**os.environ, name: value}
        run = subprocess.run([_omniwheel(), "build", "--out", str(tmp_path / "o")], capture_output=True,
                             text=True, env=env)
        assert run.returncode == 2 and name in run.stderr and value in run.stderr
        assert not (tmp_path / "o").exists()


def _other(value):
    """A value unlike `value`, of its type."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, (int, float)):
        return value * 1.25 + 1
    return value + "x"


def test_the_measured_spec_keeps_every_key_but_the_judging_limits():
    """A build is made from `Spec.measured()` and kept by it: a change of any key but a judging
    limit must reach it (else the kept build would be used across the change), and a change of
    a judging limit must not (else nothing is gained)."""
    from omniwheel.wheel.spec import JUDGING, Spec

    base = Spec()
    keys = [f"{sec.name}.{f.name}" for sec in dataclasses.fields(Spec)
            for f in dataclasses.fields(getattr(base, sec.name))]
    assert len(keys) > 60 and set(JUDGING) < set(keys)
    def with_value(section, name, value):
        return dataclasses.replace(base, **{section: dataclasses.replace(getattr(base, section), **{name: value})})

    for key in keys:
        section, name = key.split(".")
        value = getattr(getattr(base, section), name)
        if dataclasses.is_dataclass(value):  # rollers.big, rollers.small: each of their keys
            changed = [with_value(section, name, dataclasses.replace(value, **{f.name: _other(getattr(value, f.name))}))
                       for f in dataclasses.fields(value)]
        else:
            changed = [with_value(section, name, _other(value))]
        for spec in changed:
            assert (spec.measured() == base.measured()) == (key in JUDGING), key


def test_a_judged_check_follows_the_spec_it_is_judged_against():
    from omniwheel.checks.report import Check, _at_least, _at_most
    from omniwheel.wheel.spec import Spec

    spec = Spec().replace(checks__max_rim_gap=2.0)
    c = _at_most("rim_gap", 2.45, "mm", 2.5, "note", "checks.max_rim_gap")
    assert c.passed and not c.judged(spec).passed and c.judged(spec).limit == "<= 2"
    assert c.judged(spec).note == "note" and c.judged(Spec()) == c
    low = _at_least("x", 1.0, "mm", 0.5, key="checks.max_running_gap")
    assert not low.judged(Spec()).passed and low.judged(Spec()).limit == ">= 4"
    plain = Check("y", 1.0, "mm", "<= 2", True)
    assert plain.judged(spec) is plain
    # a limit beyond the key's value (a mecanum wheel's contact reaches its side faces) keeps its reach
    wide = _at_most("lateral_offset", 23.005, "mm", 0.01, key="checks.max_lateral_offset", beyond=23.0)
    assert wide.passed and wide.limit == "<= 23.01"
    tight = wide.judged(Spec().replace(checks__max_lateral_offset=0.001))
    assert not tight.passed and tight.limit == "<= 23.001" and tight.beyond == 23.0
    assert "beyond" in wide.to_dict() and "beyond" not in c.to_dict()  # the reports of in-plane wheels as they were


COARSE = ["--set", "mesh.tolerance=0.05", "--set", "tolerances.samples=300"]
# one key of each kind: a roller's size, the wheel's, the bracket's outline, a check's limit, the loads,
# a density, the print bed, the simulator
LIMIT = "checks.max_rim_gap=2.6"
CHANGED = ["rollers.small.length=60", "wheel.diameter=310", "bracket.clearance=0.45", LIMIT,
           "checks.dynamic_factor=2.4", "materials.cover_density=1.25", "print.bed_x=220", "sim.friction=0.9"]


@pytest.mark.slow
def test_a_rebuild_with_any_key_changed_takes_nothing_kept_that_it_would_make_otherwise(tmp_path):
    """The default's results kept, then a build with each key changed in turn, in the verify mode:
    every result the cache gives is made again and must be equal; and the files of a build
    that took results from the cache are byte for byte those of one that took none."""
    env = {k: v for k, v in os.environ.items() if k != "OMNIWHEEL_NO_CACHE"}
    env.update(OMNIWHEEL_CACHE_DIR=str(tmp_path / "cache"), OMNIWHEEL_CACHE="verify")

    def build(out, *extra, cached=True):
        run = subprocess.run([_omniwheel(), "build", "--quiet", "--out", str(out), *COARSE, *extra,
                              *([] if cached else ["--no-cache"])], capture_output=True, text=True, env=env)
        assert run.returncode in (0, 1), run.stderr
        return out

    build(tmp_path / "first")
    assert memo.fingerprint(1) and list((tmp_path / "cache").glob("*/*.omniwheel-result"))
    for k, change in enumerate(CHANGED):
        build(tmp_path / f"c{k}", "--set", change)
    kept = build(tmp_path / "kept", "--set", LIMIT)
    fresh = build(tmp_path / "fresh", "--set", LIMIT, cached=False)
    _same_files(kept, fresh)
    # every judging limit changed at once, outside the verify mode: the build and every file that
    # shows no verdict come from the cache, and must be what a build that took nothing makes
    del env["OMNIWHEEL_CACHE"]
    limits = [a for key in JUDGING for a in ("--set", f"{key}={Spec().get(key) * 0.9 + 0.001!r}")]
    _same_files(build(tmp_path / "limits-kept", *limits), build(tmp_path / "limits-fresh", *limits, cached=False))


def _same_files(kept: Path, fresh: Path) -> None:
    names = sorted(p.relative_to(kept) for p in kept.rglob("*") if p.is_file() and ".omniwheel" not in p.parts)
    assert names == sorted(p.relative_to(fresh) for p in fresh.rglob("*")
                           if p.is_file() and ".omniwheel" not in p.parts)
    assert [n for n in names if (kept / n).read_bytes() != (fresh / n).read_bytes()] == []


@pytest.mark.slow
def test_the_same_spec_again_writes_the_kept_files_and_says_the_same(tmp_path):
    """A second `omniwheel build` of the same spec writes every file the first wrote, byte for
    byte, prints the same report and exits the same; a file a user changed in the first
    folder after it was written is not what the second one writes."""
    env = {k: v for k, v in os.environ.items() if k != "OMNIWHEEL_NO_CACHE"}
    env["OMNIWHEEL_CACHE_DIR"] = str(tmp_path / "cache")
    runs = []
    for name in ("first", "second"):
        out = tmp_path / name
        runs.append(subprocess.run([_omniwheel(), "build", "--out", str(out), *COARSE], capture_output=True,
                                   text=True, env=env))
        if name == "first":
            (out / "parts.csv").write_text("changed by hand")  # after the build kept its files
    first, second = runs
    assert first.returncode == second.returncode == 0
    assert first.stdout.replace("first", "second") == second.stdout
    # kept, not made again (once, a manifest entry that named its spec no longer equalled the
    # file read back, and every rebuild made everything: the bench check's 4.9 s against 1.7)
    assert "every file kept from a build of the same spec" in second.stderr, second.stderr
    a, b = tmp_path / "first", tmp_path / "second"
    names = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file() and ".omniwheel" not in p.parts)
    assert names == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file() and ".omniwheel" not in p.parts)
    assert [n for n in names if (a / n).read_bytes() != (b / n).read_bytes()] == [Path("parts.csv")]
    assert (b / "parts.csv").read_text().startswith("part_number,")


def test_a_pipe_or_a_link_at_an_entry_is_neither_read_nor_written_through(cache, tmp_path):
    """A FIFO where a result would be is passed over (no read that waits for ever), and a link
    left at the name a result is written under does not carry the write outside the cache."""
    memo.remember("test", ("fifo",), lambda: 1)
    (entry,) = memo.entries()
    entry.unlink()
    os.mkfifo(entry)
    assert memo.remember("test", ("fifo",), lambda: 2) == 2  # made again, the pipe not read
    outside = tmp_path / "outside.txt"
    outside.write_text("mine")
    path = memo.entry_path("test", ("link",))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.symlink_to(outside)
    memo.remember("test", ("link",), lambda: 3)
    assert outside.read_text() == "mine" and tmp.is_symlink()  # not written through, not removed
