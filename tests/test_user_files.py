"""The user's files are sacred: no --out, interrupt or concurrent run makes the
program delete or alter a file it did not write.  Every test works in its own
temporary folders and compares them byte for byte before and after."""

from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from omniwheel.core import interrupts
from omniwheel.core.errors import OutputError
from omniwheel.core.interrupts import Interrupted
from omniwheel.core.outdir import META, Entry, OutputFolder

SCRIPT = shutil.which("omniwheel", path=str(Path(sys.executable).parent)) or "omniwheel"
FAST = ["--set", "mesh.tolerance=0.05", "--set", "tolerances.samples=200", "--set", "checks.trace_step_deg=0.05"]


def run(*args, cwd=None, timeout=120):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def snapshot(root: Path) -> dict:
    """Everything under root as it is on disk: files by content and mode, links by target, folders."""
    out = {}
    for dirpath, dirs, files in os.walk(root):
        for name in dirs + files:
            p = Path(dirpath) / name
            rel = str(p.relative_to(root))
            st = p.lstat()
            if p.is_symlink():
                out[rel] = ("link", os.readlink(p))
            elif p.is_dir():
                out[rel] = ("dir", st.st_mode)
            else:
                out[rel] = ("file", st.st_mode, p.read_bytes())
    return out


def one_line_refusal(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("omniwheel: "), r.stderr
    assert "Traceback" not in r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def manifest_is_true(out: Path) -> dict:
    """The manifest lists exactly the files outside .omniwheel/, each with its true hash."""
    doc = json.loads((out / META / "manifest.json").read_text())
    assert "pending" not in doc
    on_disk = {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file() and META not in p.parts}
    assert on_disk == set(doc["files"])
    for rel, e in doc["files"].items():
        data = (out / rel).read_bytes()
        assert len(data) == e["size"] and hashlib.sha256(data).hexdigest() == e["sha256"], rel
    assert sorted(p.name for p in (out / META).iterdir()) == ["manifest.json"]  # no lock, no stage left
    return doc["files"]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A finished build folder, copied by the tests that change one."""
    out = tmp_path_factory.mktemp("own") / "out"
    r = run("build", "--quiet", "--out", str(out), *FAST)
    assert r.returncode == 0, r.stderr
    return out


def copy_of(built: Path, where: Path) -> Path:
    dst = where / "out"
    shutil.copytree(built, dst, symlinks=True)
    return dst


# --- 1. ownership of output folders --------------------------------------------------

def test_a_folder_of_user_files_survives_byte_for_byte(tmp_path):
    out = tmp_path / "thesis"
    (out / "chapters").mkdir(parents=True)
    (out / "thesis.tex").write_text("\\chapter{Omni wheels}\n")
    (out / "chapters" / "one.tex").write_text("text\n")
    (out / ".hidden").write_bytes(b"\x00\x01")
    (out / "layout.json").write_text("{}")  # a name the build writes, but not a file it wrote
    before = snapshot(out)
    line = one_line_refusal(run("build", "--out", str(out), *FAST), str(out), "did not write", "thesis.tex")
    assert "and" in line or "chapters/" in line
    assert snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["thesis"]


@pytest.mark.slow
def test_out_dot_in_a_git_clone_refuses_and_touches_nothing(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    (repo / "notes.md").write_text("uncommitted work\n")
    before = snapshot(repo)
    one_line_refusal(run("build", "--out", ".", *FAST, cwd=repo), ".git/", "notes.md")
    one_line_refusal(run("check", "--out", ".", *FAST, cwd=repo), ".git/")
    one_line_refusal(run("export", "sim", "--out", ".", *FAST, cwd=repo), ".git/")
    assert snapshot(repo) == before


@pytest.mark.slow
def test_empty_and_parent_paths_refuse(tmp_path):
    sub = tmp_path / "sub"
    sub.mkdir()
    (tmp_path / "mine.txt").write_text("mine")
    before = snapshot(tmp_path)
    one_line_refusal(run("build", "--out", "", *FAST, cwd=sub), "--out ''", "empty")
    one_line_refusal(run("build", "--out", "..", *FAST, cwd=sub), "mine.txt")
    one_line_refusal(run("build", "--out", "sub/..", *FAST, cwd=tmp_path), "mine.txt")
    assert snapshot(tmp_path) == before


@pytest.mark.slow
def test_the_default_output_folders_follow_the_same_rules(tmp_path):
    for name in ("out", "report"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "mine.txt").write_text("mine")
    before = snapshot(tmp_path)
    one_line_refusal(run("build", *FAST, cwd=tmp_path), "--out 'out'", "mine.txt")
    one_line_refusal(run("export", "sim", *FAST, cwd=tmp_path), "--out 'out'", "mine.txt")
    one_line_refusal(run("check", *FAST, cwd=tmp_path), "--out 'report'", "mine.txt")
    assert snapshot(tmp_path) == before


def test_the_spec_file_inside_the_output_folder_survives(tmp_path):
    out = tmp_path / "work"
    out.mkdir()
    spec = out / "wheel.toml"
    spec.write_text(run("spec").stdout)
    before = snapshot(out)
    one_line_refusal(run("build", "--spec", str(spec), "--out", str(out), *FAST), "wheel.toml")
    assert snapshot(out) == before


def test_a_changed_file_in_an_own_folder_makes_it_foreign(built, tmp_path):
    out = copy_of(built, tmp_path)
    with (out / "parts.csv").open("a") as f:
        f.write("my own line\n")
    before = snapshot(out)
    one_line_refusal(run("build", "--out", str(out), *FAST), "parts.csv (changed since omniwheel wrote it)")
    assert snapshot(out) == before


def test_symbolic_links_are_never_followed(built, tmp_path):
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "precious.txt").write_text("keep me")
    out = copy_of(built, tmp_path)
    (out / "parts" / "link").symlink_to(victim)
    (out / "file_link").symlink_to(victim / "precious.txt")
    before, victim_before = snapshot(out), snapshot(victim)
    one_line_refusal(run("build", "--out", str(out), *FAST), "a symbolic link")
    assert snapshot(out) == before and snapshot(victim) == victim_before


def test_a_damaged_manifest_cannot_point_outside_the_folder(built, tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    out = copy_of(built, tmp_path)
    doc = json.loads((out / META / "manifest.json").read_text())
    doc["files"]["../victim.txt"] = {"size": 7, "sha256": hashlib.sha256(b"keep me").hexdigest()}
    (out / META / "manifest.json").write_text(json.dumps(doc))
    before = snapshot(tmp_path)
    one_line_refusal(run("build", "--out", str(out), *FAST), "did not write")
    assert snapshot(tmp_path) == before


@pytest.mark.slow
def test_an_output_folder_that_is_a_link_is_written_in_place(tmp_path):
    real = tmp_path / "real"
    real.mkdir()
    link = tmp_path / "link"
    link.symlink_to(real)
    r = run("build", "--quiet", "--out", str(link), *FAST)
    assert r.returncode == 0, r.stderr
    assert link.is_symlink() and os.readlink(link) == str(real)
    manifest_is_true(real)


@pytest.fixture
def mount(tmp_path):
    """A tmpfs mounted at a path the test names, where this machine lets a test mount one."""
    mounted = []

    def make(where: Path, *options: str) -> Path:
        where.mkdir(parents=True, exist_ok=True)
        opts = ",".join(("size=64m", *options))
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(where)], capture_output=True)
        if r.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
        mounted.append(where)
        return where

    yield make
    for where in reversed(mounted):
        subprocess.run(["umount", "-l", str(where)], capture_output=True)


def test_another_file_system_inside_the_folder_is_never_entered(built, tmp_path, mount):
    out = copy_of(built, tmp_path)
    inside = mount(out / "sim" / "mnt")
    (inside / "data.bin").write_bytes(b"other disk")
    before = snapshot(out)
    one_line_refusal(run("build", "--out", str(out), *FAST), "another file system")
    assert snapshot(out) == before


def test_a_full_disk_is_one_line_and_leaves_the_folder_as_it_was(built, tmp_path, mount):
    size = sum(f.stat().st_size for f in built.rglob("*") if f.is_file())
    disk = mount(tmp_path / "small", f"size={size * 3 // 2 // 1024 + 1}k")  # the folder fits; a finer rebuild not
    out = disk / "out"
    shutil.copytree(built, out, symlinks=True)
    before = snapshot(out)
    one_line_refusal(run("build", "--quiet", "--out", str(out), *FAST, "--set", "mesh.tolerance=0.01"), "No space left")
    assert snapshot(out) == before


def test_a_disk_full_before_the_lock_is_written_leaves_nothing_behind(tmp_path, mount):
    """The lock's pid cannot be written: the refusal removes the lock, omniwheel's folder
    and the folders the run made, and leaves a user's empty folder as it was."""
    disk = mount(tmp_path / "full", "size=64k")
    (disk / "mine").mkdir()
    with open(disk / "fill", "wb", buffering=0) as f:  # to the last block
        try:
            while True:
                f.write(b"\0" * 4096)
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    before = snapshot(disk)
    for out in (disk / "new" / "out", disk / "mine"):
        one_line_refusal(run("build", "--quiet", "--out", str(out), *FAST), "file system is full")
        assert snapshot(disk) == before, out


@pytest.mark.slow
def test_an_empty_mount_point_is_an_output_folder_like_any_other(tmp_path, mount):
    where = mount(tmp_path / "stick")
    r = run("build", "--quiet", "--out", str(where), *FAST)
    assert r.returncode == 0, r.stderr
    manifest_is_true(where)


# --- 2. commands that write part of a folder; concurrent runs ------------------------------

def test_check_and_export_replace_only_their_own_files(built, tmp_path):
    out = copy_of(built, tmp_path)
    files = manifest_is_true(out)
    before = snapshot(out)
    r = run("check", "--quiet", "--out", str(out), *FAST, "--set", "checks.max_ripple_um=5")
    assert r.returncode == 1
    after = snapshot(out)
    changed = {k for k in before if before[k] != after.get(k)} - {f"{META}/manifest.json"}
    assert changed and all(k.startswith("report") for k in changed), changed
    assert manifest_is_true(out).keys() == files.keys()
    (out / "sim" / "base.xml").unlink()  # omniwheel's own file, gone: export makes it again
    del after["sim/base.xml"]
    r = run("export", "sim", "--quiet", "--out", str(out), *FAST, "--set", "checks.max_ripple_um=5")
    assert r.returncode == 0, r.stderr
    again = snapshot(out)
    changed = {k for k in again if after.get(k) != again[k]} - {f"{META}/manifest.json"}
    assert changed == {"sim/base.xml"}, changed
    manifest_is_true(out)


def test_a_command_refuses_to_write_beside_files_made_from_another_spec(built, tmp_path):
    """check or export sim with another wheel (or a rebuild beside another spec's results)
    would leave one spec's report or simulator files beside another's parts: refused
    before any work, with the folder as it was.  A limit that only judges is not another
    wheel: its check belongs with the parts."""
    out = copy_of(built, tmp_path)
    before = snapshot(out)
    for args in (["check", "--set", "wheel.cover=0.7"], ["export", "sim", "--set", "sim.friction=0.8"]):
        one_line_refusal(run(*args, "--out", str(out), *FAST), "made from another spec", "nothing was changed")
        assert snapshot(out) == before, args
    r = run("check", "--quiet", "--out", str(out), *FAST, "--set", "checks.max_rim_gap=3")
    assert r.returncode == 0, r.stderr
    doc = json.loads((out / META / "manifest.json").read_text())
    assert len({e["spec"] for e in doc["files"].values()}) == 1  # every file marked, all with one spec
    # a folder an older omniwheel marked with no spec is taken as it is
    one = json.loads((out / META / "manifest.json").read_text())
    for e in one["files"].values():
        del e["spec"]
    one.pop("mac")
    from omniwheel.core.outdir import _mac

    one["mac"] = _mac(one)
    (out / META / "manifest.json").write_text(json.dumps(one, indent=1) + "\n")
    r = run("check", "--quiet", "--out", str(out), *FAST, "--set", "wheel.cover=0.7")
    assert r.returncode in (0, 1), r.stderr



@pytest.mark.slow
def test_a_build_of_another_spec_drops_the_other_commands_files_the_old_one_had(built, tmp_path):
    """A sweep written beside a build, then the wheel built again from another spec: the
    sweep's table described the old wheel's neighbourhood, and goes with it (said, and
    gone from the manifest); a sweep of the same spec stays, as a rebuild leaves it."""
    out = copy_of(built, tmp_path)
    sweep = ["sweep", "--quiet", "--no-cache", "--grid", "wheel.pairs=7", "--out", str(out), *FAST]
    r = run(*sweep)
    assert r.returncode == 0, r.stderr
    r = run("build", "--out", str(out), *FAST)  # the same spec: the sweep's files stay
    assert r.returncode == 0 and (out / "sweep.csv").is_file(), r.stderr
    r = run("build", "--out", str(out), *FAST, "--set", "wheel.cover=0.7")
    assert "files of other commands made from another spec (sweep.csv and more) are dropped with the old build" \
        in r.stderr, r.stderr
    assert not (out / "sweep.csv").exists() and not (out / "sweep.html").exists()
    assert "sweep.csv" not in manifest_is_true(out)


def test_a_commit_drops_the_commands_old_files_and_only_those(tmp_path):
    out = tmp_path / "o"
    everything = lambda rel: True  # noqa: E731
    with OutputFolder.open(out, everything) as folder:
        stage = folder.stage()
        (stage / "a").mkdir()
        for rel in ("a/one.txt", "two.txt"):
            (stage / rel).write_text(rel)
        folder.commit({rel: Entry.of(rel.encode()) for rel in ("a/one.txt", "two.txt")})
    assert manifest_is_true(out).keys() == {"a/one.txt", "two.txt"}
    with OutputFolder.open(out, everything) as folder:
        (folder.stage() / "three.txt").write_text("three")
        folder.commit({"three.txt": Entry.of(b"three")})
    assert manifest_is_true(out).keys() == {"three.txt"}
    assert not (out / "a").exists()  # the folder it made and emptied goes too


def _start(args, out):
    """A build running in the background, its progress lines readable."""
    return subprocess.Popen([SCRIPT, *args, "--out", str(out), *FAST], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _wait_for(proc, words: str, timeout: float = 60) -> None:
    deadline = time.monotonic() + timeout
    for line in proc.stderr:
        if words in line:
            return
        assert time.monotonic() < deadline, f"no {words!r} in time"
    raise AssertionError(f"the run ended before {words!r}")


def test_every_command_refuses_a_folder_another_run_holds(built, tmp_path):
    out = copy_of(built, tmp_path)
    with OutputFolder.open(out):  # the lock a run holds from before its build until its files are in place
        before = snapshot(out)
        for args in (["build"], ["check"], ["export", "sim"]):
            one_line_refusal(run(*args, "--out", str(out), *FAST), "another omniwheel run", f"pid {os.getpid()}")
        assert snapshot(out) == before
    manifest_is_true(out)


def _open_briefly(path: str, answers) -> None:
    try:
        with OutputFolder.open(path):
            time.sleep(0.001)
        answers.put("opened")
    except OutputError as exc:
        answers.put(exc.reason)


@pytest.mark.slow
def test_runs_racing_to_make_one_new_folder_either_open_it_or_are_told_another_holds_it(tmp_path):
    """Three processes open the same new folder at once, 150 times: a run that made a
    folder and gave it up removes it again, which a run that looked a moment before once
    met as "No such file or directory" (98 of 900 opens here)."""
    import collections
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    answers, seen = ctx.Queue(), collections.Counter()
    for k in range(150):
        procs = [ctx.Process(target=_open_briefly, args=(str(tmp_path / f"r{k}" / "out"), answers)) for _ in range(3)]
        for p in procs:
            p.start()
        for p in procs:
            p.join()
        seen.update(answers.get(timeout=10) for _ in procs)
    assert seen["opened"] >= 150  # at least one run of each round
    others = {r for r in seen if r != "opened"}
    assert all(r.startswith("another omniwheel run") for r in others), seen
    # nothing written: at most the empty folder a run made while another held it (neither may remove
    # what the other may still use)
    assert [p for p in tmp_path.rglob("*") if p.name != "out" and not p.name.startswith("r")] == []
    assert all(not any(p.iterdir()) for p in tmp_path.rglob("out"))


@pytest.mark.slow
def test_a_check_beside_a_running_build_refuses_and_the_build_completes(tmp_path):
    out = tmp_path / "o"
    first = subprocess.Popen([SCRIPT, "build", "--out", str(out)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)  # the default mesh: a few seconds
    _wait_for(first, "rollers")
    one_line_refusal(run("check", "--out", str(out), *FAST), "another omniwheel run", f"pid {first.pid}")
    first.communicate(timeout=120)
    assert first.returncode == 0
    manifest_is_true(out)


# --- 3. interrupts ---------------------------------------------------------------------------

PHASES = ["rollers", "brackets, hub plates, axles", "contact trace", "chassis ripple", "drawing"]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=lambda s: s.name)
def test_an_interrupted_rebuild_leaves_the_old_folder_and_no_leftovers(built, tmp_path, sig):
    out = copy_of(built, tmp_path)
    before = snapshot(out)
    for phase in PHASES:
        proc = _start(["build", "--set", "wheel.cover=0.7"], out)
        _wait_for(proc, phase)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=30)
        assert proc.returncode == 128 + sig, (phase, err)
        last = err.strip().splitlines()[-1]
        assert last == f"omniwheel: interrupted by {sig.name}; nothing written: {out} is as it was", phase
        assert snapshot(out) == before, phase
        assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.slow
def test_a_hostile_folder_name_is_echoed_escaped(tmp_path):
    """ESC, a newline and U+202E (right-to-left override) in --out: the interrupt's message
    stays one line that cannot drive the terminal or forge a second line."""
    out = tmp_path / "x\x1b[31mred\nforged line\u202e"
    proc = _start(["build"], out)
    _wait_for(proc, "rollers")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130
    last = err.rstrip("\n").split("\n")[-1]
    assert last.startswith("omniwheel: interrupted by SIGINT; nothing written: ") and last.isprintable()
    assert "x\\x1b[31mred\\nforged line\\u202e is as it was" in last
    assert "\x1b" not in err and "\u202e" not in err


@pytest.mark.slow
def test_an_interrupted_first_build_leaves_no_folder(tmp_path):
    for phase in ("layout", "contact trace", "drawing"):
        proc = _start(["build"], tmp_path / "new" / "out")
        _wait_for(proc, phase)
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)
        assert proc.returncode == 130
        assert list(tmp_path.iterdir()) == [], phase  # the folders it made are gone again


