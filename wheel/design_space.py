"""The sizes `omniwheel design` may choose for a wheel type whose rollers are all alike (a
mecanum wheel): each a key with its range, as a share of another key's value (a roller's
diameter of the wheel's width) or as plain values, and the step a drawing states it to.

The APR's alternating wheel has a search of its own (`omniwheel.design`: the cups, the
rim gap and the two rollers' proportions are tied by closed forms); a type that sizes by
these ranges declares them as its `design_keys` and is searched by the same stages."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Free:
    key: str  # the dotted spec key it sets
    lo: float  # the range, in the unit of `of`'s value (a share of it), or of the key itself
    hi: float
    step: float  # the value is rounded to this (a size a drawing states)
    of: str | None = None  # the key whose value the range is a share of
    centre: float = 0.5  # where in the range the sample starts (the type's own default's place)
    choices: tuple[float, ...] = ()  # where set, the values it may take (bearing bores, roller counts)
    at_most: bool = False  # the choices no larger than the key's value before the search (the size's axle)

    def value(self, u: float, spec) -> float:
        """The key's value at u in [0, 1] of its range."""
        if self.choices:
            top = [c for c in self.choices if not self.at_most or c <= spec.get(self.key) + 1e-9] \
                or list(self.choices[:1])
            return top[min(int(u * len(top)), len(top) - 1)]
        scale = float(spec.get(self.of)) if self.of else 1.0
        # to the step and no finer: 16.4, not the 16.400000000000002 that 82 * 0.2 gives
        return round(round((self.lo + (self.hi - self.lo) * u) * scale / self.step) * self.step, 9)
