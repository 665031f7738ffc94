"""The wheel spec: one frozen, typed parameter model with the APR wheel's defaults.

A spec is loaded from TOML or a dict, overridden by dotted `key=value` pairs and
printed back as TOML that loads to the same spec.  Every value is checked on the
way in, first on its own (type, range) and then against the others (a roller
that does not fit its share of the circle, a cup wider than the roller's end);
each refusal is one `SpecError` naming the key, the value and what is allowed.

Lengths are millimetres.  The defaults are the paper's (Sensors 2016, 16, 1658)
where it gives a number, and a feasible design choice where it does not.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import stat
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any

from omniwheel.core.errors import NOT_SHOWN, SpecError
from omniwheel.wheel import geometry as g
from omniwheel.wheel.bearings import CATALOGUE
from omniwheel.wheel.bolting import CLASS_12_LEAST, CLEARANCE, GRADES, metric_size
from omniwheel.wheel.materials import PRINT_MATERIALS
from omniwheel.wheel.registry import MAKINGS, WHEEL_TYPES, wheel_type
from omniwheel.wheel.ring import Ring


@dataclass(frozen=True)
class Bound:
    """The allowed interval of a number, and how to say it."""

    lo: float | None = None
    lo_open: bool = False
    hi: float | None = None
    hi_open: bool = False
    zero: bool = False  # 0 is allowed too, meaning "none" (no cover, no cup, a sharp edge)

    def admits(self, v: float) -> bool:
        if self.zero and v == 0:
            return True
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        if self.hi is not None and (v >= self.hi if self.hi_open else v > self.hi):
            return False
        return True

    def describe(self) -> str:
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '>='} {self.lo:g}")
        if self.hi is not None:
            parts.append(f"{'<' if self.hi_open else '<='} {self.hi:g}")
        text = " and ".join(parts)
        return f"0 or {text}" if self.zero else text


POSITIVE = Bound(lo=0.0, lo_open=True, hi=1e5)
MIN_RIM = 1.0  # mm of metal a turned end face keeps round a cup or a bore
NON_NEGATIVE = Bound(lo=0.0, hi=1e5)
# The thinnest feature a part may have (a sleeve, a plate, a fillet, a hole), in
# mm: far below anything a shop makes, yet far above what a mesh file holds round
# a wheel of this size, so that no part is ever written empty or flat.
MIN_FEATURE = 0.05
FEATURE = Bound(lo=MIN_FEATURE, hi=1e5)
FEATURE_OR_NONE = Bound(lo=MIN_FEATURE, hi=1e5, zero=True)
MIN_SIZE = 1.0  # mm: the least diameter or length of a roller, an axle, a bore
SIZE = Bound(lo=MIN_SIZE, hi=1e5)
DENSITY = Bound(lo=0.01, hi=25.0)  # g/cm3: from foams to the densest metals
SPEED_RPM = Bound(lo=0.01, hi=1e4)


def param(default: Any, doc: str, unit: str = "mm", bound: Bound | None = POSITIVE,
          choices: Sequence[str] = (), judges: bool = False) -> Any:
    """A spec key; `judges` marks a limit that only judges a value measured without it (a
    build need not be made again when it changes: `Spec.measured`)."""
    return field(default=default, metadata={"doc": doc, "unit": unit, "bound": bound, "choices": choices,
                                            "judges": judges})


@dataclass(frozen=True)
class WheelSpec:
    type: str = param("alternating", "the wheel's type (the paper's Fig. 1): alternating big and small rollers in one "
                      "plane (the APR's, rollers.*), a single row of equal rollers (single_row.*), two such rows "
                      "side by side, the second turned half a pitch (double_row.*), or mecanum rollers leaning from "
                      "the wheel's axis between two side plates (mecanum.*)", unit="", bound=None,
                      choices=WHEEL_TYPES)
    diameter: float = param(300.0, "outer diameter of the running surface, cover included",
                            bound=Bound(lo=10.0, hi=1e4))
    width: float = param(46.0, "axial width of the wheel (of each row, for a double row)", bound=SIZE)
    cover: float = param(0.8, "thickness of the adherent plastic cover on every roller (0: none)",
                         bound=Bound(lo=MIN_FEATURE, hi=5.0, zero=True))
    pairs: int = param(7, "number of big + small roller pairs (wheel.type = alternating)", unit="",
                       bound=Bound(lo=3, hi=60))
    making: str = param("machined", "how the rollers, brackets and hub plates are made: turned and laser-cut "
                        "aluminium (the APR's), or printed in print.material, each roller as two halves, "
                        "by the rules of print.* (bearings, pins, fasteners and covers are the same either way)",
                        unit="", bound=None, choices=MAKINGS)


@dataclass(frozen=True)
class BigRollerSpec:
    diameter: float = param(44.48, "largest diameter of the metal barrel", bound=SIZE)
    length: float = param(67.5, "length of the roller between its end planes", bound=SIZE)
    cup_radius: float = param(16.75, "radius of the recess at each end that houses the small roller's end",
                              bound=SIZE)
    cup_depth: float = param(15.5, "depth of that recess (0: no cup)", bound=FEATURE_OR_NONE)


@dataclass(frozen=True)
class SmallRollerSpec:
    diameter: float = param(26.52, "largest diameter of the metal barrel", bound=SIZE)
    length: float = param(60.5, "length of the roller between its end planes", bound=SIZE)


@dataclass(frozen=True)
class RollersSpec:
    big: BigRollerSpec = field(default_factory=BigRollerSpec)
    small: SmallRollerSpec = field(default_factory=SmallRollerSpec)
    edge_fillet: float = param(0.5, "radius of the fillet on every roller's end edges (0: sharp)",
                               bound=FEATURE_OR_NONE)


@dataclass(frozen=True)
class SingleRowSpec:
    count: int = param(12, "number of equal rollers round the wheel (wheel.type = single-row); even, since every "
                       "other roller is a module on a solid axle and those between go in on split pins", unit="",
                       bound=Bound(lo=6, hi=120))
    diameter: float = param(40.0, "largest diameter of each metal barrel", bound=SIZE)
    length: float = param(50.0, "length of each roller between its end planes", bound=SIZE)


@dataclass(frozen=True)
class DoubleRowSpec:
    count: int = param(8, "number of equal rollers in each of the two rows (wheel.type = double-row); even, as "
                       "single_row.count", unit="", bound=Bound(lo=4, hi=120))
    diameter: float = param(40.0, "largest diameter of each metal barrel", bound=SIZE)
    length: float = param(70.0, "length of each roller between its end planes: long enough that each row's "
                          "rollers reach over the other row's gaps", bound=SIZE)
    spacing: float = param(44.0, "distance between the two rows' mid-planes, each row a hub of its own (two "
                           "plates round its brackets), joined by the boss's bolts", bound=SIZE)


@dataclass(frozen=True)
class MecanumSpec:
    angle: float = param(45.0, "angle of the rollers' axes from the wheel's axis (wheel.type = mecanum)", unit="deg",
                         bound=Bound(lo=15.0, hi=75.0))
    diameter: float = param(28.4, "largest diameter of each metal roller (the running surface is twice wheel.cover "
                            "more); its profile follows, exact for a circular silhouette, as long as the contact "
                            "spans wheel.width", bound=SIZE)
    count: int = param(0, "number of rollers (0: the least that keeps a roller under the wheel at every angle)",
                       unit="", bound=Bound(lo=3, hi=120, zero=True))


@dataclass(frozen=True)
class AxleSpec:
    diameter: float = param(5.0, "diameter of the roller axles (and of the bearings' bores)", bound=SIZE)
    small: str = param("split", "the small roller's axle: two pins a spring inside the roller pushes into their "
                       "seats, so that the ring closes (split), or one rod (solid: the last roller cannot go in)",
                       unit="", bound=None, choices=("split", "solid"))


@dataclass(frozen=True)
class BearingsSpec:
    type: str = param("auto", "the ball bearing at each roller end (omniwheel.wheel.bearings); auto: the "
                      "largest static rating that fits the axle with 1 mm of metal round its seat (the APR: 625), "
                      "or a plain bore when none fits; plain: the roller's bore runs on the axle", unit="",
                      bound=None, choices=("auto", *CATALOGUE, "plain"))
    axial_play: float = param(0.02, "least axial play of each roller between its brackets' faces, at the worst "
                              "case of every tolerance in its chain", bound=Bound(lo=0.0, lo_open=True, hi=2.0))


@dataclass(frozen=True)
class BracketSpec:
    thickness: float = param(8.0, "thickness of the laser-cut roller bracket plate", bound=SIZE)
    clearance: float = param(0.5, "least running clearance between a rotating and a fixed part", bound=FEATURE)
    engagement: float = param(6.0, "depth an axle end enters its seat in the bracket", bound=FEATURE)
    wall: float = param(1.5, "least metal round an axle seat", bound=FEATURE)
    base_length: float = param(28.0, "radial length of the bracket base clamped between the hub plates", bound=SIZE)
    base_width: float = param(20.0, "width of the bracket base", bound=SIZE)


@dataclass(frozen=True)
class HubSpec:
    plate_thickness: float = param(3.0, "thickness of each hub side plate (a mecanum wheel: of its two bent side "
                                   "plates)", bound=FEATURE)
    bore_diameter: float = param(12.0, "motor shaft bore at the hub centre", bound=SIZE)
    bolt_diameter: float = param(6.6, "clearance hole of the bolts through hub plates and bracket bases (M6)",
                                 bound=Bound(lo=2.2, hi=1e5))  # ISO 273's fine hole for M2, the least bolt modelled
    bolt_grade: str = param("12.9", "property class of the hub's bolts (ISO 898-1): their clamp holds each "
                            "bracket base against turning", unit="", bound=None, choices=GRADES)
    dowel_diameter: float = param(4.0, "dowel pin (ISO 8734, m6 in reamed H7 holes) that locates each bracket "
                                  "base on the lower hub plate", bound=SIZE)
    drive: str = param("key", "how the motor shaft drives the hub: a DIN 6885 parallel key, or a D-flat",
                       unit="", bound=None, choices=("key", "flat"))
    carrier: str = param("plates", "how an in-plane wheel holds its rollers: brackets clamped between two hub "
                         "plates (plates), or each row's hub and brackets as one part, every roller on split pins "
                         "set in radially (spider: the small wheels' carrier, for rows of cup-less rollers)",
                         unit="", bound=None, choices=("plates", "spider"))
    flat_depth: float = param(1.0, "depth of the shaft's flat (hub.drive = flat)", bound=FEATURE)
    spokes: int = param(7, "spokes the hub plates are lightened to, between the boss and the bracket bases "
                        "(0: solid plates)", unit="", bound=Bound(lo=3, hi=60, zero=True))
    spoke_width: float = param(8.0, "width of each spoke", bound=SIZE)


@dataclass(frozen=True)
class MaterialsSpec:
    aluminium_density: float = param(2.70, "rollers, brackets and hub plates", unit="g/cm3", bound=DENSITY)
    cover_density: float = param(1.20, "roller cover (polyurethane)", unit="g/cm3", bound=DENSITY)
    axle_density: float = param(7.90, "axles (stainless steel)", unit="g/cm3", bound=DENSITY)
    bracket: str = param("aluminium", "the roller brackets: laser-cut aluminium 6082-T6, or printed ABS (the "
                         "paper's first prototype, whose brackets broke in fatigue)", unit="", bound=None,
                         choices=("aluminium", "abs"))


@dataclass(frozen=True)
class ChecksSpec:
    max_rim_gap: float = param(2.5, "largest metal rim gap (the paper's 2.5 mm)", judges=True)
    max_running_gap: float = param(4.0, "largest gap of the covered running surfaces, fillets included", judges=True)
    max_ripple_um: float = param(15.0, "largest peak-to-peak ripple of the wheel centre, nominal", unit="um",
                                 judges=True)
    max_ripple_p99_um: float = param(150.0, "largest 99th-percentile ripple over the tolerances", unit="um",
                                     judges=True)
    sim_ripple_allowance_um: float = param(10.0, "what the simulator's soft contacts may add to the chassis "
                                           "ripple beyond the contact trace's and the hulls' facets, stated before "
                                           "the run (MuJoCo's default contacts add some 170 um)", unit="um",
                                           bound=NON_NEGATIVE, judges=True)
    max_lateral_offset: float = param(0.01, "largest sideways excursion of the contact beyond where its type puts "
                                      "it (in-plane types: the mid-plane; a double row: its rows' planes; "
                                      "mecanum: the wheel's side faces)",
                                      bound=NON_NEGATIVE, judges=True)
    wheel_speed_rpm: float = param(45.0, "wheel speed the vibration is reported at (the paper's 62 % PWM)",
                                   unit="rpm", bound=SPEED_RPM)
    trace_step_deg: float = param(0.01, "angular step of the contact trace", unit="deg",
                                  bound=Bound(lo=1e-3, hi=1.0))  # 1e-4 took 2.7 GB
    dynamic_factor: float = param(2.5, "the wheel's load in the strength checks, in times its share of the robot's "
                                  "weight: kerbs, steps and sills at walking speed", unit="",
                                  bound=Bound(lo=1.0, hi=20.0))
    safety_factor: float = param(1.5, "least safety factor of every strength check, against yield under the "
                                 "dynamic load and against fatigue under the rolling load", unit="",
                                 bound=Bound(lo=1.0, hi=10.0))


SHOP_LIMIT = Bound(lo=0.0, hi=1.0)  # a +/- limit a drawing states


@dataclass(frozen=True)
class TolerancesSpec:
    """The limits the drawings state and the checks assume: one set of numbers.  The ripple's
    Monte Carlo takes the first three as 3 sigma; the axial chains stack the rest at their
    worst (`omniwheel.wheel.rotation`).  Each is printed on the drawing of its part."""

    roller_diameter: float = param(0.02, "turned diameter of a roller's barrel, +/- (3 sigma)", bound=NON_NEGATIVE)
    axis_position: float = param(0.02, "radial position of a roller's axis: its bracket seats' place from the "
                                 "bracket's dowel hole, +/- (3 sigma)", bound=NON_NEGATIVE)
    cover_thickness: float = param(0.05, "cover thickness, +/- (3 sigma)", bound=NON_NEGATIVE)
    roller_length: float = param(0.02, "a roller's turned length, end face to end face, +/-", bound=SHOP_LIMIT)
    seat_depth: float = param(0.01, "a roller's bearing seat: its shoulder from the end face and its depth, "
                              "turned in the same set-up, +/-", bound=SHOP_LIMIT)
    spacer_thickness: float = param(0.01, "a spacer's ground thickness, +/-", bound=SHOP_LIMIT)
    seat_face: float = param(0.02, "a bracket's spot-faced seat face from its dowel hole, +/-", bound=SHOP_LIMIT)
    dowel_position: float = param(0.01, "a reamed dowel hole's position, in the hub plates and the bracket, +/-",
                                  bound=SHOP_LIMIT)
    axle_length: float = param(0.05, "an axle's length, or a pin's from its collar to its tip, faced, +/-",
                               bound=SHOP_LIMIT)
    blind_depth: float = param(0.05, "a bracket's blind axle seat, its drilled depth, +/-", bound=SHOP_LIMIT)
    tab_face: float = param(0.2, "a mecanum side plate's bent tab from the plate's datum, +/-", bound=SHOP_LIMIT)
    samples: int = param(10000, "Monte Carlo samples (drawn in seeded chunks of 10000: past a million or so, "
                         "--scheduler spreads them over Dask workers)", unit="", bound=Bound(lo=10, hi=20_000_000))
    seed: int = param(1, "random seed: the same seed gives the same samples", unit="", bound=Bound(lo=0, hi=2**32 - 1))


@dataclass(frozen=True)
class BaseSpec:
    radius: float = param(220.0, "robot centre to each wheel centre (the paper's R)")
    wheels: int = param(3, "omni wheels on the base, evenly round its centre: wheel 1 at 180/n deg, the rest "
                        "clockwise (the paper's three at 60, -60 and 180 deg; four at the corners)", unit="",
                        bound=Bound(lo=3, hi=12))
    robot_mass: float = param(35.0, "mass of the whole robot, its wheels included", unit="kg",
                              bound=Bound(lo=0.1, hi=1e4))
    com_height: float = param(150.0, "height of the robot's centre of mass above the floor", bound=SIZE)


@dataclass(frozen=True)
class SimSpec:
    hull_tolerance: float = param(0.005, "largest deviation of a roller's collision hull from the exact barrel",
                                  bound=Bound(lo=1e-3, hi=5.0))
    max_hull_vertices: int = param(0, "cap on a roller hull's vertices for engines that limit them (0: none)",
                                   unit="", bound=Bound(lo=0, hi=100000))
    collision: str = param("hull", "what a roller collides by in MuJoCo: its convex hull (exact to "
                           "sim.hull_tolerance), a capsule, or a row of sim.spheres spheres; lighter models "
                           "run faster and roll less true (`omniwheel simulate --experiment collision` measures "
                           "them)", unit="", bound=None, choices=("hull", "capsule", "spheres"))
    spheres: int = param(9, "spheres along each roller for sim.collision = spheres", unit="",
                         bound=Bound(lo=2, hi=200))
    friction: float = param(1.0, "sliding friction of a roller's cover on the floor", unit="",
                            bound=Bound(lo=0.01, hi=10.0))
    run_speed: float = param(0.3, "speed of the simulated runs of `omniwheel simulate` (validation, curve; the "
                             "rotation's rim speed)", unit="m/s", bound=Bound(lo=0.01, hi=5.0))
    run_distance: float = param(1000.0, "planned distance of each simulated straight or curved run (the "
                                "paper's 1000 mm)", bound=Bound(lo=10.0, hi=100000.0))
    curve_rate: float = param(0.05, "turning rate of the curved runs, in parts of the robot's greatest "
                              "(the paper's 5 %)", unit="", bound=Bound(lo=0.0, hi=1.0))
    robot_errors: str = param("on", "whether `omniwheel simulate` runs the straight and curved runs again with a "
                              "real robot's errors (omniwheel.sim.errors: the encoders' noise, the rolling radii "
                              "the tolerances allow, a rough floor), reported beside the model's exact ones",
                              unit="", bound=None, choices=("on", "off"))
    encoder_jitter_us: float = param(50.0, "each encoder pulse's capture time off by this, +/- (3 sigma), in the "
                                     "runs with a real robot's errors (the pulses' quantisation is the model's "
                                     "already)", unit="us", bound=Bound(lo=0.0, hi=1e4))
    floor_roughness: float = param(0.2, "RMS height of the floor's irregularities in the runs with a real robot's "
                                   "errors (0: flat)", bound=Bound(lo=0.0, hi=10.0))
    floor_cell: float = param(20.0, "spacing of the rough floor's heights", bound=Bound(lo=2.0, hi=1000.0))


@dataclass(frozen=True)
class PrintSpec:
    bed_x: float = param(250.0, "print bed's width (x) for the print plates", bound=Bound(lo=50.0, hi=2000.0))
    bed_y: float = param(210.0, "print bed's depth (y) for the print plates", bound=Bound(lo=50.0, hi=2000.0))
    spacing: float = param(5.0, "gap between parts on a print plate, and from the bed's edge",
                           bound=Bound(lo=1.0, hi=50.0))
    material: str = param("petg", "what the printed parts are printed in (wheel.making = printed), solid: "
                          "its strength along and across the layers in omniwheel.wheel.materials", unit="",
                          bound=None, choices=tuple(PRINT_MATERIALS))
    nozzle: float = param(0.4, "the printer's nozzle; a perimeter is 1.125 of it wide (PrusaSlicer's default)",
                          bound=Bound(lo=0.1, hi=2.0))
    layer_height: float = param(0.2, "the layer height the plates are sliced at", bound=Bound(lo=0.05, hi=1.0))
    perimeters: int = param(3, "the least perimeters a printed wall is made of: the thinnest wall a printed part "
                            "may have", unit="", bound=Bound(lo=1, hi=20))
    tolerance: float = param(0.1, "every printed dimension as printed, +/- (3 sigma): the drawings state it and "
                             "the axial chains and the ripple's Monte Carlo assume it in place of the turned "
                             "and drilled tolerances.*", bound=SHOP_LIMIT)
    max_bridge: float = param(10.0, "the longest span a downward face may bridge without support (wider "
                              "overhangs than 45 deg need support, which the printed parts are laid out to avoid)",
                              bound=Bound(lo=0.0, hi=100.0), judges=True)


@dataclass(frozen=True)
class MeshSpec:
    tolerance: float = param(0.004, "largest deviation of a tessellated surface from the exact one (vertices on "
                             "it); the build's memory grows as it shrinks (the APR: 1.1 GB at 0.001, 1.75 GB at "
                             "0.0005, more than 5.4 GB at 0.0001)", bound=Bound(lo=5e-4, hi=1.0))


@dataclass(frozen=True)
class Spec:
    wheel: WheelSpec = field(default_factory=WheelSpec)
    rollers: RollersSpec = field(default_factory=RollersSpec)
    single_row: SingleRowSpec = field(default_factory=SingleRowSpec)
    double_row: DoubleRowSpec = field(default_factory=DoubleRowSpec)
    mecanum: MecanumSpec = field(default_factory=MecanumSpec)
    axle: AxleSpec = field(default_factory=AxleSpec)
    bearings: BearingsSpec = field(default_factory=BearingsSpec)
    bracket: BracketSpec = field(default_factory=BracketSpec)
    hub: HubSpec = field(default_factory=HubSpec)
    materials: MaterialsSpec = field(default_factory=MaterialsSpec)
    checks: ChecksSpec = field(default_factory=ChecksSpec)
    tolerances: TolerancesSpec = field(default_factory=TolerancesSpec)
    base: BaseSpec = field(default_factory=BaseSpec)
    sim: SimSpec = field(default_factory=SimSpec)
    print: PrintSpec = field(default_factory=PrintSpec)
    mesh: MeshSpec = field(default_factory=MeshSpec)

    def get(self, key: str) -> Any:
        """The value at a dotted key, e.g. ``spec.get("rollers.big.length")``."""
        node: Any = self
        for name in key.split("."):
            node = getattr(node, name)
        return node

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def measured(self) -> Spec:
        """This spec with every limit that only judges (`JUDGING`) at its default: what
        everything a build measures and makes is made from, so that a change of such a limit
        takes the build from the cache and judges it again (`CheckReport.judged`)."""
        sections: dict[str, dict[str, Any]] = {}
        for key in JUDGING:
            section, name = key.split(".")
            sections.setdefault(section, {})[name] = _DEFAULTS[key]
        return dataclasses.replace(self, **{sec: dataclasses.replace(getattr(self, sec), **vals)
                                            for sec, vals in sections.items()})

    def replace(self, **dotted: Any) -> Spec:
        """A new, validated spec with some dotted keys changed (use '__' for '.')."""
        data = self.to_dict()
        for key, value in dotted.items():
            _assign(data, key.replace("__", "."), value)
        return spec_from_dict(data)


def _judging() -> dict[str, Any]:
    """Dotted key -> default of every limit that only judges."""
    out = {}
    base = Spec()
    for sec in fields(base):
        for f in fields(getattr(base, sec.name)):
            if f.metadata.get("judges"):
                out[f"{sec.name}.{f.name}"] = f.default
    return out


_DEFAULTS = _judging()
JUDGING: tuple[str, ...] = tuple(_DEFAULTS)  # the limits that only judge: `Spec.measured` leaves them out


# --- loading ---------------------------------------------------------------

def spec_from_dict(data: Mapping[str, Any]) -> Spec:
    """Build and validate a spec from nested tables; missing keys take defaults."""
    spec = _build(Spec, data, "")
    _check_geometry(spec)
    return spec


def load_spec(path: str | Path | None = None, overrides: list[str] | tuple[str, ...] = (),
              geometry: bool = True) -> Spec:
    """Load a spec from a TOML file (or the defaults) and apply `key=value` overrides.
    With geometry=False each value is checked on its own but not against the others:
    the requirements a design starts from (`omniwheel.design`), whose free keys'
    defaults need not fit the stated ones."""
    data: dict[str, Any] = {}
    if path is not None:
        data = read_toml(path)
    for item in overrides:
        key, value = parse_override(item)
        _assign(data, key, value)
    return spec_from_dict(data) if geometry else _build(Spec, data, "")


MAX_SPEC_BYTES = 1 << 20  # a spec is a page of text; anything larger is not one
MAX_KEY_PARTS = 8  # the deepest key is three parts (rollers.big.length)
MAX_KEY_CHARS = 100
MAX_VALUE_CHARS = 200
MAX_DIGITS = 40  # no number a spec holds needs more digits than this


def read_toml(path: str | Path) -> dict[str, Any]:
    """The tables of a TOML spec file, refusing anything that is not a small text
    file before it is parsed: a device, a pipe, a folder, a huge file, a key
    nested so deep or a number so long that the parser itself would choke."""
    name = str(path)
    try:
        fd = os.open(name, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise SpecError("--spec", name, f"cannot be read ({exc.strerror or exc})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise SpecError("--spec", name, "is not a regular file")
        if st.st_size > MAX_SPEC_BYTES:
            raise SpecError("--spec", name, f"is {st.st_size} bytes; a spec file must be at most "
                                           f"{MAX_SPEC_BYTES} bytes (1 MiB)")
        with os.fdopen(os.dup(fd), "rb") as f:
            raw = f.read(MAX_SPEC_BYTES + 1)
    except OSError as exc:
        raise SpecError("--spec", name, f"cannot be read ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if len(raw) > MAX_SPEC_BYTES:
        raise SpecError("--spec", name, f"grew past {MAX_SPEC_BYTES} bytes while it was read")
    try:
        text = raw.decode("utf-8-sig")  # a byte-order mark is harmless
    except UnicodeDecodeError as exc:
        raise SpecError("--spec", name, f"is not UTF-8 text (byte {exc.start})") from None
    _prescan(text, name)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpecError("--spec", name, f"is not valid TOML ({exc})") from None
    except (RecursionError, MemoryError):
        raise SpecError("--spec", name, "is nested too deeply to be a spec") from None
    except ValueError as exc:  # e.g. a number past the interpreter's digit limit
        raise SpecError("--spec", name, f"holds a value no spec can hold ({exc})") from None


def _prescan(text: str, name: str) -> None:
    """Refuse, in one linear pass, the two inputs the TOML parser handles badly:
    dotted keys of thousands of parts (its memory and time grow with their square) and
    integers of thousands of digits.  Named by the key on that line.

    One state machine over the whole text, as TOML reads it: a key (a table's header, a
    key before its `=`, a key inside an inline table) counts every dot outside its quotes,
    whatever stands round it (`1.1.1` is three parts); a basic string's backslash escapes
    the next character; strings of three quotes, and arrays, run on over lines."""
    table = ""
    key_text: list[str] = []  # the key read so far, character by character
    number = 1
    dots = run = 0
    in_key, header, quote, depth, braces = True, False, "", 0, 0
    i, n = 0, len(text)

    def refuse_dots() -> None:
        key = "".join(key_text).strip(" []")[:60]
        where = key if header or not table else f"{table}.{key}"
        raise SpecError(where, f"line {number}", f"a key has at most {MAX_KEY_PARTS} dotted parts")

    while i < n:
        ch = text[i]
        if quote:  # inside a string: only its end (and a basic string's escapes) matter
            if ch == "\\" and quote[0] == '"':
                i += 2
                continue
            if text.startswith(quote, i):
                i += len(quote)
                quote = ""
                continue
            if ch == "\n":
                number += 1
            i += 1
            continue
        run = run + 1 if ch.isdigit() else 0
        if run > MAX_DIGITS:
            key = "".join(key_text).strip(" []")[:60]
            where = f"{table}.{key}" if table and key else key
            raise SpecError(where or "--spec", f"a number of more than {MAX_DIGITS} digits (line {number})",
                            f"must be a number of at most {MAX_DIGITS} digits")
        if ch in "\"'":
            quote = ch * 3 if text.startswith(ch * 3, i) else ch
            i += len(quote)
            continue
        if ch == "#":  # a comment runs to the end of its line
            while i < n and text[i] != "\n":
                i += 1
            continue
        if ch == "\n":
            number += 1
            if depth == 0 and braces == 0:  # a new line starts a key, unless an array runs on
                if header:
                    table = "".join(key_text).strip(" []").strip()
                in_key, header, dots, key_text = True, False, 0, []
            i += 1
            continue
        if in_key:
            if ch == "[" and not "".join(key_text).strip() and braces == 0:
                header = True
            elif ch == "]" and header:
                in_key = False
            elif ch == "=":
                in_key, dots = False, 0
            elif ch == ".":
                dots += 1
                if dots >= MAX_KEY_PARTS:
                    refuse_dots()
            if in_key or header:
                key_text.append(ch)
        else:
            if ch == "[":
                depth += 1
            elif ch == "]":
                depth = max(depth - 1, 0)
            elif ch == "{":
                braces += 1
                in_key, dots, key_text = True, 0, []
            elif ch == "}":
                braces = max(braces - 1, 0)
            elif ch == "," and braces:
                in_key, dots, key_text = True, 0, []
        i += 1


def parse_override(item: str) -> tuple[str, Any]:
    """`rollers.big.length=70` -> ("rollers.big.length", 70); values are TOML values,
    and a value that is not one is taken as a string."""
    key, sep, raw = item.partition("=")
    key = key.strip()
    if not sep or not key:
        raise SpecError("--set", item, "must be KEY=VALUE with a dotted key, e.g. rollers.big.length=67.5")
    if len(key) > MAX_KEY_CHARS or key.count(".") >= MAX_KEY_PARTS:
        raise SpecError("--set", item, f"the key must have at most {MAX_KEY_PARTS} dotted parts "
                                       f"and {MAX_KEY_CHARS} characters")
    if any(not part.strip() for part in key.split(".")):
        raise SpecError("--set", item, "the key has an empty part; write it like rollers.big.length")
    raw = raw.strip()
    digits = raw.lstrip("+-").replace("_", "")
    if digits.isdigit() and len(digits) > MAX_DIGITS:
        raise SpecError(key, f"a number of {len(digits)} digits", f"must be a number of at most {MAX_DIGITS} digits")
    if len(raw) > MAX_VALUE_CHARS:
        raise SpecError(key, raw, f"a value has at most {MAX_VALUE_CHARS} characters")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    except (RecursionError, MemoryError, ValueError):
        raise SpecError(key, raw, "is not a value a spec can hold") from None
    return key, value


def _assign(data: dict[str, Any], key: str, value: Any) -> None:
    names = [n.strip() for n in key.split(".")]
    node = data
    for i, name in enumerate(names[:-1]):
        child = node.setdefault(name, {})
        if not isinstance(child, dict):
            raise SpecError(".".join(names[: i + 1]), child, "is a value, not a table")
        node = child
    node[names[-1]] = value


def _build(cls: type, data: Any, prefix: str) -> Any:
    if not isinstance(data, Mapping):
        raise SpecError(prefix.rstrip(".") or "spec", data, "must be a table of keys")
    known = {f.name: f for f in fields(cls)}
    for key in data:
        if key not in known:
            allowed = ", ".join(prefix + k for k in known)
            raise SpecError(prefix + str(key), NOT_SHOWN, f"unknown key; allowed here: {allowed}")
    values = {}
    for f in fields(cls):
        key = prefix + f.name
        default = f.default_factory() if f.default is dataclasses.MISSING else f.default
        if is_dataclass(default):
            values[f.name] = _build(type(default), data.get(f.name, {}), key + ".")
        elif f.name in data:
            values[f.name] = _coerce(key, data[f.name], type(default), f.metadata["bound"], f.metadata["choices"])
        else:
            values[f.name] = default
    return cls(**values)


def _coerce(key: str, value: Any, kind: type, bound: Bound | None, choices: Sequence[str] = ()) -> Any:
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SpecError(key, value, f"must be a number ({bound.describe()})" if bound else "must be a number")
        if isinstance(value, int) and bound is not None and not bound.admits(value):
            raise SpecError(key, value, f"must be {bound.describe()}")  # before float() can overflow
        try:
            value = float(value)
        except OverflowError:
            raise SpecError(key, value, "must be a number a float can hold") from None
        if not math.isfinite(value):
            raise SpecError(key, value, "must be a finite number")
    elif kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise SpecError(key, value, f"must be a whole number ({bound.describe()})" if bound else "must be a whole number")
    elif (kind is str and choices and isinstance(value, (int, float)) and not isinstance(value, bool)
          and str(value) in choices):
        value = str(value)  # a bearing or a property class named by its number: bearings.type=625, 12.9
    elif not isinstance(value, kind):
        raise SpecError(key, value, f"must be one of {', '.join(choices)}" if choices else f"must be a {kind.__name__}")
    if choices and value not in choices:
        raise SpecError(key, value, f"must be one of {', '.join(choices)}")
    if bound is not None and not bound.admits(value):
        raise SpecError(key, value, f"must be {bound.describe()}")
    return value


# --- relations between values ---------------------------------------------

def _check_geometry(s: Spec) -> None:
    """Refuse specs whose values do not fit together, naming the key to change."""
    R = s.wheel.diameter / 2.0
    cover = s.wheel.cover
    if cover >= R / 4:
        raise SpecError("wheel.cover", cover, f"must be < {R / 4:g} mm, a quarter of the wheel radius")
    Rm = R - cover
    kind = wheel_type(s.wheel.type)
    ring = kind.ring(s)
    for k in ring.kinds:
        if k.diameter >= Rm:
            raise SpecError(f"{k.key}.diameter", k.diameter,
                            f"must be < {Rm:g} mm, the metal envelope radius (the axle would pass the wheel centre)")
        if k.diameter > s.wheel.width:
            raise SpecError(f"{k.key}.diameter", k.diameter,
                            f"must be <= {s.wheel.width:g} mm, the wheel width (wheel.width)")
        if k.length >= 2 * Rm:
            raise SpecError(f"{k.key}.length", k.length, f"must be < {2 * Rm:g} mm, the metal envelope diameter")
    if s.hub.carrier not in kind.carriers:
        raise SpecError("hub.carrier", s.hub.carrier, f"must be {' or '.join(kind.carriers)} for the "
                        f"{s.wheel.type} wheel" + kind.carrier_note)
    kind.check_ring(s, ring, Rm)

    f = s.rollers.edge_fillet
    bore = s.axle.diameter / 2.0
    for k in ring.kinds:
        end_r = k.end_radius  # rim of the sharp-edged end face
        need = 2 * MIN_RIM
        if end_r < need and k.lean_deg:  # a mecanum roller's end is where its contact ends
            raise SpecError(f"{k.key}.diameter", k.diameter, f"must be larger: the roller's end face would have "
                            f"radius {end_r:.3f} mm, less than {need:g} mm")
        if end_r < need:  # the barrel curves in so fast that its ends close up
            least = 2 * (need + Rm - math.sqrt(Rm**2 - (k.length / 2) ** 2))
            raise SpecError(f"{k.key}.diameter", k.diameter,
                            f"must be >= {least:.3f} mm for a {k.length:g} mm long barrel: its end face would "
                            f"have radius {end_r:.3f} mm, less than {need:g} mm")
        if k.has_cup:
            if k.cup_radius <= bore:
                raise SpecError(f"{k.key}.cup_radius", k.cup_radius,
                                f"must be > {bore:g} mm, the bore radius (axle.diameter / 2)")
            if k.cup_radius > end_r - MIN_RIM:
                raise SpecError(f"{k.key}.cup_radius", k.cup_radius,
                                f"must be <= {end_r - MIN_RIM:.3f} mm: the {k.title}'s end face has radius "
                                f"{end_r:.3f} mm and its rim needs {MIN_RIM:g} mm of metal")
            inner = k.cup_radius
        else:
            inner = bore
            if bore > end_r - MIN_RIM:
                raise SpecError("axle.diameter", s.axle.diameter,
                                f"must be <= {2 * (end_r - MIN_RIM):.3f} mm: the {k.title}'s end face has "
                                f"radius {end_r:.3f} mm and needs {MIN_RIM:g} mm of metal round the bore")
        most = min((end_r - inner) / 2, k.length / 4)
        if f >= most:
            raise SpecError("rollers.edge_fillet", f,
                            f"must be < {most:.3f} mm so that the {k.title} keeps a flat end face "
                            f"(ring from {inner:g} to {end_r:.3f} mm)")
    _check_bearings(s)
    if s.hub.dowel_diameter >= s.hub.bolt_diameter + 2:
        raise SpecError("hub.dowel_diameter", s.hub.dowel_diameter,
                        f"must be < {s.hub.bolt_diameter + 2:g} mm: it shares the bracket base with the bolt")
    if s.hub.bolt_grade == "12.9" and metric_size(s.hub.bolt_diameter) < CLASS_12_LEAST:
        least = CLEARANCE[CLASS_12_LEAST][0]
        raise SpecError("hub.bolt_grade", s.hub.bolt_grade, f"must be 8.8 or 10.9 for bolts under M{CLASS_12_LEAST} "
                        f"(hub.bolt_diameter {s.hub.bolt_diameter:g} mm): class 12 nuts (ISO 4033) start at "
                        f"M{CLASS_12_LEAST}, a {least:g} mm hole")
    bore = s.hub.bore_diameter
    if s.hub.drive == "key" and not 6 < bore <= 30:
        raise SpecError("hub.bore_diameter", bore, "must be over 6 and at most 30 mm for a DIN 6885 key "
                        "(or set hub.drive = flat)")
    if s.hub.drive == "flat" and s.hub.flat_depth > bore / 4:
        raise SpecError("hub.flat_depth", s.hub.flat_depth, f"must be <= {bore / 4:g} mm, a quarter of the bore")
    if s.sim.max_hull_vertices and s.sim.max_hull_vertices < 16:
        raise SpecError("sim.max_hull_vertices", s.sim.max_hull_vertices, "must be 0 (no cap) or at least 16")
    if s.base.radius <= R:
        raise SpecError("base.radius", s.base.radius, f"must be > {R:g} mm, the wheel radius, or the wheels would meet")
    for k in ring.kinds:
        if k.has_cup and k.cup_depth >= k.length / 2 - f:
            raise SpecError(f"{k.key}.cup_depth", k.cup_depth,
                            f"must be < {k.length / 2 - f:.3f} mm: the cups at both ends must not meet")


def ring_of(s: Spec) -> Ring:
    """The spec's ring of rollers, as its wheel type makes it."""
    return wheel_type(s.wheel.type).ring(s)


