"""The assembled wheel: every placed part with its pose, grouped into rigid bodies.

A body is what moves as one: a roller (its barrel and cover, spinning about its
own axis) or a fixed part (axle, bracket, hub plate, all turning with the
wheel).  Each body carries the one mesh the checks measure it by and the
bodies it touches by design (an axle in its bore and seats, a bracket between
the hub plates).  Poses map a part's own frame to the wheel frame, in mm.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import trimesh

from ..bracket.plate import TURN_OVER
from ..meshing import to_trimesh
from ..part import Part
from ..rollers.solids import RollerSolids
from .layout import Layout


@dataclass(frozen=True)
class Placement:
    name: str  # e.g. "roller_big_00", "bracket_03"
    part: Part
    pose: np.ndarray  # 4x4, part frame -> wheel frame (mm)
    body: str


@dataclass(frozen=True)
class Body:
    name: str
    kind: str  # "roller", "axle", "bracket", "hub_plate"
    moving: bool  # True for rollers: they spin relative to the rest of the wheel
    mesh: trimesh.Trimesh  # what the checks measure, in the body's own frame
    pose: np.ndarray
    fits: frozenset[str]  # bodies it touches by design
    probe: trimesh.Trimesh | None = None  # the body shrunk by FIT_PROBE_MM: touching nothing proves its fits


@dataclass(frozen=True)
class MassProperties:
    mass_kg: float
    com_m: np.ndarray  # centre of mass, wheel frame, m
    inertia_kg_m2: np.ndarray  # 3x3 about the centre of mass, wheel axes

    def to_dict(self) -> dict:
        return {"mass_kg": self.mass_kg, "com_m": [float(c) for c in self.com_m],
                "inertia_kg_m2": [[float(c) for c in row] for row in self.inertia_kg_m2]}


@dataclass(frozen=True)
class Assembly:
    layout: Layout
    parts: tuple[Part, ...]
    placements: tuple[Placement, ...]
    bodies: tuple[Body, ...]

    def part(self, name: str) -> Part:
        return next(p for p in self.parts if p.name == name)

    def body(self, name: str) -> Body:
        return next(b for b in self.bodies if b.name == name)

    @cached_property
    def _part_inertia(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Per part: centre of mass (mm) and inertia about it per kg (mm^2), own frame."""
        out = {}
        for p in self.parts:
            props = p.mesh.mass_properties  # unit density: mass = volume (mm^3)
            out[p.name] = (np.asarray(props.center_mass), np.asarray(props.inertia) / props.mass)
        return out

    def mass_properties(self, placements: tuple[Placement, ...] | None = None) -> MassProperties:
        """Mass, centre of mass and inertia of some placements (default: the wheel)."""
        items = self.placements if placements is None else placements
        masses, coms, inertias = [], [], []
        for pl in items:
            c, i_per_kg = self._part_inertia[pl.part.name]
            R, t = pl.pose[:3, :3], pl.pose[:3, 3]
            m = pl.part.mass_kg
            masses.append(m)
            coms.append((R @ c + t) * 1e-3)
            inertias.append(m * (R @ i_per_kg @ R.T) * 1e-6)
        M = float(sum(masses))
        com = sum(m * c for m, c in zip(masses, coms)) / M
        I = np.zeros((3, 3))
        for m, c, Ic in zip(masses, coms, inertias):
            d = c - com
            I += Ic + m * (d @ d * np.eye(3) - np.outer(d, d))
        return MassProperties(mass_kg=M, com_m=com, inertia_kg_m2=I)

    def placement_mass(self, placement: Placement) -> MassProperties:
        return self.mass_properties((placement,))


FIT_PROBE_MM = 1e-3


def _shrunk_cylinder(mesh: trimesh.Trimesh, by: float) -> trimesh.Trimesh:
    """A cylinder along z centred on its frame, shrunk by `by` all round (its
    vertices stay on the smaller cylinder: same facets, scaled)."""
    r, length = mesh.extents[0] / 2, mesh.extents[2]
    probe = mesh.copy()
    probe.apply_scale([(r - by) / r, (r - by) / r, (length - 2 * by) / length])
    return probe


def _translate(z: float) -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = z
    return T


def roller_bodies(layout: Layout, rollers: dict[str, RollerSolids]) -> tuple[Body, ...]:
    """The ring of spinning rollers, each measured by its covered body."""
    mesh = {k: to_trimesh(rs.body) for k, rs in rollers.items()}
    return tuple(Body(f"roller_{r.index:02d}", "roller", True, mesh[r.kind], r.pose(),
                      frozenset({f"axle_{r.index:02d}"})) for r in layout.rollers)


def ring_assembly(layout: Layout, parts: list[Part], rollers: tuple[Body, ...]) -> Assembly:
    """The rollers alone, placed: what a report can still measure of a design
    that leaves no room for brackets."""
    by_name = {p.name: p for p in parts}
    placements = []
    for r in layout.rollers:
        for name in (f"roller_{r.kind}", f"roller_{r.kind}_cover"):
            if name in by_name:
                placements.append(Placement(f"{name}_{r.index:02d}", by_name[name], r.pose(), f"roller_{r.index:02d}"))
    return Assembly(layout=layout, parts=tuple(parts), placements=tuple(placements), bodies=tuple(rollers))


def build_assembly(layout: Layout, parts: list[Part], rollers: tuple[Body, ...]) -> Assembly:
    """Place every part; `rollers` are the ring's bodies from `roller_bodies`."""
    by_name = {p.name: p for p in parts}
    n = len(layout.rollers)
    placements: list[Placement] = []
    bodies: list[Body] = list(rollers)
    probes: dict[str, trimesh.Trimesh] = {}

    for r in layout.rollers:
        body = f"roller_{r.index:02d}"
        pose = r.pose()
        placements.append(Placement(f"roller_{r.kind}_{r.index:02d}", by_name[f"roller_{r.kind}"], pose, body))
        cover = by_name.get(f"roller_{r.kind}_cover")
        if cover is not None:
            placements.append(Placement(f"roller_{r.kind}_cover_{r.index:02d}", cover, pose, body))
        axle = by_name[f"axle_{r.kind}"]
        aname = f"axle_{r.index:02d}"
        placements.append(Placement(aname, axle, pose, aname))
        ends = {f"bracket_{r.index:02d}", f"bracket_{(r.index - 1) % n:02d}"}
        bodies.append(Body(aname, "axle", False, axle.mesh, pose, frozenset({body} | ends),
                           probe=probes.setdefault(r.kind, _shrunk_cylinder(axle.mesh, FIT_PROBE_MM))))

    bracket = by_name["bracket"]
    for j in layout.junctions:
        pose = j.pose() if j.hand > 0 else j.pose() @ TURN_OVER
        name = f"bracket_{j.index:02d}"
        placements.append(Placement(name, bracket, pose, name))
        axles = {f"axle_{i:02d}" for i in j.rollers}
        bodies.append(Body(name, "bracket", False, bracket.mesh, pose,
                           frozenset(axles | {"hub_plate_a", "hub_plate_b"})))

    hub = by_name["hub_plate"]
    t = layout.spec.bracket.thickness
    brackets = {f"bracket_{j:02d}" for j in range(n)}
    for name, pose in (("hub_plate_a", _translate(t / 2)), ("hub_plate_b", _translate(-t / 2) @ TURN_OVER)):
        placements.append(Placement(name, hub, pose, name))
        bodies.append(Body(name, "hub_plate", False, hub.mesh, pose, frozenset(brackets)))

    return Assembly(layout=layout, parts=tuple(parts), placements=tuple(placements), bodies=tuple(bodies))
