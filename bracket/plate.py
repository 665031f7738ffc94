"""The roller bracket: one laser-cut plate per junction, derived from free space.

The plate lies in the wheel's mid-plane, `bracket.thickness` thick.  The room
it may use is the mid-plane less the shadow of the spinning rollers inside the
plate's slab (|z| <= t/2 + clearance), grown by the clearance.  Its outline is a
designed envelope -- the convex hull of the base clamped between the hub
plates and of both axle seats -- less that blocked region, keeping the piece
that holds the base.  Any spec then gives either a plate or a `DesignError`
naming the constraint that fails and its numbers.

Everything here is in the frame of junction 0 (see `omniwheel.wheel.layout`):
origin where the two roller axes meet, x radial, z the wheel axis.  The big
roller is on the -y side.  Odd junctions are the mirror image, which is the
same plate turned over (rotated 180 deg about x).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from omniwheel.bracket.outline import least_feature, least_web
from omniwheel.bracket.strength import CUT_STEP_MM, finger_stress
from omniwheel.core import csg
from omniwheel.core.arcs import Contour, fit_arcs, sample
from omniwheel.core.errors import DesignError
from omniwheel.core.meshing import circle_segments
from omniwheel.rollers.solids import RollerDesign
from omniwheel.wheel.layout import (
    ARC_VERTEX_MM,
    BLOCKED_SIMPLIFY_MM,
    MERGE_MM,
    OUTLINE_SIMPLIFY_MM,
    Junction,
    Layout,
    arc_chord,
    design_clearance,
)
from omniwheel.wheel.loads import wheel_loads
from omniwheel.wheel.materials import ALUMINIUM_6082_T6
from omniwheel.wheel.rotation import rotation_design, seat_face_gap

TURN_OVER = np.diag([1.0, -1.0, -1.0, 1.0])  # 180 deg about the junction's x axis
ENVELOPE_MARGINS = (0.0, 3.0, 6.0, 9.0, 12.0, 16.0, 20.0)  # mm
MARGIN_STEP = 0.5  # mm: how finely the least envelope is searched
MAX_NECK_STEPS = 24
STRENGTH_GRID_MM = 1.0  # the grid the growing outline's strength is found on (the check uses 0.5 mm)


@dataclass(frozen=True)
class Seat:
    """A blind hole drilled into the plate's edge along a roller's axis, its face
    spot-faced back to the mouth (where the spacer bears)."""

    kind: str  # "big" or "small": whose axle it holds
    roller: int  # index of the roller at junction 0
    mouth: tuple[float, float]  # where the hole opens, on the plate's face (junction frame, mm)
    direction: tuple[float, float]  # unit vector into the plate along the roller's axis
    diameter: float  # nominal (its fit: omniwheel.wheel.rotation.SEAT_FIT)
    depth: float
    segments: int  # facets round the hole: the same as the axle's, so that the two meshes coincide
    bore: float  # as modelled: the middle of its fit's limits
    spot_face: float  # diameter of the spot face round the mouth

    @property
    def tip(self) -> tuple[float, float]:
        return (self.mouth[0] + self.depth * self.direction[0], self.mouth[1] + self.depth * self.direction[1])


@dataclass(frozen=True)
class BracketDesign:
    junction: Junction
    plate: csg.CrossSection  # the plate's outline before the bolt holes, junction frame
    contours: tuple[Contour, ...]  # that outline as it is cut: lines and true arcs (its polygon is inscribed in them)
    outline: csg.CrossSection  # with its bolt holes
    seats: tuple[Seat, ...]
    bolt_holes: tuple[tuple[float, float], ...]  # centres of the base's holes (junction frame): dowel, bolt
    hole_diameters: tuple[float, ...]  # of each of `bolt_holes`
    bolt_diameter: float
    thickness: float
    walls_mm: dict[str, float]  # least metal round each seat, measured in the plate's plane
    label_at: tuple[float, float]  # where the part number is engraved: across the base's inner end
    label_angle_deg: float
    blocked: csg.CrossSection  # the shadow of the rollers grown by the clearance (for pictures)

    @property
    def area_mm2(self) -> float:
        return self.outline.area()


LEAST_SEGMENT_MM = 0.1  # no outline segment shorter than this


def _to_junction(layout: Layout, j: Junction) -> np.ndarray:
    return np.linalg.inv(j.pose())


def junction_seats(layout: Layout, j: Junction, rollers: dict[str, RollerDesign]) -> tuple[Seat, ...]:
    """The two seats at a junction, in that junction's frame."""
    s = layout.spec
    T = _to_junction(layout, j)
    seats = []
    for index, side in ((j.rollers[0], +1.0), (j.rollers[1], -1.0)):
        r = layout.rollers[index]
        h = r.length_mm / 2
        face = h - layout.kind(r.kind).cup_depth
        mouth_local = side * (face + seat_face_gap(layout))
        P = T @ r.pose()
        mouth = P @ [0.0, 0.0, mouth_local, 1.0]
        direction = P[:3, :3] @ [0.0, 0.0, side]
        seats.append(Seat(kind=r.kind, roller=index, mouth=(float(mouth[0]), float(mouth[1])),
                          direction=(float(direction[0]), float(direction[1])),
                          diameter=s.axle.diameter, depth=s.bracket.engagement,
                          segments=rollers[r.kind].segments, bore=rotation_design(layout, r.kind).seat_diameter,
                          spot_face=rotation_design(layout, r.kind).spacer.outside + 1.0))
    return tuple(seats)


