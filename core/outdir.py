"""Output folders: the program deletes or replaces only what it wrote itself.

Every folder the program writes holds `.omniwheel/manifest.json`, the size and
SHA-256 of each file it wrote there.  A run may use a folder that does not
exist, is empty, or holds nothing but files its manifest lists, unchanged;
anything else (a user's file, a file changed since, a symbolic link, another
file system mounted inside) makes it refuse before any work, touching nothing.

A run holds an advisory lock on the folder from before its build until its
files are in place, so two runs never write one folder at once.  Files are
made in a staging folder inside `.omniwheel/` and moved into place by rename,
with interrupts held, after a manifest that lists both the old and the new
files: an interrupted or killed run leaves the folder as it was or complete,
and a staging folder that a killed run left is removed by the next run.  Every
deletion goes through file descriptors opened without following symbolic
links and is confined to the folder's own file system.
"""

from __future__ import annotations

import dataclasses
import errno
import fcntl
import hashlib
import hmac
import json
import os
import re
import stat
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from omniwheel.core.errors import OutputError, printable
from omniwheel.core.interrupts import deferred

META = ".omniwheel"
MANIFEST = "manifest.json"
LOCK = "lock"
STAGE = "stage-"
ASIDE = ".old"  # in a stage: the files a commit replaces or drops, until it is done
OWN_STAGE = re.compile(r"stage-\d+-[0-9a-f]{8}")  # the names stage() gives; a user's stage-* is the user's
OWN_LOCK = re.compile(rb"(\d{1,20}\n)?")  # what a lock file holds: the pid of the run that took it, or nothing
FORMAT = 2  # 2: signed with this account's key (1, unsigned, is an older omniwheel's)
KEY_FILE = "manifest-key"
UNSIGNED = "not signed by omniwheel on this account"
MAX_MANIFEST_BYTES = 16 << 20
SHOWN_ENTRIES = 4

Scope = Callable[[str], bool]  # which of a folder's files a command writes (relative POSIX paths)


def everything(_rel: str) -> bool:
    return True


@dataclass(frozen=True)
class Entry:
    size: int
    sha256: str
    # the digest of the spec the file was made from ("" where none was stated): what made the file,
    # not what it holds, so two entries of the same bytes are equal whatever their specs
    spec: str = field(default="", compare=False)

    @classmethod
    def of(cls, data: bytes) -> Entry:
        return cls(len(data), hashlib.sha256(data).hexdigest())

    def to_dict(self) -> dict:
        return {"size": self.size, "sha256": self.sha256, **({"spec": self.spec} if self.spec else {})}


@dataclass
class Manifest:
    files: dict[str, Entry] = field(default_factory=dict)
    pending: dict[str, Entry] = field(default_factory=dict)  # a commit under way: these may be present too

    def owns(self, rel: str) -> tuple[Entry, ...]:
        return tuple(e for e in (self.files.get(rel), self.pending.get(rel)) if e is not None)

    def folders(self) -> set[str]:
        out = set()
        for rel in (*self.files, *self.pending):
            parts = rel.split("/")[:-1]
            out.update("/".join(parts[: i + 1]) for i in range(len(parts)))
        return out

    def to_json(self) -> bytes:
        doc = {"program": "omniwheel", "format": FORMAT,
               "note": "the files omniwheel wrote in this folder; it replaces or deletes nothing else",
               "files": {k: v.to_dict() for k, v in sorted(self.files.items())}}
        if self.pending:
            doc["pending"] = {k: v.to_dict() for k, v in sorted(self.pending.items())}
        doc["mac"] = _mac(doc)
        return (json.dumps(doc, indent=1) + "\n").encode()

    @classmethod
    def from_json(cls, data: bytes) -> Manifest | None:
        """The manifest, or None when it is not one this program wrote on this account: its
        entries are signed with the account's key (`manifest_key`), so that a manifest made by
        hand, or copied with the true hashes of someone's files, never makes a run delete them."""
        try:
            doc = json.loads(data)
            if doc.get("program") != "omniwheel" or doc.get("format") != FORMAT:
                return None
            mac = doc.pop("mac", None)
            if not isinstance(mac, str) or not hmac.compare_digest(mac, _mac(doc)):
                return None
            tables = [{_checked_rel(k): Entry(int(v["size"]), str(v["sha256"]), str(v.get("spec", "")))
                       for k, v in doc.get(t, {}).items()}
                      for t in ("files", "pending")]
        except (ValueError, TypeError, KeyError, AttributeError):
            return None
        return cls(*tables)


