"""Machined, the APR's way: rollers turned from aluminium 6082-T6 bar, brackets and hub
plates laser cut from its plate (a bracket printed in ABS if `materials.bracket` asks,
the paper's first prototype), their holes drilled and reamed to the turned and drilled
tolerances of `tolerances.*`."""

from __future__ import annotations

import math
from typing import Any

from omniwheel.wheel.materials import ALUMINIUM_6082_T6, BRACKET_MATERIALS, Material
from omniwheel.wheel.spec import Spec, TolerancesSpec


class Machined:
    name = "machined"

    def material(self, spec: Spec, part: str) -> Material:
        return BRACKET_MATERIALS[spec.materials.bracket] if part == "bracket" else ALUMINIUM_6082_T6

    def density(self, spec: Spec, part: str) -> float:
        m = self.material(spec, part)
        return spec.materials.aluminium_density if m is ALUMINIUM_6082_T6 else m.density_g_cm3

    def process(self, spec: Spec, part: str) -> str:
        return "turned" if part == "roller" else "laser cut"

    def stock(self, spec: Spec, part: str, size: tuple[float, ...]) -> str:
        if part == "roller":  # round bar: the next 5 mm size with 2 mm to turn off, 5 mm to part off
            diameter, length = size
            return f"aluminium round bar D{5 * math.ceil((diameter + 2) / 5):g} x {math.ceil(length + 5):g} mm"
        thickness, x, y = size
        return f"{thickness:g} mm aluminium plate, blank {math.ceil(x + 4)} x {math.ceil(y + 4)} mm"

    def tolerances(self, spec: Spec) -> TolerancesSpec:
        return spec.tolerances

    def tolerance_key(self, name: str) -> str:
        return f"tolerances.{name}"

    def general_tolerance(self, spec: Spec, part: str) -> str | None:
        return None

    def drawing_note(self, spec: Spec, part: str, what: str, number: str) -> str:
        return {
            "made": "turned from bar",
            "outline": f"laser DXF {number}",
            "seats": "seats coaxial within %%c0.01, their shoulders square to the axis within 0.01, Ra 0.8",
            "edges": "break sharp edges 0.2 unless dimensioned",
            "holes": "laser pilot, drill and ream H7",
            "keyway": "keyway broached",
            "grooves": "milled with a ball-nosed cutter of its diameter along the axis, ends square",
        }[what]

    def hardware(self, spec: Spec, chosen: dict[str, Any]) -> dict[str, Any]:
        return chosen  # the rules are the machined wheel's

    def manufacturing_checks(self, layout: Any, structure: Any, rollers: dict) -> list:
        return []  # the laser's and the lathe's rules are the wheel type's own (omniwheel.checks.manufacture)

    def printed(self, result: Any) -> list:
        """The covers, in TPU; a bracket, if printed in ABS."""
        from omniwheel.export.printing import Printed as Item

        out = [Item(p.name, p.part_number, p.title, p.mesh, p.quantity, "TPU") for p in result.parts
               if p.name.endswith("_cover")]
        if result.spec.materials.bracket == "abs":
            out += [Item(p.name, p.part_number, p.title, p.mesh, p.quantity, "ABS") for p in result.parts
                    if p.name == "bracket"]
        return out

    def shop_files(self, result: Any) -> list:
        from omniwheel.export.dxf import turning_profile_dxf
        from omniwheel.export.tables import laser_files

        out: list = []
        st = result.structure
        if st is not None:  # a wheel of rollers alone (`check` on a design that cannot be built) has no plates
            wtype = result.layout.wheel_type
            out += laser_files(wtype.lasers(st, {p.name: p for p in result.parts}))
            out += wtype.shop_tables(result)
        num = {p.name: p.part_number for p in result.parts}
        for kind, rs in result.rollers.items():
            out.append((f"turning/roller_{kind}_profile.dxf",
                        (lambda rs=rs, k=kind: turning_profile_dxf(rs.design, num[f"roller_{k}"]))))
        return out


MAKING = Machined()
