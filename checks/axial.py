"""The axial chains as checks: every roller floats between its brackets with
positive play at the worst case, never touches a bracket or its neighbour, and
its axle (or pins) neither binds nor comes out of its seats.

The chains are worst-case (arithmetic) stacks of the limits the drawings state
(see `omniwheel.wheel.rotation`); the neighbour check measures two neighbouring
rollers' bodies swept along their axes over their floats, whose distance is
the least over every pair of shifts.
"""

from __future__ import annotations

from omniwheel.bracket.parts import StructureDesign
from omniwheel.checks.interference import Measurer
from omniwheel.checks.report import Check, _at_least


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
    return _at_least("roller_neighbour_clearance", value, "mm", 0.0,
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


def _neighbour_clearance(layout, designs: dict, reach: dict[str, float],
                         measurer: Measurer) -> tuple[float, str] | None:
    """(least distance, pair) over both neighbours of the second roller, each roller's body
    swept along its axis over its float: one distance per pair answers every shift of both."""
    from omniwheel.assembly.wheel import roller_bodies
    from omniwheel.rollers.solids import swept_body

    if len(layout.rollers) < 3:
        return None
    bodies = roller_bodies(layout, {k: swept_body(layout, designs[k], reach[k]) for k in reach})[:3]
    worst = None
    for a, b in ((bodies[0], bodies[1]), (bodies[1], bodies[2])):
        value = measurer.gap(a, b)
        if worst is None or value < worst[0]:
            worst = (value, f"{a.name} / {b.name}")
    return worst
