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

A mecanum wheel's ring is one kind of roller, leaning by `mecanum.angle` from
the wheel's axis, each held at both ends by the tabs of the two side plates
(`omniwheel.bracket.side_plate`): its length follows from the width its
contact must span, its count from the overlap of neighbouring contacts.

Each type makes its ring from the spec (`omniwheel.wheeltypes`); the spec's own
checks and the layout both ask the type for it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from omniwheel.wheel import geometry as g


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
    end_radius: float  # of the metal end face's rim (the cup's floor aside)
    lean_deg: float = 0.0  # a mecanum roller's axis from the wheel's axis (0: in the wheel plane)

    @property
    def has_cup(self) -> bool:
        return self.cup_depth > 0


@dataclass(frozen=True)
class Ring:
    type: str
    kinds: tuple[RollerKind, ...]  # (module, insert): roller i of a row is kinds[i % 2]; a mecanum ring's one
    count: int  # rollers round the wheel in each row
    key: str  # the spec key that sets the count, for messages
    rows: int = 1
    spacing: float = 0.0  # between the rows' mid-planes

    @property
    def per_kind(self) -> int:
        """Rollers of each kind in the whole wheel."""
        return self.rows * self.count // len(self.kinds)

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
        return self.kinds[-1]

    def kind_of(self, index: int) -> RollerKind:
        """The kind of roller `index` (numbered row after row)."""
        return self.kinds[index % len(self.kinds)]

    def kind(self, name: str) -> RollerKind:
        return next(k for k in self.kinds if k.name == name)


def barrel_kind(name: str, key: str, title: str, plural: str, diameter: float, length: float, metal_radius: float,
                cup_radius: float = 0.0, cup_depth: float = 0.0) -> RollerKind:
    """An in-plane roller: a barrel on the metal envelope, its end face's rim where the barrel ends."""
    Rm = metal_radius
    end = g.barrel_radius(length / 2, Rm, g.axis_distance(Rm, diameter)) if length < 2 * Rm else 0.0
    return RollerKind(name, key, title, plural, diameter, length, cup_radius, cup_depth, end)
