"""The axial chains as checks: every roller floats between its brackets with
positive play at the worst case, never touches a bracket or its neighbour, and
its axle (or pins) neither binds nor comes out of its seats.

The chains are worst-case (arithmetic) stacks of the limits the drawings state
(see `omniwheel.wheel.rotation`); the neighbour check measures two neighbouring
rollers' bodies swept along their axes over their floats, whose distance is
the least over every pair of shifts.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

from omniwheel.bracket.parts import StructureDesign
from omniwheel.checks.interference import Measurer
from omniwheel.checks.report import Check, _above, _at_least


def axial_checks(structure: StructureDesign, layout, designs: dict, measurer: Measurer | None = None) -> list[Check]:
    """The chains' checks, the neighbours' clearance among them, measured on the meshes of
    the rollers' bodies swept over their floats (`designs`: each kind's `RollerDesign`)."""
    checks = chain_checks(structure, layout.wheel_type.holder)
    near = neighbour_check(structure, layout, designs, measurer)
    if near is not None:
        checks.insert(len(structure.axles) + 1, near)
    return checks


def neighbour_check(structure: StructureDesign, layout, designs: dict,
                    measurer: Measurer | None = None) -> Check | None:
    """Neighbouring rollers apart however each floats along its axle."""
    rot = {k: a.rotation for k, a in structure.axles.items()}
    reach = {k: max(rot[k].play.most, 0.0) / 2 for k in rot}
    near = _neighbour_clearance(layout, designs, reach, measurer or Measurer())
    if near is None:
        return None
    value, pair = near
    floats = ", ".join(f"+-{reach[k]:.3f} mm ({k})" for k in reach)
    return _above("roller_neighbour_clearance", value, "mm", 0.0,
                  f"least distance between neighbouring rollers ({pair}), each anywhere in its "
                  f"worst-case float along its axis ({floats}): their bodies swept over it, meshed")


def chain_checks(structure: StructureDesign, holder: str) -> list[Check]:
    """The checks that are closed-form stacks of the drawings' limits (no mesh): play, the
    end face's clearance (to `holder`, what holds the roller's ends), the axle's float or
    the pins' engagement."""
    rot = {k: a.rotation for k, a in structure.axles.items()}
    checks = []
    for kind in rot:
        r = rot[kind]
        checks.append(_at_least(f"axial_play_{kind}", r.play.least, "mm", 0.0,
                                f"worst case; nominal {r.play.nominal:.3f} mm, most {r.play.most:.3f} mm "
                                f"({len(r.play.links)} links, assembly.json rotation)"))
    least_face = min((rot[k].face_clearance.least, k) for k in rot)
    checks.append(_at_least("roller_face_clearance", least_face[0], "mm", 0.0,
                            f"least gap from a roller's end face to {holder}, the roller pushed over, "
                            f"worst case ({least_face[1]} roller); nominal "
                            f"{rot[least_face[1]].face_clearance.nominal:.3f} mm"))
    for kind, r in rot.items():
        if r.axle_float is None:  # a mecanum roller's axle passes through both tabs
            continue
        if r.pin is None:
            checks.append(_at_least(f"axle_float_{kind}", r.axle_float.least, "mm", 0.0,
                                    f"worst case free length between the blind seats' bottoms; nominal "
                                    f"{r.axle_float.nominal:.3f} mm"))
        else:
            need = r.fits[0].nominal  # one axle diameter
            checks.append(_at_least(f"pin_engagement_{kind}", r.axle_float.least, "mm", need,
                                    f"least depth of a split axle's pin in its seat, worst case, against one "
                                    f"pin diameter; nominal {r.axle_float.nominal:.3f} mm"))
    return checks


NEAR_MM = 1.0  # how near its neighbour a roller's swept body is kept for the first, quick distance
BOUND_SLACK = 2.0  # a swept body's mesh lies within this many mesh.tolerance of the exact swept solid


