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


NEAR_MM = 5.0  # how far round a neighbour its roller's swept body is kept for the first, quick distance


def _neighbour_clearance(layout, designs: dict, reach: dict[str, float],
                         measurer: Measurer) -> tuple[float, str] | None:
    """(least distance, pair) over both neighbours of the second roller, each roller's body
    swept along its axis over its float: one distance per pair answers every shift of both.

    Each body is first cut to the stretch of its axis that its neighbour's box, grown by
    NEAR_MM, spans: every point cut away lies farther than NEAR_MM from the neighbour, so a
    distance of the cut bodies no larger than NEAR_MM is the whole bodies' distance (their
    nearest points lie in what is kept).  Only a larger one is measured again, whole."""
    from omniwheel.assembly.wheel import Body
    from omniwheel.core.csg import to_trimesh
    from omniwheel.rollers.solids import swept_body, swept_extent

    if len(layout.rollers) < 3:
        return None
    extent = {k: swept_extent(layout, designs[k], reach[k]) for k in reach}

    def body(r, along=None) -> Body:
        return Body(r.body, "roller", True, to_trimesh(swept_body(layout, designs[r.kind], reach[r.kind], along)),
                    r.pose(), frozenset())

    rollers = layout.rollers[:3]
    worst = None
    for a, b in ((rollers[0], rollers[1]), (rollers[1], rollers[2])):
        rel = np.linalg.inv(a.pose()) @ b.pose()
        near = []
        for me, other, to_me in ((a, b, rel), (b, a, np.linalg.inv(rel))):
            x0, x1, r = extent[other.kind]
            m = NEAR_MM
            box = np.array([[u, v, w, 1.0] for u in (-r - m, r + m) for v in (-r - m, r + m)
                            for w in (x0 - m, x1 + m)])
            along = (box @ to_me.T)[:, 2]  # the grown box's corners on my axis
            near.append(body(me, (float(along.min()), float(along.max()))))
        # nothing kept of a body: all of it is farther than NEAR_MM from the other
        value = measurer.gap(*near) if all(len(b.mesh.faces) for b in near) else math.inf
        if value > NEAR_MM:
            value = measurer.gap(body(a), body(b))
        if worst is None or value < worst[0]:
            worst = (value, f"{a.body} / {b.body}")
    return worst
