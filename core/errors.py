"""The two ways a run can refuse to go on, each carrying what a user needs to fix it."""

from __future__ import annotations

from typing import Any


class OmniwheelError(Exception):
    """Base of every error the command line turns into one line and exit code 2."""


class SpecError(OmniwheelError, ValueError):
    """A spec value that is not allowed: names the key, the value and what is allowed."""

    def __init__(self, key: str, value: Any, allowed: str):
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(f"spec error: {key} = {_show(value)}: {allowed}")


class DesignError(OmniwheelError):
    """A spec that is valid value by value but gives a part that cannot be built."""

    def __init__(self, constraint: str, detail: str):
        self.constraint = constraint
        self.detail = detail
        super().__init__(f"design error: {constraint}: {detail}")


def _show(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return repr(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