def _mac(doc: dict) -> str:
    text = json.dumps({k: doc[k] for k in ("format", "files", "pending") if k in doc}, sort_keys=True)
    return hmac.new(manifest_key(), text.encode(), hashlib.sha256).hexdigest()


_KEY: list[bytes] = []


def manifest_key() -> bytes:
    """This account's key for the manifests, made once and kept with its data
    (`$XDG_DATA_HOME/omniwheel/manifest-key`, else `~/.local/share/...`; not in the
    cache, which `omniwheel cache clear` empties)."""
    if _KEY:
        return _KEY[0]
    base = Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share") / "omniwheel"
    path = base / KEY_FILE
    try:
        key = path.read_bytes()
    except FileNotFoundError:
        try:
            base.mkdir(parents=True, exist_ok=True)
            tmp = base / f".{KEY_FILE}.{os.getpid()}-{os.urandom(4).hex()}"
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o600)
            try:
                os.write(fd, os.urandom(32))
                os.fsync(fd)
            finally:
                os.close(fd)
            try:
                os.link(tmp, path)  # the first run to get here makes the key; the others read it
            except FileExistsError:
                pass
            finally:
                os.unlink(tmp)
            key = path.read_bytes()
        except OSError as exc:
            raise OutputError(str(path), f"omniwheel keeps its key for output folders here and cannot: "
                              f"{_why(exc)} (set XDG_DATA_HOME to a folder it may write)") from None
    except OSError as exc:
        raise OutputError(str(path), f"omniwheel's key for output folders cannot be read: {_why(exc)}") from None
    if len(key) != 32:
        raise OutputError(str(path), "is not omniwheel's key for output folders (32 bytes); move it away")
    _KEY.append(key)
    return key


def _checked_rel(rel: str) -> str:
    p = PurePosixPath(rel)
    if (not rel or p.is_absolute() or any(part in ("", ".", "..") for part in rel.split("/"))
            or p.parts[0] == META or "\0" in rel):
        raise ValueError(rel)
    return rel


