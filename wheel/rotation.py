"""How a roller turns and how it is held: bearings, spacers, axles, their fits
and the axial chain between the brackets.

Each roller runs on two deep groove ball bearings pressed into seats at its
end faces (the big roller's at its cup floors), their outer faces flush with
the face; between the seats the bore is relieved.  The outer ring turns with
the roller against a load that stays put on the axle (the floor pushes the
roller towards the wheel centre), so the housing is a light press fit (N7)
and the inner ring slides on the fixed axle (g6; a split axle's pins, which must
slide under their spring through the inner rings and into their seats, f6: a
clearance fit with the bearing's bore at every size).  A spacer on the axle
between each inner ring and the bracket's seat face takes the roller's
thrust, so that the inner ring, not the roller, bears on the bracket; the
roller floats between the two seat faces with a small axial play.

The big roller's axle is one rod in blind seats at both ends.  The small
roller's axle is split: two pins, each stopped by a collar against its
bearing's inner ring and pushed outward by a spring between the collars.  Held
back, the pins lie inside the spacers, and the small roller goes in last,
radially between its two big neighbours; released, they snap into their
seats.  That is how the ring closes (see `omniwheel.checks.sequence`).

The default ("auto") bearing is, for each kind of roller, the one with the largest
static rating whose seat leaves 1 mm of metal round it: for the APR the 635
(5 x 19 x 6) in the big roller's 33.5 mm cup floor, where the contact out at the
roller's end loads the bearing nearest it with twice the floor's load (see
`omniwheel.wheel.loads`), and the 625 (5 x 16 x 5) in the small roller's 19.5 mm
end, 1.75 mm of metal round it (the 635's 19 mm would leave 0.25 mm).

Roller-local coordinates: x along the axis from the roller's middle, as in
`omniwheel.rollers.profile`.  Every length is mm.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from omniwheel.wheel.bearings import Bearing
from omniwheel.wheel.fasteners import DOWEL_FIT, DOWEL_HOLE_FIT
from omniwheel.wheel.fits import Fit, fit
from omniwheel.wheel.layout import Layout, design_clearance
from omniwheel.wheel.spec import TolerancesSpec, resolve_bearing
from omniwheel.wheel.springs import Spring, design_spring

HOUSING_FIT = "N7"  # the bearing's seat in the roller: rotating outer-ring load
SHAFT_FIT = "g6"  # a solid axle: the inner ring slides on, the seats take it without force
PIN_FIT = "f6"  # a split axle's pins: they slide under their spring (a 5 mm f6 pin: 2 to 18 um in the bore)
SEAT_FIT = "H7"  # the bracket's seat, drilled and reamed
PLAIN_BORE_FIT = "H8"  # a plain roller bore running on the g6 axle

# The limits the drawings state for the lengths in the axial chains are the spec's (`tolerances.*`:
# the roller's length and seats, the spacer, the bracket's seat faces and blind seats, the dowel
# holes, the axles and pins, the side plates' tabs): the chains read them there, the drawings print them
BEARING_WIDTH = (0.0, -0.12)  # ISO 492 normal class, inner and outer ring width, bore up to 10 mm
INTERNAL_AXIAL_PLAY = 0.10  # a 5 mm deep groove ball bearing's axial internal play, upper bound

LEAST_SPACER = 0.05  # mm: the thinnest spacer ground
LEAST_FACE_GAP = 0.01  # mm a seat face gap widened for the tolerances leaves at the end face's worst case
AXLE_FLOAT = 0.3  # a solid axle's nominal free length between the bottoms of its blind seats, at least
AXLE_FLOAT_LEAST = 0.05  # and at its worst case, where the tolerances' stack takes more than AXLE_FLOAT
PIN_END_GAP = 0.15  # a split pin's tip short of its seat's bottom
PIN_HELD_INSIDE = 0.05  # a held-back pin's tip inside its spacer's outer face
COLLAR_LENGTH = 1.0
SPRING_SEAT_MARGIN = 0.5  # the spring's outside this much inside its collar's: it bears on the collar alone
PLAIN_LAND = 1.0  # a plain bore's running land, in axle diameters


@dataclass(frozen=True)
class Link:
    """One length of an axial chain: its nominal share of the result and its limits."""

    name: str
    nominal: float  # signed: + widens the result
    upper: float  # largest deviation of its share (mm)
    lower: float  # smallest deviation of its share (mm)
    source: str

    def to_dict(self) -> dict:
        return {"name": self.name, "nominal_mm": self.nominal, "deviation_mm": [self.lower, self.upper],
                "source": self.source}


@dataclass(frozen=True)
class Chain:
    """A worst-case (arithmetic) tolerance stack."""

    name: str
    links: tuple[Link, ...]

    @property
    def nominal(self) -> float:
        return sum(k.nominal for k in self.links)

    @property
    def most(self) -> float:
        return self.nominal + sum(k.upper for k in self.links)

    @property
    def least(self) -> float:
        return self.nominal + sum(k.lower for k in self.links)

    def to_dict(self) -> dict:
        return {"name": self.name, "nominal_mm": self.nominal, "least_mm": self.least, "most_mm": self.most,
                "links": [k.to_dict() for k in self.links]}


@dataclass(frozen=True)
class Spacer:
    bore: float
    outside: float
    thickness: float
    x: float  # roller-local position of its face against the inner ring (the right-hand one; mirrored)


@dataclass(frozen=True)
class Pin:
    """One half of a split axle: a rod with a collar at its inner end."""

    diameter: float
    collar_diameter: float
    collar_length: float
    inner: float  # roller-local x of the collar's inner face (right-hand pin; the left is mirrored)
    tip: float  # roller-local x of its tip, in place
    travel: float  # how far it is held back for the roller to go in

    @property
    def length(self) -> float:
        """The whole pin, collar included."""
        return self.tip - self.inner + self.collar_length


@dataclass(frozen=True)
class Shoulder:
    """A mecanum roller's axle: a headed pin whose shank runs through both side plates'
    tabs and the roller's bearings, its thread end's nut outside the far tab."""

    diameter: float  # the shank, modelled at the g6 mean
    head_diameter: float
    head_length: float
    face: float  # roller-local x of the head's face against tab a's outer face
    thread: float  # metric size of the turned-down end
    thread_length: float  # past tab b's outer face (-face): the nut and two threads

    @property
    def length(self) -> float:
        """Head to thread tip."""
        return self.head_length + 2 * self.face + self.thread_length


@dataclass(frozen=True)
class RotationDesign:
    kind: str
    bearing: Bearing | None  # None: a plain bore
    face_x: float  # roller-local x of the end face the bearing sits in (the cup floor for a cupped roller)
    seat_radius: float  # the bearing's housing (or the plain land's) radius: the N7 (H8) mean
    seat_depth: float
    relief_radius: float  # the bore between the seats
    face_gap: float  # end face to the bracket's seat face, nominal
    seat_mouth: float  # roller-local x of the bracket's seat face
    seat_depth_bracket: float  # how deep the bracket's seat is drilled past its face
    spacer: Spacer
    axle_length: float | None  # a solid axle, tip to tip
    pin: Pin | None  # a split axle's pins
    axle_diameter: float  # modelled size: the g6 mean
    seat_diameter: float  # modelled size of the bracket's seat: the H7 mean
    bearing_rings: tuple[float, float] | None  # modelled bore and outside of the bearing: their ISO 492 means
    fits: tuple[Fit, ...]
    play: Chain  # the roller's axial play between its brackets' seat faces
    face_clearance: Chain  # the least gap from the roller's face to a bracket face, the roller pushed over
    axle_float: Chain | None  # a solid axle's free length between its seats' bottoms, or a pin's gap at its
    # seat's bottom (None: a mecanum roller's axle passes through its tabs)
    shoulder: Shoulder | None = None  # a mecanum roller's axle
    spring: Spring | None = None  # a split axle's, between its pins' collars (`omniwheel.wheel.springs`)

    @property
    def split(self) -> bool:
        return self.pin is not None

    @property
    def shaft_class(self) -> str:
        """The axle's (or pins') tolerance class, as its drawing and title state it."""
        return self.fits[0].shaft


def tab_holders(face: float, gap: float, tol: TolerancesSpec) -> tuple[Link, ...]:
    """The side plates' tabs, bent: their faces as the press brake leaves them."""
    return (Link("tab faces apart (2 x end face + gap)", 2 * (face + gap), 2 * tol.tab_face, -2 * tol.tab_face,
                 f"bent tabs, +/-{tol.tab_face:g} each from the plate"),)


