"""The wheel's spec and layout (and, later, its assembly)."""

from .layout import Junction, Layout, RollerPlacement, compute_layout
from .spec import Spec, load_spec, spec_from_dict, spec_to_toml

__all__ = ["Junction", "Layout", "RollerPlacement", "Spec", "compute_layout", "load_spec",
           "spec_from_dict", "spec_to_toml"]
