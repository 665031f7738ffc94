"""omniwheel: parametric CAD, manufacturing and verification of omnidirectional wheels."""

from pathlib import Path as _Path


def _checkout() -> list[str]:
    """In a checkout the stage folders (core/, wheel/, ...) stand beside this one, and the
    installed package maps them in (pyproject's package-dir).  When the checkout itself is on
    sys.path (`python -m pytest` or a script run in it), this folder is found first: let its
    subpackages be found beside it too.  Installed, there is no checkout, and nothing changes."""
    here = _Path(__file__).resolve().parent
    root = here.parent
    if (root / "pyproject.toml").is_file() and (root / "core" / "errors.py").is_file() and here.name == "omniwheel":
        return [str(root)]
    return []


__path__ = [*__path__, *_checkout()]  # noqa: F821 (a package's own search path)

from omniwheel.core.errors import DesignError, OmniwheelError, SpecError  # noqa: E402
from omniwheel.core.versions import OMNIWHEEL as __version__  # noqa: E402

__all__ = ["DesignError", "OmniwheelError", "SpecError", "__version__"]