def bracket_holders(face: float, gap: float, radial_play: float, dowel: Fit, shaft: Fit,
                    tol: TolerancesSpec) -> tuple[Link, ...]:
    """Two brackets' seat faces, each bracket located on the lower hub plate by a dowel."""
    return (
        Link("seat faces apart (2 x end face + gap)", 2 * (face + gap), 2 * tol.seat_face, -2 * tol.seat_face,
             f"spot-faced seat faces, +/-{tol.seat_face:g} each from the bracket's dowel hole"),
        Link("dowel holes in the lower hub plate", 0.0, 2 * tol.dowel_position, -2 * tol.dowel_position,
             f"reamed, +/-{tol.dowel_position:g} each"),
        Link("dowels and seats in their holes", 0.0, 2 * radial_play, -2 * radial_play,
             f"{dowel.designation} and {shaft.designation}: half their largest clearance, each bracket"))


def spider_holders(face: float, gap: float, radial_play: float, dowel: Fit, shaft: Fit,
                   tol: TolerancesSpec) -> tuple[Link, ...]:
    """Two seat faces of one spider, each the ends of its two halves' grooves: the halves are
    registered by the axles in their grooves, so the one that stands out is at most the axle's
    clearance in its groove nearer (the spacer bears on it; the halves move together, nearer at
    one end and farther at the other)."""
    return (Link("seat faces apart (2 x end face + gap)", 2 * (face + gap), 2 * tol.seat_face, -2 * tol.seat_face,
                 f"the grooves' end faces, +/-{tol.seat_face:g} each from the half's bore"),
            Link("the halves registered by the axles in their grooves", 0.0, 0.0, -2 * radial_play,
                 f"{shaft.designation}: its largest clearance"))


