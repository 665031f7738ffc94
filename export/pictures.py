"""The pictures a build writes beside its files."""

from __future__ import annotations

from typing import TYPE_CHECKING

import manifold3d as m3
import numpy as np
import trimesh

from ..meshing import to_trimesh
from .render import render_png

if TYPE_CHECKING:
    from ..pipeline import BuildResult

ALUMINIUM = (0.72, 0.75, 0.80)
COVER = (0.85, 0.45, 0.20)


def cutaway(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """The mesh with the quarter x > 0, y < 0 removed, to show bores and cups."""
    solid = m3.Manifold(m3.Mesh(vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
                                tri_verts=np.asarray(mesh.faces, dtype=np.uint32)))
    big = float(np.abs(mesh.bounds).max()) * 2 + 1
    quarter = m3.Manifold.cube([big, big, 2 * big]).translate([0, -big, -big])
    return to_trimesh(solid - quarter)


def rollers_png(result: "BuildResult") -> bytes:
    """Both roller kinds, covered, cut open a quarter, standing on their axes."""
    items, labels = [], []
    offset = 0.0
    for kind in ("big", "small"):
        metal = result.part(f"roller_{kind}").mesh
        names = [(metal, ALUMINIUM)]
        cover_name = f"roller_{kind}_cover"
        if any(p.name == cover_name for p in result.parts):
            names.append((result.part(cover_name).mesh, COVER))
        for mesh, rgb in names:
            m = cutaway(mesh)
            m.apply_translation([0, offset, 0])
            items.append((m, rgb))
        labels.append(((0, offset, -metal.bounds[1][2] - 8), f"{kind}: {result.layout.roller(kind).metal_diameter_mm:g} x {result.layout.roller(kind).length_mm:g} mm"))
        offset += metal.extents[0] / 2 + 40
    return render_png(items, title="omniwheel rollers (aluminium, cover sleeve), quarter cut away",
                      elev=15, azim=-35, labels=labels)
