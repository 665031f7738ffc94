"""The ways of making a wheel (`wheel.making`): what the stages ask of the way a wheel is
made instead of asking which it is (`omniwheel.wheel.registry` names them).

A way of making says what its parts are made of, how (turned, laser cut, printed),
what the shop starts from, which tolerances its drawings state (and so which the
checks assume), which parts go on the print plates, and the rules of its process as
checks.  The ways live in `omniwheel.makings`, above every stage, as the wheel types
do; the registry names them by module and loads one only when a spec asks for it.

Parts are named as the stages name them: "roller" (every kind of roller's body),
"bracket" and "hub_plate" (an in-plane wheel's carrier).  Bought parts (bearings,
fasteners, pins) and a mecanum wheel's bent side plates are the same whatever the
way: they are not asked for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from omniwheel.wheel.materials import Material
    from omniwheel.wheel.spec import Spec, TolerancesSpec

MADE = ("roller", "bracket", "hub_plate")  # the parts a way of making decides (a spider is made as a bracket)
# the carriers' plate parts, by name: what the pictures draw in aluminium, the simulators show as
# the hub's visuals, and the page names for a plate's checks
PLATE_PARTS = ("bracket", "hub_plate", "side_plate", "spider")


class Making(Protocol):
    name: str  # its `wheel.making`

    # --- what the parts are (omniwheel.wheel, .rollers, .bracket) -------------------------
    def material(self, spec: Spec, part: str) -> Material:
        """The material `part` (one of MADE) is made of: what the strength checks take."""
    def density(self, spec: Spec, part: str) -> float:
        """Its density, g/cm3, for the masses."""
    def process(self, spec: Spec, part: str) -> str:
        """How it is made, in its title: "turned", "laser cut", "printed"."""
    def stock(self, spec: Spec, part: str, size: tuple[float, ...]) -> str:
        """What the shop starts from for a part of this size (a roller: diameter, length;
        a plate: thickness, blank width, blank depth)."""
    def tolerances(self, spec: Spec) -> TolerancesSpec:
        """The limits its drawings state, which the axial chains and the Monte Carlo assume."""
    def tolerance_key(self, name: str) -> str:
        """The spec key that sets `tolerances()`'s field `name`, for a refusal to name."""
    def general_tolerance(self, spec: Spec, part: str) -> str | None:
        """What holds a drawing's sizes that state no limit of their own (None: ISO 2768-mK)."""
    def drawing_note(self, spec: Spec, part: str, what: str, number: str) -> str:
        """How `part` is made, as its drawing says it: `what` is "outline" (a plate's, `number`
        its laser file), "made" (a roller's), "seats" (a roller's bearing seats' form and finish),
        "edges", "holes" (a plate's reamed holes), "keyway" or "grooves" (a spider half's seats)."""

    def hardware(self, spec: Spec, chosen: dict[str, Any]) -> dict[str, Any]:
        """The hardware `omniwheel design` sets for the wheel's size (`omniwheel.wheel.hardware`),
        as this way of making needs it."""

    # --- the checks (omniwheel.checks) ------------------------------------------------------
    def manufacturing_checks(self, layout: Any, structure: Any, rollers: dict) -> list:
        """Its process's rules as checks, beside the wheel type's own."""

    # --- the shop's files (omniwheel.export) --------------------------------------------
    def printed(self, result: Any) -> list:
        """(name, part number, title, mesh, quantity, filament) of everything printed, as it
        prints (a printed roller as its two halves)."""
    def shop_files(self, result: Any) -> list:
        """(file, maker) of its process's own files: laser DXF, turning profiles."""
