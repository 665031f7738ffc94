"""Every file of DIR/sim, as (relative path, bytes) pairs."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Callable, Iterator

import trimesh

from ..export.collision import collision_model, wheel_json
from ..export.stl import stl_bytes
from .mjcf import base_mjcf, scene_mjcf, wheel_test_rig_mjcf
from .model import base_description

if TYPE_CHECKING:
    from ..pipeline import BuildResult


def _obj(mesh: trimesh.Trimesh) -> bytes:
    v = "".join(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in mesh.vertices.tolist())
    f = "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in mesh.faces.tolist())
    return ("# omniwheel collision hull, metres\n" + v + f).encode("ascii")


def sim_files(result: "BuildResult") -> Iterator[tuple[str, Callable[[], bytes | str]]]:
    from .readme import sim_readme
    from .ros import ros_controller_yaml
    from .sdf import base_sdf
    from .urdf import base_urdf

    model = collision_model(result)
    d = base_description(result, model)
    load = result.spec.base.robot_mass / 3
    for kind, c in model.rollers.items():
        yield f"sim/meshes/roller_{kind}_hull.stl", (lambda c=c, k=kind: stl_bytes(c.hull_m, f"roller_{k}_hull m"))
        yield f"sim/meshes/roller_{kind}_hull.obj", (lambda c=c: _obj(c.hull_m))
    yield "sim/meshes/wheel_hub_visual.stl", lambda: stl_bytes(model.hub_visual_m, "wheel_hub_visual m")
    yield "sim/wheel.json", lambda: json.dumps(wheel_json(result, model), indent=2) + "\n"
    yield "sim/base.xml", lambda: base_mjcf(d)
    yield "sim/scene.xml", lambda: scene_mjcf(d)
    yield "sim/wheel_rig.xml", lambda: wheel_test_rig_mjcf(d, load)
    yield "sim/base.urdf", lambda: base_urdf(d)
    yield "sim/base.sdf", lambda: base_sdf(d)
    yield "sim/omni_wheel_drive_controller.yaml", lambda: ros_controller_yaml(d)
    yield "sim/README.md", lambda: sim_readme(d, result)