def check_in_plane_ring(s: Spec, ring: Ring, Rm: float, count: str) -> None:
    """A ring of in-plane rollers: an even count, and each pitch's share of the circle
    (`count`: how the spec states the count, for messages)."""
    if ring.count % 2:
        raise SpecError(ring.key, ring.count, "must be even: every other roller is a module on a solid "
                        "axle, and those between go in on split pins")
    module, insert = ring.kinds
    pitch = 2 * math.pi / ring.count
    insert_half = g.half_span(insert.length, Rm)
    if insert_half >= pitch:
        most = 2 * Rm * math.sin(pitch)
        raise SpecError(f"{insert.key}.length", insert.length,
                        f"must be < {most:.3f} mm, or it would cover a whole pitch of the circle "
                        f"({math.degrees(pitch):.3f} deg with {count})")
    room = pitch - insert_half
    most_module = 2 * Rm * math.sin(room)
    if module.length >= most_module:
        raise SpecError(f"{module.key}.length", module.length,
                        f"must be < {most_module:.3f} mm, the share of the circle the {insert.title} "
                        f"({insert.length:g} mm) leaves at a pitch of {math.degrees(pitch):.3f} deg")


def check_row_spacing(s: Spec, ring: Ring) -> None:
    """Rows side by side: room between them for each row's hub and a tube."""
    stack = s.bracket.thickness + 2 * s.hub.plate_thickness  # a row's hub: its brackets between two plates
    if ring.spacing < stack + 1.0:
        raise SpecError("double_row.spacing", ring.spacing,
                        f"must be >= {stack + 1.0:g} mm: each row's hub is {stack:g} mm thick "
                        f"(bracket.thickness and two hub.plate_thickness) and a tube at least 1 mm long stands "
                        "between them")


