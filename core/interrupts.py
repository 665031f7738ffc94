"""Interrupts that are never lost and never land in the middle of a commit.

SIGINT, SIGTERM and SIGHUP all become `Interrupted` (a KeyboardInterrupt) in
the main thread.  The signal is also remembered, so that a library which
catches BaseException while it is imported cannot turn an interrupt into a
finished build: `checkpoint()` raises it again.  Inside `deferred()` a signal
is only remembered, and raised when the block ends: the few renames that put a
finished build in place are never cut in half.  While the command line runs,
every import in the main thread is such a block too.
"""

from __future__ import annotations

import builtins
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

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
_import = None  # the interpreter's own __import__, while `install` has wrapped it
_main = threading.main_thread()


def _atomic_import(*args, **kwargs):
    """__import__ with the signals held in the main thread: an interrupt raised in the middle of
    an extension module's initialisation (manifold3d's enums, OCCT's, MuJoCo's) aborts the
    process; held, it is raised as soon as the outermost import is done."""
    global _deferring
    if threading.current_thread() is not _main:
        return _import(*args, **kwargs)
    before = _received
    _deferring += 1
    try:
        module = _import(*args, **kwargs)
    finally:
        _deferring -= 1
    if before is None and _received is not None and not _deferring:  # it came during this import
        raise Interrupted(_received)
    return module


def _handler(signum: int, _frame) -> None:
    global _received
    if _received is None:
        _received = signum
    if not _deferring:
        raise Interrupted(signum)


_early: int | None = None  # a SIGINT that came before `install`, while the command line was imported


def _early_handler(signum: int, frame) -> None:
    """Python's own SIGINT handling, remembered: the interpreter swallows a KeyboardInterrupt
    raised in a weak reference's callback (one of its import locks', say), and a signal there,
    in the command line's first tenth of a second, once let a whole build run on."""
    global _early
    _early = signum
    signal.default_int_handler(signum, frame)


_MAIN_AS_PYTHON_LEFT_IT = threading.current_thread() is threading.main_thread() and \
    signal.getsignal(signal.SIGINT) is signal.default_int_handler
if _MAIN_AS_PYTHON_LEFT_IT:
    signal.signal(signal.SIGINT, _early_handler)


def install() -> dict:
    """Route the three signals through `_handler` (main thread only; the command
    line does this first) and return the handlers they had, for `restore`; a SIGINT
    that came while the command line was imported is remembered, for `checkpoint`."""
    global _installed, _import, _received, _early
    if threading.current_thread() is not threading.main_thread():
        return {}
    if _early is not None:
        _received, _early = _received or _early, None
    previous = {s: signal.signal(s, _handler) for s in SIGNALS}
    _installed = True
    if _import is None:
        _import, builtins.__import__ = builtins.__import__, _atomic_import
    return previous


def restore(previous: dict) -> None:
    """Give the signals back the handlers `install` found (a caller of main() in
    its own process gets its own handling back)."""
    global _installed, _import
    for s, h in previous.items():
        if h is not _handler:
            signal.signal(s, h)
            _installed = False
    if not _installed and _import is not None:
        builtins.__import__, _import = _import, None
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
