"""A small catalogue of 5 mm bore deep groove ball bearings, shielded both sides.

Dimensions and basic load ratings are SKF's catalogue values for these
designations (C dynamic, C0 static, kN; mass kg; d1 the inner ring's shoulder
diameter and D1 the outer ring's, which a spacer or a housing shoulder must
respect).  The common trade names are given beside them: 685 is SKF's 638/5,
695 its 619/5.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Bearing:
    name: str  # trade name used in the spec
    designation: str  # the maker's designation
    d: float  # bore, mm
    D: float  # outside diameter, mm
    B: float  # width, mm
    C_kN: float  # basic dynamic load rating
    C0_kN: float  # basic static load rating
    mass_kg: float
    d1: float  # inner ring shoulder diameter, mm
    D1: float  # outer ring shoulder diameter, mm


CATALOGUE = {b.name: b for b in (
    Bearing("628/5", "SKF 628/5-2Z", 5, 11, 4, 0.64, 0.26, 0.0014, 6.8, 9.9),
    Bearing("685", "SKF 638/5-2Z", 5, 11, 5, 0.64, 0.26, 0.0016, 6.2, 9.9),
    Bearing("695", "SKF 619/5-2Z", 5, 13, 4, 0.884, 0.335, 0.0025, 7.5, 11.2),
    Bearing("625", "SKF 625-2Z", 5, 16, 5, 1.14, 0.38, 0.005, 8.4, 13.3),
    Bearing("635", "SKF 635-2Z", 5, 19, 6, 2.21, 0.95, 0.009, 11.1, 16.5),
)}


def bearing(name: str) -> Bearing:
    return CATALOGUE[name]