def _longest_edges(mesh: trimesh.Trimesh) -> np.ndarray:
    """Each triangle's longest edge."""
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))
    return np.sqrt(np.maximum.reduce([((a - b) ** 2).sum(axis=1), ((b - c) ** 2).sum(axis=1),
                                      ((c - a) ** 2).sum(axis=1)]))


def _neighbour_clearance(layout, designs: dict, reach: dict[str, float],
                         measurer: Measurer) -> tuple[float, str] | None:
    """(least distance, pair) over both neighbours of the second roller, each roller's body
    swept along its axis over its float: one distance per pair answers every shift of both.

    Each kind's swept body is meshed once; of it, a pair measures only the triangles that
    could lie within NEAR_MM of the neighbour.  No point of the neighbour's mesh is nearer a
    vertex than its exact distance to the neighbour's unswept body (`Meridian`), less the
    float and the mesh's deviation (BOUND_SLACK tolerances), and no point of a triangle is
    farther than its longest edge from a vertex: a triangle left out holds no point within
    NEAR_MM of the neighbour.  So a distance of the kept triangles no larger than NEAR_MM is
    the whole meshes' (their nearest points lie in what is kept); only a larger one is
    measured again, whole."""
    from omniwheel.assembly.wheel import Body
    from omniwheel.core.csg import to_trimesh
    from omniwheel.rollers.clearance import Meridian
    from omniwheel.rollers.solids import swept_body

    if len(layout.rollers) < 3:
        return None
    rollers = layout.rollers[:3]
    kinds = {r.kind for r in rollers}
    meshes = {k: to_trimesh(swept_body(layout, designs[k], reach[k])) for k in kinds}
    meridians = {k: Meridian.of(designs[k]) for k in kinds}
    slack = BOUND_SLACK * layout.spec.mesh.tolerance
    boxes = {k: float(np.hypot(m.vertices[:, 0], m.vertices[:, 1]).max()) for k, m in meshes.items()}
    longest = {k: _longest_edges(m) for k, m in meshes.items()}

    def body(r, mesh) -> Body:
        return Body(r.body, "roller", True, mesh, r.pose(), frozenset())

    def near_part(me, other, to_other: np.ndarray):
        mesh = meshes[me.kind]
        v = mesh.vertices @ to_other[:3, :3].T + to_other[:3, 3]
        x, rho = v[:, 2], np.hypot(v[:, 0], v[:, 1])
        # first the other's bounding cylinder (a bound too), then the exact distance where it is near
        h, top = designs[other.kind].length / 2 + reach[other.kind], boxes[other.kind]
        bound = np.hypot(np.maximum(np.abs(x) - h, 0.0), np.maximum(rho - top, 0.0)) - slack
        room = NEAR_MM + longest[me.kind].max()
        close = np.flatnonzero(bound <= room)
        bound[close] = meridians[other.kind].distance(x[close], rho[close]) - reach[other.kind] - slack
        faces = mesh.faces[bound[mesh.faces].min(axis=1) <= NEAR_MM + longest[me.kind]]
        used, local = np.unique(faces, return_inverse=True)
        return trimesh.Trimesh(mesh.vertices[used], local.reshape(-1, 3), process=False)

    worst = None
    for a, b in ((rollers[0], rollers[1]), (rollers[1], rollers[2])):
        rel = np.linalg.inv(a.pose()) @ b.pose()
        near = [near_part(a, b, np.linalg.inv(rel)), near_part(b, a, rel)]
        # nothing kept of a body: all of it is farther than NEAR_MM from the other
        value = measurer.gap(body(a, near[0]), body(b, near[1])) if all(len(m.faces) for m in near) else math.inf
        if value > NEAR_MM:
            value = measurer.gap(body(a, meshes[a.kind]), body(b, meshes[b.kind]))
        if worst is None or value < worst[0]:
            worst = (value, f"{a.body} / {b.body}")
    return worst
