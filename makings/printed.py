"""Printed: rollers, brackets and hub plates printed solid in `print.material` (PLA or
PETG) on an FDM printer, by the rules of `print.*`.

How each part prints, and why:
- a roller as two halves, each standing on its mid-plane face: every cup, bearing seat
  and step of its bore then opens upwards and its barrel narrows upwards, so nothing
  overhangs; the halves are bonded on their mid faces at assembly.  The stress along a
  roller's axis crosses its layers (and the bond), so its body is checked there;
- a bracket and a hub plate flat on the bed, as laser-cut plates lie: the fingers' and
  spokes' stresses run along the layers; the bracket's edge seats are horizontal holes
  whose tops the printer bridges; a spider's half flat, its mating face up, so that its
  seats' half-grooves open upwards;
- the covers in TPU, standing, as the machined wheel's.

Every printed dimension is held to `print.tolerance`, which the drawings state and
the axial chains and the Monte Carlo assume; bought parts keep `tolerances.*`.
Metal stays where a printed part would fail: the checks say so, by number.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from omniwheel.wheel.materials import PRINT_MATERIALS, Material
from omniwheel.wheel.spec import Spec, TolerancesSpec

PRINTED = ("roller", "bracket", "hub_plate", "spider")
# the tolerances.* a printed part's dimension sets: the rest (spacers, axles and pins, covers, a
# mecanum wheel's bent tabs) belong to parts made the same way either way
PRINTED_DIMENSIONS = ("roller_diameter", "axis_position", "roller_length", "seat_depth", "seat_face",
                      "dowel_position", "blind_depth")
LINE_WIDTH = 1.125  # a perimeter's width in nozzles: PrusaSlicer's default extrusion width


class Printed:
    name = "printed"

    def material(self, spec: Spec, part: str) -> Material:
        return PRINT_MATERIALS[spec.print.material]

    def density(self, spec: Spec, part: str) -> float:
        return self.material(spec, part).density_g_cm3

    def process(self, spec: Spec, part: str) -> str:
        return "printed in two halves" if part == "roller" else "printed"

    def stock(self, spec: Spec, part: str, size: tuple[float, ...]) -> str:
        m = spec.print
        how = "two halves, each on its mid-plane face" if part == "roller" else "flat"
        return (f"{m.material.upper()} filament, printed solid ({how}), {m.nozzle:g} mm nozzle, "
                f"{m.layer_height:g} mm layers, {m.perimeters} perimeters")

    def tolerances(self, spec: Spec) -> TolerancesSpec:
        t = spec.print.tolerance
        printed: dict[str, Any] = dict.fromkeys(PRINTED_DIMENSIONS, t)
        return dataclasses.replace(spec.tolerances, **printed)

    def tolerance_key(self, name: str) -> str:
        return "print.tolerance" if name in PRINTED_DIMENSIONS else f"tolerances.{name}"

    def general_tolerance(self, spec: Spec, part: str) -> str | None:
        return f"%%p{spec.print.tolerance:g} as printed"

    def drawing_note(self, spec: Spec, part: str, what: str, number: str) -> str:
        p = spec.print
        return {
            "made": f"printed solid in {p.material.upper()}, in two halves each standing on its mid face",
            "outline": f"printed flat, solid, {p.layer_height:g} mm layers, {p.perimeters} perimeters",
            "seats": "seats reamed to size after printing; halves bonded on their mid faces (epoxy) on a mandrel",
            "edges": "remove the brim and any elephant's foot at the mid face",
            "holes": "printed 0.2 under size, drilled and reamed H7",
            "keyway": "keyway printed to size, then filed to JS9",
            "grooves": "printed with the mating face up (the grooves open upwards), reamed with the halves clamped",
        }[what]

    def least_wall(self, spec: Spec) -> float:
        """The thinnest wall the printer makes of `print.perimeters` perimeters, mm."""
        return spec.print.perimeters * LINE_WIDTH * spec.print.nozzle

    def hardware(self, spec: Spec, chosen: dict[str, Any]) -> dict[str, Any]:
        """A printed seat's wall is at least the printer's least wall (`print.perimeters` of them),
        to the plate's faces too: the plate as thick as the axle and two such walls (to 0.5 mm)."""
        wall = max(chosen.get("bracket.wall", spec.bracket.wall), math.ceil(self.least_wall(spec) * 1000) / 1000)
        axle = chosen.get("axle.diameter", spec.axle.diameter)
        thick = max(chosen.get("bracket.thickness", spec.bracket.thickness), math.ceil((axle + 2 * wall) * 2) / 2)
        return chosen | {"bracket.wall": wall, "bracket.thickness": thick}

    def manufacturing_checks(self, layout: Any, structure: Any, rollers: dict) -> list:
        from omniwheel.checks.printing import print_checks

        return print_checks(layout, structure, rollers, self.least_wall(layout.spec))

    def printed(self, result: Any) -> list:
        """The covers in TPU; each roller's two halves, the brackets and the hub plates in the
        print material."""
        from omniwheel.export.printing import Printed as Item
        from omniwheel.export.printing import roller_half

        filament = result.spec.print.material.upper()
        out = []
        for p in result.parts:
            if p.name.endswith("_cover"):
                out.append(Item(p.name, p.part_number, p.title, p.mesh, p.quantity, "TPU"))
            elif p.name == "spider":  # its mating face up, so that the grooves open upwards
                flipped = p.mesh.copy()
                flipped.apply_transform(np.diag([1.0, -1.0, -1.0, 1.0]))
                out.append(Item(p.name, p.part_number, p.title, flipped, p.quantity, filament))
            elif p.name in PRINTED:
                out.append(Item(p.name, p.part_number, p.title, p.mesh, p.quantity, filament))
        for kind in result.rollers:
            p = result.part(f"roller_{kind}")
            out.append(Item(f"{p.name}_half", p.part_number, f"{p.title}: one half", roller_half(p.mesh),
                            2 * p.quantity, filament))
        return out

    def shop_files(self, result: Any) -> list:
        """The laser's files of the parts it does not print (a mecanum wheel's bent side plates)."""
        from omniwheel.export.tables import laser_files

        st = result.structure
        if st is None:
            return []
        return laser_files([lp for lp in result.layout.wheel_type.lasers(st, {p.name: p for p in result.parts})
                            if lp.name not in PRINTED])


MAKING = Printed()