@functools.lru_cache(maxsize=16)  # read by the rollers, the brackets, the axles and the assembly: made once
def rotation_design(layout: Layout, kind: str) -> RotationDesign:
    """One spacer serves every kind of roller: the thinnest of the spacers each kind's own
    chain allows (their seats' fits differ: a split axle's pins are f6, a solid axle g6)."""
    return _designed(layout, kind, min(_designed(layout, k, None).spacer.thickness for k in layout.kinds))


@functools.lru_cache(maxsize=32)
def _designed(layout: Layout, kind: str, spacer_thickness: float | None, trial_gap: float | None = None
              ) -> RotationDesign:
    """The kind's design with the spacer given, or (None) the thickest its own chain allows; at
    the layout's seat face gap, or (`trial_gap`) at another, where no spacer is refused."""
    s = layout.spec
    r = layout.roller(kind)
    d = s.axle.diameter
    tol = layout.tolerances
    face = r.length_mm / 2 - layout.kind(kind).cup_depth
    gap = seat_face_gap(layout) if trial_gap is None else trial_gap
    engagement = s.bracket.engagement
    bearing = resolve_bearing(s, kind)

    carrier = layout.wheel_type
    style = carrier.axle_style(layout, kind)
    split = style == "split"
    shaft_class = PIN_FIT if split else SHAFT_FIT
    # every fitted size is modelled at the middle of its limits (the size CAM cuts to): the
    # seats in the roller, the bearing's rings, the axle and the bracket's seats
    shaft = fit("pin in the bracket's seat" if split else "axle in the bracket's seat", d, SEAT_FIT, shaft_class)
    fits = [shaft]
    if bearing is not None:
        housing = fit(f"bearing {bearing.name} in the {kind} roller", bearing.D, HOUSING_FIT, "bearing outside")
        on_axle = fit(f"bearing {bearing.name} on the {'pin' if split else 'axle'}", d, "bearing bore", shaft_class)
        seat_r, depth = housing.hole_middle / 2, bearing.B
        rings = (on_axle.hole_middle, housing.shaft_middle)
        relief = math.floor(bearing.D1 - 1.0) / 2  # under the outer ring's shoulder, clear of its shield
        # on the inner rings only: a half-millimetre size under the least d1 of every kind's bearing,
        # so that one spacer serves every roller
        d1 = min(b.d1 for b in (resolve_bearing(s, k) for k in layout.kinds) if b is not None)
        spacer_out = math.floor(2 * d1) / 2
        fits += [housing, on_axle]
        width_dev = BEARING_WIDTH
    else:
        plain = fit(f"the {kind} roller's plain bore on the axle", d, PLAIN_BORE_FIT, shaft_class)
        seat_r, depth = plain.hole_middle / 2, PLAIN_LAND * d
        rings = None
        relief = d / 2 + 1.0
        spacer_out = 1.6 * d
        fits.append(plain)
        width_dev = (0.0, 0.0)
    fits.append(fit("dowel in a bracket base and the lower hub plate", s.hub.dowel_diameter, DOWEL_HOLE_FIT, DOWEL_FIT))
    fits.append(bolt_fit(s.hub.bolt_diameter))

    mouth = face + gap
    shaft_mean, seat_mean = shaft.shaft_middle, shaft.hole_middle
    dowel = fits[-2]
    radial_play = max(shaft.max_clearance, 0.0) / 2 + max(dowel.max_clearance, 0.0) / 2

    def play_chain(thickness: float) -> Chain:
        return Chain(f"{kind} roller: axial play between its {carrier.holder_faces}", (
            *carrier.holder_links(face, gap, radial_play, dowel, shaft, tol),
            Link("roller seat shoulders apart", -2 * (face - depth), 2 * tol.seat_depth + tol.roller_length,
                 -2 * tol.seat_depth - tol.roller_length,
                 f"turned: length +/-{tol.roller_length:g}, each shoulder from its end face +/-{tol.seat_depth:g}"),
            Link("bearing widths" if bearing else "plain lands", -2 * depth, -2 * width_dev[1], -2 * width_dev[0],
                 "ISO 492 normal class" if bearing else "part of the roller"),
            Link("spacers", -2 * thickness, 2 * tol.spacer_thickness, -2 * tol.spacer_thickness,
                 f"ground, +/-{tol.spacer_thickness:g}"),
        ))

    # the thickest spacer, in 0.01 mm steps, that leaves the spec's least play at the worst case
    bare = play_chain(0.0)
    thickness = math.floor((bare.least - s.bearings.axial_play) / 2 * 100 + 1e-9) / 100
    if spacer_thickness is not None:
        thickness = spacer_thickness
    elif thickness < LEAST_SPACER and trial_gap is None:
        from omniwheel.core.errors import DesignError  # late: errors import nothing of the wheel
        # the gap is the design clearance rounded up (seat_face_gap); the tolerances, as this way of
        # making sets them
        keys = ("bearings.axial_play", "bracket.clearance",
                *dict.fromkeys(layout.making.tolerance_key(n) for n in ("roller_length", "seat_face", "seat_depth")))
        raise DesignError("spacer", f"the {gap:.3f} mm gap to the bracket leaves {thickness:.2f} mm for a spacer "
                          f"at {s.bearings.axial_play:g} mm least axial play; it needs at least {LEAST_SPACER:g} mm",
                          keys, shortfall=(LEAST_SPACER - thickness) / LEAST_SPACER)
    spacer = Spacer(bore=d + 0.1, outside=spacer_out, thickness=thickness, x=face)
    play = play_chain(thickness)
    # the roller pushed against one side: its face is the spacer (and the inner
    # ring's stand-out beyond the face) from the bracket, less the bearing's own play
    preloaded = split  # the pins' spring pushes the inner rings apart
    internal = INTERNAL_AXIAL_PLAY if bearing is not None and not preloaded else 0.0
    face_clearance = Chain(f"{kind} roller: least gap from its end face to a bracket face", (
        Link("spacer", thickness, tol.spacer_thickness, -tol.spacer_thickness, f"ground, +/-{tol.spacer_thickness:g}"),
        Link("inner ring standing out of the face", 0.0, tol.seat_depth + width_dev[0], width_dev[1] - tol.seat_depth,
             "bearing width (ISO 492) less the seat's depth" if bearing else "none: the land is the face"),
        Link("bearing's internal axial play", 0.0, 0.0, -internal,
             "deep groove ball bearing, upper bound" if internal else
             ("none: the pins' spring preloads the bearings" if bearing else "none: a plain bore")),
    ))

    bottom = mouth + engagement
    pin = None
    axle_length = None
    shoulder = None
    spring = None
    if style == "through":
        from omniwheel.wheel.bolting import HEADS
        from omniwheel.wheel.fasteners import NUTS  # late: the fasteners read the spec

        tab = s.hub.plate_thickness
        thread = max(m for m in HEADS if m < d - 0.5) if any(m < d - 0.5 for m in HEADS) else min(HEADS)
        shoulder = Shoulder(diameter=shaft_mean, head_diameter=HEADS[thread][0] + 1.0, head_length=HEADS[thread][1],
                            face=mouth + tab, thread=thread, thread_length=NUTS[thread][1] + 2.0)
        axle_float = None
    elif split:
        inner = face - depth
        tip = bottom - PIN_END_GAP
        held = face + thickness - PIN_HELD_INSIDE
        pin = Pin(diameter=shaft_mean, collar_diameter=d + 1.5, collar_length=COLLAR_LENGTH, inner=inner,
                  tip=tip, travel=tip - held)
        # between the collars' backs, its outside inside theirs (smaller than the inner ring's shoulder, so
        # that it bears on the collar and the collar on the inner ring alone, never on a shield)
        if spacer_thickness is not None:  # the design itself, not the pass that sizes its own spacer
            working = 2 * (inner - COLLAR_LENGTH)
            spring = design_spring(working, working - 2 * pin.travel, 2 * relief,
                                   pin.collar_diameter - SPRING_SEAT_MARGIN)
        axle_float = Chain(f"{kind} pin: depth in its seat, the roller floated away", (
            Link("pin tip past the seat face, the roller centred", tip - mouth, PIN_END_GAP, 0.0,
                 "it may go on to the seat's bottom"),
            Link("the roller floated away from this seat", 0.0, 0.0, -max(play.most, 0.0) / 2, "half the most play"),
            Link("pin, collar to tip", 0.0, tol.axle_length, -tol.axle_length, f"faced, +/-{tol.axle_length:g}"),
            Link("bearing width under the collar", 0.0, -width_dev[0], width_dev[1], "ISO 492 normal class"),
        ))
    else:
        def float_chain(length: float) -> Chain:
            return Chain(f"{kind} axle: free length between its blind seats' bottoms", (
                Link("seat faces apart", 2 * (face + gap), 2 * (tol.seat_face + tol.dowel_position + radial_play),
                     -2 * (tol.seat_face + tol.dowel_position + radial_play), "as in the play chain"),
                Link("seat depths", 2 * engagement, 2 * tol.blind_depth, -2 * tol.blind_depth,
                     f"drilled flat, +/-{tol.blind_depth:g}"),
                Link("axle", -length, tol.axle_length, -tol.axle_length, f"faced, +/-{tol.axle_length:g}"),
            ))

        # AXLE_FLOAT nominal, or more where the stack's worst case would leave less than AXLE_FLOAT_LEAST
        stack = float_chain(0.0).nominal - float_chain(0.0).least
        free = max(AXLE_FLOAT, stack + AXLE_FLOAT_LEAST)
        axle_length = math.floor((2 * bottom - free) * 100) / 100
        axle_float = float_chain(axle_length)
    return RotationDesign(
        kind=kind, bearing=bearing, face_x=face, seat_radius=seat_r, seat_depth=depth, relief_radius=relief,
        face_gap=gap, seat_mouth=mouth, seat_depth_bracket=engagement, spacer=spacer, axle_length=axle_length,
        pin=pin, axle_diameter=shaft_mean, seat_diameter=seat_mean, bearing_rings=rings, fits=tuple(fits), play=play,
        face_clearance=face_clearance, axle_float=axle_float, shoulder=shoulder, spring=spring)


