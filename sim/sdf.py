"""SDF 1.9 of the base (Gazebo): the same bodies and joints as the URDF, each
pose relative to its parent link, per-roller continuous joints."""

from __future__ import annotations

import numpy as np

from .model import BaseDescription, pose6


def _pose(pos, R, rel: str | None = None) -> str:
    attr = f' relative_to="{rel}"' if rel else ""
    return f"<pose{attr}>{pose6(pos, R)}</pose>"


def _inertial(b) -> str:
    inertia = "".join(f"<{k}>{v:.9g}</{k}>" for k, v in b.components.items())
    return f"<inertial>{_pose(b.com_m, np.eye(3))}<mass>{b.mass_kg:.9g}</mass><inertia>{inertia}</inertia></inertial>"


def base_sdf(d: BaseDescription) -> str:
    eye = np.eye(3)
    friction = (f"<surface><friction><ode><mu>{d.friction:g}</mu><mu2>{d.friction:g}</mu2></ode></friction>"
                "</surface>")
    out = ['<?xml version="1.0"?>', '<sdf version="1.9">', f'  <model name="{d.name}">',
           f'    <link name="base_link">{_inertial(d.body)}',
           f'      <visual name="body">{_pose((0, 0, 2 * d.running_radius_m + 0.01), eye)}<geometry><cylinder>'
           f"<radius>{d.body_radius_m:.6g}</radius><length>0.02</length></cylinder></geometry></visual>",
           "    </link>"]
    for w in d.wheels:
        out += [f'    <link name="{w.name}">{_pose(w.pos_m, w.rotation, "base_link")}'
                f"{_inertial(d.collision.hub_inertia)}",
                '      <visual name="hub"><geometry><mesh><uri>meshes/wheel_hub_visual.stl</uri></mesh></geometry>'
                "</visual>",
                "    </link>",
                f'    <joint name="{w.name}_joint" type="continuous"><parent>base_link</parent>'
                f"<child>{w.name}</child><axis><xyz>0 0 1</xyz></axis></joint>"]
        for r in d.rollers:
            name = f"{w.name}_{r.name}"
            mesh = f"<geometry><mesh><uri>meshes/roller_{r.kind}_hull.stl</uri></mesh></geometry>"
            out += [f'    <link name="{name}">{_pose(r.pos_m, r.rotation, w.name)}'
                    f"{_inertial(d.collision.rollers[r.kind].inertia)}",
                    f'      <visual name="cover">{mesh}</visual><collision name="running_surface">{mesh}'
                    f"{friction}</collision>",
                    "    </link>",
                    f'    <joint name="{name}_joint" type="continuous"><parent>{w.name}</parent>'
                    f"<child>{name}</child><axis><xyz>0 0 1</xyz></axis></joint>"]
    out += ["  </model>", "</sdf>", ""]
    return "\n".join(out)
