"""Headless pictures of parts: flat-shaded triangles drawn by matplotlib.

Good enough to see a part's shape (cups, fillets, covers) in a README or a
report without a viewer; not a substitute for opening the STL.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
import trimesh

_LIGHT = np.array([0.35, -0.55, 0.75])


def pyplot():
    """matplotlib.pyplot on the headless Agg backend, imported when a picture is
    drawn (it costs a quarter of a second to import)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _shade(mesh: trimesh.Trimesh, rgb: Sequence[float], view_dir: np.ndarray) -> np.ndarray:  # noqa: ARG001
    n = mesh.face_normals
    light = _LIGHT / np.linalg.norm(_LIGHT)
    lambert = np.clip(n @ light, 0.0, 1.0)
    k = 0.35 + 0.65 * lambert
    return np.clip(np.asarray(rgb)[None, :] * k[:, None], 0, 1)


def render_png(items: Sequence[tuple[trimesh.Trimesh, Sequence[float]]], title: str = "",
               elev: float = 20.0, azim: float = -60.0, size_px: tuple[int, int] = (1000, 700),
               labels: Sequence[tuple[Sequence[float], str]] = (), zoom: float = 1.3) -> bytes:
    """PNG bytes of the meshes (each with an RGB colour) seen from (elev, azim) degrees."""
    plt = pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    dpi = 100
    fig = plt.figure(figsize=(size_px[0] / dpi, size_px[1] / dpi), dpi=dpi)
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    e, a = np.radians(elev), np.radians(azim)
    view_dir = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    tris, colours = [], []
    for mesh, rgb in items:
        front = mesh.face_normals @ view_dir > 0  # closed meshes: back faces are hidden anyway
        tris.append(mesh.vertices[mesh.faces[front]])
        colours.append(_shade(mesh, rgb, view_dir)[front])
    tri = np.concatenate(tris)
    col = np.concatenate(colours)
    # painter's order: far triangles first
    depth = tri.mean(axis=1) @ view_dir
    order = np.argsort(depth)
    ax.add_collection3d(Poly3DCollection(tri[order], facecolors=col[order], edgecolors=col[order], linewidths=0.2))
    lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1), zoom=zoom)
    ax.view_init(elev=elev, azim=azim)
    ax.set_axis_off()
    for pos, text in labels:
        ax.text(*pos, text, fontsize=10, ha="center")
    if title:
        ax.set_title(title, fontsize=12)
    fig.subplots_adjust(0, 0, 1, 0.95)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()