def check_mecanum_ring(s: Spec, ring: Ring) -> None:
    """Mecanum rollers: at least the count that keeps one under the wheel."""
    k = ring.kinds[0]
    R = s.wheel.diameter / 2
    d = R - s.wheel.cover - k.diameter / 2
    gamma = math.radians(k.lean_deg)
    least = g.mecanum_count(d, gamma, g.mecanum_contact_station(s.wheel.width, gamma))
    if ring.count < least:
        raise SpecError("mecanum.count", ring.count, f"must be >= {least} (or 0): with fewer, the wheel drops "
                        f"between two rollers at {s.wheel.diameter:g} mm, {s.wheel.width:g} mm wide")


def seat_room(s: Spec, kind: str | None = None) -> tuple[float, str]:
    """The largest radius a bearing seat may have in the `kind` of roller (every kind: the
    least), and where that is decided: every seat keeps MIN_RIM of metal round it in its
    roller's end face (the big roller's cup floor when it has cups)."""
    rooms = []
    for k in reversed(ring_of(s).kinds):
        if kind is None or k.name == kind:
            rooms.append(((k.cup_radius if k.has_cup else k.end_radius) - MIN_RIM,
                          f"the {k.title}'s {'cup floor' if k.has_cup else 'end face'}"))
    return min(rooms)


