"""Work that can run beside the main line of a build, on the machine's second core.

A worker is a forked child: it shares the parent's memory as it was at the
fork, so nothing is pickled but its result, which comes back through a pipe.
Where fork is not available, or OMNIWHEEL_SERIAL is set, everything runs in
order in this process: the results are the same either way.  Workers must not
use manifold3d: its thread pool does not survive a fork (python-fcl, which has
none, may be used: the assembly sequence and the interference check's
distances are measured in workers).

A worker never outlives its parent and never answers a signal meant for it:
it ignores SIGINT and SIGHUP (the parent stops it), dies on SIGTERM, and the
kernel kills it when the parent dies (PR_SET_PDEATHSIG), so no caller is left
waiting on a pipe that a stray child still holds open.
"""

from __future__ import annotations

import ctypes
import os
import pickle
import select
import signal
import struct
import sys
import time
from collections.abc import Callable
from typing import Any

from omniwheel.core.interrupts import SIGNALS

WORKER_TIMEOUT_S = 120.0  # far beyond any worker's work: past it, the work is redone in this process
_PR_SET_PDEATHSIG = 1

_live: dict[int, Worker] = {}


def can_fork() -> bool:
    return hasattr(os, "fork") and sys.platform != "darwin" and not os.environ.get("OMNIWHEEL_SERIAL")


class Worker:
    """fn(*args) running in a forked child; result() waits for it, and computes
    it here instead if the child fails or hangs (the answer does not depend on
    where it is computed)."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        self._fn, self._args = fn, args
        self.pid: int | None = None
        self._fd = -1
        if not can_fork():
            return
        parent = os.getpid()
        read, write = os.pipe()
        held = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)  # no handler of ours may run in the child
        try:
            pid = os.fork()
            if pid == 0:  # the child: never returns
                os.close(read)
                _child(fn, args, write, parent, held)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
        os.close(write)
        self.pid, self._fd = pid, read
        _live[pid] = self

    def result(self, timeout: float = WORKER_TIMEOUT_S) -> Any:
        if self.pid is None:
            return self._fn(*self._args)
        data = self._read(timeout)
        self._reap()
        if data:
            try:
                status, value = pickle.loads(data)
            except Exception:
                status, value = "broken", None
            if status == "ok":
                return value
        return self._fn(*self._args)

    def kill(self) -> None:
        """Stop the child at once and reap it."""
        if self.pid is None:
            return
        try:
            os.kill(self.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self._reap()

    def _read(self, timeout: float) -> bytes:
        chunks, deadline = [], time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                self.kill()
                return b""
            ready, _, _ = select.select([self._fd], [], [], min(left, 1.0))
            if ready:
                chunk = os.read(self._fd, 1 << 20)
                if not chunk:
                    return b"".join(chunks)
                chunks.append(chunk)

    def _reap(self) -> None:
        if self.pid is None:
            return
        try:
            os.waitpid(self.pid, 0)
        except ChildProcessError:
            pass
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1
        _live.pop(self.pid, None)
        self.pid = None


def _child(fn: Callable[..., Any], args: tuple, write: int, parent: int, held) -> None:
    code = 1
    try:
        for s in SIGNALS:
            signal.signal(s, signal.SIG_DFL if s == signal.SIGTERM else signal.SIG_IGN)
        _die_with_parent(parent)
        signal.pthread_sigmask(signal.SIG_SETMASK, held)
        try:
            payload = pickle.dumps(("ok", fn(*args)), protocol=pickle.HIGHEST_PROTOCOL)
        except BaseException as exc:  # report, and let the parent do the work
            payload = pickle.dumps(("error", f"{exc.__class__.__name__}: {exc}"))
        view = memoryview(payload)
        while view:
            view = view[os.write(write, view):]
        code = 0
    finally:
        os._exit(code)  # no parent's atexit, finaliser or cleanup may run here


def dies_with_this_process() -> Callable[[], None]:
    """A `preexec_fn` for subprocess: the child is killed when this process dies, even by
    SIGKILL, so that no command it started (a benchmark's build) runs on without it."""
    parent = os.getpid()
    return lambda: _die_with_parent(parent)


def _die_with_parent(parent: int) -> None:
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)


class Tasks:
    """Task numbers 0..n-1, each taken once by whichever process asks first: a pipe filled
    with them before the workers are forked, read two bytes at a time (a read that small
    is whole), so that there is no lock a killed worker could leave held."""

    MOST = 8192  # two bytes each: well inside the 64 KiB a pipe holds before a write would wait

    def __init__(self, n: int) -> None:
        if not 0 <= n <= self.MOST:
            raise ValueError(f"{n} tasks: a list holds 0 to {self.MOST}")
        read, write = os.pipe()
        try:
            os.write(write, b"".join(struct.pack("<H", i) for i in range(n)))
        finally:
            os.close(write)
        self._fd = read

    def take(self) -> int | None:
        data = os.read(self._fd, 2)
        return struct.unpack("<H", data)[0] if len(data) == 2 else None

    def close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


def beside(fn: Callable[..., Any], *args: Any) -> Worker:
    """Start fn(*args) on the other core (or later, here) and return a handle to its result."""
    return Worker(fn, *args)


def stop_all() -> None:
    """Kill every worker still running (an interrupted run stops its children first)."""
    for worker in list(_live.values()):
        worker.kill()
