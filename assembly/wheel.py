"""The assembled wheel: every placed part with its pose, grouped into rigid bodies.

A body is what moves as one: a roller (its barrel and cover, spinning about its
own axis) or a fixed part (axle, bracket, hub plate, all turning with the
wheel).  Each body carries the one mesh the checks measure it by and the
bodies it touches by design (an axle in its bore and seats, a bracket between
the hub plates).  Poses map a part's own frame to the wheel frame, in mm.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import trimesh

from omniwheel.bracket.parts import bearing_part_name
from omniwheel.bracket.plate import TURN_OVER
from omniwheel.core import csg
from omniwheel.core.csg import to_trimesh
from omniwheel.core.part import FIT_PROBE_MM, Part
from omniwheel.wheel.layout import Layout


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
    profile: tuple[tuple[float, float], ...] | None = None  # a solid of revolution's half-section (`Part.profile`)
    probe_profile: tuple[tuple[float, float], ...] | None = None  # its probe's, where that is one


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


def _shrunk(mesh: trimesh.Trimesh, by: float) -> trimesh.Trimesh:
    """The part with every vertex moved `by` inwards along its normal: each
    face, an end or a collar's shoulder as much as a round side, lies at least
    about by / 2 inside the part's surface."""
    probe = mesh.copy()
    probe.vertices = mesh.vertices - by * mesh.vertex_normals
    return probe


def _probe(probes: dict[str, trimesh.Trimesh], part: Part) -> trimesh.Trimesh:
    """A part's shrunk stand-in, made once per part (the part's own where it has one)."""
    if part.name not in probes:
        probes[part.name] = part.probe if part.probe is not None else _shrunk(part.mesh, FIT_PROBE_MM)
    return probes[part.name]


def _turning_bodies(layout: Layout, i: int, kind: str, pose: np.ndarray, by_name: dict[str, Part],
                    probes: dict[str, trimesh.Trimesh]) -> tuple[list[Placement], list[Body]]:
    """Roller i's bearings, spacers and axle (or pins), placed and joined: each end
    'a' (+z of the roller, towards bracket i, or a mecanum roller's side plate a) and
    'b' (towards bracket i - 1, or side plate b)."""
    roller = layout.rollers[i].body
    ends = layout.wheel_type.roller_ends(layout, i)
    bearing = by_name.get(bearing_part_name(layout, kind))
    spacer = by_name["spacer"]
    placements, bodies = [], []
    pin = by_name.get(f"pin_{kind}")
    right, left = _end_frames(layout, kind)
    holders: dict[str, str] = {}  # end -> the body that carries the inner ring there
    if pin is None:
        axle = by_name[f"axle_{kind}"]
        name = f"axle_{i:02d}"
        placements.append(Placement(name, axle, pose, name))
        holders = {"a": name, "b": name}
        axle_fits = set(ends.values()) | ({roller} if bearing is None else set())
        bodies.append(Body(name, "axle", False, axle.mesh, pose, frozenset(axle_fits),
                           probe=_probe(probes, axle), profile=axle.profile))
    spring = by_name.get("pin_spring") if pin is not None else None
    if spring is not None:  # between the pins' collars, which it bears on
        name = f"spring_{i:02d}"
        placements.append(Placement(name, spring, pose, name))
        bodies.append(Body(name, "spring", False, spring.mesh, pose, frozenset({f"pin_{i:02d}_a", f"pin_{i:02d}_b"}),
                           profile=spring.profile))
    for end, frame in (("a", right), ("b", left)):
        at = pose @ frame
        if pin is not None:
            name = f"pin_{i:02d}_{end}"
            pin_pose = at @ _translate(-layout_pin_offset(layout, kind))
            placements.append(Placement(name, pin, pin_pose, name))
            holders[end] = name
            bodies.append(Body(name, "pin", False, pin.mesh, pin_pose,
                               frozenset({ends[end]} | ({roller} if bearing is None else set())),
                               probe=_probe(probes, pin), profile=pin.profile))
        sname = f"spacer_{i:02d}_{end}"
        placements.append(Placement(sname, spacer, at, sname))
        if bearing is not None:
            bname = f"bearing_{i:02d}_{end}"
            placements.append(Placement(bname, bearing, at, bname))
            bodies.append(Body(bname, "bearing", True, bearing.mesh, at, frozenset({roller, holders[end], sname}),
                               probe=_probe(probes, bearing), profile=bearing.profile,
                               probe_profile=bearing.probe_profile))
            bodies.append(Body(sname, "spacer", False, spacer.mesh, at, frozenset({bname}), profile=spacer.profile))
        else:
            bodies.append(Body(sname, "spacer", False, spacer.mesh, at, frozenset({roller}), profile=spacer.profile))
    return placements, bodies


