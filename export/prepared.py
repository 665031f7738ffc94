"""A file's maker split where a forked worker may take over.

Some files need manifold3d for part of their work (a picture's cut-aways, the
report page's display meshes), and manifold's thread pool must not be touched
after a fork; the rest (drawing, formatting) is pure Python and numpy.  The
build prepares every such file in its own process, then hands the rest to the
workers that draw while it writes the other files (`omniwheel.outputs`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


class Prepared:
    """Calling it makes the file's bytes from what prepare() made, here and once."""

    def __init__(self, prepare: Callable[[], Any], make: Callable[[Any], bytes | str]) -> None:
        self._prepare, self._make = prepare, make
        self._done, self._value = False, None

    def prepare(self) -> None:
        if not self._done:
            self._value, self._done = self._prepare(), True

    def __call__(self) -> bytes | str:
        self.prepare()
        return self._make(self._value)