@pytest.mark.slow
def test_an_interrupt_in_the_first_second_never_becomes_a_build(tmp_path):
    """Imports take most of the first second, and a library that catches BaseException
    round an import would swallow a plain KeyboardInterrupt there."""
    for i, delay in enumerate((0.05, 0.15, 0.3, 0.45, 0.6, 0.8)):
        out = tmp_path / f"o{i}"
        proc = subprocess.Popen([SCRIPT, "build", "--quiet", "--out", str(out), *FAST], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        # -SIGINT: the signal came before the program's first line ran (the interpreter's default); on a
        # loaded machine it can land in the interpreter's own start, importing `site`, which it ends with 1
        started = not err.startswith("Fatal Python error: init_import_site")
        assert proc.returncode in ((130, -signal.SIGINT) if started else (1,)), (delay, proc.returncode, err)
        assert not out.exists(), delay


def test_an_interrupt_the_interpreter_swallows_while_importing_is_not_lost(tmp_path):
    """Python ignores an exception raised in a weak reference's callback (its import locks have
    them): a SIGINT landing there, before the command line had installed its handlers, once let a
    build run on to exit 0.  Here the signal is sent inside such a callback, then the command runs."""
    code = (
        "import os, signal, sys, weakref\n"
        "import omniwheel.core.interrupts\n"
        "class T: pass\n"
        "t = T()\n"
        "r = weakref.ref(t, lambda _: os.kill(os.getpid(), signal.SIGINT))\n"
        "del t\n"  # the callback runs, the KeyboardInterrupt is printed and ignored
        "from omniwheel.cli import main\n"
        f"sys.exit(main(['build', '--quiet', '--out', {str(tmp_path / 'o')!r}]))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "KeyboardInterrupt" in r.stderr  # the interpreter did swallow it
    assert r.returncode == 130, (r.returncode, r.stderr[-500:])
    assert not (tmp_path / "o").exists()


def test_a_signal_during_the_commit_waits_for_it_to_finish(tmp_path, monkeypatch):
    """The renames that put a build in place are never cut: the signal is raised after them."""
    out = tmp_path / "o"
    names = [f"f{i}.txt" for i in range(5)]
    folder = OutputFolder.open(out)
    stage = folder.stage()
    for n in names:
        (stage / n).write_text(n)
    real_rename, calls = os.rename, []

    def rename_with_a_signal(*a, **k):
        calls.append(a)
        if len(calls) == 2:
            os.kill(os.getpid(), signal.SIGINT)  # lands in the middle of the moves
        return real_rename(*a, **k)

    monkeypatch.setattr(os, "rename", rename_with_a_signal)
    previous = interrupts.install()
    try:
        with pytest.raises(Interrupted):
            try:
                folder.commit({n: Entry.of(n.encode()) for n in names})
            finally:
                folder.close()
    finally:
        interrupts.restore(previous)
    assert folder.committed
    assert manifest_is_true(out).keys() == set(names)


def _old_folder(tmp_path: Path) -> Path:
    out = tmp_path / "o"
    with OutputFolder.open(out) as folder:
        for n in ("a.txt", "b.txt", "c.txt", "sub/d.txt"):
            (folder.stage() / n).parent.mkdir(exist_ok=True)
            (folder.stage() / n).write_text("old " + n)
        folder.commit({n: Entry.of(("old " + n).encode()) for n in ("a.txt", "b.txt", "c.txt", "sub/d.txt")})
    return out


def _failing_rename(monkeypatch, at: int, error: OSError) -> None:
    real_rename, calls = os.rename, []

    def failing(*a, **k):
        calls.append(a)
        if len(calls) == at:
            raise error
        return real_rename(*a, **k)

    monkeypatch.setattr(os, "rename", failing)


NEW = {"a.txt": "new a.txt", "b.txt": "new b.txt", "new/e.txt": "new e.txt"}  # c.txt and sub/d.txt dropped


def _stage_new(folder: OutputFolder) -> dict[str, Entry]:
    for rel, text in NEW.items():
        (folder.stage() / rel).parent.mkdir(exist_ok=True)
        (folder.stage() / rel).write_text(text)
    return {rel: Entry.of(text.encode()) for rel, text in NEW.items()}


@pytest.mark.parametrize("at", [1, 2, 3, 4, 6, 7])
@pytest.mark.parametrize("error", [OSError(28, "No space left on device"), OSError(1, "Operation not permitted")])
def test_a_commit_that_fails_part_way_is_undone_whole(tmp_path, monkeypatch, at, error):
    """No inodes or space left for a move, or a file that may not be replaced (immutable), at
    any move of a commit that replaces two files, drops two and adds one in a new folder: the
    folder is the old one byte for byte and its manifest the old one."""
    out = _old_folder(tmp_path)
    before = snapshot(out)
    folder = OutputFolder.open(out)
    written = _stage_new(folder)
    _failing_rename(monkeypatch, at, error)
    with pytest.raises(OSError):
        folder.commit(written)
    monkeypatch.undo()
    folder.close()
    assert not folder.partial and not folder.committed
    assert snapshot(out) == before
    assert manifest_is_true(out).keys() == {"a.txt", "b.txt", "c.txt", "sub/d.txt"}


@pytest.mark.parametrize("short", ["inodes", "bytes"])
def test_a_commit_its_file_system_has_no_room_for_is_refused_before_any_move(tmp_path, mount, short):
    """The staged files are written; then the file system's last inodes (or blocks) go to
    another process: the commit, which needs a new folder, the stage's aside folder and
    the manifest's temporary, is refused in one line and the folder is the old one."""
    disk = mount(tmp_path / "d", "size=4m", "nr_inodes=400")
    out = _old_folder(disk)
    before = snapshot(out)
    folder = OutputFolder.open(out)
    written = _stage_new(folder)
    (disk / "other").mkdir()
    k = 0
    try:
        while True:  # another process takes what is left
            with open(disk / "other" / str(k), "wb") as f:
                k += 1
                if short == "bytes":
                    while True:
                        f.write(b"\0" * 65536)
    except OSError as exc:
        assert exc.errno == errno.ENOSPC
    if short == "bytes":  # each file took an inode: give back some, none of the blocks
        for n in range(1, min(k, 20)):
            (disk / "other" / str(n)).unlink()
    with pytest.raises(OutputError) as e:
        folder.commit(written)
    assert "too little room left" in str(e.value) and "nothing was changed" in str(e.value)
    folder.close()
    assert snapshot(out) == before
    assert manifest_is_true(out).keys() == {"a.txt", "b.txt", "c.txt", "sub/d.txt"}


def test_a_commit_killed_half_way_leaves_a_folder_the_next_run_owns(tmp_path, monkeypatch):
    """A commit stopped after some moves with no chance to undo them (kill -9): old and new
    files side by side, every one listed in the manifest, and the next run takes it."""
    out = _old_folder(tmp_path)
    folder = OutputFolder.open(out)
    written = _stage_new(folder)
    _failing_rename(monkeypatch, 4, OSError(5, "Input/output error"))  # a.txt aside, a.txt in, b.txt aside
    def killed(*a, **k):  # the process is gone before it can undo anything
        raise OSError(9, "killed")

    monkeypatch.setattr(OutputFolder, "_undo", killed)
    with pytest.raises(OSError):
        folder.commit(written)
    monkeypatch.undo()
    assert (out / "a.txt").read_text() == "new a.txt" and not (out / "b.txt").exists()
    folder._stage = None  # the kill leaves the stage, with b.txt's old file aside in it
    folder.close()
    with OutputFolder.open(out) as again:  # nothing foreign: old and new are both omniwheel's
        again.commit(_stage_new(again))
    assert all((out / rel).read_text() == text for rel, text in NEW.items())
    assert manifest_is_true(out).keys() == set(NEW)


def test_an_interrupt_a_library_swallowed_is_raised_again(tmp_path):
    from omniwheel.pipeline import build
    from omniwheel.wheel import load_spec

    previous = interrupts.install()
    try:
        try:  # what a library that catches BaseException round its imports does
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.5)
        except BaseException:
            pass
        with pytest.raises(Interrupted):
            build(load_spec(overrides=["mesh.tolerance=0.05"]))
    finally:
        interrupts.restore(previous)


def test_a_killed_run_leaves_a_stage_the_next_run_removes(built, tmp_path):
    out = copy_of(built, tmp_path)
    proc = _start(["build", "--set", "wheel.cover=0.7"], out)
    _wait_for(proc, "drawing")  # the picture workers are running
    proc.kill()
    proc.communicate(timeout=10)  # returns: no worker outlives its parent holding the pipes
    assert any(p.name.startswith("stage-") for p in (out / META).iterdir())
    r = run("build", "--quiet", "--out", str(out), *FAST)
    assert r.returncode == 0, r.stderr
    manifest_is_true(out)


@pytest.mark.slow
def test_terminate_then_communicate_returns_with_workers_running(tmp_path):
    proc = _start(["build"], tmp_path / "o")
    _wait_for(proc, "drawing")
    proc.terminate()
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == 128 + signal.SIGTERM
    assert not (tmp_path / "o").exists()


# --- 4. hostile input ---------------------------------------------------------------------

@pytest.mark.parametrize("make, words", [
    (lambda d: "/dev/zero", "not a regular file"),
    (lambda d: str(d), "not a regular file"),
    (lambda d: _file(d, b"# padding\n" * 120_000), "at most 1048576 bytes"),
    (lambda d: _file(d, ("a" + ".a" * 100_000 + " = 1\n").encode()), "at most 8 dotted parts"),
    # a key of digits, and one past an escaped quote, slipped past the scan that took them for a
    # number and a string (the parser then took 197 s and 2.8 GB on 60,000 parts)
    (lambda d: _file(d, (".".join(["1"] * 60_000) + " = 1\n").encode()), "at most 8 dotted parts"),
    (lambda d: _file(d, ('"\\"".' + ".".join(["a"] * 60_000) + " = 1\n").encode()), "at most 8 dotted parts"),
    (lambda d: _file(d, ("x = {" + ".".join(["b"] * 60_000) + " = 1}\n").encode()), "at most 8 dotted parts"),
    (lambda d: _file(d, ("[wheel]\npairs = " + "9" * 5000 + "\n").encode()), "wheel.pairs"),
    (lambda d: _file(d, ("[wheel]\ndiameter = " + "1" * 400 + "\n").encode()), "wheel.diameter"),
    (lambda d: _file(d, b"[wheel]\ndiameter = 1e999\n"), "finite"),
    (lambda d: _file(d, b"x = " + b"[" * 5000 + b"]" * 5000 + b"\n"), "nested too deeply"),
])
def test_hostile_spec_files_are_refused_in_one_line(tmp_path, make, words):
    r = run("build", "--spec", make(tmp_path), "--out", str(tmp_path / "o"), timeout=60)
    one_line_refusal(r, words)
    assert not (tmp_path / "o").exists()


def _file(d: Path, data: bytes) -> str:
    p = d / "spec.toml"
    p.write_bytes(data)
    return str(p)


def test_a_byte_order_mark_is_accepted(tmp_path):
    f = tmp_path / "bom.toml"
    f.write_bytes(b"\xef\xbb\xbf[wheel]\npairs = 7\n")
    r = run("spec", "--spec", str(f))
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("item, words", [
    ("a" + ".a" * 10_000 + "=1", "at most 8 dotted parts"),
    ("wheel.diameter=" + "9" * 5000, "wheel.diameter"),
    ("wheel.pairs=" + "9" * 30, "wheel.pairs"),
    ("wheel.diameter=" + "[" * 3000 + "]" * 3000, "wheel.diameter"),
    ("wheel.pairs\x1b[2J\n=3", "\\x1b[2J"),
    ("wheel.diameter=\x1b[31mred\nspec error: forged", "\\x1b[31m"),
])
def test_hostile_overrides_cannot_break_the_line(item, words):
    r = run("spec", "--set", item, timeout=60)
    line = one_line_refusal(r, words)
    assert "\x1b" not in r.stderr and len(line) < 400


@pytest.mark.parametrize("speed", ["", "fast", "1e999rpm", "nanrpm", "-3rpm", "0rpm", "1e9m/s", "x" * 500])
def test_bad_speeds_name_the_speed_option(tmp_path, speed):
    r = run("check", "--out", str(tmp_path / "r"), f"--speed={speed}")
    line = one_line_refusal(r, "--speed")
    assert len(line) < 300
    assert not (tmp_path / "r").exists()


# --- 5. nothing broken is written; 6. output path errors; 7. check on a broken design ---------

SMALLEST = ["wheel.cover=0.05", "rollers.big.cup_depth=0.05", "rollers.edge_fillet=0.05", "axle.diameter=1",
            "bracket.clearance=0.05", "bracket.engagement=0.05", "bracket.wall=0.05", "bracket.base_length=1",
            "bracket.base_width=1", "hub.plate_thickness=0.05", "hub.bore_diameter=6.001",
            "hub.drive=flat hub.bore_diameter=1 hub.flat_depth=0.05", "hub.bolt_diameter=3.2 hub.bolt_grade=10.9",
            "bracket.thickness=1", "materials.cover_density=0.01", "base.robot_mass=0.1"]


@pytest.mark.parametrize("item", SMALLEST)
@pytest.mark.slow
def test_each_smallest_allowed_value_builds_sound_parts_or_names_its_constraint(item):
    from omniwheel import DesignError
    from omniwheel.checks.integrity import assert_sound_parts
    from omniwheel.pipeline import build
    from omniwheel.wheel import load_spec

    spec = load_spec(overrides=[*item.split(), "mesh.tolerance=0.05", "tolerances.samples=100",
                                "checks.trace_step_deg=0.1"])
    try:
        result = build(spec, simulated=False)
    except DesignError as e:
        assert e.constraint and ("mm" in e.detail or "wall" in e.detail), str(e)
        return
    assert_sound_parts(result.assembly)  # the gate, again: it would have raised inside build
    for p in result.parts:
        assert len(p.mesh.faces) > 0 and p.mesh.is_watertight and p.mesh.volume > 0, p.name


def test_the_file_gate_refuses_empty_meshes_and_non_numbers():
    from omniwheel import DesignError
    from omniwheel.checks.integrity import assert_sound_file

    with pytest.raises(DesignError, match="0 triangles"):
        assert_sound_file("parts/x.stl", b"\0" * 84)
    with pytest.raises(DesignError, match="line 2"):
        assert_sound_file("sim/base.xml", b"<a>\n<b mass='nan'/>\n")
    with pytest.raises(DesignError, match="-Infinity"):
        assert_sound_file("assembly.json", b'{"x": -Infinity, "y": -inf}')
    assert_sound_file("sim/README.md", b"information about infinite and nano things: 1e-9")


def test_the_gate_finds_the_first_non_number_the_whole_pattern_finds():
    """The gate tries its pattern only where the letters are: on random text of signs,
    letters and separators it finds what a scan of every byte finds, first match first."""
    from omniwheel.checks.integrity import _NOT_A_NUMBER, _first_not_a_number

    rng = np.random.default_rng(7)
    words = [b"nan", b"NaN", b"inf", b"-inf", b"+Infinity", b"infinity", b"info", b"nano", b"_nan", b"inf_",
             b"x", b"1.5", b" ", b"\n", b"-", b"+", b"i", b"n", b"a", b"f", b"_", b"e3"]
    for _ in range(3000):
        text = b"".join(words[k] for k in rng.integers(0, len(words), rng.integers(0, 12)))
        full, fast = _NOT_A_NUMBER.search(text), _first_not_a_number(text)
        assert (full and full.span()) == (fast and fast.span()), text


@pytest.mark.parametrize("make, words", [
    (lambda d: _touch(d / "file") + "/sub", "a part of it is a file"),
    (lambda d: _touch(d / "file"), "exists and is not a folder"),
    (lambda d: str(d / ("n" * 300)), "too long"),
    (lambda d: _loop(d) + "/x", "loop of symbolic links"),
])
def test_output_path_errors_are_one_line_before_any_work(tmp_path, make, words):
    out = make(tmp_path)
    before = snapshot(tmp_path)
    r = run("build", "--out", out, *FAST)  # not quiet: any progress line would show work began
    one_line_refusal(r, words)
    assert snapshot(tmp_path) == before


@pytest.mark.slow
def test_a_read_only_file_system_is_refused_before_any_work(tmp_path, mount):
    ro = mount(tmp_path / "ro", "ro")
    one_line_refusal(run("build", "--out", str(ro / "out"), *FAST), "read-only")
    one_line_refusal(run("build", "--out", str(ro), *FAST), "read-only")


def _touch(p: Path) -> str:
    p.write_text("x")
    return str(p)


def _loop(d: Path) -> str:
    (d / "a").symlink_to(d / "b")
    (d / "b").symlink_to(d / "a")
    return str(d / "a")


@pytest.mark.slow
def test_check_on_interpenetrating_rollers_reports_and_exits_1(tmp_path):
    out = tmp_path / "r"
    r = run("check", "--quiet", "--out", str(out), *FAST, "--set", "rollers.big.cup_depth=0")
    assert r.returncode == 1, r.stderr
    assert "check failed: interference" in r.stderr
    doc = json.loads((out / "report.json").read_text())
    failing = {c["name"]: c for c in doc["checks"] if not c["passed"]}
    assert failing["interference"]["value"] == 14  # every junction of 7 pairs
    assert "roller_00 / roller_01" in failing["interference"]["note"]
    assert "structure" in failing
    assert "interference" in (out / "report.html").read_text()
    manifest_is_true(out)


def test_usage_errors_are_one_line():
    for args in (["build", "--bogus"], ["check", "--speed"], ["nonsense"], ["export"]):
        one_line_refusal(run(*args), "--help")


@pytest.mark.slow
def test_quiet_prints_nothing_on_a_good_build(tmp_path):
    r = run("build", "--quiet", "--out", str(tmp_path / "o"), *FAST)
    assert r.returncode == 0 and r.stdout == "" and r.stderr == ""


# --- inside .omniwheel/: what is omniwheel's is told by what it holds, not by its name alone ----------------

def _own_folder(tmp_path: Path) -> Path:
    """A folder omniwheel wrote (one file, its manifest), made without a build."""
    out = tmp_path / "o"
    with OutputFolder.open(out) as folder:
        (folder.stage() / "one.txt").write_text("one")
        folder.commit({"one.txt": Entry.of(b"one")})
    return out


def _refused_in_time(out: Path, words: str) -> None:
    """Opening the folder, in a process of its own so that a hang is a failure, is refused naming `words`."""
    code = f"from omniwheel.core.outdir import OutputFolder\nOutputFolder.open({str(out)!r}).close()"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=30)
    assert r.returncode != 0 and words in r.stderr, r.stderr[-500:]


