"""Every file of DIR/sim, as (relative path, bytes) pairs."""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

import trimesh

from omniwheel.export.collision import collision_model, wheel_json
from omniwheel.sim.mjcf import base_mjcf, example_mjcf, scene_mjcf, wheel_mjcf, wheel_test_rig_mjcf
from omniwheel.sim.model import ROBOT_NAME, base_description

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult


def _obj(mesh: trimesh.Trimesh) -> bytes:
    v = "".join(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in mesh.vertices.tolist())
    f = "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in mesh.faces.tolist())
    return ("# omniwheel collision hull, metres\n" + v + f).encode("ascii")


def simulator(result: BuildResult, drive: str = "duty"):
    """The base in MuJoCo, from the same model as DIR/sim: duty actuators for
    `omniwheel simulate`'s firmware model, or the shipped PI actuators (`speed`)."""
    from omniwheel.sim.experiments import Simulator

    model = result.collision or collision_model(result)
    return Simulator(base_description(result, model), model.stl_files, drive)


def sim_files(result: BuildResult) -> Iterator[tuple[str, Callable[[], bytes | str]]]:
    from omniwheel.sim.readme import sim_readme
    from omniwheel.sim.ros import mesh_names, package_files, package_name, package_paths
    from omniwheel.sim.sdf import base_sdf, model_config
    from omniwheel.sim.urdf import base_urdf
    from omniwheel.sim.usd import (
        EXAMPLE_USD,
        HUB_VISUAL,
        WHEEL_ASSET,
        base_usda,
        example_usda,
        hub_visual_usdc,
        scene_usda,
        wheel_usda,
    )

    # made on first use, so that listing the files costs nothing
    model = functools.cache(lambda: result.collision or collision_model(result))
    desc = functools.cache(lambda: base_description(result, model()))
    MESHES = mesh_names(result.layout.kinds)
    meshes = {name: (lambda name=name: model().stl_files[name]) for name in MESHES}  # sim/meshes, ROS 2, Gazebo
    load = result.spec.base.robot_mass / result.spec.base.wheels  # a wheel's mean share, for its rolling radius
    for name in MESHES:
        yield f"sim/meshes/{name}", meshes[name]
    for kind in result.layout.kinds:
        yield f"sim/meshes/roller_{kind}_hull.obj", (lambda k=kind: _obj(model().rollers[k].hull_m))
    yield "sim/wheel.json", lambda: json.dumps(wheel_json(result, model()), indent=2) + "\n"
    yield "sim/base.xml", lambda: base_mjcf(desc())
    yield "sim/scene.xml", lambda: scene_mjcf(desc())
    yield "sim/wheel_rig.xml", lambda: wheel_test_rig_mjcf(desc(), load)
    yield "sim/wheel.xml", lambda: wheel_mjcf(desc())
    yield "sim/example_four_wheel_robot.xml", lambda: example_mjcf(desc())
    yield "sim/base.urdf", lambda: base_urdf(desc())
    yield "sim/base.sdf", lambda: base_sdf(desc())
    # the ROS 2 description package and the Gazebo model, named after the robot
    pkg = f"sim/ros2/{package_name(ROBOT_NAME)}"
    texts = functools.cache(lambda: package_files(desc()))
    for rel in package_paths(ROBOT_NAME):
        yield f"{pkg}/{rel}", (lambda rel=rel: texts()[rel])
    for mesh in MESHES:
        yield f"{pkg}/meshes/{mesh}", meshes[mesh]
    gz = f"sim/gazebo/{ROBOT_NAME}"
    yield f"{gz}/model.config", lambda: model_config(desc())
    yield f"{gz}/model.sdf", lambda: base_sdf(desc(), meshes=f"model://{ROBOT_NAME}/meshes/", plugins=True)
    for mesh in MESHES:
        yield f"{gz}/meshes/{mesh}", meshes[mesh]
    yield "sim/usd/base.usda", lambda: base_usda(desc())
    yield "sim/usd/scene.usda", lambda: scene_usda(desc())
    yield f"sim/usd/{HUB_VISUAL}", lambda: hub_visual_usdc(desc())
    yield f"sim/usd/{WHEEL_ASSET}", lambda: wheel_usda(desc())
    yield f"sim/usd/{EXAMPLE_USD}", lambda: example_usda(desc())
    yield "sim/README.md", lambda: sim_readme(desc(), result)


def simulation_files(sim) -> list[tuple[str, Callable[[], bytes | str]]]:
    """DIR/simulation: the runs of `omniwheel simulate` (a `pipeline.SimulationResult`)."""
    from omniwheel.export.page import page_html
    from omniwheel.sim.plots import drive_png, errors_png, trajectories_png, wheels_png
    from omniwheel.sim.validation import validation_dict, validation_md

    doc = functools.cache(lambda: validation_dict(sim.description, sim.runs, sim.settings, sim.fidelity,
                                                  sim.build.report.vibration.ripple_pp_um, sim.errors,
                                                  sim.real_runs))
    pictures = [("trajectories.png", "the paths", lambda: trajectories_png(sim.runs)),
                ("errors.png", "the errors against the paper's bounds", lambda: errors_png(sim.runs)),
                ("wheels.png", "the wheels' speeds", lambda: wheels_png(sim.runs[0]))] if sim.runs else []
    pictures.append(("drive.png", "the drive", lambda: drive_png(sim.description.drive)))
    made = [(name, caption, functools.cache(make)) for name, caption, make in pictures]  # page and file alike
    files = [("simulation/validation.json", lambda: json.dumps(doc(), indent=1) + "\n"),
             ("simulation/README.md", lambda: validation_md(doc())),
             ("simulation/validation.html", lambda: page_html(
                 f"{sim.description.name}: the paper's experiments in MuJoCo", doc(),
                 "each run driven through the paper's firmware; the numbers are validation.json's, the method "
                 "README.md's", pictures=[(caption, make()) for _, caption, make in made]))]
    return files + [(f"simulation/{name}", make) for name, _, make in made]
