"""3MF (3D Manufacturing Format) of the assembly, millimetres.

Each unique part is one mesh object; each placed part is a named component
object referencing it with its pose, so slicers list parts by name and the
meshes are stored once.  Written by hand rather than through trimesh so that
the file is byte-identical from run to run (no random UUIDs).
"""

from __future__ import annotations

import io
import zipfile

import numpy as np

from omniwheel.assembly.wheel import Assembly
from omniwheel.core.memo import remember

_CONTENT_TYPES = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
    '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
    '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
    "</Types>\n")
_RELS = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
    '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
    'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>'
    "</Relationships>\n")


def mesh_xml(vertices: np.ndarray, faces: np.ndarray) -> str:
    # one %-format over the whole array: the formatting loop runs in C
    v = ('<vertex x="%.6f" y="%.6f" z="%.6f"/>' * len(vertices)) % tuple(vertices.ravel().tolist())
    t = ('<triangle v1="%d" v2="%d" v3="%d"/>' * len(faces)) % tuple(faces.ravel().tolist())
    return f"<mesh><vertices>{v}</vertices><triangles>{t}</triangles></mesh>"


def transform_3mf(pose: np.ndarray) -> str:
    # 3MF stores the 3x4 affine row-major as m00 m01 m02 m10 ... m32 (row vectors, translation last)
    m = pose[:3, :3].T
    vals = [*m[0], *m[1], *m[2], *pose[:3, 3]]
    return " ".join(f"{x:.9g}" for x in vals)


def threemf_bytes(assembly: Assembly) -> bytes:
    """The assembled wheel as 3MF: each part's mesh once, each placement a component of it.
    Kept by the parts' meshes and the placements (`omniwheel.core.memo`)."""
    key = ([(p.name, p.part_number, p.mesh) for p in assembly.parts],
           [(pl.name, pl.part.name, pl.pose) for pl in assembly.placements])
    return remember("assembly-3mf", key, lambda: _threemf_bytes(assembly))


def _threemf_bytes(assembly: Assembly) -> bytes:
    objects = []
    ids = {}
    for i, part in enumerate(assembly.parts, start=1):
        ids[part.name] = i
        objects.append(f'<object id="{i}" name="{part.part_number} {part.name}" type="model">'
                       f"{mesh_xml(part.mesh.vertices, part.mesh.faces)}</object>")
    items = []
    next_id = len(assembly.parts) + 1
    for pl in assembly.placements:
        objects.append(f'<object id="{next_id}" name="{pl.name}" type="model"><components>'
                       f'<component objectid="{ids[pl.part.name]}" transform="{transform_3mf(pl.pose)}"/>'
                       "</components></object>")
        items.append(f'<item objectid="{next_id}"/>')
        next_id += 1
    return package_3mf("".join(objects), "".join(items))


_THUMBNAIL_REL = "http://schemas.openxmlformats.org/package/2006/relationships/metadata/thumbnail"


def package_3mf(resources: str, items: str, thumbnail: bytes | None = None, title: str = "") -> bytes:
    """The 3MF package (zip) of one model: its resources and build items, and a PNG thumbnail."""
    meta = '<metadata name="Application">omniwheel</metadata>'
    if title:
        meta += f'<metadata name="Title">{title}</metadata>'
    model = ('<?xml version="1.0" encoding="UTF-8"?>\n'
             '<model unit="millimeter" xml:lang="en-US" '
             'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
             f"{meta}<resources>{resources}</resources><build>{items}</build></model>\n")
    rels = _RELS
    types = _CONTENT_TYPES
    files = [("3D/3dmodel.model", model)]
    if thumbnail is not None:
        rels = rels.replace("</Relationships>", f'<Relationship Target="/Metadata/thumbnail.png" Id="rel1" '
                                                f'Type="{_THUMBNAIL_REL}"/></Relationships>')
        types = types.replace("</Types>", '<Default Extension="png" ContentType="image/png"/></Types>')
        files.append(("Metadata/thumbnail.png", thumbnail))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in (("[Content_Types].xml", types), ("_rels/.rels", rels), *files):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            # the quickest deflate: the mesh XML shrinks 4.4 x at level 1, 5.6 x at 6 in four times the time
            # (a ZipInfo takes the level given here, not the ZipFile's)
            z.writestr(info, data, compresslevel=1)
    return buf.getvalue()