def blocked_region(layout: Layout, j: Junction, rollers: dict[str, RollerDesign]) -> csg.CrossSection:
    """Shadow on the mid-plane of every spinning roller inside the plate's slab, grown by
    the clearance: each roller's in closed form on its exact profile (`RollerDesign.slab_shadow`),
    so that the bracket is derived in the plane, with no mesh."""
    s = layout.spec
    c = design_clearance(layout)
    half = s.bracket.thickness / 2 + c
    T = _to_junction(layout, j)
    tol = s.mesh.tolerance / 2  # the rollers' own profile chords (`roller_design`)
    near = []
    origin = np.array(j.origin_mm)
    for r in layout.rollers:
        if np.linalg.norm(np.array(r.centre_mm) - origin) > r.length_mm + 60:
            continue  # too far from this junction to matter
        P = T @ r.pose()
        axis, centre = P[:3, 2], P[:3, 3]
        if abs(axis[2]) > 1e-9:
            raise ValueError("a bracket's free space needs every roller axis parallel to its plate")
        shadow = rollers[r.kind].slab_shadow(float(centre[2]), half, tol)
        if shadow is None:
            continue
        across = np.array([-axis[1], axis[0]])
        # (x along the axis, y across) -> the junction's plane
        near.append(shadow.transform(np.column_stack([axis[:2], across, centre[:2]])))
    shadow = csg.CrossSection.batch_boolean(near, csg.OpType.Add)
    segs = circle_segments(max(c, 0.1), s.mesh.tolerance)
    # simplified (edges long enough to cut) it may lose BLOCKED_SIMPLIFY_MM, which
    # the design clearance holds in reserve
    grown = csg.offset_round(shadow, c, segs)
    return grown.simplify(BLOCKED_SIMPLIFY_MM)


