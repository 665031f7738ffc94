"""URDF of the base: continuous joints for the wheels and every roller, SI units,
REP 103 axes (x forward, y left, z up).  Mesh paths are relative to the file."""

from __future__ import annotations

import numpy as np

from .model import BaseDescription, pose6


def _origin(pos, R) -> str:
    v = pose6(pos, R).split()
    return f'<origin xyz="{" ".join(v[:3])}" rpy="{" ".join(v[3:])}"/>'


def _inertial(b) -> str:
    inertia = " ".join(f'{k}="{v:.9g}"' for k, v in b.components.items())
    return (f'<inertial>{_origin(b.com_m, np.eye(3))}'
            f'<mass value="{b.mass_kg:.9g}"/><inertia {inertia}/></inertial>')


def base_urdf(d: BaseDescription) -> str:
    eye = np.eye(3)
    out = ['<?xml version="1.0"?>', f'<robot name="{d.name}">',
           '  <material name="cover"><color rgba="0.85 0.45 0.2 1"/></material>',
           '  <material name="aluminium"><color rgba="0.72 0.75 0.8 1"/></material>',
           f'  <link name="base_link">{_inertial(d.body)}',
           f'    <visual>{_origin((0, 0, 2 * d.running_radius_m + 0.01), eye)}<geometry>'
           f'<cylinder radius="{d.body_radius_m:.6g}" length="0.02"/></geometry></visual>',
           "  </link>"]
    for w in d.wheels:
        out += [f'  <link name="{w.name}">{_inertial(d.collision.hub_inertia)}',
                '    <visual><geometry><mesh filename="meshes/wheel_hub_visual.stl"/></geometry>'
                '<material name="aluminium"/></visual>',
                "  </link>",
                f'  <joint name="{w.name}_joint" type="continuous"><parent link="base_link"/>'
                f'<child link="{w.name}"/>{_origin(w.pos_m, w.rotation)}<axis xyz="0 0 1"/></joint>']
        for r in d.rollers:
            mesh = f'<geometry><mesh filename="meshes/roller_{r.kind}_hull.stl"/></geometry>'
            name = f"{w.name}_{r.name}"
            out += [f'  <link name="{name}">{_inertial(d.collision.rollers[r.kind].inertia)}',
                    f'    <visual>{mesh}<material name="cover"/></visual><collision>{mesh}</collision>',
                    "  </link>",
                    f'  <joint name="{name}_joint" type="continuous"><parent link="{w.name}"/>'
                    f'<child link="{name}"/>{_origin(r.pos_m, r.rotation)}<axis xyz="0 0 1"/></joint>',
                    f'  <gazebo reference="{name}"><mu1>{d.friction:g}</mu1><mu2>{d.friction:g}</mu2></gazebo>']
    out += ["</robot>", ""]
    return "\n".join(out)
