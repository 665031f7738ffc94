"""omniwheel: parametric CAD, manufacturing and verification of omnidirectional wheels."""

from .errors import DesignError, OmniwheelError, SpecError

__version__ = "0.1.0"
__all__ = ["DesignError", "OmniwheelError", "SpecError"]
