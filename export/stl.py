"""Binary STL: little-endian, float32, millimetres (the header says so)."""

from __future__ import annotations

import numpy as np
import trimesh

# everything in STL is little-endian regardless of the machine that wrote it
_STL_DTYPE = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attr", "<u2")])


def stl_bytes(mesh: trimesh.Trimesh, name: str) -> bytes:
    header = f"omniwheel {name} units=mm".encode("ascii")[:80].ljust(80, b" ")
    faces = np.asarray(mesh.faces)
    data = np.zeros(len(faces), dtype=_STL_DTYPE)
    data["normal"] = mesh.face_normals
    data["vertices"] = mesh.vertices[faces]
    return header + np.uint32(len(faces)).astype("<u4").tobytes() + data.tobytes()
