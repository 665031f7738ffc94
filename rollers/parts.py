"""The rollers as shop parts: the turned barrels and their cover sleeves."""

from __future__ import annotations

import math

from omniwheel.core.csg import to_trimesh
from omniwheel.core.part import Part
from omniwheel.rollers.solids import RollerSolids
from omniwheel.wheel.layout import Layout

PART_NUMBERS = ("OW-101", "OW-102")  # the ring's module and insert kinds (big, small)
COVER_NUMBERS = ("OW-111", "OW-112")


def bar_stock(diameter: float, length: float) -> str:
    """Round bar a lathe starts from: the next 5 mm size with 2 mm to turn off, 5 mm to part off."""
    bar = 5 * math.ceil((diameter + 2) / 5)
    return f"aluminium round bar D{bar:g} x {math.ceil(length + 5):g} mm"


def roller_parts(layout: Layout, solids: dict[str, RollerSolids]) -> list[Part]:
    parts = []
    spec = layout.spec
    pairs = layout.ring.per_kind
    for i, k in enumerate(layout.ring.kinds):
        kind = k.name
        rs = solids[kind]
        placement = layout.roller(kind)
        parts.append(Part(
            name=f"roller_{kind}", part_number=PART_NUMBERS[i],
            title=f"{k.title}, turned barrel", material="aluminium 6082-T6",
            density_g_cm3=spec.materials.aluminium_density, quantity=pairs,
            mesh=to_trimesh(rs.metal), exact_volume_mm3=rs.design.metal_volume(),
            stock=bar_stock(placement.metal_diameter_mm, placement.length_mm)))
        if rs.cover is not None:
            parts.append(Part(
                name=f"roller_{kind}_cover", part_number=COVER_NUMBERS[i],
                title=f"{k.title} cover sleeve, {spec.wheel.cover:g} mm",
                material="polyurethane", density_g_cm3=spec.materials.cover_density, quantity=pairs,
                mesh=to_trimesh(rs.cover), exact_volume_mm3=rs.design.cover_volume(),
                stock=f"{spec.wheel.cover:g} mm adherent plastic on the barrel"))
    return parts
