"""Roller profiles and solids: barrel-shaped, turned, covered rollers."""

from .profile import BarrelCurve
from .solids import RollerDesign, RollerSolids, roller_design, roller_solids

__all__ = ["BarrelCurve", "RollerDesign", "RollerSolids", "roller_design", "roller_solids"]