def test_a_users_lock_file_is_the_users(tmp_path):
    out = _own_folder(tmp_path)
    (out / META / "lock").write_text("my notes on the lock\n")
    with pytest.raises(OutputError, match="lock"):
        OutputFolder.open(out)
    assert (out / META / "lock").read_text() == "my notes on the lock\n"  # neither truncated nor removed


def test_a_hard_linked_lock_never_writes_through_to_the_file_it_names(tmp_path):
    out = _own_folder(tmp_path)
    outside = tmp_path / "precious.txt"
    outside.write_text("")  # empty, as a lock may be: the link alone makes it not omniwheel's
    os.link(outside, out / META / "lock")
    with pytest.raises(OutputError, match="lock"):
        OutputFolder.open(out)
    assert outside.read_text() == "" and (out / META / "lock").exists()


def test_a_hard_linked_manifest_tmp_is_unlinked_not_written_through(tmp_path):
    out = _own_folder(tmp_path)
    outside = tmp_path / "precious.json"
    outside.write_text("keep me")
    os.link(outside, out / META / "manifest.json.tmp")
    with OutputFolder.open(out) as folder:
        (folder.stage() / "two.txt").write_text("two")
        folder.commit({"two.txt": Entry.of(b"two")})
    assert outside.read_text() == "keep me"
    assert manifest_is_true(out).keys() == {"two.txt"}


