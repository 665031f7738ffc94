"""The fixed parts: roller brackets derived from free space, hub plates, axles."""

from omniwheel.bracket.axles import AxleDesign, axle_design
from omniwheel.bracket.hub import HubDesign, hub_design
from omniwheel.bracket.parts import StructureDesign, design_structure, structure_parts
from omniwheel.bracket.plate import BracketDesign, Seat, design_bracket

__all__ = ["AxleDesign", "BracketDesign", "HubDesign", "Seat", "StructureDesign", "axle_design",
           "design_bracket", "design_structure", "hub_design", "structure_parts"]
