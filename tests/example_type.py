"""A fifth wheel type, made outside the package: a single row of equal barrels spaced so
that the gap between two rollers' sharp ends, a chord on the metal envelope, is at least
a roller's diameter (the largest even count that leaves it), where single-row takes its
count from the spec.  Everything else is single-row's, so the type is this module and
one registration, `register("spaced-row", TYPE)`: nothing shared is touched."""

import math

from omniwheel.wheel.ring import Ring
from omniwheel.wheeltypes.single_row import SingleRow, equal_barrels


class SpacedRow(SingleRow):
    name = "spaced-row"
    count_key = "single_row.diameter"  # the count follows from the rollers' size

    def ring(self, spec) -> Ring:
        row = spec.single_row
        Rm = spec.wheel.diameter / 2 - spec.wheel.cover
        span = 2 * math.asin(row.length / (2 * Rm)) + 2 * math.asin(row.diameter / (2 * Rm))
        return Ring(self.name, equal_barrels(spec, row, "single_row"), 2 * math.floor(math.pi / span),
                    key=self.count_key)

    def surface_note(self, layout) -> str:
        return f"{layout.ring.count} rollers spaced a roller's diameter apart (single_row.*)"


TYPE = SpacedRow()
