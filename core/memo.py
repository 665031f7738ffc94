"""Results kept by the content of what made them, so that a rebuild re-does only what changed.

A function whose result depends on its arguments alone (a picture of meshes, a drawing's
PDF of its DXF, the sweep of the assembly's moves, the MuJoCo run of a model's files) is
asked through `remember(kind, key, make)`.  The key is a fingerprint of the arguments'
content (numbers exactly, arrays and meshes by their bytes, dataclasses field by field),
of omniwheel's own source files and of the libraries' releases: a kept result is used
only where making it again would give the same bytes, never across a change that could
alter it, whichever spec key, file or release changed.  Change a check's limit and the
meshes, pictures, drawings and proofs come back from the cache; change a roller's length
and only what that roller touches is made again.

The results live in the user's cache folder (`$OMNIWHEEL_CACHE_DIR`, else
`$XDG_CACHE_HOME/omniwheel`, else `~/.cache/omniwheel`), one file per result written
whole and renamed into place (a concurrent run or an interrupt leaves no half-written
entry), the oldest dropped past `$OMNIWHEEL_CACHE_MB` (default 1024).  `--no-cache` or
`OMNIWHEEL_NO_CACHE=1` turns it off; `omniwheel cache clear` deletes the entries and
nothing else.  Kept results are loaded back as Python objects, so the folder is made for
its user alone (mode 0700): point `OMNIWHEEL_CACHE_DIR` at no folder others may write.
With `OMNIWHEEL_CACHE=verify` every result found is also made again and compared, so
that a key missing an input shows as an error (tests/test_memo.py builds this way).
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import importlib.util
import io
import os
import pickle
import stat
import struct
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")

# the packages whose source makes the results (all of omniwheel's): their files are in every key
PACKAGES = ("omniwheel", "omniwheel.core", "omniwheel.wheel", "omniwheel.rollers", "omniwheel.bracket",
            "omniwheel.assembly", "omniwheel.checks", "omniwheel.kinematics", "omniwheel.export",
            "omniwheel.export.web", "omniwheel.sim", "omniwheel.wheeltypes")
ENTRY_SUFFIX = ".omniwheel-result"  # the only files `clear` deletes
TAG = "CACHEDIR.TAG"  # marks the folder as a cache to backup tools (bford.info/cachedir)
TAG_TEXT = "Signature: 8a477f597d28d172789f06886806bc55\n# omniwheel's results, kept by the content that made them\n"
DEFAULT_MB = 1024


class StaleResult(AssertionError):
    """A kept result differs from the one made again: its key misses an input."""


def fingerprint(*parts: Any) -> str:
    """A hex digest of the parts' content: equal exactly when the content is."""
    h = hashlib.blake2b(digest_size=20)
    # an array or mesh met again (shared by many bodies) is hashed once; each is held here with its
    # digest, so that no object made and dropped during the walk (a manifold's mesh) leaves its id
    # to another that would then be taken for it
    seen: dict[int, tuple[Any, bytes]] = {}
    for p in parts:
        _feed(h, p, seen)
    return h.hexdigest()


def _feed(h, x: Any, seen: dict[int, tuple[Any, bytes]]) -> None:
    if x is None or isinstance(x, (bool, int, str)):
        h.update(f"{type(x).__name__}:{x!r};".encode())
    elif isinstance(x, float):
        h.update(b"f" + struct.pack("<d", x))
    elif isinstance(x, bytes):
        h.update(b"b%d:" % len(x) + x)
    elif isinstance(x, enum.Enum):
        h.update(f"enum:{type(x).__qualname__}.{x.name};".encode())
    elif isinstance(x, np.ndarray) or isinstance(x, np.generic):
        if id(x) not in seen:
            a = np.ascontiguousarray(x)
            digest = hashlib.blake2b(f"{a.dtype.str}{a.shape}".encode() + a.tobytes(), digest_size=20).digest()
            seen[id(x)] = (x, digest)
        h.update(b"a" + seen[id(x)][1])
    elif isinstance(x, (tuple, list)):
        h.update(b"(%d" % len(x))
        for v in x:
            _feed(h, v, seen)
        h.update(b")")
    elif isinstance(x, dict):
        h.update(b"{%d" % len(x))
        for k in sorted(x, key=repr):
            _feed(h, k, seen)
            _feed(h, x[k], seen)
        h.update(b"}")
    elif isinstance(x, (set, frozenset)):
        _feed(h, ("set", sorted(x, key=repr)), seen)
    elif dataclasses.is_dataclass(x) and not isinstance(x, type):
        h.update(f"dc:{type(x).__module__}.{type(x).__qualname__}".encode())
        for f in dataclasses.fields(x):
            _feed(h, f.name, seen)
            _feed(h, getattr(x, f.name), seen)
    elif type(x).__name__ == "CrossSection" and hasattr(x, "to_polygons"):  # manifold3d's, by its outline
        _feed(h, ("cross-section", [np.asarray(p) for p in x.to_polygons()]), seen)
    elif type(x).__name__ == "Manifold" and hasattr(x, "to_mesh"):  # manifold3d's, by its mesh
        m = x.to_mesh()
        _feed(h, ("manifold", np.asarray(m.vert_properties), np.asarray(m.tri_verts)), seen)
    elif hasattr(x, "vertices") and hasattr(x, "faces") and hasattr(x, "face_normals"):  # a trimesh
        if id(x) not in seen:
            seen[id(x)] = (x, bytes.fromhex(fingerprint(np.asarray(x.vertices), np.asarray(x.faces))))
        h.update(b"mesh" + seen[id(x)][1])
    else:
        raise TypeError(f"no fingerprint for a {type(x).__name__}: give its content in the key")