def design_bracket(layout: Layout, rollers: dict[str, RollerDesign], junction: int = 0, hub=None,
                   root: tuple[float, float, float] | None = None) -> BracketDesign:
    """A junction's plate: from its base (clamped between the hub plates, its bolt holes drilled)
    or, given `root` (outer radius, length, width), from a root that a spider's hub disc holds
    (`omniwheel.bracket.spider`), out to both seats."""
    s = layout.spec
    from omniwheel.bracket.hub import hub_design  # the hub's radius fixes where the base is clamped

    j = layout.junctions[junction]
    hub = hub_design(layout) if hub is None else hub
    seats = junction_seats(layout, j, rollers)
    blocked = blocked_region(layout, j, rollers)

    # the base: a rectangle along the junction's bisector, under the hub plates
    T = _to_junction(layout, j)
    bis = hub.bracket_angle(junction)
    u = T[:3, :3] @ [math.cos(bis), math.sin(bis), 0.0]
    v = np.array([-u[1], u[0]])
    u = u[:2]
    w = (T @ [0.0, 0.0, 0.0, 1.0])[:2]  # wheel centre
    # what simplifying, cutting in arcs and meshing the outline may take off an edge: the
    # seats' walls keep it, and so does the base's inner end, whose bolt hole stands
    # exactly EDGE_DISTANCE diameters from it
    reserve = OUTLINE_SIMPLIFY_MM + ARC_VERTEX_MM + arc_chord(s.mesh.tolerance) + s.mesh.tolerance
    if root is None:
        r_out, r_in = hub.plate_radius, hub.plate_radius - s.bracket.base_length - reserve
        half_w = s.bracket.base_width / 2
    else:
        r_out, r_in, half_w = root[0], root[0] - root[1], root[2] / 2
    base = [w + r * u + k * half_w * v for r in (r_in, r_out) for k in (-1, 1)]

    rb = s.axle.diameter / 2
    pad = rb + s.bracket.wall + 1.0
    ring = [(pad * math.cos(t), pad * math.sin(t)) for t in np.linspace(0, 2 * math.pi, 32, endpoint=False)]
    pts = list(base)
    for seat in seats:
        for p in (seat.mouth, seat.tip):
            pts += [(p[0] + dx, p[1] + dy) for dx, dy in ring]
    hull = csg.CrossSection.hull_points(np.array(pts, dtype=float))
    rim = csg.CrossSection.circle(layout.metal_radius_mm - design_clearance(layout),
                                 circle_segments(layout.metal_radius_mm, s.mesh.tolerance)).translate(tuple(w))
    base_centre = w + (r_in + r_out) / 2 * u
    holes = [_seat_rectangle(seat) for seat in seats]

    # Grow the envelope until the free space joins the base to both seats (the
    # path may have to go round a cup's rim), as little as will do: coarse
    # steps, then halving; then on, in small steps, past any neck narrower than
    # the least web (an opening keeps a short neck).
    need = least_feature(s.bracket.thickness)
    pads = [_seat_rectangle(seat, s.bracket.wall + reserve) for seat in seats]

    # each bracket keeps to its junction's sector of the wheel, its edges half the clearance in from
    # the lines halfway to the neighbouring junctions: grown for strength, neighbours would meet
    half = math.pi / layout.ring.count  # a row's junctions: the other rows' brackets lie in other planes
    reach = 2 * layout.metal_radius_mm
    mid = math.atan2(u[1], u[0])
    corners = [w] + [w + reach * np.array([math.cos(a), math.sin(a)]) for a in np.linspace(mid - half, mid + half, 9)]
    sector = csg.CrossSection([np.ascontiguousarray(corners, dtype=float)])
    sector = sector.offset(-s.bracket.clearance / 2, csg.JoinType.Miter)
    base_outside = (csg.even_odd([np.array([base[0], base[1], base[3], base[2]], dtype=float)]) - sector).area()
    if base_outside > 1e-6 and root is None:
        # the sector cuts the base's inner corners off (the plate is cut to it below), which the
        # base may lose while each hole keeps its edge distance from the sector's sides
        from omniwheel.bracket.hub import EDGE_DISTANCE

        for r_hole, fitted in zip(hub.bolt_radii, hub.hole_fits):
            room = r_hole * math.sin(half) - s.bracket.clearance / 2 - reserve
            need_room = EDGE_DISTANCE * fitted.nominal
            if room < need_room - 1e-9:
                raise DesignError("bracket base", f"the {fitted.nominal:g} mm hole at radius {r_hole:.1f} mm keeps "
                                  f"{room:.2f} mm from the line halfway to the next junction, "
                                  f"{EDGE_DISTANCE:g} diameters are {need_room:.2f} mm: fewer rollers or larger "
                                  f"hub plates give it room",
                                  (layout.ring.key, "bracket.base_length", "hub.bolt_diameter",
                                   "hub.dowel_diameter", "bracket.clearance"),
                                  shortfall=(need_room - room) / need_room)

    def trial(margin: float):
        # round offsets in chords within the mesh tolerance, so that the cut outline's arcs restore them
        envelope = csg.offset_round(hull, margin, circle_segments(margin, arc_chord(s.mesh.tolerance))) if margin else hull
        free = ((envelope ^ sector) - blocked) ^ rim
        pieces = [p for p in free.decompose() if _contains(p, base_centre)]
        if not pieces:
            raise DesignError("bracket base", f"the rollers leave no room for the {s.bracket.base_width:g} mm base "
                              f"at radius {r_in:.1f}-{r_out:.1f} mm",
                              ("bracket.base_width", "bracket.base_length", "bracket.clearance"))
        plate = _open(pieces[0], need / 2, base_centre, pads, arc_chord(s.mesh.tolerance))
        outside = [(hole - plate).area() for hole in holes] if plate is not None else [h.area() for h in holes]
        # a hole is inside when what pokes out is a sliver thinner than the outline's own simplification
        inside = [o <= OUTLINE_SIMPLIFY_MM * 2 * (seat.diameter + seat.depth) for o, seat in zip(outside, seats)]
        return plate, outside, all(inside)

    below = None
    for margin in ENVELOPE_MARGINS:
        plate, outside, reaches = trial(margin)
        if reaches:
            break
        below = margin
    else:
        worst = int(np.argmax(outside))
        seat = seats[worst]
        raise DesignError(f"{seat.kind}-axle seat",
                          f"no path from the hub reaches the seat: {outside[worst]:.3g} mm2 of the "
                          f"{seat.diameter:g} x {seat.depth:g} mm hole lies outside the free space the rollers "
                          f"leave at {s.bracket.clearance:g} mm clearance",
                          ("bracket.clearance", "bracket.engagement", "axle.diameter",
                           f"{layout.kind(seat.kind).key}.length"),
                          shortfall=outside[worst] / holes[worst].area())
    if below is not None:
        lo, hi = below, margin
        while hi - lo > MARGIN_STEP / 2:
            mid = (lo + hi) / 2
            p, _, ok = trial(mid)
            lo, hi, plate = (lo, mid, p) if ok else (mid, hi, plate)
        margin = hi
    for _ in range(MAX_NECK_STEPS):
        web = least_web(plate, need)
        if web >= need:
            break
        margin += MARGIN_STEP
        wider, _, ok = trial(margin)
        plate = wider if ok else plate
    else:
        raise DesignError("bracket web", f"the free space between the rollers leaves a web of {web:.2f} mm, "
                          f"narrower than the {need:g} mm a laser cuts cleanly in {s.bracket.thickness:g} mm plate",
                          ("bracket.thickness", "bracket.clearance"))
    # then on until the plate, as a cantilever from each seat to its base, is strong enough in
    # aluminium (the material it is drawn for; the strength checks measure the spec's material)
    allowed = _allowed_finger_stress(layout)
    W, _, mu = wheel_loads(s)
    plates = {0: plate}

    def grown(k: int) -> bool:
        """Whether the envelope k steps on reaches both seats (kept in `plates` when it does)."""
        if k not in plates:
            wider, _, ok = trial(margin + k * MARGIN_STEP)
            if not ok:
                return False
            plates[k] = wider
        return True

    def strength(k: int, step: float = STRENGTH_GRID_MM) -> float:
        return finger_stress(layout, plates[k], seats, j, hub, s.bracket.thickness, W, mu, step=step)[0] \
            if grown(k) else math.inf

    chosen = least_step(strength, allowed, MAX_NECK_STEPS)
    # searched on a coarse grid, the plate must hold on the check's grid too: on, step by step, till it does
    while chosen < MAX_NECK_STEPS and chosen in plates and strength(chosen, CUT_STEP_MM) > allowed:
        chosen += 1
        grown(chosen)
    plate = plates[max(k for k in plates if k <= chosen)]  # an envelope that reached no seat is not taken
    web = least_web(plate, need)
    if web < need:
        raise DesignError("bracket web", f"grown to hold its load, the plate leaves a web of {web:.2f} mm, "
                          f"narrower than the {need:g} mm a laser cuts cleanly in {s.bracket.thickness:g} mm plate",
                          ("bracket.thickness", "materials.bracket", "bracket.clearance"))

    # booleans of offset outlines leave vertices nanometres apart, which float32
    # files (STL, 3MF) would fold together: drop what deviates less than 0.1 um,
    # then every segment too short for a cutting machine's controller
    plate = without_short_segments(plate.simplify(OUTLINE_SIMPLIFY_MM), LEAST_SEGMENT_MM)
    # cut as lines and true arcs; the plate that is meshed and measured is inscribed in them
    contours = tuple(fit_arcs(np.asarray(p, dtype=float), ARC_VERTEX_MM, arc_chord(s.mesh.tolerance))
                     for p in plate.to_polygons())
    plate = csg.even_odd([sample(c, s.mesh.tolerance) for c in contours])
    walls = {seat.kind: _seat_wall(plate, seat) for seat in seats}
    walls["plate faces"] = (s.bracket.thickness - s.axle.diameter) / 2
    for name, wall in walls.items():
        if wall < s.bracket.wall - 1e-9:
            label = "seat wall to the plate faces" if name == "plate faces" else f"{name}-axle seat"
            keys = (("bracket.thickness", "axle.diameter", "bracket.wall") if name == "plate faces" else
                    ("bracket.wall", "bracket.engagement", "axle.diameter", "bracket.clearance",
                     f"{layout.kind(name).key}.length"))
            raise DesignError(label, f"needs {s.bracket.wall:g} mm wall, has {wall:.2f} mm", keys,
                              shortfall=(s.bracket.wall - wall) / s.bracket.wall)

    label_at = w + (r_in + 1.7) * u
    if root is not None:  # a spider's finger: no base, no holes
        return BracketDesign(junction=j, plate=plate, outline=plate, contours=contours,
                             label_at=(float(label_at[0]), float(label_at[1])),
                             label_angle_deg=math.degrees(math.atan2(v[1], v[0])), seats=seats, bolt_holes=(),
                             hole_diameters=(), bolt_diameter=0.0, thickness=s.bracket.thickness, walls_mm=walls,
                             blocked=blocked)
    bolts = tuple((float(p[0]), float(p[1])) for p in (w + r * u for r in hub.bolt_radii))
    bd = max(hub.hole_diameters)
    if bd + 2 * s.bracket.wall > s.bracket.base_width:
        raise DesignError("bracket base", f"a {bd:g} mm bolt hole needs a base {bd + 2 * s.bracket.wall:g} mm wide, "
                          f"bracket.base_width is {s.bracket.base_width:g} mm",
                          ("bracket.base_width", "hub.bolt_diameter", "bracket.wall"))
    bolt_holes = csg.CrossSection.batch_boolean(
        [csg.CrossSection.circle(d / 2, circle_segments(d / 2, s.mesh.tolerance)).translate(p)
         for p, d in zip(bolts, hub.hole_diameters)], csg.OpType.Add)
    outline = plate - bolt_holes
    return BracketDesign(junction=j, plate=plate, outline=outline, contours=contours,
                         label_at=(float(label_at[0]), float(label_at[1])),
                         label_angle_deg=math.degrees(math.atan2(v[1], v[0])), seats=seats, bolt_holes=bolts,
                         hole_diameters=hub.hole_diameters, bolt_diameter=s.hub.bolt_diameter,
                         thickness=s.bracket.thickness, walls_mm=walls, blocked=blocked)


