"""Roller profiles and solids: barrel-shaped, turned, covered rollers."""

from omniwheel.rollers.profile import BarrelCurve
from omniwheel.rollers.solids import RollerDesign, RollerSolids, roller_design, roller_solids

__all__ = ["BarrelCurve", "RollerDesign", "RollerSolids", "roller_design", "roller_solids"]
