"""ISO 286 limits and fits for the sizes a wheel of this kind uses (1 to 50 mm).

A tolerance class such as "N7" or "h6" is a fundamental deviation (the letter:
where the zone lies against the nominal size) and a standard tolerance grade
(the number: how wide it is).  The tables hold ISO 286-1 values in micrometres
for the nominal size ranges up to 50 mm; `limits` gives a class's upper and
lower deviation, `Fit` a hole and a shaft together with their clearance or
interference, all in millimetres.  Rolling bearings carry their own ISO 492
tolerances (normal class), which `bearing_bore` and `bearing_outside` give.
"""

from __future__ import annotations

from dataclasses import dataclass

# upper bounds of the nominal size ranges (mm): a size d falls in the first range with d <= bound
RANGES = (3, 6, 10, 18, 30, 50)

# standard tolerance grades IT5..IT11, micrometres, per range
IT = {
    5: (4, 5, 6, 8, 9, 11),
    6: (6, 8, 9, 11, 13, 16),
    7: (10, 12, 15, 18, 21, 25),
    8: (14, 18, 22, 27, 33, 39),
    9: (25, 30, 36, 43, 52, 62),
    10: (40, 48, 58, 70, 84, 100),
    11: (60, 75, 90, 110, 130, 160),
}

# shaft fundamental deviations, micrometres: upper deviation es for f, g, h; lower ei for k, m, n, p
SHAFT_ES = {"f": (-6, -10, -13, -16, -20, -25), "g": (-2, -4, -5, -6, -7, -9), "h": (0, 0, 0, 0, 0, 0)}
SHAFT_EI = {"k": (0, 1, 1, 1, 2, 2), "m": (2, 4, 6, 7, 8, 9), "n": (4, 8, 10, 12, 15, 17),
            "p": (6, 12, 15, 18, 22, 26)}

# ISO 492 normal tolerance class, micrometres (upper, lower): bore by d, outside by D
_BORE = ((10, (0, -8)), (18, (0, -8)), (30, (0, -10)))
_OUTSIDE = ((18, (0, -8)), (30, (0, -9)), (50, (0, -11)))


def _range(size: float) -> int:
    if not 0 < size <= RANGES[-1]:
        raise ValueError(f"ISO 286 tables here cover 0 < size <= {RANGES[-1]} mm, not {size:g}")
    return next(i for i, bound in enumerate(RANGES) if size <= bound)


def it(grade: int, size: float) -> int:
    """The standard tolerance ITgrade for a nominal size, micrometres."""
    return IT[grade][_range(size)]


def limits(tolerance_class: str, size: float) -> tuple[float, float]:
    """(upper, lower) deviation of a class such as "H7", "N7", "h6", "js6" at a nominal size, mm.

    Holes (capitals) mirror the shafts: EI = -es for F, G, H; for K, M, N up to
    grade 8 ES = -ei + delta, where delta = IT(n) - IT(n-1) above 3 mm and 0 up to
    it (ISO 286-1, the rule for holes of grades up to 8); N9 and coarser lie
    under the nominal size, ES = 0."""
    letter, grade = tolerance_class.rstrip("0123456789"), int(tolerance_class.lstrip("abcdefghjkmnpsABCDEFGHJKMNPS"))
    i, width = _range(size), it(grade, size)
    low = letter.lower()
    if letter.islower():
        if low == "js":
            up, lo = width / 2, -width / 2
        elif low in SHAFT_ES:
            up = SHAFT_ES[low][i]
            lo = up - width
        elif low in SHAFT_EI:
            lo = SHAFT_EI[low][i] if (low != "k" or 4 <= grade <= 7) else 0
            up = lo + width
        else:
            raise ValueError(f"no shaft deviation {letter!r} in the table")
    else:
        if low == "js":
            up, lo = width / 2, -width / 2
        elif low in SHAFT_ES:
            lo = -SHAFT_ES[low][i]
            up = lo + width
        elif low in ("k", "m", "n") and grade <= 8:
            delta = width - it(grade - 1, size) if i > 0 else 0  # no delta up to 3 mm
            up = -SHAFT_EI[low][i] + delta
            lo = up - width
        elif low == "n":  # grades 9 and coarser
            up, lo = 0, -width
        else:
            raise ValueError(f"no hole deviation {letter!r}{grade} in the table")
    return up / 1000.0, lo / 1000.0


def middle(tolerance_class: str, size: float) -> float:
    """The size at the middle of a class's limits: what a fitted feature is modelled at."""
    up, lo = limits(tolerance_class, size)
    return size + (up + lo) / 2


def bearing_bore(d: float) -> tuple[float, float]:
    """ISO 492 normal class: the mean bore deviation (upper, lower), mm."""
    t = next(t for bound, t in _BORE if d <= bound)
    return t[0] / 1000, t[1] / 1000


def bearing_outside(D: float) -> tuple[float, float]:
    """ISO 492 normal class: the mean outside diameter deviation (upper, lower), mm."""
    t = next(t for bound, t in _OUTSIDE if D <= bound)
    return t[0] / 1000, t[1] / 1000


@dataclass(frozen=True)
class Fit:
    """A hole and a shaft of one nominal size with their limits (mm, deviations from nominal)."""

    what: str  # e.g. "bearing in the small roller"
    nominal: float
    hole: str  # class, or "bearing bore" for a bearing's own tolerance
    hole_limits: tuple[float, float]
    shaft: str
    shaft_limits: tuple[float, float]

    @property
    def hole_middle(self) -> float:
        """The hole at the middle of its limits: the size it is modelled at, the size CAM cuts to."""
        return self.nominal + (self.hole_limits[0] + self.hole_limits[1]) / 2

    @property
    def shaft_middle(self) -> float:
        return self.nominal + (self.shaft_limits[0] + self.shaft_limits[1]) / 2

    @property
    def max_clearance(self) -> float:
        """Largest hole less smallest shaft (negative: an interference at best)."""
        return self.hole_limits[0] - self.shaft_limits[1]

    @property
    def min_clearance(self) -> float:
        """Smallest hole less largest shaft (negative: the largest interference)."""
        return self.hole_limits[1] - self.shaft_limits[0]

    @property
    def kind(self) -> str:
        if self.min_clearance >= 0:
            return "clearance"
        if self.max_clearance <= 0:
            return "interference"
        return "transition"

    @property
    def designation(self) -> str:
        return f"{self.nominal:g} {self.hole}/{self.shaft}"

    def to_dict(self) -> dict:
        return {"what": self.what, "fit": self.designation, "kind": self.kind,
                "hole_mm": [self.nominal + d for d in self.hole_limits],
                "shaft_mm": [self.nominal + d for d in self.shaft_limits],
                "clearance_mm": [self.min_clearance, self.max_clearance]}


def fit(what: str, nominal: float, hole: str, shaft: str) -> Fit:
    """A fit of two ISO 286 classes, or of a class with a bearing ring ("bearing bore" / "bearing outside")."""
    hl = bearing_bore(nominal) if hole == "bearing bore" else limits(hole, nominal)
    sl = bearing_outside(nominal) if shaft == "bearing outside" else limits(shaft, nominal)
    return Fit(what, nominal, hole, hl, shaft, sl)
