"""The rollers as shop parts: the turned barrels and their cover sleeves."""

from __future__ import annotations

from ..meshing import to_trimesh
from ..part import Part
from ..wheel.layout import Layout
from .solids import roller_solids

PART_NUMBERS = {"big": "OW-101", "small": "OW-102", "big_cover": "OW-111", "small_cover": "OW-112"}


def roller_parts(layout: Layout) -> list[Part]:
    parts = []
    pairs = layout.spec.wheel.pairs
    for kind in ("big", "small"):
        solids = roller_solids(layout, kind)
        parts.append(Part(
            name=f"roller_{kind}", part_number=PART_NUMBERS[kind],
            title=f"{kind} roller, turned barrel", material="aluminium 6082",
            quantity=pairs, mesh=to_trimesh(solids.metal),
            exact_volume_mm3=solids.design.metal_volume()))
        if solids.cover is not None:
            parts.append(Part(
                name=f"roller_{kind}_cover", part_number=PART_NUMBERS[f"{kind}_cover"],
                title=f"{kind} roller cover sleeve, {layout.spec.wheel.cover:g} mm",
                material="polyurethane", quantity=pairs, mesh=to_trimesh(solids.cover),
                exact_volume_mm3=solids.design.cover_volume()))
    return parts
