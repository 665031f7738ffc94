"""The ring of rollers a wheel type is made of: which kinds of roller, how many,
and the spec keys that set them.

Both in-plane types are one ring of rollers round the wheel, each held between
two brackets, and both are assembled the same way: every other roller is built
into a module on a solid axle with its two brackets, and the rollers between the
modules go in radially on split pins.  So a ring has two kinds, the module's and
the insert's, even when, as in a single row, their barrels are alike:

- alternating (the APR): the big cupped roller is the module, the small one
  the insert, `wheel.pairs` of each;
- single-row: `single_row.count / 2` of each of two equal cup-less barrels, "a"
  on solid axles and "b" on split pins.

This is the one place that reads the ring from the spec: the spec's own checks
and the layout both ask it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .spec import Spec


@dataclass(frozen=True)
class RollerKind:
    name: str  # in part names: roller_<name>, axle_<name>
    key: str  # the spec table that sets its size, for messages
    title: str  # what a parts list calls it
    plural: str
    diameter: float
    length: float
    cup_radius: float  # 0: no cup
    cup_depth: float

    @property
    def has_cup(self) -> bool:
        return self.cup_depth > 0


@dataclass(frozen=True)
class Ring:
    type: str
    kinds: tuple[RollerKind, RollerKind]  # (module, insert): roller i is kinds[i % 2]
    count: int  # rollers round the wheel

    @property
    def per_kind(self) -> int:
        return self.count // 2

    @property
    def module(self) -> RollerKind:
        return self.kinds[0]

    @property
    def insert(self) -> RollerKind:
        return self.kinds[1]

    def kind(self, name: str) -> RollerKind:
        return next(k for k in self.kinds if k.name == name)


def ring(s: "Spec") -> Ring:
    if s.wheel.type == "single-row":
        row = s.single_row
        kinds = tuple(RollerKind(name, "single_row", f"roller {name}", f"rollers {name}", row.diameter, row.length,
                                 0.0, 0.0) for name in ("a", "b"))
        return Ring("single-row", kinds, row.count)
    big, small = s.rollers.big, s.rollers.small
    return Ring("alternating", (
        RollerKind("big", "rollers.big", "big roller", "big rollers", big.diameter, big.length, big.cup_radius, big.cup_depth),
        RollerKind("small", "rollers.small", "small roller", "small rollers", small.diameter, small.length, 0.0, 0.0)),
        2 * s.wheel.pairs)
