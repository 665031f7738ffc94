"""The ways a run can refuse to go on, each carrying what a user needs to fix it.

Every message is one line: whatever a user typed (a key, a value, a path) is
shown shortened and with its control characters escaped, so that no input can
break the line, forge further output or drive the terminal.
"""

from __future__ import annotations

import reprlib
from typing import Any

SHOWN_CHARS = 60  # longest echo of a user's input in a message


class OmniwheelError(Exception):
    """Base of every error the command line turns into one line and exit code 2."""


class _NotShown:
    """The value of a key no spec has: a file given as a spec by mistake (a credentials
    file, say) must not have its secrets echoed, so the message names the key alone."""

    def __repr__(self) -> str:
        return "NOT_SHOWN"

    def __reduce__(self):
        return "NOT_SHOWN"


NOT_SHOWN = _NotShown()


class SpecError(OmniwheelError, ValueError):
    """A spec value that is not allowed: names the key, the value (unless NOT_SHOWN) and
    what is allowed."""

    def __init__(self, key: str, value: Any, allowed: str):
        self.key = key
        self.value = value
        self.allowed = allowed
        shown = " (its value not shown)" if value is NOT_SHOWN else f" = {show(value)}"
        super().__init__(f"spec error: {printable(key)}{shown}: {allowed}")

    def __reduce__(self):  # across processes (a worker's refusal) with its fields, not its message
        return type(self), (self.key, self.value, self.allowed)


class DesignError(OmniwheelError):
    """A spec that is valid value by value but gives a part that cannot be built; `keys`
    are the spec keys that move the constraint, the first the one most likely to free it;
    `shortfall` how far it is missed, as a share of what it needs (None where it has no
    measure), by which a search names its nearest miss."""

    def __init__(self, constraint: str, detail: str, keys: tuple[str, ...] = (), shortfall: float | None = None):
        self.constraint = constraint
        self.detail = detail
        self.keys = tuple(keys)
        self.shortfall = shortfall
        moves = f" (spec keys that move it: {', '.join(self.keys)})" if self.keys else ""
        super().__init__(f"design error: {constraint}: {detail}{moves}")

    def __reduce__(self):
        return type(self), (self.constraint, self.detail, self.keys, self.shortfall)


class OutputError(OmniwheelError):
    """An output folder the program may not or cannot write: names it and why."""

    def __init__(self, path: Any, reason: str, option: str = "--out"):
        self.path = path
        self.reason = reason
        self.option = option
        super().__init__(f"{option} '{printable(str(path), 200)}': {reason}")

    def __reduce__(self):
        return type(self), (self.path, self.reason, self.option)


def printable(text: str, limit: int = SHOWN_CHARS) -> str:
    """`text` with control and other unprintable characters escaped, cut to about `limit`."""
    out = []
    for ch in text[: limit + 1]:
        out.append(ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii"))
    shown = "".join(out)
    if len(text) > limit:
        shown = shown[:limit] + f"... ({len(text)} characters)"
    return shown


def show(value: Any) -> str:
    """A value as a message shows it: numbers short, strings quoted and escaped,
    anything long cut, and no value too big to print (an integer of thousands of
    digits, a table nested thousands deep) can fail the message itself."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, int):
        if abs(value) >= 10**SHOWN_CHARS:
            return f"an integer of {value.bit_length()} bits"
        return str(value)
    if isinstance(value, str):
        return "'" + printable(value) + "'"
    return printable(_SHORT.repr(value))


def _short_repr() -> reprlib.Repr:
    r = reprlib.Repr()
    r.maxlevel, r.maxdict, r.maxlist, r.maxtuple, r.maxstring, r.maxother = 2, 3, 4, 4, SHOWN_CHARS, SHOWN_CHARS
    r.repr_int = lambda x, level: show(x)  # reprlib would print the whole number first
    return r


_SHORT = _short_repr()
