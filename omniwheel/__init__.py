"""omniwheel: parametric CAD, manufacturing and verification of omnidirectional wheels."""

from omniwheel.core.errors import DesignError, OmniwheelError, SpecError
from omniwheel.core.versions import OMNIWHEEL as __version__

__all__ = ["DesignError", "OmniwheelError", "SpecError", "__version__"]