def least_step(stress, allowed: float, most: int) -> int:
    """The least k in 0..most with stress(k) <= allowed (`most` if none), for a stress that
    falls as k grows the outline: a finger's nominal stress goes as 1 / width**2 and its width
    grows about linearly with k, so 1 / sqrt(stress) is interpolated (or, with no passing k
    yet, extrapolated) to the next k tried.  While the stress falls with k, the same k as
    trying 0, 1, 2, ... in turn, in about four trials instead of ten."""
    grow = {}  # k -> 1 / sqrt(stress(k)), which rises with k
    need = 1 / math.sqrt(allowed)
    fail, ok = -1, None  # the largest k known to fail, the least known to pass
    k = 0
    while True:
        sigma = stress(k)
        grow[k] = 1 / math.sqrt(sigma) if sigma > 0 else math.inf
        if grow[k] >= need:
            ok = k
        else:
            fail = k
        if ok == fail + 1 or (ok is None and fail >= most):
            return ok if ok is not None else most
        top = ok if ok is not None else most + 1
        lower = [i for i in grow if i <= fail]
        if ok is not None:  # interpolate between the nearest failing and passing k
            a, b = fail, ok
        elif len(lower) >= 2:  # extrapolate from the two largest failing k
            a, b = sorted(lower)[-2:]
        else:
            k = fail + 1
            continue
        ga, gb = grow[a], grow[b]
        guess = a + (need - ga) * (b - a) / (gb - ga) if math.isfinite(gb) and gb > ga else fail + 1
        k = min(max(math.ceil(guess), fail + 1), top - 1)


