"""Interrupts that are never lost and never land in the middle of a commit.

SIGINT, SIGTERM and SIGHUP all become `Interrupted` (a KeyboardInterrupt) in
the main thread.  The signal is also remembered, so that a library which
catches BaseException while it is imported cannot turn an interrupt into a
finished build: `checkpoint()` raises it again.  Inside `deferred()` a signal
is only remembered, and raised when the block ends: the few renames that put a
finished build in place are never cut in half.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Iterator

SIGNALS = tuple(s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP")) if s is not None)


class Interrupted(KeyboardInterrupt):
    """A run stopped by a signal; `signum` says which."""

    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(signal.Signals(signum).name)

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


_received: int | None = None
_deferring = 0
_installed = False


def _handler(signum: int, _frame) -> None:
    global _received
    if _received is None:
        _received = signum
    if not _deferring:
        raise Interrupted(signum)


def install() -> dict:
    """Route the three signals through `_handler` (main thread only; the command
    line does this first) and return the handlers they had, for `restore`."""
    global _installed
    if threading.current_thread() is not threading.main_thread():
        return {}
    previous = {s: signal.signal(s, _handler) for s in SIGNALS}
    _installed = True
    return previous


def restore(previous: dict) -> None:
    """Give the signals back the handlers `install` found (a caller of main() in
    its own process gets its own handling back)."""
    global _installed
    for s, h in previous.items():
        if h is not _handler:
            signal.signal(s, h)
            _installed = False
    reset()


def hold() -> None:
    """From now on a signal is only remembered: the process is about to exit with its own code."""
    global _deferring
    _deferring += 1


def received() -> int | None:
    """The signal that came, if one did (a library may have turned it into another error)."""
    return _received


def checkpoint() -> None:
    """Raise the interrupt that arrived while someone else was holding it."""
    if _received is not None and not _deferring:
        raise Interrupted(_received)


def reset() -> None:
    """Forget a remembered signal (for callers that handled it themselves)."""
    global _received
    _received = None


@contextmanager
def deferred(raise_after: bool = True) -> Iterator[None]:
    """Hold the three signals for the length of the block; with raise_after, one
    that came meanwhile is raised as the block ends."""
    global _deferring
    own = None
    if not _installed and threading.current_thread() is threading.main_thread():
        own = {s: signal.signal(s, _handler) for s in SIGNALS}  # a library caller: hold them for this block
    _deferring += 1
    try:
        yield
    finally:
        _deferring -= 1
        if own is not None:
            for s, h in own.items():
                signal.signal(s, h)
            sig = _received
            reset()  # the caller's own handlers are back: hand the signal over once
            if raise_after and sig is not None:
                raise Interrupted(sig)
        elif raise_after and not _deferring:
            checkpoint()
