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


PREVIEW_TOLERANCE = 0.05  # mm: pictures do not need the shop's tessellation


def _preview_rollers(result: "BuildResult") -> dict[str, trimesh.Trimesh]:
    from ..rollers.solids import roller_solids
    from ..wheel.layout import compute_layout

    coarse = compute_layout(result.spec.replace(mesh__tolerance=max(PREVIEW_TOLERANCE, result.spec.mesh.tolerance)))
    return {k: to_trimesh(roller_solids(coarse, k).body) for k in ("big", "small")}


def _placed(mesh: trimesh.Trimesh, pose: np.ndarray) -> trimesh.Trimesh:
    m = mesh.copy()
    m.apply_transform(pose)
    return m


def wheel_png(result: "BuildResult") -> bytes:
    """The assembled wheel: covered rollers, brackets, hub plates."""
    rollers = _preview_rollers(result)
    items = [(_placed(rollers[r.kind], r.pose()), COVER) for r in result.layout.rollers]
    for pl in result.assembly.placements:
        if pl.part.name in ("bracket", "hub_plate"):
            items.append((_placed(pl.part.mesh, pl.pose), ALUMINIUM))
    lay = result.layout
    return render_png(items, title=f"omniwheel: {2 * lay.running_radius_mm:g} mm wheel, "
                      f"{len(lay.rollers)} rollers, mass {result.assembly.mass_properties().mass_kg:.2f} kg",
                      elev=35, azim=-60, size_px=(900, 800), zoom=1.25)


def bracket_png(result: "BuildResult") -> bytes:
    """Junction 0 seen from above the wheel: the bracket between the lower halves
    of its two rollers, the axles in their seats."""
    import manifold3d as m3

    j = result.layout.junctions[0]
    to_j = np.linalg.inv(j.pose())
    rollers = _preview_rollers(result)
    items = []
    for i in j.rollers:
        r = result.layout.rollers[i]
        m = _placed(rollers[r.kind], to_j @ r.pose())
        solid = m3.Manifold(m3.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                    tri_verts=np.asarray(m.faces, dtype=np.uint32)))
        items.append((to_trimesh(solid.trim_by_plane((0.0, 0.0, -1.0), 0.0)), COVER))
        items.append((_placed(result.part(f"axle_{r.kind}").mesh, to_j @ r.pose()), (0.45, 0.45, 0.5)))
    items.append((result.part("bracket").mesh, ALUMINIUM))
    return render_png(items, title="roller bracket in its place (junction 0, rollers cut at the mid-plane)",
                      elev=60, azim=-100, size_px=(900, 800), zoom=1.1)
