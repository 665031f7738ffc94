"""Proof of the design: interference (python-fcl), the contact trace on the meshes, vibration, tolerances, the report.

The names below are loaded when first asked for: a module of this package that needs
neither python-fcl nor trimesh (the tolerances, vibration) imports neither."""

from importlib import import_module
from typing import Any

_WHERE = {"InterferenceReport": "interference", "Measurer": "interference", "check_interference": "interference",
          "Check": "report", "CheckReport": "report", "analyse_contact": "report", "run_checks": "report",
          "tolerance_ripple": "tolerance", "Vibration": "vibration", "vibration": "vibration"}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f"{__name__}.{_WHERE[name]}"), name)
