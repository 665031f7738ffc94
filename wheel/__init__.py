"""The wheel's spec, its ring of rollers and their layout, and the hardware catalogues (bearings, fasteners)."""

from omniwheel.wheel.layout import Junction, Layout, RollerPlacement, compute_layout
from omniwheel.wheel.spec import Spec, load_spec, spec_from_dict, spec_to_toml

__all__ = ["Junction", "Layout", "RollerPlacement", "Spec", "compute_layout", "load_spec",
           "spec_from_dict", "spec_to_toml"]
