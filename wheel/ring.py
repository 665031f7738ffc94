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
  on solid axles and "b" on split pins;
- double-row: two such rings (`double_row.*`), each with its own hub, their
  mid-planes `double_row.spacing` apart, the second turned half a pitch so
  that each row's rollers stand over the other's gaps.

This is the one place that reads the ring from the spec: the spec's own checks
and the layout both ask it.
"""

from __future__ import annotations

import math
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
    kinds: tuple[RollerKind, RollerKind]  # (module, insert): roller i of a row is kinds[i % 2]
    count: int  # rollers round the wheel in each row
    rows: int = 1
    spacing: float = 0.0  # between the rows' mid-planes

    @property
    def per_kind(self) -> int:
        """Rollers of each kind in the whole wheel."""
        return self.rows * self.count // 2

    @property
    def key(self) -> str:
        """The spec table that sets the count, for messages."""
        return {"alternating": "wheel.pairs", "single-row": "single_row.count"}.get(self.type, "double_row.count")

    def row_z(self, row: int) -> float:
        """Row `row`'s mid-plane: the first row on +z."""
        return (self.rows - 1) * self.spacing / 2 - row * self.spacing

    def row_turn(self, row: int) -> float:
        """How far row `row` is turned about the wheel's axis: half a pitch per row."""
        return row * math.pi / self.count

    @property
    def module(self) -> RollerKind:
        return self.kinds[0]

    @property
    def insert(self) -> RollerKind:
        return self.kinds[1]

    def kind(self, name: str) -> RollerKind:
        return next(k for k in self.kinds if k.name == name)


def ring(s: "Spec") -> Ring:
    if s.wheel.type in ("single-row", "double-row"):
        double = s.wheel.type == "double-row"
        row, key = (s.double_row, "double_row") if double else (s.single_row, "single_row")
        kinds = tuple(RollerKind(name, key, f"roller {name}", f"rollers {name}", row.diameter, row.length,
                                 0.0, 0.0) for name in ("a", "b"))
        if double:
            return Ring("double-row", kinds, row.count, rows=2, spacing=row.spacing)
        return Ring("single-row", kinds, row.count)
    big, small = s.rollers.big, s.rollers.small
    return Ring("alternating", (
        RollerKind("big", "rollers.big", "big roller", "big rollers", big.diameter, big.length, big.cup_radius, big.cup_depth),
        RollerKind("small", "rollers.small", "small roller", "small rollers", small.diameter, small.length, 0.0, 0.0)),
        2 * s.wheel.pairs)