def resolve_bearing(s: Spec, kind: str):
    """The catalogue bearing the spec asks for in the `kind` of roller; for "auto" the one
    with the largest static rating that fits the axle and that roller's seats (a cupped
    big roller takes a larger one than the small roller's end leaves room for); None for
    a plain bore (and for "auto" when no catalogued bearing fits)."""
    if s.bearings.type == "plain":
        return None
    if s.bearings.type != "auto":
        return CATALOGUE[s.bearings.type]
    room, _ = seat_room(s, kind)
    fitting = [b for b in CATALOGUE.values() if b.d == s.axle.diameter and b.D / 2 <= room]
    return max(fitting, key=lambda b: (b.C0_kN, -b.D), default=None)


def _check_bearings(s: Spec) -> None:
    """A bearing asked for by name must fit the axle and sit in the roller's end with metal round it."""
    if s.bearings.type in ("plain", "auto"):
        return
    b = CATALOGUE[s.bearings.type]
    if b.d != s.axle.diameter:
        raise SpecError("bearings.type", s.bearings.type,
                        f"has a {b.d:g} mm bore and axle.diameter is {s.axle.diameter:g} mm: choose a bearing with "
                        f"that bore, auto or plain (the catalogue's bores: "
                        f"{', '.join(sorted({f'{c.d:g}' for c in CATALOGUE.values()}, key=float))} mm)")
    room, where = seat_room(s)
    if b.D / 2 > room:
        raise SpecError("bearings.type", s.bearings.type,
                        f"is {b.D:g} mm across; {where} leaves room for a seat of at most {2 * room:.3f} mm "
                        f"with {MIN_RIM:g} mm of metal round it: choose a smaller bearing, auto or plain")


