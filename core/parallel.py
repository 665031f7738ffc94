"""Work that can run beside the main line of a build, on the machine's second core.

Forked worker processes share the parent's memory as it was at the fork, so
they need no pickling of their inputs; only their results come back.  Where
fork is not available, or OMNIWHEEL_SERIAL is set, everything runs in order
in this process: the results are the same either way.  Workers must not use
manifold3d or python-fcl: their thread pools do not survive a fork.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable

WORKER_TIMEOUT_S = 120.0  # far beyond any worker's work: past it, the work is redone in this process


def can_fork() -> bool:
    return "fork" in mp.get_all_start_methods() and not os.environ.get("OMNIWHEEL_SERIAL")


class Beside:
    """fn(*args) started in a forked worker (its arguments pickled, its result
    sent back); result() waits, and computes it here if the worker fails or hangs."""

    def __init__(self, fn: Callable[..., Any], *args: Any) -> None:
        self._fn, self._args = fn, args
        self._pool = None
        if can_fork():
            self._pool = ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("fork"))
            self._future = self._pool.submit(fn, *args)

    def result(self, timeout: float = WORKER_TIMEOUT_S) -> Any:
        if self._pool is None:
            return self._fn(*self._args)
        try:
            return self._future.result(timeout)
        except Exception:  # a broken or hung worker: the answer does not depend on where it is computed
            return self._fn(*self._args)
        finally:
            self._pool.shutdown(wait=False, cancel_futures=True)


def beside(fn: Callable[..., Any], *args: Any) -> Beside:
    """Start fn(*args) on the other core (or later, here) and return a handle to its result."""
    return Beside(fn, *args)


class Forked:
    """fn() running in a forked child that inherits everything (nothing is pickled
    but a failure's message); join() waits and raises if the child failed."""

    def __init__(self, fn: Callable[[], None]) -> None:
        self._fn = fn
        self._proc = None
        if can_fork():
            ctx = mp.get_context("fork")
            self._recv, send = ctx.Pipe(duplex=False)
            self._proc = ctx.Process(target=self._child, args=(send,), daemon=True)
            self._proc.start()
            send.close()

    def _child(self, send) -> None:
        try:
            self._fn()
            send.send(None)
        except BaseException as exc:  # report, then fail the child
            send.send(f"{exc.__class__.__name__}: {exc}")
            raise SystemExit(1)

    def join(self, timeout: float = WORKER_TIMEOUT_S) -> None:
        """Wait for the child; if it fails or hangs, do the work here instead."""
        if self._proc is None:
            self._fn()
            return
        message = "no answer"
        try:
            if self._recv.poll(timeout):
                message = self._recv.recv()
        except EOFError:
            message = "worker died"
        self._proc.join(1.0)
        if message is not None or self._proc.exitcode != 0:
            if self._proc.is_alive():
                self._proc.kill()
                self._proc.join()
            self._fn()