def _allowed_finger_stress(layout: Layout) -> float:
    """The most a finger may carry under the rolling load W, MPa: yield over the safety
    factor at the dynamic load, and the Goodman line for a stress from 0 to it."""
    c = layout.spec.checks
    m = ALUMINIUM_6082_T6
    static = m.yield_mpa / (c.safety_factor * c.dynamic_factor)
    fatigue = 2 / (c.safety_factor * (1 / m.fatigue_mpa + 1 / m.tensile_mpa))
    return min(static, fatigue)


def bracket_solid(design: BracketDesign) -> csg.Manifold:
    """The plate extruded about the mid-plane, with both seats drilled along the roller axes."""
    t = design.thickness
    plate = design.outline.extrude(t).translate([0, 0, -t / 2])
    return plate - csg.Manifold.batch_boolean([seat_drill(seat) for seat in design.seats], csg.OpType.Add)


def seat_drill(seat: Seat) -> csg.Manifold:
    """What drilling a seat takes out of the plate: the hole, started outside the face so that
    it opens cleanly, and the spot face that cuts the edge back to the mouth round it."""
    lead = 1.0
    drill = csg.Manifold.cylinder(seat.depth + lead, seat.bore / 2, seat.bore / 2, seat.segments)
    rs = seat.spot_face / 2
    drill = drill + csg.Manifold.cylinder(lead, rs, rs, seat.segments)
    d = np.array([*seat.direction, 0.0])
    ez = np.array([0.0, 0.0, 1.0])
    start = np.array([*seat.mouth, 0.0]) - lead * d
    # the drill's own z becomes the hole axis d; (ez, d x ez, d) is right-handed
    return drill.transform(np.column_stack([ez, np.cross(d, ez), d, start]))