_SOURCE: str | None = None


def source_fingerprint() -> str:
    """omniwheel's own files (every module and the page's scripts) and the libraries' releases."""
    global _SOURCE
    if _SOURCE is None:
        from omniwheel.core.versions import versions

        h = hashlib.blake2b(digest_size=20)
        for name in PACKAGES:
            spec = importlib.util.find_spec(name)
            for folder in (spec.submodule_search_locations or []) if spec else []:
                for f in sorted(Path(folder).iterdir()):
                    if f.is_file() and f.suffix in (".py", ".js", ".css"):
                        h.update(f"{name}/{f.name}".encode() + b"\0" + f.read_bytes())
        h.update(repr(sorted(versions().items())).encode())
        _SOURCE = h.hexdigest()
    return _SOURCE


def cache_dir() -> Path:
    if os.environ.get("OMNIWHEEL_CACHE_DIR"):
        return Path(os.environ["OMNIWHEEL_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "omniwheel"


def enabled() -> bool:
    return not os.environ.get("OMNIWHEEL_NO_CACHE")


def disable() -> None:
    """`--no-cache`: this process and its workers make everything."""
    os.environ["OMNIWHEEL_NO_CACHE"] = "1"


def _path(kind: str, key: str) -> Path:
    return cache_dir() / kind / f"{key}{ENTRY_SUFFIX}"


def remember(kind: str, key: tuple, make: Callable[[], T], found: Callable[[], None] | None = None) -> T:
    """make(), or the result a call with the same `key` (the content of every input of
    `make`) kept; `kind` names the function, a folder of the cache; `found` is told when a
    kept result is used."""
    path = entry_path(kind, key)
    if path is None:
        return make()
    kept = lookup(path)
    if kept is not MISSING:
        if verifying():
            fresh = make()
            if not same(fresh, kept):
                raise StaleResult(f"the kept {kind} result differs from the one made again at "
                                  f"{difference(fresh, kept)}: its key misses an input")
        elif found is not None:
            found()
        return kept
    result = make()
    keep(path, result)
    return result


def verifying() -> bool:
    return os.environ.get("OMNIWHEEL_CACHE") == "verify"


def entry_path(kind: str, key: tuple) -> Path | None:
    """Where the result of `kind` for `key` is kept; None with the cache off, or for a key
    this module cannot read (then the result is made and not kept; the verify mode fails)."""
    if not enabled():
        return None
    try:
        return _path(kind, fingerprint(kind, source_fingerprint(), *key))
    except TypeError:
        if verifying():
            raise
        return None


def lookup(path: Path) -> Any:
    """The result kept at `path`, or MISSING."""
    try:
        # a regular file only, opened without following a link or waiting on a pipe
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                return MISSING
            with os.fdopen(fd, "rb", closefd=False) as f:
                data = f.read()
        finally:
            os.close(fd)
        kept = pickle.loads(data)
    except Exception:  # missing, unreadable or damaged (a pickle of garbage may raise almost anything)
        return MISSING
    try:
        os.utime(path)  # the least recently used go first when the cache is trimmed
    except OSError:
        pass
    return kept


def same(a: Any, b: Any) -> bool:
    """Equal content (pickles of equal values may differ in which objects they share)."""
    try:
        return fingerprint(a) == fingerprint(b)
    except TypeError:
        return pickle.dumps(a) == pickle.dumps(b)


def difference(a: Any, b: Any, where: str = "result", depth: int = 8) -> str:
    """Where two results first differ in content (a field, an item, a key), for the message
    of a StaleResult: the input its key misses is found from there."""
    if same(a, b):
        return ""
    if depth == 0:
        return where
    if dataclasses.is_dataclass(a) and type(a) is type(b):
        parts = [(f.name, getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a)]
    elif isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and len(a) == len(b):
        parts = [(f"[{i}]", x, y) for i, (x, y) in enumerate(zip(a, b))]
    elif isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        parts = [(f"[{k!r}]", a[k], b[k]) for k in a]
    else:
        return f"{where} ({str(a)[:60]!r} against {str(b)[:60]!r})"
    for name, x, y in parts:
        found = difference(x, y, f"{where}.{name}" if not name.startswith("[") else where + name, depth - 1)
        if found:
            return found
    return where


class _Missing:
    pass


MISSING: Any = _Missing()


def keep(path: Path, result: Any) -> None:
    """Written whole to a file of its own, then renamed into place; a full disk or a
    read-only cache only means the result is not kept."""
    buf = io.BytesIO()
    _Pickler(buf, protocol=pickle.HIGHEST_PROTOCOL).dump(result)
    data = buf.getvalue()
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    made = False
    try:
        root = cache_dir()
        root.mkdir(mode=0o700, parents=True, exist_ok=True)  # results are loaded back: only the user writes here
        path.parent.mkdir(mode=0o700, exist_ok=True)
        _new_file(root / TAG, TAG_TEXT.encode())
        # a new file of its own (never through a link someone left at its name), then renamed
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
        made = True
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except OSError:
        if made:  # only the file this call made
            tmp.unlink(missing_ok=True)
        return
    global _WRITES
    _WRITES += 1
    if (_WRITES - 1) % TRIM_EVERY == 0:  # the first write, then every TRIM_EVERY
        _trim()


_WRITES = 0
TRIM_EVERY = 64  # writes between two looks at the cache's size


class _Pickler(pickle.Pickler):
    """A trimesh kept by its vertices, faces and metadata: what it caches (edges, normals,
    the triangles' corners) is made again when asked for, and is most of its pickle."""

    def reducer_override(self, obj):
        if type(obj).__name__ == "Trimesh" and not obj.visual.defined:
            return _trimesh, (np.asarray(obj.vertices), np.asarray(obj.faces), obj.metadata)
        return NotImplemented


def _trimesh(vertices: np.ndarray, faces: np.ndarray, metadata: dict):
    import trimesh

    return trimesh.Trimesh(vertices=vertices, faces=faces, metadata=metadata, process=False, validate=False)


def _new_file(path: Path, data: bytes) -> None:
    """`data` into a file that did not exist (nothing done if anything is at `path`)."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
    except FileExistsError:
        return
    with os.fdopen(fd, "wb") as f:
        f.write(data)


def entries() -> list[Path]:
    """The cache's result files (nothing else in its folder is ever read or deleted)."""
    root = cache_dir()
    if not root.is_dir():
        return []
    return [p for p in root.glob(f"*/*{ENTRY_SUFFIX}") if p.is_file() and not p.is_symlink()]


def cap_mb() -> float:
    """The cache's size limit (`$OMNIWHEEL_CACHE_MB`); a value that is no size means the default."""
    try:
        value = float(os.environ.get("OMNIWHEEL_CACHE_MB", DEFAULT_MB))
    except ValueError:
        return DEFAULT_MB
    return value if value >= 0 else DEFAULT_MB


def check_settings() -> None:
    """Refuse a cache setting that is no size, before any work (one message, exit 2)."""
    from omniwheel.core.errors import SpecError

    raw = os.environ.get("OMNIWHEEL_CACHE_MB")
    if raw is not None:
        try:
            ok = float(raw) >= 0
        except ValueError:
            ok = False
        if not ok:
            raise SpecError("OMNIWHEEL_CACHE_MB", raw, "must be a size in megabytes, 0 or more")
    mode = os.environ.get("OMNIWHEEL_CACHE")
    if mode not in (None, "", "verify"):
        raise SpecError("OMNIWHEEL_CACHE", mode, "must be verify (or unset)")


def _trim() -> None:
    """The oldest results dropped while the cache is over its size."""
    cap = cap_mb() * 1e6
    found = []
    for p in entries():
        try:
            st = p.stat()
        except OSError:
            continue
        found.append((st.st_mtime, st.st_size, p))
    total = sum(size for _, size, _ in found)
    for _, size, p in sorted(found):
        if total <= cap:
            break
        p.unlink(missing_ok=True)
        total -= size


def clear() -> tuple[int, int]:
    """Delete every result; (files, bytes) deleted."""
    n = size = 0
    for p in entries():
        try:
            size += p.stat().st_size
            p.unlink()
            n += 1
        except OSError:
            continue
    return n, size
