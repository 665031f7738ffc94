"""Headless pictures of parts: flat-shaded triangles drawn by matplotlib.

Good enough to see a part's shape (cups, fillets, covers) in a README or a
report without a viewer; not a substitute for opening the STL.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
import trimesh

from omniwheel.core.memo import remember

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


def _camera(elev: float, azim: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit vectors towards the viewer, to the picture's right and up, for a view from
    (elev, azim) degrees as matplotlib's 3-D axes take them."""
    e, a = np.radians(elev), np.radians(azim)
    towards = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    return towards, right, np.cross(towards, right)


class _Triangles:
    """Flat-shaded triangles, projected already, drawn in the order given (far ones first)
    by the renderer's own triangle filler in one call: no path per triangle."""

    def __init__(self, xy: np.ndarray, rgba: np.ndarray):
        self.xy, self.rgba = xy, rgba  # (n, 3, 2) data coordinates, (n, 4)

    def artist(self):
        from matplotlib.artist import Artist

        xy, rgba = self.xy, self.rgba

        class TriangleArtist(Artist):
            def draw(self, renderer):
                gc = renderer.new_gc()
                colours = np.repeat(rgba[:, None, :], 3, axis=1)
                renderer.draw_gouraud_triangles(gc, xy, colours, self.axes.transData.frozen())
                gc.restore()

        return TriangleArtist()


SPLIT_SHARE = 1 / 25  # of the scene's extent: longer triangles are split before the painter sorts them


def _split_long(tri: np.ndarray, col: np.ndarray, longest: float) -> tuple[np.ndarray, np.ndarray]:
    """Triangles with an edge over `longest` split in four at their edges' midpoints, again
    until none is: a long sliver sorted by its centre paints over what stands before its ends."""
    done_t, done_c = [], []
    for _ in range(8):
        edges = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2).max(axis=1)
        long = edges > longest
        done_t.append(tri[~long])
        done_c.append(col[~long])
        if not long.any():
            break
        t, c = tri[long], col[long]
        a, b, d = t[:, 0], t[:, 1], t[:, 2]
        ab, bd, da = (a + b) / 2, (b + d) / 2, (d + a) / 2
        tri = np.concatenate([np.stack(v, axis=1) for v in ((a, ab, da), (ab, b, bd), (da, bd, d), (ab, bd, da))])
        col = np.tile(c, (4, 1))
    else:
        done_t.append(tri)
        done_c.append(col)
    return np.concatenate(done_t), np.concatenate(done_c)


def render_png(items: Sequence[tuple[trimesh.Trimesh, Sequence[float]]], title: str = "",
               elev: float = 20.0, azim: float = -60.0, size_px: tuple[int, int] = (1000, 700),
               labels: Sequence[tuple[Sequence[float], str]] = (), zoom: float = 1.3) -> bytes:
    """PNG bytes of the meshes (each with an RGB colour) seen from (elev, azim) degrees,
    in parallel projection: each closed mesh's front faces, far ones first (the painter's
    order), projected here and filled by Agg in one call.  Kept by the meshes' content
    (`omniwheel.core.memo`): a rebuild whose parts did not change draws nothing."""
    key = ([(m, tuple(map(float, rgb))) for m, rgb in items], title, float(elev), float(azim), tuple(size_px),
           [(tuple(map(float, p)), t) for p, t in labels], float(zoom))
    return remember("picture", key, lambda: _render_png(items, title, elev, azim, size_px, labels, zoom))


def _render_png(items, title, elev, azim, size_px, labels, zoom) -> bytes:
    plt = pyplot()
    towards, right, up = _camera(elev, azim)
    tris, colours = [], []
    for mesh, rgb in items:
        front = mesh.face_normals @ towards > 0  # closed meshes: back faces are hidden anyway
        tris.append(mesh.vertices[mesh.faces[front]])
        colours.append(_shade(mesh, rgb, towards)[front])
    tri, col = _split_long(np.concatenate(tris), np.concatenate(colours),
                           float(np.ptp(np.concatenate(tris).reshape(-1, 3), axis=0).max()) * SPLIT_SHARE)
    order = np.argsort(tri.mean(axis=1) @ towards, kind="stable")
    tri, col = tri[order], col[order]
    xy = np.stack((tri @ right, tri @ up), axis=-1)
    dpi = 100
    fig = plt.figure(figsize=(size_px[0] / dpi, size_px[1] / dpi), dpi=dpi)
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.95))
    marks = np.array([[np.asarray(p, dtype=float) @ right, np.asarray(p, dtype=float) @ up] for p, _ in labels])
    points = np.concatenate([xy.reshape(-1, 2), marks.reshape(-1, 2)])  # the labels inside the picture too
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = (lo + hi) / 2
    # the picture fits the projected scene with a margin, `zoom` 1.3 leaving a fifth
    aspect = size_px[0] / (0.95 * size_px[1])
    hy = max((hi[1] - lo[1]) / 2, (hi[0] - lo[0]) / 2 / aspect) * 1.2 * 1.3 / zoom
    hx = hy * aspect
    ax.set_xlim(centre[0] - hx, centre[0] + hx)
    ax.set_ylim(centre[1] - hy, centre[1] + hy)
    ax.set_axis_off()
    rgba = np.concatenate([col, np.ones((len(col), 1))], axis=1)
    ax.add_artist(_Triangles(xy, rgba).artist())
    for (x, y), (_, text) in zip(marks, labels):
        ax.text(float(x), float(y), text, fontsize=10, ha="center")
    if title:
        fig.suptitle(title, fontsize=12, y=0.985)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()