# --- writing ---------------------------------------------------------------

def spec_digest(spec: Spec) -> str:
    """What a folder's files are marked with as made from this spec: the digest of its
    TOML with the limits that only judge at their defaults (`Spec.measured`), so that a
    check with another limit still belongs with the parts it judges."""
    return hashlib.sha256(spec_to_toml(spec.measured()).encode()).hexdigest()


def spec_to_toml(spec: Spec) -> str:
    """TOML text of the whole spec, with each key's meaning and unit as a comment."""
    lines: list[str] = ["# omniwheel spec (lengths in mm)"]

    def emit(obj: Any, prefix: str) -> None:
        scalars = [f for f in fields(obj) if not is_dataclass(getattr(obj, f.name))]
        tables = [f for f in fields(obj) if is_dataclass(getattr(obj, f.name))]
        if scalars:
            if prefix:
                lines.extend(["", f"[{prefix}]"])
            for f in scalars:
                value = getattr(obj, f.name)
                unit = f" [{f.metadata['unit']}]" if f.metadata.get("unit") else ""
                lines.append(f"{f.name} = {_toml_value(value)}  # {f.metadata['doc']}{unit}")
        for f in tables:
            emit(getattr(obj, f.name), f"{prefix}.{f.name}" if prefix else f.name)

    emit(spec, "")
    return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return '"' + str(value).replace("\\", "\\\\").replace('"', '\\"') + '"'
