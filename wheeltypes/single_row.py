"""One row of equal cup-less barrels (the paper's Fig. 1a): `single_row.count / 2` of
each of two kinds, "a" on solid axles and "b" on split pins, held as the APR's are."""

from __future__ import annotations

from omniwheel.wheel.ring import Ring, barrel_kind
from omniwheel.wheel.spec import Spec
from omniwheel.wheeltypes.in_plane import InPlane


def equal_barrels(spec: Spec, row, key: str) -> tuple:
    """The two kinds of a row of equal barrels: alike but for how they are held."""
    Rm = spec.wheel.diameter / 2 - spec.wheel.cover
    return tuple(barrel_kind(name, key, f"roller {name}", f"rollers {name}", row.diameter, row.length, Rm)
                 for name in ("a", "b"))


class SingleRow(InPlane):
    name = "single-row"
    count_key = "single_row.count"

    def ring(self, spec: Spec) -> Ring:
        row = spec.single_row
        return Ring(self.name, equal_barrels(spec, row, "single_row"), row.count, key=self.count_key)


TYPE = SingleRow()
