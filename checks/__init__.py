"""Proof of the design: interference (python-fcl), contact trace, vibration, tolerances, the report."""

from omniwheel.checks.contact import ContactTrace, SupportModel, contact_trace
from omniwheel.checks.interference import InterferenceReport, Measurer, check_interference
from omniwheel.checks.report import Check, CheckReport, analyse_contact, run_checks
from omniwheel.checks.tolerance import tolerance_ripple
from omniwheel.checks.vibration import Vibration, vibration

__all__ = ["Check", "CheckReport", "ContactTrace", "InterferenceReport", "Measurer", "SupportModel", "Vibration",
           "analyse_contact", "check_interference", "contact_trace", "run_checks", "tolerance_ripple", "vibration"]