def _fastener_bodies(layout: Layout, by_name: dict[str, Part], placements: list[Placement]) -> list[Body]:
    """Per bracket base: its dowel from the lower plate's outer face up into the bracket (short of the
    upper plate), its bolt from the upper plate's side and the nut on the lower, each on a washer; the
    boss on the first row's upper plate, its bolts through every row's plates and tubes, a washer under
    each nut."""
    from omniwheel.bracket.hub import hub_design
    from omniwheel.wheel.fasteners import dowel_length, fasteners

    s = layout.spec
    face = s.bracket.thickness / 2 + s.hub.plate_thickness
    t = fasteners(s).washer[2]
    centres = hub_design(layout).bolt_centres()
    dowel_z = dowel_length(s) / 2 - face  # its end flush with the lower plate's outer face
    bodies = []

    def add(name: str, part: Part, pose: np.ndarray, fits: set[str], kind: str | None = None) -> None:
        placements.append(Placement(name, part, pose, name))
        bodies.append(Body(name, kind or part.name, False, part.mesh, pose, frozenset(fits)))

    for j in layout.junctions:
        row = layout.row_of(j.index)
        upper, lower = row.plates
        bracket = f"bracket_{j.index:02d}"
        k = j.index - row.first
        (dx, dy), (bx, by) = centres[2 * k], centres[2 * k + 1]
        at = row.pose()
        add(f"dowel_{j.index:02d}", by_name["dowel"], at @ _at(dx, dy, dowel_z), {bracket, lower})
        bolt, nut = f"bolt_{j.index:02d}", f"nut_{j.index:02d}"
        wa, wb = f"washer_{j.index:02d}_a", f"washer_{j.index:02d}_b"
        add(wa, by_name["washer"], at @ _at(bx, by, face), {upper, bolt}, "washer")
        add(wb, by_name["washer"], at @ _at(bx, by, -face - t), {lower, nut}, "washer")
        add(bolt, by_name["bolt"], at @ _at(bx, by, face + t), {wa, nut})
        add(nut, by_name["nut"], at @ _at(bx, by, -face - t), {wb, bolt})
    boss = hub_design(layout).boss
    if boss is not None:
        first, last = layout.rows[0], layout.rows[-1]
        top = _at(0.0, 0.0, first.z_mm + face)
        add("boss", by_name["boss"], top, {first.plates[0]})
        for k, (x, y) in enumerate(boss.bolt_centres()):
            bolt, nut = f"boss_bolt_{k}", f"boss_nut_{k}"
            for row in layout.rows:
                add(boss_spacer_name(k, row.index), by_name["boss_spacer"], _at(x, y, row.z_mm), set(row.plates),
                    "boss_spacer")
            for upper_row, lower_row in zip(layout.rows, layout.rows[1:]):
                add(boss_tube_name(k, upper_row.index), by_name["boss_tube"],
                    _at(x, y, (upper_row.z_mm + lower_row.z_mm) / 2), {upper_row.plates[1], lower_row.plates[0]})
            add(bolt, by_name["boss_bolt"], _at(x, y, first.z_mm + face + boss.flange), {"boss", nut})
            add(f"boss_washer_{k}", by_name["washer"], _at(x, y, last.z_mm - face - t), {last.plates[1], nut},
                "washer")
            add(nut, by_name["nut"], _at(x, y, last.z_mm - face - t), {f"boss_washer_{k}", bolt}, "boss_nut")
    return bodies


def side_plate_bodies(layout: Layout, by_name: dict[str, Part], placements: list[Placement],
                      bodies: list[Body]) -> list[Body]:
    """A mecanum wheel's side plates (plate b plate a turned over), each roller axle's nut past
    tab b, and the boss on plate a with its bolts through both plates and a tube between them."""
    from omniwheel.bracket.side_plate import side_plate_design
    from omniwheel.wheel.fasteners import fasteners
    from omniwheel.wheel.rotation import rotation_design

    side = side_plate_design(layout)
    bodies = []

    def add(name: str, part: Part, pose: np.ndarray, fits: set[str], kind: str | None = None) -> None:
        placements.append(Placement(name, part, pose, name))
        bodies.append(Body(name, kind or part.name, False, part.mesh, pose, frozenset(fits)))

    axles = {f"axle_{r.index:02d}" for r in layout.rollers}
    plate = by_name["side_plate"]
    for name, pose in side.plate_poses().items():
        add(name, plate, pose, axles, "side_plate")
    for r in layout.rollers:
        face = rotation_design(layout, r.kind).shoulder.face
        add(f"axle_nut_{r.index:02d}", by_name["axle_nut"], r.pose() @ _translate(-face),
            {"side_plate_b", f"axle_{r.index:02d}"}, "axle_nut")
    boss = side.hub.boss
    top = boss.z0
    t = fasteners(layout.spec).washer[2]
    add("boss", by_name["boss"], _at(0.0, 0.0, top), {"side_plate_a"})
    for k, (x, y) in enumerate(boss.bolt_centres()):
        bolt, nut = f"boss_bolt_{k}", f"boss_nut_{k}"
        add(boss_spacer_name(k, 0), by_name["boss_spacer"], _at(x, y, 0.0), {"side_plate_a", "side_plate_b"},
            "boss_spacer")
        add(bolt, by_name["boss_bolt"], _at(x, y, top + boss.flange), {"boss", nut})
        add(f"boss_washer_{k}", by_name["washer"], _at(x, y, -top - t), {"side_plate_b", nut}, "washer")
        add(nut, by_name["nut"], _at(x, y, -top - t), {f"boss_washer_{k}", bolt}, "boss_nut")
    return bodies