@pytest.mark.parametrize("name", ["lock", "manifest.json"])
def test_a_fifo_in_omniwheels_folder_is_refused_at_once(tmp_path, name):
    out = _own_folder(tmp_path)
    (out / META / name).unlink(missing_ok=True)
    os.mkfifo(out / META / name)
    _refused_in_time(out, name)
    assert stat.S_ISFIFO(os.lstat(out / META / name).st_mode)


def test_a_users_stage_folder_is_kept_and_named(tmp_path):
    out = _own_folder(tmp_path)
    mine = out / META / "stage-mine"
    mine.mkdir()
    (mine / "draft.txt").write_text("draft")
    with pytest.raises(OutputError, match="stage-mine"):
        OutputFolder.open(out)
    assert (mine / "draft.txt").read_text() == "draft"


def _manifest(files: dict, **extra) -> bytes:
    doc = {"program": "omniwheel", "format": 2, "files": {k: vars(v) for k, v in files.items()}, **extra}
    return json.dumps(doc).encode()


def test_a_forged_manifest_cannot_make_a_run_delete_a_users_file(tmp_path):
    """A manifest listing a user's file with its true hash, not signed with this account's key
    (by hand, or by an older omniwheel), is not omniwheel's: the folder is refused, the file kept."""
    from omniwheel.core.outdir import Manifest

    out = tmp_path / "o"
    (out / META).mkdir(parents=True)
    (out / "notes.md").write_text("mine")
    listed = {"notes.md": Entry.of(b"mine")}
    for forged in (_manifest(listed), _manifest(listed, mac="0" * 64),
                   json.dumps({"program": "omniwheel", "format": 1, "files": {"notes.md": vars(listed["notes.md"])}})
                   .encode()):
        (out / META / "manifest.json").write_bytes(forged)
        with pytest.raises(OutputError, match="manifest.json"):
            OutputFolder.open(out)
        assert (out / "notes.md").read_text() == "mine"
    # the same entries signed with the account's key are omniwheel's own: the key alone decides
    (out / META / "manifest.json").write_bytes(Manifest(files=listed).to_json())
    with OutputFolder.open(out) as folder:
        (folder.stage() / "two.txt").write_text("two")
        folder.commit({"two.txt": Entry.of(b"two")})
    assert not (out / "notes.md").exists() and manifest_is_true(out).keys() == {"two.txt"}


