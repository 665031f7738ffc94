"""Binary glTF (GLB) of the assembly for viewers.

glTF is metres with +Y up; the wheel frame is millimetres with +Z along the
wheel axis.  Each node's transform is mapped here, in one place:
G = C @ pose, C = scale 1/1000 then rotate -90 deg about x (Z-up to Y-up,
glTF 2.0 spec section 3.4).
"""

from __future__ import annotations

import numpy as np
import trimesh

from ..wheel.assembly import Assembly

Z_UP_MM_TO_Y_UP_M = np.array([[1e-3, 0, 0, 0], [0, 0, 1e-3, 0], [0, -1e-3, 0, 0], [0, 0, 0, 1]], dtype=float)

_COLOURS = {"aluminium": (185, 190, 200, 255), "polyurethane": (215, 110, 50, 255),
            "stainless": (120, 120, 130, 255)}


def glb_bytes(assembly: Assembly) -> bytes:
    scene = trimesh.Scene()
    meshes = {}
    for part in assembly.parts:
        m = part.mesh.copy()
        colour = next((c for k, c in _COLOURS.items() if part.material.startswith(k)), (200, 200, 200, 255))
        m.visual = trimesh.visual.ColorVisuals(m, face_colors=np.tile(colour, (len(m.faces), 1)))
        meshes[part.name] = m
    for pl in assembly.placements:
        scene.add_geometry(meshes[pl.part.name], node_name=pl.name, geom_name=pl.part.name,
                           transform=Z_UP_MM_TO_Y_UP_M @ pl.pose)
    return scene.export(file_type="glb")