def _open(plate: csg.CrossSection, radius: float, keep: np.ndarray,
          pads: list[csg.CrossSection], tolerance: float) -> csg.CrossSection | None:
    """The plate less every web narrower than 2 radius (a morphological opening),
    never larger than it was, the metal round each seat (`pads`) kept whole so
    that its face stays flat; the piece that holds `keep` (the base), or None."""
    segments = circle_segments(radius, tolerance)
    opened = csg.offset_round(csg.offset_round(plate, -radius, segments), radius, segments)
    opened = csg.without_slivers((opened + csg.CrossSection.batch_boolean(pads, csg.OpType.Add)) ^ plate)
    pieces = [p for p in opened.decompose() if _contains(p, keep)]
    return pieces[0] if pieces else None


def without_short_segments(cs: csg.CrossSection, least: float) -> csg.CrossSection:
    """The outline with no segment shorter than `least`: a short segment loses its
    end at a convex corner (cutting a sliver of material off, never adding any),
    or at a dent no deeper than MERGE_MM; vertices closer than a nanometre are merged."""
    loops = []
    for poly in cs.to_polygons():
        p = [tuple(v) for v in np.asarray(poly, dtype=float)]
        changed = True
        while changed and len(p) > 3:
            changed = False
            for i in range(len(p)):
                a, b = np.array(p[i]), np.array(p[(i + 1) % len(p)])
                if np.linalg.norm(b - a) >= least:
                    continue
                for k in ((i + 1) % len(p), i):  # try to drop either end
                    prev, here, nxt = (np.array(p[(k - 1) % len(p)]), np.array(p[k]),
                                       np.array(p[(k + 1) % len(p)]))
                    turn = (here[0] - prev[0]) * (nxt[1] - here[1]) - (here[1] - prev[1]) * (nxt[0] - here[0])
                    chord = nxt - prev
                    dent = abs(turn) / max(float(np.linalg.norm(chord)), 1e-12)  # how far the chord passes the vertex
                    # material on the left: a left turn is convex, and dropping it only cuts a sliver
                    # off; a shallow dent may be filled by as much as the design clearance reserves
                    if turn >= 0 or dent <= MERGE_MM or np.linalg.norm(b - a) < 1e-6:
                        del p[k]
                        changed = True
                        break
                if changed:
                    break
        loops.append(np.array(p))
    return csg.positive(loops)