SEAT_FACE_STEP_MM = 0.05


@functools.lru_cache(maxsize=16)
def seat_face_gap(layout: Layout) -> float:
    """From a roller's end face to its bracket's seat face: the design clearance
    rounded up to 0.05 mm, a dimension the drawing can state and that does not move
    with the mesh tolerance (0.55 mm for every tolerance up to 0.013 mm).  The plate's
    cut edge stays at the design clearance; the seat face is spot-faced back to this.

    Wider, in the same steps, where the tolerances' worst case (a printed part's, say) would
    leave a roller's spacer thinner than LEAST_SPACER or its end face nearer the seat face than
    LEAST_FACE_GAP:
    each step of the gap makes the spacer that much thicker (the play chain holds the gap twice
    and the two spacers), and the face's clearance with it."""
    gap = math.ceil(design_clearance(layout) / SEAT_FACE_STEP_MM - 1e-9) * SEAT_FACE_STEP_MM
    trials = [_designed(layout, kind, None, gap) for kind in layout.kinds]
    shared = min(t.spacer.thickness for t in trials)  # one spacer serves every kind (rotation_design)
    short = max(LEAST_SPACER - shared, *(LEAST_FACE_GAP - (t.face_clearance.least - (t.spacer.thickness - shared))
                                         for t in trials))
    if short > 1e-9:
        gap = round(gap + math.ceil(short / SEAT_FACE_STEP_MM - 1e-9) * SEAT_FACE_STEP_MM, 9)
    return gap


def bolt_fit(hole: float) -> Fit:
    """A bolt in its clearance hole: the hole drilled H13 (ISO 273's holes), the thread's
    major diameter 6g (ISO 965: es -0.019, Td 0.150 mm for M4), against the thread's nominal size."""
    size = math.floor(hole)
    h13 = 0.18 if hole <= 6 else 0.22
    return Fit(f"M{size} bolt in its {hole:g} mm hole", hole, "H13", (h13, 0.0), f"M{size} 6g",
               (size - hole - 0.019, size - hole - 0.169))

