"""The axial chains as checks: every roller floats between its brackets with
positive play at the worst case, never touches a bracket or its neighbour, and
its axle (or pins) neither binds nor comes out of its seats.

The chains are worst-case (arithmetic) stacks of the limits the drawings state
(see `omniwheel.wheel.rotation`); the neighbour check takes the least distance
between two neighbouring rollers over the box of their floats along their
axes, bounded from below by branch and bound (the distance moves no faster
than the rollers do).
"""

from __future__ import annotations

from dataclasses import replace

from omniwheel.assembly.wheel import Body
from omniwheel.bracket.parts import StructureDesign
from omniwheel.checks.interference import Measurer
from omniwheel.checks.report import Check, _at_least

NEIGHBOUR_RESOLUTION = 0.005  # mm: how close the bound comes to the least distance measured


def axial_checks(structure: StructureDesign, layout, bodies, measurer: Measurer | None = None) -> list[Check]:
    """The chains' checks, the neighbours' clearance among them, measured on the rollers' meshes
    (`bodies`: the assembly's, or the fast path's three rollers); `measurer` (the interference
    check's) lends its BVHs."""
    checks = chain_checks(structure, layout.wheel_type.holder)
    near = neighbour_check(structure, layout, bodies, measurer)
    if near is not None:
        checks.insert(len(structure.axles) + 1, near)
    return checks


def neighbour_check(structure: StructureDesign, layout, bodies, measurer: Measurer | None = None) -> Check | None:
    """Neighbouring rollers apart however each floats along its axle."""
    rot = {k: a.rotation for k, a in structure.axles.items()}
    near = _neighbour_clearance(layout, bodies, {k: max(rot[k].play.most, 0.0) / 2 for k in rot},
                                measurer or Measurer())
    if near is None:
        return None
    value, pair, nominal = near
    return _at_least("roller_neighbour_clearance", value, "mm", 0.0,
                     f"least distance between neighbouring rollers ({pair}), each anywhere in its "
                     f"worst-case float along its axis; {nominal:.3f} mm centred")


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


def _neighbour_clearance(layout, bodies, half_float: dict[str, float],
                         measurer: Measurer) -> tuple[float, str, float] | None:
    """(least distance, pair, distance with both centred) over both neighbours of
    one small roller, each roller shifted anywhere within its float along its axis:
    a lower bound by branch and bound over the box of the two shifts."""
    rollers = [b for b in bodies if b.kind == "roller"]
    if len(rollers) < 3:
        return None
    kinds = {r.index: r.kind for r in layout.rollers}

    def shifted(body: Body, shift: float) -> Body:
        pose = body.pose.copy()
        pose[:3, 3] += shift * pose[:3, 2]  # along the roller's own axis
        return replace(body, pose=pose)

    worst = None
    for a, b in ((rollers[0], rollers[1]), (rollers[1], rollers[2])):
        fa, fb = half_float[kinds[int(a.name[-2:])]], half_float[kinds[int(b.name[-2:])]]

        def at(x: float, y: float) -> float:
            return measurer.gap(shifted(a, x), shifted(b, y))

        centred = at(0.0, 0.0)
        value = _least_over_box(at, fa, fb, centred)
        if worst is None or value < worst[0]:
            worst = (value, f"{a.name} / {b.name}", centred)
    return worst


def _least_over_box(at, fa: float, fb: float, centre_value: float, budget: int = 400) -> float:
    """A lower bound of at(x, y) over |x| <= fa, |y| <= fb, for a function that
    changes by at most |dx| + |dy| (a distance between two bodies each moved along
    a unit axis): branch and bound on cells, each bounded by its centre's value
    less its half-widths, until the least bound is within NEIGHBOUR_RESOLUTION of
    the least value measured."""
    import heapq

    best = centre_value
    heap = [(centre_value - fa - fb, 0.0, 0.0, fa, fb)]
    evaluations = 0
    while heap:
        bound, x, y, hx, hy = heap[0]
        if bound >= best - NEIGHBOUR_RESOLUTION or evaluations >= budget:
            return float(bound)
        heapq.heappop(heap)
        for cx in (x - hx / 2, x + hx / 2):
            for cy in (y - hy / 2, y + hy / 2):
                v = at(cx, cy)
                evaluations += 1
                best = min(best, v)
                heapq.heappush(heap, (v - hx / 2 - hy / 2, cx, cy, hx / 2, hy / 2))
    return float(best)