def boss_spacer_name(bolt: int, row: int) -> str:
    """The tube round boss bolt `bolt` between row `row`'s plates."""
    return f"boss_spacer_{bolt}" if row == 0 else f"boss_spacer_{bolt}_{row}"


def boss_tube_name(bolt: int, row: int) -> str:
    """The tube round boss bolt `bolt` between row `row`'s hub and the next row's."""
    return f"boss_tube_{bolt}" if row == 0 else f"boss_tube_{bolt}_{row}"


def _at(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def _end_frames(layout: Layout, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """Roller-local frames of the two end faces the bearings sit in, z out of the roller."""
    from omniwheel.wheel.rotation import rotation_design

    x = rotation_design(layout, kind).face_x
    right = _translate(x)
    left = np.diag([1.0, -1.0, -1.0, 1.0]) @ _translate(x)
    return right, left


def layout_pin_offset(layout: Layout, kind: str) -> float:
    """How far a pin's own frame (its collar's inner end) lies inside the end face frame."""
    from omniwheel.wheel.rotation import rotation_design

    r = rotation_design(layout, kind)
    return r.face_x - (r.pin.inner - r.pin.collar_length)


def _translate(z: float) -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = z
    return T


def roller_bodies(layout: Layout, bodies: dict[str, csg.Manifold],
                  profiles: dict[str, tuple[tuple[float, float], ...]] | None = None) -> tuple[Body, ...]:
    """The ring of spinning rollers, each measured by its covered body (`bodies`: each kind's solid,
    revolved from `profiles`' half-section where given)."""
    mesh = {k: to_trimesh(body) for k, body in bodies.items()}
    return tuple(Body(r.body, "roller", True, mesh[r.kind], r.pose(), frozenset(),
                      profile=(profiles or {}).get(r.kind)) for r in layout.rollers)


def ring_assembly(layout: Layout, parts: list[Part], rollers: tuple[Body, ...]) -> Assembly:
    """The rollers alone, placed: what a report can still measure of a design
    that leaves no room for brackets."""
    by_name = {p.name: p for p in parts}
    placements = []
    for r in layout.rollers:
        for name in (f"roller_{r.kind}", f"roller_{r.kind}_cover"):
            if name in by_name:
                placements.append(Placement(f"{name}_{r.index:02d}", by_name[name], r.pose(), r.body))
    return Assembly(layout=layout, parts=tuple(parts), placements=tuple(placements), bodies=tuple(rollers))


def build_assembly(layout: Layout, parts: list[Part], rollers: tuple[Body, ...]) -> Assembly:
    """Place every part; `rollers` are the ring's bodies from `roller_bodies`."""
    by_name = {p.name: p for p in parts}
    placements: list[Placement] = []
    bodies: list[Body] = list(rollers)
    probes: dict[str, trimesh.Trimesh] = {}

    for r in layout.rollers:
        body = r.body
        pose = r.pose()
        placements.append(Placement(f"roller_{r.kind}_{r.index:02d}", by_name[f"roller_{r.kind}"], pose, body))
        cover = by_name.get(f"roller_{r.kind}_cover")
        if cover is not None:
            placements.append(Placement(f"roller_{r.kind}_cover_{r.index:02d}", cover, pose, body))
        placements_, bodies_ = _turning_bodies(layout, r.index, r.kind, pose, by_name, probes)
        placements += placements_
        bodies += bodies_
    rollers_fits = {b.name: set() for b in bodies if b.kind == "roller"}
    for b in bodies:
        for other in b.fits:
            if other in rollers_fits:
                rollers_fits[other].add(b.name)
    bodies = [replace(b, fits=b.fits | rollers_fits[b.name]) if b.name in rollers_fits else b for b in bodies]

    bodies += layout.wheel_type.carrier_bodies(layout, by_name, placements, bodies)
    return Assembly(layout=layout, parts=tuple(parts), placements=tuple(placements), bodies=tuple(bodies))


def bracket_ends(layout: Layout, i: int) -> dict[str, str]:
    """Roller i's ends: 'a' in bracket i, 'b' in the bracket of the junction before it."""
    return {"a": f"bracket_{i:02d}", "b": f"bracket_{layout.junction_before(i):02d}"}


def bracket_bodies(layout: Layout, by_name: dict[str, Part], placements: list[Placement],
                   bodies: list[Body]) -> list[Body]:
    """An in-plane wheel's brackets, each turned over at alternate junctions, their fasteners,
    and each row's two hub plates (`placements` grows with theirs)."""
    added: list[Body] = []
    bracket = by_name["bracket"]
    for j in layout.junctions:
        pose = j.pose() if j.hand > 0 else j.pose() @ TURN_OVER
        name = f"bracket_{j.index:02d}"
        placements.append(Placement(name, bracket, pose, name))
        held = {b.name for b in bodies if b.kind in ("axle", "pin") and name in b.fits}
        added.append(Body(name, "bracket", False, bracket.mesh, pose,
                          frozenset(held | set(layout.row_of(j.index).plates))))

    added += _fastener_bodies(layout, by_name, placements)
    hub = by_name["hub_plate"]
    t = layout.spec.bracket.thickness
    for row in layout.rows:
        brackets = {f"bracket_{j:02d}" for j in row.indices}
        upper, lower = row.plates
        for name, pose in ((upper, row.pose() @ _translate(t / 2)), (lower, row.pose() @ _translate(-t / 2) @ TURN_OVER)):
            placements.append(Placement(name, hub, pose, name))
            added.append(Body(name, "hub_plate", False, hub.mesh, pose, frozenset(brackets)))
    return added


def spider_ends(layout: Layout, i: int) -> dict[str, str]:
    """Roller i's solid axle lies in both halves of its row's spider, at both ends: its holders
    (a set, as `_turning_bodies` takes them: the upper half at a, the lower at b)."""
    from omniwheel.bracket.spider import spider_name

    row = layout.row_of(i)
    return {"a": spider_name(row, "a"), "b": spider_name(row, "b")}


def spider_bodies(layout: Layout, by_name: dict[str, Part], placements: list[Placement],
                  bodies: list[Body]) -> list[Body]:
    """Each row's spider halves, the upper on the row's plane and the lower turned over under it;
    a tube on each bolt between two rows; and the bolts down through a washer, every half and
    tube, and a washer, each nutted under the bottom row (`placements` grows with theirs)."""
    from omniwheel.bracket.parts import spider_bolt, spider_stack
    from omniwheel.bracket.spider import LOWER, row_spider, spider_name

    spider = by_name["spider"]
    design = row_spider(layout)
    f = spider_bolt(layout, design)
    t = f.washer[2]
    top, bottom = spider_stack(layout, design)
    rows = sorted(layout.rows, key=lambda r: -r.z_mm)  # from the top down
    added = []

    def add(name: str, part: Part, pose: np.ndarray, fits: set[str], kind: str | None = None) -> None:
        placements.append(Placement(name, part, pose, name))
        added.append(Body(name, kind or part.name, False, part.mesh, pose, frozenset(fits)))

    for row in rows:
        upper, lower = spider_name(row, "a"), spider_name(row, "b")
        for name, pose in ((upper, row.pose()), (lower, row.pose() @ LOWER)):
            held = {b.name for b in bodies if b.kind in ("axle", "pin") and name in b.fits}
            add(name, spider, pose, held | ({lower} if name == upper else {upper}), "spider")
    boss = design.hub.boss
    if boss is not None:  # its flange on the top half, under the bolts' heads
        add("boss", by_name["boss"], _at(0.0, 0.0, top), {spider_name(rows[0], "a")})
    for k, (x, y) in enumerate(design.bolts_at()):
        bolt, nut, wa, wb = f"bolt_{k}", f"nut_{k}", f"washer_{k}_a", f"washer_{k}_b"
        for above, below in zip(rows, rows[1:]):
            tube = f"spider_tube_{k}_{above.index + 1}"
            add(tube, by_name["spider_tube"], _at(x, y, below.z_mm + design.half),
                {spider_name(above, "b"), spider_name(below, "a")})
        if boss is None:
            add(wa, by_name["washer"], _at(x, y, top), {spider_name(rows[0], "a"), bolt}, "washer")
            add(bolt, by_name["bolt"], _at(x, y, top + t), {wa, nut})
        else:
            add(bolt, by_name["bolt"], _at(x, y, top + boss.flange), {"boss", nut})
        add(wb, by_name["washer"], _at(x, y, bottom - t), {spider_name(rows[-1], "b"), nut}, "washer")
        add(nut, by_name["nut"], _at(x, y, bottom - t), {wb, bolt})
    return added
