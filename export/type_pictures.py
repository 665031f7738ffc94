"""Each wheel type of the paper's Fig. 1 drawn as its rollers stand (`omniwheel
compare`'s wheels.png): the running surfaces exactly as traced, revolved at a
picture's tolerance, with the rollers' carriers drawn as plain discs (one per
row for the omni types, two side plates for mecanum), which only locate them."""

from __future__ import annotations

import io

import numpy as np
import trimesh

from omniwheel.export.collision import profile_hull, roller_frame
from omniwheel.export.plots import _png
from omniwheel.export.render import pyplot, render_png
from omniwheel.wheel.registry import wheel_type
from omniwheel.wheel.types import WheelSurfaces

PICTURE_MM = 0.2  # chords of the picture's rollers
COVER = (0.85, 0.45, 0.2)
CARRIER = (0.6, 0.63, 0.7)


def _carriers(wheel: WheelSurfaces) -> list[trimesh.Trimesh]:
    centres = np.array([r.centre for r in wheel.rollers])
    inner = float(np.min(np.linalg.norm(centres[:, :2], axis=1))) - float(max(r.profile[:, 1].max()
                                                                                for r in wheel.rollers))
    zs, t, radius = wheel_type(wheel.type).carrier_discs(wheel, centres, inner)
    return [trimesh.creation.cylinder(radius=radius, height=t, sections=96).apply_translation((0, 0, z)) for z in zs]


def type_wheel_png(wheel: WheelSurfaces, title: str) -> bytes:
    cache: dict[bytes, trimesh.Trimesh] = {}
    items = []
    for r in wheel.rollers:
        key = r.profile.tobytes()
        if key not in cache:
            cache[key] = profile_hull(r.profile, PICTURE_MM)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = roller_frame(np.asarray(r.centre, float), np.asarray(r.axis, float)), r.centre
        items.append((cache[key].copy().apply_transform(T), COVER))
    items += [(c, CARRIER) for c in _carriers(wheel)]
    return render_png(items, title=title, elev=25, azim=-60, size_px=(640, 540), zoom=1.45)


def wheel_types_picture(wheels: dict[str, WheelSurfaces]) -> bytes:
    """The types side by side, each as its rollers stand round its carriers."""
    plt = pyplot()
    n = len(wheels)
    cols = min(n, 2)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.4 * rows + 0.4), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_axis_off()
    for ax, (name, w) in zip(axes.flat, wheels.items()):
        title = f"{name}: {len(w.rollers)} rollers"
        ax.imshow(plt.imread(io.BytesIO(type_wheel_png(w, ""))))
        ax.set_title(title, fontsize=11)
        ax.set_axis_off()
    fig.suptitle(f"the wheel types at {2 * next(iter(wheels.values())).running_radius_mm:g} mm: rollers as traced, "
                 "carriers drawn as plain discs", fontsize=11)
    fig.tight_layout()
    return _png(fig)
