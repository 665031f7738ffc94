"""The wheel's section (the paper's Fig. 6) and the three-wheel base, as pictures.

The section is the wheel cut in its mid-plane, where every roller axis lies
(a double row: its first row's):
each placed body sliced there by manifold3d (exact on the meshes), filled by
material, beside a close-up of one junction.  The base is three wheels placed
as the kinematics places them, under a plate standing for the chassis.
"""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

import numpy as np

from omniwheel.core import csg
from omniwheel.export.pictures import ALUMINIUM, COVER, STEEL, Preview, Scene, _bodies, _placed

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult

BEARING = (0.30, 0.45, 0.70)
BRACKET = (0.55, 0.60, 0.68)
HATCH = {"bracket": "\\\\", "roller": "//"}  # the rollers' barrels, not their covers
CUT_Z = 1e-3  # mm off the mid-plane: no face of the wheel lies on the cut


def _hatch(part: str) -> str | None:
    barrel = part.startswith("roller_") and not part.endswith("_cover")
    return HATCH["roller"] if barrel else HATCH.get(part)


def section_loops(result: BuildResult) -> list[tuple[str, str, list[np.ndarray]]]:
    """(placement name, part name, loops) of every placed part the mid-plane cuts, in the wheel frame."""
    z = result.layout.rows[0].z_mm + CUT_Z
    out = []
    solids = {}
    for pl in result.assembly.placements:
        if pl.part.name not in solids:
            m = pl.part.mesh
            solids[pl.part.name] = csg.from_trimesh(m)
        cut = solids[pl.part.name].transform(pl.pose[:3, :]).slice(z)
        if not cut.is_empty():
            out.append((pl.name, pl.part.name, [np.asarray(p, dtype=float) for p in cut.to_polygons()]))
    return out


def _colour(part: str) -> tuple[float, float, float]:
    if part.endswith("_cover"):
        return COVER
    if part.startswith("bearing"):
        return BEARING
    if part == "bracket":
        return BRACKET
    if part.startswith("roller") or part in ("hub_plate", "boss_spacer", "boss_tube"):
        return ALUMINIUM
    return STEEL


def section_png(result: BuildResult, loops) -> bytes:
    """The whole wheel's mid-plane section and a close-up of junction 0."""
    from matplotlib.figure import Figure
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    fig = Figure(figsize=(14, 7), dpi=100)
    whole, close = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for name, part, polys in loops:
        verts, codes = [], []
        for p in polys:
            verts += [*p, p[0]]
            codes += [Path.MOVETO] + [Path.LINETO] * (len(p) - 1) + [Path.CLOSEPOLY]
        path = Path(np.array(verts), codes)
        for ax in (whole, close):  # as artists: the limits are set below, so no patch need grow them
            ax.add_artist(PathPatch(path, facecolor=_colour(part), edgecolor="black", lw=0.3,
                                    hatch=_hatch(part) if ax is close else None))
    R = result.layout.running_radius_mm
    whole.set_xlim(-1.05 * R, 1.05 * R)
    whole.set_ylim(-1.05 * R, 1.05 * R)
    # the close-up: round the part the wheel's type names (bracket 0 and the two rollers it holds,
    # or roller 0), shifted along x by its share of the span
    lay = result.layout
    near, shift, close_title = lay.wheel_type.section_close_up(lay)
    pts = np.vstack([p for name, _, polys in loops if name == near for p in polys])
    cx, cy = (pts.min(axis=0) + pts.max(axis=0)) / 2
    span = 0.75 * result.layout.roller(result.layout.kinds[0]).length_mm
    cx += shift * span
    close.set_xlim(cx - span, cx + span)
    close.set_ylim(cy - span, cy + span)
    rows = result.layout.rows
    plane = "its mid-plane" if len(rows) == 1 else f"the first row's mid-plane, z = {rows[0].z_mm:+g} mm"
    for ax, title in ((whole, f"section A-A: the wheel cut in {plane}"), (close, close_title)):
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=11)
        ax.set_xlabel("mm")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


class SectionPicture:
    """The section as a picture to write: sliced here (manifold), drawn by a worker (matplotlib)."""

    def __init__(self, result: BuildResult, loops: list | None = None) -> None:
        self.result = result
        self.loops = section_loops(result) if loops is None else loops

    def png(self) -> bytes:
        return section_png(self.result, self.loops)


def base_scene(result: BuildResult, preview: Preview) -> Scene:
    """The base's wheels where the kinematics puts them (the paper's three: wheel 1 at +60 deg, 2 at
    -60, 3 at 180), each axis radial, under a plate for the chassis."""
    from omniwheel.kinematics.base import wheel_angles_deg

    rollers = _bodies(preview)
    lay = result.layout
    wheel_items = [(_placed(rollers[r.kind], r.pose()), COVER) for r in lay.rollers]
    wheel_items += [(_placed(preview.mesh(pl.part.mesh), pl.pose), ALUMINIUM) for pl in result.assembly.placements
                    if pl.part.name == "hub_plate"]
    items = []
    Rw = lay.running_radius_mm
    Rb = result.spec.base.radius
    angles = wheel_angles_deg(result.spec.base.wheels)
    for deg in angles:
        p = math.radians(deg)
        axis = np.array([math.cos(p), math.sin(p), 0.0])  # the wheel's z: radial
        up = np.array([0.0, 0.0, 1.0])
        x = np.cross(up, axis)
        pose = np.eye(4)
        pose[:3, :3] = np.column_stack([x, up, axis])  # wheel x horizontal, y up, z radial
        pose[:3, 3] = [Rb * math.cos(p), Rb * math.sin(p), Rw]
        items += [(_placed(m, pose), rgb) for m, rgb in wheel_items]
    import trimesh

    plate = trimesh.creation.cylinder(radius=Rb + 20, height=8, sections=6)
    plate.apply_translation([0, 0, 2 * Rw + 20])
    items.append((plate, (0.3, 0.3, 0.32)))
    count = {3: "three", 4: "four"}.get(len(angles), str(len(angles)))
    return Scene(items, dict(title=f"the {count}-wheel base: wheels at {', '.join(f'{a:+g}' for a in angles)}"
                                   f" deg, {Rb:g} mm from the centre", elev=12, azim=-60, size_px=(1000, 800),
                             zoom=1.2))