def _seat_rectangle(seat: Seat, wall: float = 0.0, back: float = 0.0) -> csg.CrossSection:
    """The hole's section in the plate's plane, grown by `wall` beside it and past its tip (and
    by `back` behind its mouth)."""
    d = np.array(seat.direction)
    n = np.array([-d[1], d[0]]) * (seat.diameter / 2 + wall)
    m, t = np.array(seat.mouth) - back * d, np.array(seat.tip) + wall * d
    return csg.CrossSection([np.array([m - n, t - n, t + n, m + n])])


def _seat_wall(plate: csg.CrossSection, seat: Seat) -> float:
    """Least distance from the hole (a slot from mouth to tip) to the plate's edge,
    the mouth's own face excepted."""
    pts = _boundary_points(plate, step=0.02)
    d = np.array(seat.direction)
    rel = pts - np.array(seat.mouth)
    s = rel @ d
    lateral = np.abs(rel @ np.array([-d[1], d[0]]))
    # boundary in front of the mouth plane, past the face's own corners: a short segment there
    # loses its end, cutting up to LEAST_SEGMENT_MM off the corner (`without_short_segments`), and
    # the drawing breaks the edge by more
    ahead = s > LEAST_SEGMENT_MM
    beside = np.maximum(lateral - seat.diameter / 2, 0.0)
    # the hole is flat-bottomed: beside it the wall is lateral, past its bottom it is the
    # distance to the bottom's rectangle edge
    dist = np.where(s <= seat.depth, lateral - seat.diameter / 2, np.hypot(s - seat.depth, beside))
    return float(dist[ahead].min())


def _boundary_points(cs: csg.CrossSection, step: float) -> np.ndarray:
    out = []
    for poly in cs.to_polygons():
        p = np.asarray(poly)
        q = np.roll(p, -1, axis=0)
        for a, b in zip(p, q):
            n = max(1, int(math.ceil(np.linalg.norm(b - a) / step)))
            t = np.linspace(0, 1, n, endpoint=False)[:, None]
            out.append(a + t * (b - a))
    return np.vstack(out)


def _contains(cs: csg.CrossSection, p: np.ndarray) -> bool:
    probe = csg.CrossSection.square([0.02, 0.02], center=True).translate(tuple(p))
    return (probe ^ cs).area() > 0.5 * probe.area()
