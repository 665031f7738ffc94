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

This is the one place that reads the ring from the spec: the spec's own checks
and the layout both ask it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from omniwheel.wheel import geometry as g

if TYPE_CHECKING:
    from omniwheel.wheel.spec import Spec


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
    rows: int = 1
    spacing: float = 0.0  # between the rows' mid-planes

    @property
    def per_kind(self) -> int:
        """Rollers of each kind in the whole wheel."""
        return self.rows * self.count // len(self.kinds)

    @property
    def key(self) -> str:
        """The spec table that sets the count, for messages."""
        return {"alternating": "wheel.pairs", "single-row": "single_row.count", "mecanum": "mecanum.count"}.get(
            self.type, "double_row.count")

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


def ring(s: Spec) -> Ring:
    R = s.wheel.diameter / 2
    Rm = R - s.wheel.cover

    def barrel(name, key, title, plural, diameter, length, cup_radius=0.0, cup_depth=0.0) -> RollerKind:
        end = g.barrel_radius(length / 2, Rm, g.axis_distance(Rm, diameter)) if length < 2 * Rm else 0.0
        return RollerKind(name, key, title, plural, diameter, length, cup_radius, cup_depth, end)

    if s.wheel.type == "mecanum":
        m = s.mecanum
        gamma = math.radians(m.angle)
        d = Rm - m.diameter / 2
        station = g.mecanum_contact_station(s.wheel.width, gamma)
        half = float(g.canal_point(R, d, gamma, station)[0])  # the end plane: where the contact ends
        end = float(g.canal_point(Rm, d, gamma, g.canal_station(Rm, d, gamma, half))[1])
        kind = RollerKind("mecanum", "mecanum", "mecanum roller", "mecanum rollers", m.diameter, 2 * half, 0.0, 0.0,
                          end, lean_deg=m.angle)
        return Ring("mecanum", (kind,), m.count or g.mecanum_count(d, gamma, station))
    if s.wheel.type in ("single-row", "double-row"):
        double = s.wheel.type == "double-row"
        row, key = (s.double_row, "double_row") if double else (s.single_row, "single_row")
        kinds = tuple(barrel(name, key, f"roller {name}", f"rollers {name}", row.diameter, row.length)
                      for name in ("a", "b"))
        if double:
            return Ring("double-row", kinds, row.count, rows=2, spacing=row.spacing)
        return Ring("single-row", kinds, row.count)
    big, small = s.rollers.big, s.rollers.small
    return Ring("alternating", (
        barrel("big", "rollers.big", "big roller", "big rollers", big.diameter, big.length, big.cup_radius,
               big.cup_depth),
        barrel("small", "rollers.small", "small roller", "small rollers", small.diameter, small.length)),
        2 * s.wheel.pairs)