def test_a_commit_drops_files_whose_folder_a_user_removed(tmp_path):
    out = _old_folder(tmp_path)
    shutil.rmtree(out / "sub")  # the user removed a folder of omniwheel's files
    with OutputFolder.open(out) as folder:
        folder.commit(_stage_new(folder))
    assert manifest_is_true(out).keys() == set(NEW)


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs /proc/self/fd (Linux)")
def test_a_folder_moved_or_swapped_for_a_link_mid_run_is_still_the_one_written(tmp_path):
    """The staged files are written through the staging folder's descriptor: moving the output
    folder away and putting a link to another folder in its place, while a run makes its files,
    writes nothing into that other folder and no stray stage at the old path."""
    out, moved, victims = tmp_path / "o", tmp_path / "moved", tmp_path / "victims"
    victims.mkdir()
    (victims / "theirs.txt").write_text("theirs")
    before = snapshot(victims)
    folder = OutputFolder.open(out)
    (folder.stage() / "one.txt").write_text("one")
    out.rename(moved)
    out.symlink_to(victims, target_is_directory=True)
    (folder.stage() / "sub").mkdir()
    (folder.stage() / "sub" / "two.txt").write_text("two")
    folder.commit({"one.txt": Entry.of(b"one"), "sub/two.txt": Entry.of(b"two")})
    folder.close()
    assert snapshot(victims) == before
    assert (moved / "sub" / "two.txt").read_text() == "two"
    assert manifest_is_true(moved).keys() == {"one.txt", "sub/two.txt"}
