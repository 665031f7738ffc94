"""Proof of the design: interference (python-fcl), contact trace, vibration, tolerances, the report."""

from .contact import ContactTrace, SupportModel, contact_trace
from .interference import InterferenceReport, Measurer, check_interference
from .report import Check, CheckReport, analyse_contact, run_checks
from .tolerance import tolerance_ripple
from .vibration import Vibration, vibration

__all__ = ["Check", "CheckReport", "ContactTrace", "InterferenceReport", "Measurer", "SupportModel", "Vibration",
           "analyse_contact", "check_interference", "contact_trace", "run_checks", "tolerance_ripple", "vibration"]