class OutputFolder:
    """An output folder held for one run: checked, locked, staged, committed, released.

    Use as a context manager around the build and the writing:

        with OutputFolder.open("out") as folder:
            stage = folder.stage()
            ... write files under stage ...
            folder.commit(written)
    """

    def __init__(self, given: str, target: Path, scope: Scope, created: list[Path]):
        self.given = given  # as the user wrote it, for messages
        self.path = target  # the real path of the folder
        self.scope = scope
        self._created = created  # folders this run made, outermost first
        self._fd = -1
        self._meta_fd = -1
        self._lock_fd = -1
        self._made_meta = False
        self._stage: str | None = None
        self._stage_fd = -1  # the staging folder, held open: its files are written through it
        self.committed = False
        self.partial = False  # a commit that failed half-way: old and new files side by side
        self.manifest = Manifest()
        self.spec = ""  # the digest of the spec this run's files are made from (made_from)
        self.stale: tuple[str, ...] = ()  # other commands' files of another spec, this commit drops

    # --- opening -----------------------------------------------------------

    @classmethod
    def open(cls, given: str | os.PathLike, scope: Scope = everything) -> OutputFolder:
        """Check, create if missing, and lock the folder; refuse with an `OutputError` before any work."""
        text = os.fspath(given)
        if isinstance(text, bytes):
            text = os.fsdecode(text)
        if not text.strip():
            raise OutputError(text, "must name a folder (it is empty)")
        if "\0" in text:
            raise OutputError(text, "holds a NUL character")
        try:
            target = Path(os.path.realpath(text))
        except (OSError, ValueError) as exc:
            raise OutputError(text, _why(exc)) from None
        for _ in range(RACE_TRIES):
            try:
                created = _make_folders(text, target)
            except _Vanished:
                time.sleep(0.005)
                continue
            folder = cls(text, target, scope, created)
            try:
                folder._open()
                return folder
            except _Vanished:  # another run made or removed a folder on the way: look again
                folder._release(remove_created=True)
            except BaseException:
                folder._release(remove_created=True)
                raise
            time.sleep(0.005)
        raise OutputError(text, "is made and removed again by other runs as this one opens it; try again")

    def _open(self) -> None:
        try:
            self._fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
        except FileNotFoundError:
            raise _Vanished from None
        except OSError as exc:
            raise OutputError(self.given, _why(exc)) from None
        self._dev = os.fstat(self._fd).st_dev
        try:
            self._refuse_busy()
            self._refuse_foreign(self._read_manifest())  # before the folder is touched at all
            try:
                os.mkdir(META, 0o755, dir_fd=self._fd)
                self._made_meta = True
            except FileExistsError:
                pass
            self._meta_fd = _open_dir(self._fd, META, self._dev)
            self._lock()
            # under the lock: what another run may have changed meanwhile
            self.manifest = self._read_manifest()
            self._refuse_foreign(self.manifest)
            self._remove_stale_stages()
        except FileNotFoundError:  # the folder or its META removed by a run that gave up on it
            raise _Vanished from None
        except OSError as exc:
            raise OutputError(self.given, _why(exc)) from None

    def _refuse_busy(self) -> None:
        """Refuse a folder another run holds, without creating anything in it."""
        try:
            meta = _open_dir(self._fd, META, self._dev)
        except OSError:
            return
        try:  # a FIFO put there opens at once, not blocking; the scan then names it
            fd = os.open(LOCK, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=meta)
        except OSError:
            return
        finally:
            os.close(meta)
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                return
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            self._busy(fd)
        finally:
            os.close(fd)

    def _busy(self, fd: int) -> None:
        holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
        raise OutputError(self.given, f"another omniwheel run{f' (pid {holder})' if holder.isdigit() else ''}"
                          " is writing this folder; wait for it to end or choose another folder")

    def _lock(self) -> None:
        for _ in range(8):
            fd = os.open(LOCK, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, 0o644,
                         dir_fd=self._meta_fd)
            if not _own_file(fd, OWN_LOCK):  # put there since the scan: a user's file, or a link to one
                os.close(fd)
                raise OutputError(self.given, f"{META}/{LOCK} is not omniwheel's lock; nothing was changed. "
                                  "Move it away, or give another folder")
            if not _flock(fd):
                try:
                    self._busy(fd)
                finally:
                    os.close(fd)
            try:  # the lock file may have been removed by the run that held it: lock the one in place
                same = os.fstat(fd).st_ino == os.stat(LOCK, dir_fd=self._meta_fd, follow_symlinks=False).st_ino
            except FileNotFoundError:
                same = False
            if same:
                self._lock_fd = fd  # held from here: a failure below (a full disk) still removes it
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
                return
            os.close(fd)
        raise OutputError(self.given, "its lock keeps changing hands; try again")

    # --- what is whose --------------------------------------------------------

    def _read_manifest(self) -> Manifest:
        try:
            meta = _open_dir(self._fd, META, self._dev)
        except OSError:  # none, or not ours to read: the scan names what is there
            return Manifest()
        try:
            fd = os.open(MANIFEST, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=meta)
        except OSError:
            return Manifest()
        finally:
            os.close(meta)
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                return Manifest()
            data = os.read(fd, MAX_MANIFEST_BYTES + 1)
        finally:
            os.close(fd)
        return Manifest.from_json(data) or Manifest()

    def foreign(self, manifest: Manifest) -> list[str]:
        """Every entry of the folder that this program did not write, as a user would name it."""
        found: list[str] = []
        _scan(self._fd, "", manifest, manifest.folders(), self._dev, found)
        return found

    def _refuse_foreign(self, manifest: Manifest) -> None:
        found = self.foreign(manifest)
        if not found:
            return
        shown = ", ".join(found[:SHOWN_ENTRIES])
        more = f" and {len(found) - SHOWN_ENTRIES} more" if len(found) > SHOWN_ENTRIES else ""
        hint = ""
        if any(f.endswith(f"({UNSIGNED})") for f in found):
            hint = (" (written by an omniwheel before manifests were signed, on another account, or by hand: "
                    "move or delete that folder yourself)")
        elif not manifest.files and not manifest.pending and ({"layout.json", "report.json"} & set(found)):
            hint = " (an older omniwheel wrote no manifest: move or delete that folder yourself)"
        raise OutputError(self.given, f"holds what omniwheel did not write: {shown}{more}{hint}; "
                          "nothing was changed. Give a new or empty folder, or one omniwheel wrote")

    def _remove_stale_stages(self) -> None:
        for entry in os.scandir(self._meta_fd):
            if OWN_STAGE.fullmatch(entry.name) and entry.is_dir(follow_symlinks=False) and entry.name != self._stage:
                _remove_tree(self._meta_fd, entry.name, self._dev)

    def made_from(self, spec: str, replaces_stale: bool = False) -> None:
        """This run's files are made from the spec of this digest, and are marked with it.
        Another command's files made from another spec would sit beside them as if they
        belonged together (a report of one wheel beside the parts of another): a run that
        `replaces_stale` (a build, which makes the wheel the others describe) drops them in
        its commit, like its own old files; any other run is refused before any work."""
        other = sorted(rel for rel, e in self.manifest.files.items()
                       if e.spec and e.spec != spec and not self.scope(rel))
        if other and not replaces_stale:
            shown = ", ".join(printable(r, 40) for r in other[:SHOWN_ENTRIES])
            more = f" and {len(other) - SHOWN_ENTRIES} more" if len(other) > SHOWN_ENTRIES else ""
            raise OutputError(self.given, f"holds files made from another spec ({shown}{more}), which this run's "
                              "would sit beside as if from one; nothing was changed. Give the spec they were "
                              "made from, build the wheel again with this one first, or give another folder")
        self.spec, self.stale = spec, tuple(other)

    # --- staging and commit ----------------------------------------------------

    def stage(self) -> Path:
        """A fresh staging folder inside the output folder (same file system), for the new files."""
        if self._stage is None:
            name = f"{STAGE}{os.getpid()}-{os.urandom(4).hex()}"
            os.mkdir(name, 0o755, dir_fd=self._meta_fd)
            self._stage = name
            self._stage_fd = _open_dir(self._meta_fd, name, self._dev)
        if os.path.isdir(f"/proc/self/fd/{self._stage_fd}"):
            # the folder itself, by its descriptor (the forked workers share it): a folder that is
            # moved, or swapped for a link to another, while the run makes its files, is still this one
            return Path(f"/proc/self/fd/{self._stage_fd}")
        return self.path / META / self._stage

    def commit(self, written: dict[str, Entry]) -> None:
        """Put the staged files in place and drop this command's files that the
        new run did not write again; the manifest stays true at every step, and a
        step that fails (a full disk, no inodes left, a file that may not be
        replaced) puts back everything done so far, so that the folder is the old
        one whole or the new one whole.

        Every old file the commit replaces or drops is first renamed aside into
        the stage (renames need no space), then the new file renamed in; undoing
        is the same renames the other way.  The only folders made are the new
        files' parents, before anything is moved."""
        if self._stage is None:
            raise RuntimeError("nothing staged")
        for rel in written:
            _checked_rel(rel)
            if not self.scope(rel):
                raise RuntimeError(f"{rel} is outside this command's files")
        written = {rel: dataclasses.replace(e, spec=self.spec) for rel, e in written.items()}
        with deferred():
            # whatever appeared while the build ran is the user's, and stops the commit
            self.manifest = self._read_manifest()
            self._refuse_foreign(self.manifest)
            old = self.manifest
            dropped = [rel for rel in old.files if self.scope(rel) and rel not in written
                       or rel in self.stale]
            self._refuse_short_of_room(old, written)
            self._write_manifest(Manifest(files=dict(old.files), pending=dict(written)))
            self.partial = True  # until the moves are done or undone: the manifest lists old and new
            stage_fd = _open_dir(self._meta_fd, self._stage, self._dev)
            made: list[str] = []  # the folders this commit made for new files, to remove if it is undone
            done: list[tuple[str, str | None]] = []  # (rel, the old file's name aside, or None)
            try:
                os.mkdir(ASIDE, 0o700, dir_fd=stage_fd)
                aside_fd = _open_dir(stage_fd, ASIDE, self._dev)
                try:
                    for rel in sorted(written):
                        os.close(_open_parent(self._fd, rel, self._dev, made))
                    for n, rel in enumerate([*sorted(written), *dropped]):
                        try:
                            parent = _open_parent(self._fd, rel, self._dev)
                        except FileNotFoundError:  # a dropped file whose folder is gone: nothing to drop
                            if rel in written:
                                raise
                            continue
                        name = rel.rsplit("/", 1)[-1]
                        try:
                            kept = None
                            if _is_file(parent, name):
                                kept = str(n)
                                os.rename(name, kept, src_dir_fd=parent, dst_dir_fd=aside_fd)
                            done.append((rel, kept))
                            if rel in written:
                                src = _open_parent(stage_fd, rel, self._dev)
                                try:
                                    os.rename(name, name, src_dir_fd=src, dst_dir_fd=parent)
                                finally:
                                    os.close(src)
                        finally:
                            os.close(parent)
                except BaseException:
                    self._undo(done, written, stage_fd, aside_fd, made)
                    self._write_manifest(old)
                    self.manifest, self.partial = old, False
                    raise
                finally:
                    os.close(aside_fd)
            finally:
                os.close(stage_fd)
            files = {k: v for k, v in old.files.items() if not self.scope(k) and k not in self.stale}
            files.update(written)
            self._write_manifest(Manifest(files=files))
            self.manifest = Manifest(files=files)
            self.committed, self.partial = True, False  # complete from here on; what follows tidies up
            for rel in sorted(dropped, key=lambda r: -r.count("/")):
                _remove_empty_parents(self._fd, rel, self.manifest.folders())
            _remove_tree(self._meta_fd, self._stage, self._dev)
            self._stage = None
            self._close_stage()

    def _undo(self, done: list, written: dict, stage_fd: int, aside_fd: int, made: list[str]) -> None:
        """Every move of a commit, the other way: the new files back into the stage, the old ones
        back into place, the folders it made removed."""
        for rel, kept in reversed(done):
            parent = _open_parent(self._fd, rel, self._dev)
            name = rel.rsplit("/", 1)[-1]
            try:
                if rel in written and _is_file(parent, name):
                    src = _open_parent(stage_fd, rel, self._dev)
                    try:
                        os.rename(name, name, src_dir_fd=parent, dst_dir_fd=src)
                    finally:
                        os.close(src)
                if kept is not None:
                    os.rename(kept, name, src_dir_fd=aside_fd, dst_dir_fd=parent)
            finally:
                os.close(parent)
        for folder in reversed(made):
            _ignore(os.rmdir, folder, dir_fd=self._fd)

    def _close_stage(self) -> None:
        if self._stage_fd >= 0:
            os.close(self._stage_fd)
            self._stage_fd = -1

    def _refuse_short_of_room(self, old: Manifest, written: dict[str, Entry]) -> None:
        """Refuse, before anything is moved, a commit its file system has no room for: the
        moves need none, but the folders made for new files, the stage's folder for the old
        ones and the manifest written twice over need blocks and inodes (a commit that ran
        out half-way would be undone; this one never starts)."""
        folders = {rel.rsplit("/", 1)[0] for rel in written if "/" in rel}
        missing = {f for f in folders if not _exists_below(self._fd, f)}
        parents = {"/".join(f.split("/")[: i + 1]) for f in missing for i in range(f.count("/") + 1)}
        new = {f for f in parents if not _exists_below(self._fd, f)}
        manifest = len(Manifest(files=dict(old.files), pending=dict(written)).to_json())
        need_bytes = 2 * manifest + COMMIT_SLACK_BYTES * (len(new) + 2)
        need_inodes = len(new) + 2  # the new folders, the aside folder and the manifest's temporary
        room = os.fstatvfs(self._fd)
        free_bytes, free_inodes = room.f_bavail * room.f_frsize, room.f_favail
        if free_bytes < need_bytes or (room.f_files and free_inodes < need_inodes):  # f_files 0: none counted
            raise OutputError(self.given, f"its file system has too little room left to put the new files in place "
                              f"({free_bytes:,} bytes and {free_inodes:,} inodes free, {need_bytes:,} and "
                              f"{need_inodes} needed); nothing was changed")

    def _write_manifest(self, manifest: Manifest) -> None:
        tmp = f"{MANIFEST}.tmp"
        _ignore(os.unlink, tmp, dir_fd=self._meta_fd)  # a killed run's, checked ours by the scan: never written through
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644,
                     dir_fd=self._meta_fd)
        try:
            data = manifest.to_json()
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, MANIFEST, src_dir_fd=self._meta_fd, dst_dir_fd=self._meta_fd)

    # --- release -----------------------------------------------------------------

    def __enter__(self) -> OutputFolder:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Remove the staging folder and the lock; a run that wrote nothing leaves
        the folder as it found it (a folder it made itself is removed again)."""
        with deferred(raise_after=False):
            self._release(remove_created=not self.committed)

    def _release(self, remove_created: bool) -> None:
        if self._meta_fd >= 0:
            if self._stage is not None:
                _ignore(_remove_tree, self._meta_fd, self._stage, self._dev)
                self._stage = None
            self._close_stage()
            if self._lock_fd >= 0:
                _ignore(os.unlink, LOCK, dir_fd=self._meta_fd)  # while still holding it
            if self._made_meta and not self.committed:
                _ignore(os.unlink, f"{MANIFEST}.tmp", dir_fd=self._meta_fd)
            os.close(self._meta_fd)
            self._meta_fd = -1
            if self._made_meta and not self.committed:
                _ignore(os.rmdir, META, dir_fd=self._fd)
        if self._lock_fd >= 0:
            os.close(self._lock_fd)
            self._lock_fd = -1
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1
        if remove_created:
            for p in reversed(self._created):
                _ignore(os.rmdir, p)  # only ever empty: rmdir refuses anything else
            self._created = []


# --- helpers: all by descriptor, never following a link, never leaving the file system

def _why(exc: OSError | ValueError) -> str:
    if isinstance(exc, OSError):
        reasons = {errno.EROFS: "is on a read-only file system", errno.EACCES: "may not be written (permission denied)",
                   errno.EPERM: "may not be written (operation not permitted)", errno.ENAMETOOLONG: "the name is too long",
                   errno.ELOOP: "runs into a loop of symbolic links", errno.ENOTDIR: "a part of it is a file, not a folder",
                   errno.ENOSPC: "its file system is full", errno.EDQUOT: "its disk quota is used up"}
        return reasons.get(exc.errno, exc.strerror or str(exc))
    return str(exc)


COMMIT_SLACK_BYTES = 4096  # a block for each folder a commit makes, and for the manifest's growth
RACE_TRIES = 50  # how often open() looks again at a folder other runs make and remove meanwhile


class _Vanished(Exception):
    """A folder on the way is missing: another run made it after this one looked, or
    removed it (one it had made and gave up on) after."""


def _make_folders(text: str, target: Path) -> list[Path]:
    """Create the missing folders up to target; name the first problem on the way."""
    missing: list[Path] = []
    p = target
    while True:
        try:
            st = os.stat(p)
        except FileNotFoundError:
            missing.append(p)
            if p.parent == p:
                raise OutputError(text, "has no existing folder above it") from None
            p = p.parent
            continue
        except OSError as exc:
            raise OutputError(text, _why(exc)) from None
        if not stat.S_ISDIR(st.st_mode):
            what = "exists and is not a folder" if p == target else f"{printable(str(p), 40)!s} is a file, not a folder"
            raise OutputError(text, what)
        break
    created: list[Path] = []
    try:
        for q in reversed(missing):
            os.mkdir(q, 0o777)
            created.append(q)
    except FileExistsError:
        pass  # made meanwhile by another run: the checks that follow decide, or open() looks again
    except OSError as exc:
        for q in reversed(created):
            _ignore(os.rmdir, q)
        if isinstance(exc, FileNotFoundError):  # a folder above removed meanwhile by another run
            raise _Vanished from None
        raise OutputError(text, _why(exc)) from None
    return created


def _flock(fd: int, tries: int = 10) -> bool:
    """The exclusive lock, allowing a moment for another run that only looks at it."""
    for i in range(tries):
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return True
        except BlockingIOError:
            if i + 1 < tries:
                time.sleep(0.02)
    return False


def _open_dir(parent_fd: int, name: str, dev: int) -> int:
    fd = os.open(name, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC, dir_fd=parent_fd)
    if os.fstat(fd).st_dev != dev:
        os.close(fd)
        raise OSError(errno.EXDEV, "another file system", name)
    return fd


def _open_parent(root_fd: int, rel: str, dev: int, made: list[str] | None = None) -> int:
    """A descriptor of rel's folder, walking down from root_fd one real folder at a time; with
    `made`, the missing folders are made on the way, and each one made is added to it."""
    fd = os.dup(root_fd)
    parts = rel.split("/")[:-1]
    for i, part in enumerate(parts):
        if made is not None:
            try:
                os.mkdir(part, 0o755, dir_fd=fd)
                made.append("/".join(parts[: i + 1]))
            except FileExistsError:
                pass
        try:
            child = _open_dir(fd, part, dev)
        finally:
            os.close(fd)
        fd = child
    return fd


def _exists_below(root_fd: int, rel: str) -> bool:
    try:
        os.stat(rel, dir_fd=root_fd, follow_symlinks=False)
        return True
    except FileNotFoundError:
        return False


def _is_file(parent: int, name: str) -> bool:
    try:
        return stat.S_ISREG(os.stat(name, dir_fd=parent, follow_symlinks=False).st_mode)
    except FileNotFoundError:
        return False


def _remove_empty_parents(root_fd: int, rel: str, keep: set[str]) -> None:
    parts = rel.split("/")[:-1]
    while parts:
        folder = "/".join(parts)
        if folder in keep:
            return
        try:
            os.rmdir(folder, dir_fd=root_fd)
        except OSError:
            return
        parts.pop()


def _remove_tree(parent_fd: int, name: str, dev: int) -> None:
    """Remove a folder this program made (a staging folder), links removed but never followed."""
    try:
        fd = _open_dir(parent_fd, name, dev)
    except FileNotFoundError:
        return
    try:
        for entry in list(os.scandir(fd)):
            if entry.is_dir(follow_symlinks=False):
                _remove_tree(fd, entry.name, dev)
            else:
                os.unlink(entry.name, dir_fd=fd)
    finally:
        os.close(fd)
    os.rmdir(name, dir_fd=parent_fd)


def _scan(fd: int, prefix: str, manifest: Manifest, folders: set[str], dev: int, found: list[str]) -> None:
    for entry in sorted(os.scandir(fd), key=lambda e: e.name):
        rel = prefix + entry.name
        shown = printable(rel, 40)
        try:
            st = entry.stat(follow_symlinks=False)
        except FileNotFoundError:
            continue
        if not prefix and entry.name == META:
            if stat.S_ISDIR(st.st_mode) and st.st_dev == dev:
                _scan_meta(fd, found, dev)
            else:
                found.append(f"{shown} (not omniwheel's own folder)")
        elif stat.S_ISLNK(st.st_mode):
            found.append(f"{shown} (a symbolic link)")
        elif stat.S_ISDIR(st.st_mode):
            if st.st_dev != dev:
                found.append(f"{shown}/ (another file system)")
            elif rel in folders:
                sub = _open_dir(fd, entry.name, dev)
                try:
                    _scan(sub, rel + "/", manifest, folders, dev, found)
                finally:
                    os.close(sub)
            else:
                found.append(shown + "/")
        elif stat.S_ISREG(st.st_mode):
            owned = manifest.owns(rel)
            if not owned:
                found.append(shown)
            elif not any(e.size == st.st_size for e in owned) or _sha256(fd, entry.name, st) not in {e.sha256 for e in owned}:
                found.append(f"{shown} (changed since omniwheel wrote it)")
        else:
            found.append(f"{shown} (not a regular file)")


def _scan_meta(fd: int, found: list[str], dev: int) -> None:
    """What in `.omniwheel/` is not omniwheel's: a file there is ours only if it is a regular
    file with no other name (a hard link would make a write there a write elsewhere) and holds
    what omniwheel writes there; a staging folder only by the name stage() gives."""
    meta = _open_dir(fd, META, dev)
    try:
        for entry in os.scandir(meta):
            shown = printable(f"{META}/{entry.name}", 40)
            if entry.name in (MANIFEST, LOCK, f"{MANIFEST}.tmp"):
                if not _own_entry(meta, entry.name):
                    why = UNSIGNED if entry.name == MANIFEST and entry.is_file(follow_symlinks=False) else \
                        "not omniwheel's"
                    found.append(f"{shown} ({why})")
                continue
            if OWN_STAGE.fullmatch(entry.name) and entry.is_dir(follow_symlinks=False) \
                    and entry.stat(follow_symlinks=False).st_dev == dev:
                continue
            found.append(shown)
    finally:
        os.close(meta)


def _own_entry(meta: int, name: str) -> bool:
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, dir_fd=meta)
    except OSError:
        return False
    try:
        if name == LOCK:
            return _own_file(fd, OWN_LOCK)
        if name == MANIFEST:  # replaced by rename, never written in place: another name for it is harmless
            return _own_file(fd, None, linked=True) and \
                Manifest.from_json(os.pread(fd, MAX_MANIFEST_BYTES + 1, 0)) is not None
        return _own_file(fd, None, linked=True)  # a killed run's half-written manifest, unlinked before a write
    finally:
        os.close(fd)


def _own_file(fd: int, holds: re.Pattern | None, linked: bool = False) -> bool:
    """A regular file small enough to be omniwheel's, holding what `holds` matches, and (unless
    `linked`) with no other name: the lock is written in place, so a hard link would carry the
    write to a file elsewhere."""
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode) or (st.st_nlink != 1 and not linked) or st.st_size > MAX_MANIFEST_BYTES:
        return False
    return holds is None or holds.fullmatch(os.pread(fd, 64, 0)) is not None


_hashes: dict[tuple, str] = {}  # a file unchanged since it was hashed (its ctime cannot be set) is not read again


def _sha256(dir_fd: int, name: str, st: os.stat_result) -> str:
    key = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
    if key in _hashes:
        return _hashes[key]
    h = hashlib.sha256()
    fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC, dir_fd=dir_fd)
    try:
        while chunk := os.read(fd, 1 << 20):
            h.update(chunk)
    finally:
        os.close(fd)
    _hashes[key] = h.hexdigest()
    return _hashes[key]


def _ignore(fn, *args, **kwargs) -> None:
    try:
        fn(*args, **kwargs)
    except OSError:
        pass

