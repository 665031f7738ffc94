"""Design from requirements (`omniwheel design`): the roller sizes a user left free,
found under every constraint the checks know.

A user states what they require (any keys of the spec: the diameter, the pairs,
the width, the axles, the gap they accept); the big and small rollers' diameters
and lengths and the cups' radius and depth they did not state are free.  (Another
wheel type is sized by the keys it declares, `WheelType.design_keys`, in
`_search_free`: a sample, its carriers in closed form, the fast path, the whole
build.)  The search has four stages, each dearer than the one before:

1. closed forms: a Sobol sample of the free keys' box, each point judged by the
   spec's own rules (walls round every seat and cup, the lengths a pitch leaves,
   the bearing's seat), the small roller smaller than the big, the rim and
   running gaps and the ripple in closed form (the support model's: the
   fillets either side of the widest gap meet at its middle), and ranked by the
   goal (the ripple, the rim gap, or the rollers' mass);
2. in that order, the fast path (`omniwheel.checks.fast`, a second or so): the
   brackets and hub plates derived in the plane from the rollers' exact
   profiles, the exact running clearance, walls, webs, strength, the axial
   chains, the tolerance Monte Carlo and the mass, without a mesh;
3. the rollers alone meshed coarsely: neighbours must keep the clearance;
4. the whole build (`omniwheel.pipeline.build`, without the MuJoCo ripple) of
   those left, first at a coarse mesh and then at the spec's, which adds
   interference between every pair of parts and the assembly sequence; the
   first that passes every check is the design.  For the ripple and gap goals
   the rim gap is then narrowed by bisection on stages 1-3, the narrowest that
   passes built whole again; where the build refuses it, the same gap with a
   wider cup (`polish`).

Where nothing passes, the answer names the constraint that fails and by how
much, and the nearest requirement that would pass, found by the same stages:
one key the nearest miss names moved a step either way (`_relax`: a size the
design chose for the wheel is then chosen so; one the user stated is named),
else a pair fewer or more, a thinner axle.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from omniwheel.core.errors import DesignError, SpecError
from omniwheel.wheel.registry import wheel_type

GOALS = ("ripple", "gap", "mass")
FREE_KEYS = ("rollers.big.diameter", "rollers.big.length", "rollers.big.cup_radius", "rollers.big.cup_depth",
             "rollers.small.diameter", "rollers.small.length")
ROUND_MM = 0.01  # the sizes a design states: a hundredth, as a drawing gives them
SCREEN_TOLERANCE_MM = 0.05  # the meshes candidates are screened on before the spec's own
GAP = 2  # the unit cube's axis of the rim gap
GAP_TOP = 0.98  # the rim gap sampled just under its limit, so that sizes rounded to ROUND_MM keep it
APR_POINT = np.array([0.78, 0.385, GAP_TOP, 0.277, 0.437, 0.75])  # the paper's wheel in `decode`'s cube
SPREAD = 0.25  # how far round it the sample reaches, in each axis
REFINE_STEPS = 5  # bisections of the rim gap: to 1/32 of its range
SMALLER_MM = 2.0  # the small roller's diameter at least this under the big one's
RING_CHECKS = 200  # candidates the later stages look at, at most
FAST_TRIES = 4  # candidates the fast path with brackets judges, per whole build allowed
HEADER = "# omniwheel design"


@dataclass(frozen=True)
class Candidate:
    u: np.ndarray  # its point of the unit cube (`decode`)
    values: dict[str, float]
    spec: object  # omniwheel.wheel.Spec
    goal: float  # lower is better
    margins: dict[str, float]  # each fast constraint's slack, in its own unit (>= 0 holds)


@dataclass
class DesignResult:
    spec: object | None  # the design, built and passing every check; None when none was found
    goal: str
    goal_value: float
    free: tuple[str, ...]
    sampled: int
    feasible: int  # sampled points the fast path accepts
    built: list[tuple[dict[str, float], str]] = field(default_factory=list)  # (values, verdict) of each build
    active: list[str] = field(default_factory=list)  # the constraints the design stands at
    reason: str = ""  # why none was found
    nearest: str = ""  # the nearest requirement that would pass
    miss: tuple[float, tuple[str, ...], Candidate] | None = None  # the fast path's nearest miss: shortfall, keys


def decode(u: np.ndarray, base, stated: frozenset[str]) -> dict[str, float]:
    """A point of the unit cube as the free sizes, in the shape the ring needs: the big
    roller nearly the width, the small a share of it, the rim gap up to its limit split
    between the two spans, the cup as deep as a share of the big roller's half length
    and as wide as a share of the room between the small roller's end (with the
    clearance and a millimetre) and the big one's rim (with its metal).  A stated size
    stays as stated.  The paper's wheel is the point APR_POINT."""
    from omniwheel.wheel import geometry as g
    from omniwheel.wheel.spec import MIN_RIM

    s = base
    Rm = s.wheel.diameter / 2 - s.wheel.cover
    pitch = 2 * math.pi / (2 * s.wheel.pairs)

    def pick(key: str, value: float) -> float:
        return float(s.get(key)) if key in stated else round(value / ROUND_MM) * ROUND_MM

    big_d = pick("rollers.big.diameter", s.wheel.width * (0.85 + 0.15 * u[0]))
    small_d = pick("rollers.small.diameter", big_d * (0.5 + 0.25 * u[1]))
    gap = (0.2 + 0.8 * u[2]) * s.checks.max_rim_gap  # the metal rim gap, as a chord
    spans = pitch - 2 * math.asin(gap / (2 * Rm))
    share = 0.5 + 0.1 * u[3]  # the big roller the longer: its cups take the small one's ends
    big_l = pick("rollers.big.length", 2 * Rm * math.sin(share * spans))
    small_l = pick("rollers.small.length", 2 * Rm * math.sin(spans - g.half_span(big_l, Rm)))
    depth = pick("rollers.big.cup_depth", (0.35 + 0.25 * u[4]) * big_l / 2)
    end_big = g.barrel_radius(big_l / 2, Rm, g.axis_distance(Rm, big_d))
    end_small = g.barrel_radius(small_l / 2, Rm, g.axis_distance(Rm, small_d)) + s.wheel.cover
    lo, hi = end_small + s.bracket.clearance + 1.0, end_big - MIN_RIM
    radius = pick("rollers.big.cup_radius", lo + (hi - lo) * (0.5 + 0.5 * u[5]))  # the wider half: room for a finger
    out = {"rollers.big.diameter": big_d, "rollers.small.diameter": small_d, "rollers.big.length": big_l,
           "rollers.small.length": small_l, "rollers.big.cup_depth": depth, "rollers.big.cup_radius": radius}
    return {k: v for k, v in out.items() if k not in stated}


def fast_check(spec, weigh: bool = True) -> tuple[float, float, float, dict[str, float]]:
    """(ripple um, rim gap mm, rollers' mass kg, margins) of a valid spec, without meshing: the
    ripple in closed form where the support model has one, else on the exact trace; the mass
    only if `weigh` (else NaN: only the mass goal ranks by it)."""
    from omniwheel.checks.fast import masses
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel.layout import compute_layout

    layout = compute_layout(spec)
    c = spec.checks
    ripple = _ripple_um(layout)
    # the rollers' and covers' exact masses, as the fast path weighs them
    mass = sum(kg for _, kg in masses(layout, {k: roller_design(layout, k) for k in layout.kinds}, None)) \
        if weigh else math.nan
    margins = {"rim_gap": c.max_rim_gap - layout.rim_gap_mm, "running_gap": c.max_running_gap - layout.running_gap_mm,
               "ripple": c.max_ripple_um - ripple,
               "small roller under the big": spec.rollers.big.diameter - SMALLER_MM - spec.rollers.small.diameter}
    big = layout.kind(layout.kinds[0])
    if big.has_cup:
        from omniwheel.wheel.spec import MIN_RIM

        margins["big cup wall"] = big.end_radius - MIN_RIM - big.cup_radius
    return ripple, layout.rim_gap_mm, mass, margins


LIMITS = {"rim_gap": ("checks.max_rim_gap", "mm"), "running_gap": ("checks.max_running_gap", "mm"),
          "ripple": ("checks.max_ripple_um", "um"), "small roller under the big": ("the big roller's diameter less "
                                                                                   f"{SMALLER_MM:g}", "mm")}


def _ripple_um(layout) -> float:
    """The ripple the search ranks by: in closed form where the support model has one, else on
    the exact trace at the spec's step, no finer than 0.05 deg."""
    from omniwheel.wheel.contact import SupportModel, contact_trace

    model = SupportModel.from_layout(layout)
    closed = model.closed_ripple_mm()
    step = max(layout.spec.checks.trace_step_deg, 0.05)
    return (closed if closed is not None else contact_trace(model, step).ripple_mm) * 1000


def _missed(key: str, by: float, gap: float) -> str:
    limit, unit = LIMITS.get(key, ("its limit", ""))
    return f"{key} over {limit} by {by:.4g} {unit}".rstrip() + (f" (the rim gap is {gap:.3f} mm)" if key == "ripple"
                                                                  else "")


def _score(goal: str, ripple: float, gap: float, mass: float) -> float:
    return {"ripple": ripple, "gap": gap, "mass": mass}[goal]


def sample(base, stated: frozenset[str], goal: str, samples: int, seed: int = 1
           ) -> tuple[list[Candidate], dict[str, tuple[int, float, str]]]:
    """The fast stage: candidates that pass it, best first, and per failing constraint
    (how many points it stopped, the least amount by which one missed it, that point's message).
    The rim gap is sampled at its limit, or as wide as the ripple allows: the most room for
    the brackets (`refine` narrows it)."""
    from scipy.stats import qmc

    # round the APR's proportions, nearest first: the bracket's free space is narrow, and they
    # are a design it is known to fit (`omniwheel design` of the APR's requirements finds it again)
    offsets = (qmc.Sobol(6, scramble=True, seed=seed).random(samples) - 0.5) * 2 * SPREAD
    points = np.clip(APR_POINT + offsets, 0.0, 1.0)
    points[0] = APR_POINT
    points[:, GAP] = widest_gap(base, stated)
    points = points[np.argsort(np.linalg.norm(points - APR_POINT, axis=1), kind="stable")]
    good: list[Candidate] = []
    failures: dict[str, tuple[int, float, str]] = {}
    seen: set[tuple] = set()

    def fail(key: str, miss: float, message: str) -> None:
        _record(failures, key, miss, message)

    for u in points:
        try:
            values = decode(u, base, stated)
        except ValueError as exc:  # no such barrel (its ends would close up): the spec says which
            fail("geometry", math.inf, str(exc))
            continue
        if tuple(values.values()) in seen:  # few keys free: the same design again
            continue
        seen.add(tuple(values.values()))
        try:
            spec = base.replace(**{k.replace(".", "__"): v for k, v in values.items()})
        except SpecError as exc:
            fail(exc.key, math.inf, str(exc))
            continue
        ripple, gap, mass, margins = fast_check(spec, weigh=goal == "mass")
        missed = {k: -m for k, m in margins.items() if m < 0}
        if missed:
            key = max(missed, key=missed.get)
            fail(key, missed[key], _missed(key, missed[key], gap))
            continue
        good.append(Candidate(u, values, spec, _score(goal, ripple, gap, mass), margins))
    if goal == "mass":
        good.sort(key=lambda c: c.goal)
    return good, failures


def _record(failures: dict[str, tuple[int, float, str]], key: str, miss: float, message: str) -> None:
    """One more point `key` stopped: its count, the least miss and that point's message (the
    first's while none has a measure)."""
    n, best, msg = failures.get(key, (0, math.inf, ""))
    failures[key] = (n + 1, min(best, miss), message if miss < best or not msg else msg)


def widest_gap(base, stated: frozenset[str], steps: int = 10) -> float:
    """The rim gap's share of its range (`decode`) at the limit, or, where the ripple is over its
    limit there (a smaller wheel turns a gap into a larger angle), the widest at which the APR's
    proportions keep the ripple, by bisection; the ripple hardly depends on the other sizes."""
    def ripple_ok(g: float) -> bool | None:
        u = APR_POINT.copy()
        u[GAP] = g
        try:
            spec = base.replace(**{k.replace(".", "__"): v for k, v in decode(u, base, stated).items()})
        except (SpecError, ValueError):
            return None
        return fast_check(spec, weigh=False)[3]["ripple"] >= 0

    if ripple_ok(GAP_TOP) in (True, None):
        return GAP_TOP
    lo, hi = 0.0, GAP_TOP
    for _ in range(steps):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ripple_ok(mid) else (lo, mid)
    return lo


def judge(base, stated: frozenset[str], goal: str, u: np.ndarray) -> tuple[Candidate | None, str]:
    """One point through every stage but the final build: the candidate, or why it fails."""
    try:
        values = decode(u, base, stated)
        spec = base.replace(**{k.replace(".", "__"): v for k, v in values.items()})
    except (SpecError, ValueError) as exc:
        return None, str(exc)
    ripple, gap, mass, margins = fast_check(spec, weigh=goal == "mass")
    missed = {k: -m for k, m in margins.items() if m < 0}
    if missed:
        key = max(missed, key=missed.get)
        return None, _missed(key, missed[key], gap)
    c = Candidate(u, values, spec, _score(goal, ripple, gap, mass), margins)
    why = fast_verdict(spec) or rollers_clear(spec)
    return (None, why) if why else (c, "")


def fast_verdict(spec) -> str:
    """The fast path's verdict at a coarse mesh (`omniwheel.checks.fast`: the brackets derived in the
    plane, the exact clearance, walls, strength, the chains): "" when every check passes."""
    return fast_miss(spec)[0]


def fast_miss(spec) -> tuple[str, float, tuple[str, ...]]:
    """The fast path's verdict, how far the design misses it, as a share of what the worst
    failing constraint needs (0 when it passes; inf where the constraint has no measure), and
    the spec keys that move what fails (as far as the failures name them)."""
    from omniwheel.checks.fast import evaluate

    try:
        report = evaluate(_coarse(spec))
    except DesignError as exc:
        return str(exc), exc.shortfall if exc.shortfall is not None else math.inf, exc.keys
    misses = [_shortfall(c) for c in report.failures if c.name != "structure"]
    keys = [c.judged_by for c in report.failures if c.judged_by]
    if report.refused is not None:
        misses.append(report.refused.shortfall if report.refused.shortfall is not None else math.inf)
        keys = [*report.refused.keys, *keys]
    return _failed(report.failures), max(misses, default=0.0), tuple(dict.fromkeys(keys))


def _shortfall(check) -> float:
    """How far a failed check misses its limit, as a share of the limit."""
    op, _, number = (check.limit or "").partition(" ")
    try:
        limit = float(number)
    except ValueError:
        return math.inf
    if op in (">=", ">"):
        return (limit - check.value) / abs(limit) if limit else math.inf
    if op == "<=":
        return (check.value - limit) / abs(limit) if limit else math.inf
    return math.inf


FAILED_NOTE_CHARS = 160  # of a failed check's note, where it says what failed (a sequence's step)


def _failed(failures) -> str:
    """The first three failures, each with the start of its note (the step a sequence stops at)."""
    def one(c) -> str:
        if c.name == "structure":
            return c.note
        note = c.note if len(c.note) <= FAILED_NOTE_CHARS else c.note[:FAILED_NOTE_CHARS - 3] + "..."
        return f"{c.name} = {c.value:.4g} {c.unit} (limit {c.limit})" + (f": {note}" if note else "")

    return "; ".join(one(c) for c in failures[:3])


def _coarse(spec):
    return spec.replace(mesh__tolerance=max(SCREEN_TOLERANCE_MM, spec.mesh.tolerance))


def refine(base, stated: frozenset[str], goal: str, found: Candidate, steps: int, say
           ) -> tuple[list[Candidate], str]:
    """The rim gap narrowed from the found design's by bisection, while the closed forms, the
    fast path and the rollers' clearance pass (the ripple falls with the gap): every
    narrower design that passed, narrowest first, and what stopped the bisection."""
    passed, stop = [], ""
    lo = 0.0
    hi = float(found.u[GAP])
    best = found.goal
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        u = found.u.copy()
        u[GAP] = mid
        c, why = judge(base, stated, goal, u)
        say(f"rim gap at {mid:.3f} of its range: " + ("passes the fast path" if c else why[:80]))
        if c is not None and c.goal <= best:
            passed.insert(0, c)
            best, hi = c.goal, mid
        else:
            lo, stop = mid, why or stop
    return passed, stop


POLISH_STEPS = (0.02, 0.04, 0.06)  # the cup's share of its room widened by, where the whole build refused
POLISH_BUILDS = 2


def polish(base, stated: frozenset[str], goal: str, refused: list[Candidate], found: Candidate, say
           ) -> Candidate | None:
    """Where the whole build refused a narrower rim gap the fast path passed (the small roller
    no longer goes in between its neighbours), the same gap with a wider cup (its radius's share
    of the room its walls leave): the best that passes every check of the whole build and beats
    the design found, or None."""
    if "rollers.big.cup_radius" in stated:
        return None
    builds = 0
    for r in refused:  # narrowest first
        for step in POLISH_STEPS:
            u = r.u.copy()
            u[5] = min(1.0, u[5] + step)
            c, why = judge(base, stated, goal, u)
            say(f"rim gap at {u[GAP]:.3f}, cup share {u[5]:.2f}: " + ("passes the fast path" if c else why[:80]))
            if c is None or c.goal >= found.goal:
                continue
            builds += 1
            if not (verify(_coarse(c.spec)) or verify(c.spec)):
                return c
            if builds >= POLISH_BUILDS:
                return None
    return None


def _distinct(candidates: list[Candidate], tries: int) -> list[Candidate]:
    """The best candidates, each at least 2 % away from every one before it in some size."""
    out: list[Candidate] = []
    for c in candidates:
        if all(any(abs(c.values[k] - o.values[k]) > 0.02 * max(abs(o.values[k]), 1.0) for k in c.values) for o in out):
            out.append(c)
        if len(out) >= tries:
            break
    return out


def rollers_clear(spec) -> str:
    """The rollers alone, coarsely meshed: "" when neighbours keep the bracket clearance, else how near."""
    from omniwheel.assembly.wheel import roller_bodies
    from omniwheel.checks.interference import Measurer, check_interference
    from omniwheel.rollers.solids import body_solid, roller_design
    from omniwheel.wheel.layout import compute_layout

    coarse = _coarse(spec)
    layout = compute_layout(coarse)
    bodies = roller_bodies(layout, {k: body_solid(layout, roller_design(layout, k)) for k in layout.kinds})
    need = spec.bracket.clearance
    report = check_interference(bodies, need, Measurer(), coarse.mesh.tolerance)
    least = report.least("clearance")
    if report.passed and (least is None or least.distance_mm >= need):
        return ""
    near = least.distance_mm if least is not None else 0.0
    return f"neighbouring rollers {near:.3f} mm apart, under the {need:g} mm clearance (bracket.clearance)"


def verify(spec) -> str:
    """The whole build's verdict: "" when every check passes, else what failed."""
    from omniwheel.pipeline import build

    try:
        result = build(spec, strict=False, simulated=False)
    except (DesignError, SpecError) as exc:
        return str(exc)
    return _failed(result.report.failures)


def design(base, stated: frozenset[str] = frozenset(), goal: str = "ripple", samples: int = 256, tries: int = 8,
           seed: int = 1, progress: Callable[[str], None] | None = None) -> DesignResult:
    """Search the roller sizes the user did not state (`stated`: the dotted keys they gave)
    for the best design that passes every check."""
    if goal not in GOALS:
        raise SpecError("--goal", goal, f"must be one of {', '.join(GOALS)}")
    kind = wheel_type(base.wheel.type)
    if not kind.designable and not kind.design_keys:
        from omniwheel.wheel.registry import WHEEL_TYPES

        sized = [t for t in WHEEL_TYPES if wheel_type(t).designable or wheel_type(t).design_keys]
        raise SpecError("wheel.type", base.wheel.type, f"must be one `omniwheel design` sizes: {', '.join(sized)}")
    say = progress or (lambda _m: None)
    base = with_hardware(base, stated, say)
    if not kind.designable:
        space = kind.design_keys
        result = _search_free(base, stated, goal, samples, tries, seed, say, space)
        if result.spec is None:
            found = _relaxed(base, stated, result, tuple(f.key for f in space), say,
                             lambda moved: _search_free(moved, stated, goal, samples, tries, seed, say, space))
            if found is not None:
                return found
        return result
    return _search(base, stated, goal, samples, tries, seed, say, relax=True)


def _search_free(base, stated, goal, samples, tries, seed, say, space) -> DesignResult:
    """A type's own sizes (`design_keys`): a Sobol sample of their ranges, nearest the type's
    proportions first; each point's fixed parts designed in closed form (cheap, and where most
    points fail), those that can be ranked by the goal (the ripple on the exact trace, the rim
    gap, or the mass with the carriers), then the fast path and the whole build as for the APR's."""
    from scipy.stats import qmc

    from omniwheel.bracket.parts import design_structure
    from omniwheel.checks.fast import masses
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel.layout import compute_layout

    free = tuple(f for f in space if f.key not in stated)
    keys = tuple(f.key for f in free)
    say(f"{samples} designs of {', '.join(keys) or 'nothing free'}, their carriers in closed form")
    centre = np.array([f.centre for f in free])
    points = qmc.Sobol(len(free), scramble=True, seed=seed).random(samples) if free else np.zeros((1, 0))
    points[0] = centre
    points = points[np.argsort(np.linalg.norm(points - centre, axis=1), kind="stable")]
    result = DesignResult(None, goal, math.nan, keys, samples, 0)
    failures: dict[str, tuple[int, float, str]] = {}
    good: list[Candidate] = []
    seen: set[tuple] = set()
    for u in points:
        values = {f.key: f.value(float(x), base) for f, x in zip(free, u)}
        if tuple(values.values()) in seen:
            continue
        seen.add(tuple(values.values()))
        try:
            spec = base.replace(**{k.replace(".", "__"): v for k, v in values.items()})
            layout = compute_layout(spec)
        except (SpecError, DesignError, ValueError) as exc:
            _record(failures, getattr(exc, "key", "layout"), math.inf, str(exc))
            continue
        try:  # a roller's own chain (its spacer) may fail as its carrier may: both a candidate's miss
            designs = {k: roller_design(layout, k) for k in layout.kinds}
            structure = design_structure(layout, designs)
        except DesignError as exc:
            miss = exc.shortfall if exc.shortfall is not None else math.inf
            _record(failures, "carriers", miss, str(exc))
            if result.miss is None or miss < result.miss[0]:
                result.miss = (miss, exc.keys, Candidate(u, values, spec, math.inf, {}))
            continue
        mass = sum(kg for _, kg in masses(layout, designs, structure))
        ripple = _ripple_um(layout) if goal == "ripple" else 0.0
        good.append(Candidate(u, values, spec, _score(goal, ripple, layout.rim_gap_mm, mass), {"mass": mass}))
    result.feasible = len(good)
    # the goal to a thousandth of its unit (a mecanum wheel's ripple is nil at every size), then the lighter
    good.sort(key=lambda c: (round(c.goal, 3), c.margins["mass"]))
    fast = 0
    for c in good[:FAST_TRIES * tries]:
        fast += 1
        why, miss, keys_ = fast_miss(c.spec)
        if why:
            say(f"fast path: {', '.join(f'{k}={v:g}' for k, v in c.values.items())}: {why[:120]}")
            _record(failures, "fast path", miss, why)
            if result.miss is None or miss < result.miss[0]:
                result.miss = (miss, keys_, c)
            continue
        sizes = ", ".join(f"{k}={v:g}" for k, v in c.values.items())
        say(f"building {sizes} ({goal} {c.goal:.4g})")
        verdict = verify(_coarse(c.spec)) or verify(c.spec)
        result.built.append((c.values, verdict or "passes every check"))
        if not verdict:
            result.spec, result.goal_value = c.spec, c.goal
            return result
        if len(result.built) >= tries:
            break
    if result.built:
        result.reason = (f"{len(good)} of {samples} designs have carriers, but none of the {len(result.built)} built "
                         f"passes every check; the best: {result.built[0][1]}")
    elif good:
        result.reason = (f"{len(good)} of {samples} designs have carriers; of the {fast} nearest the goal, none passes "
                         f"the fast path: {_nearest_miss(failures['fast path'])}")
    else:
        key, failure = max(failures.items(), key=lambda kv: kv[1][0])
        result.reason = f"no design has carriers; {key} stops {failure[0]} of {len(seen)}: {_nearest_miss(failure)}"
    return result


def with_hardware(base, stated: frozenset[str], say: Callable[[str], None]):
    """The requirements with the hardware the user left unstated in the standard sizes for
    the wheel's size (`omniwheel.wheel.hardware`); the APR's at its 300 mm."""
    from omniwheel.wheel.hardware import scaled_hardware
    from omniwheel.wheel.registry import making

    rules = making(base.wheel.making).hardware(base, scaled_hardware(base.wheel.diameter, base.wheel.width))
    chosen = {k: v for k, v in rules.items() if k not in stated}
    changed = {k: v for k, v in chosen.items() if base.get(k) != v}
    if not changed:
        return base
    say("hardware for the size: " + ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                                              for k, v in changed.items()))
    for k, v in changed.items():  # unchecked, as the requirements are, till the rollers are sized
        base = _with(base, k, v)
    return base


def _search(base, stated, goal, samples, tries, seed, say, relax) -> DesignResult:
    free = tuple(k for k in FREE_KEYS if k not in stated)
    say(f"closed forms: {samples} designs of {', '.join(free) or 'nothing free'}")
    good, failures = sample(base, stated, goal, samples, seed)
    result = DesignResult(None, goal, math.nan, free, samples, len(good))
    screened = fast = 0
    for c in _distinct(good, RING_CHECKS):
        if fast >= FAST_TRIES * tries:
            break
        fast += 1
        why, miss, keys = fast_miss(c.spec)
        if why:  # the nearest miss is the one reported
            _record(failures, "fast path", miss, why)
            if result.miss is None or miss < result.miss[0]:
                result.miss = (miss, keys, c)
            continue
        near = rollers_clear(c.spec)
        if near:
            n, best, _ = failures.get("rollers", (0, math.inf, ""))
            failures["rollers"] = (n + 1, best, near)
            continue
        sizes = ", ".join(f"{k.split('.', 1)[1]}={v:g}" for k, v in c.values.items())
        say(f"building {sizes} ({goal} {c.goal:.4g})")
        verdict = verify(_coarse(c.spec))
        result.built.append((c.values, verdict or "passes every check"))
        if not verdict:
            stop = ""
            lengths_free = not {"rollers.big.length", "rollers.small.length"} <= stated
            options = [c]
            if goal in ("ripple", "gap") and lengths_free:
                narrower, stop = refine(base, stated, goal, c, REFINE_STEPS, say)
                options = narrower + options
            refused = []
            for option in options:  # narrowest first: the whole build has the last word (its sequence)
                final = verify(option.spec) if option is c else (verify(_coarse(option.spec))
                                                                 or verify(option.spec))
                if not final:
                    break
                result.built.append((option.values, final))
                if option is not c:
                    stop = f"the whole build: {final}"
                    refused.append(option)
            if not final:
                c = option
                wider = polish(base, stated, goal, refused, c, say)
                if wider is not None:
                    c = wider
                    stop += f"; with the cup widened to R{c.spec.rollers.big.cup_radius:g} it passes"
                result.spec, result.goal_value = c.spec, c.goal
                result.active = [f"{k} (slack {m:.3g})" for k, m in sorted(c.margins.items(), key=lambda kv: kv[1])
                                 if m < 0.05 * max(1.0, abs(m) + 1.0)]
                if stop:
                    result.active.append(f"a narrower rim gap: {stop}")
                return result
        screened += 1
        if screened >= tries:
            break
    if result.built:
        result.reason = (f"{len(good)} of {samples} designs pass the closed forms, but none of the {len(result.built)} "
                         f"built passes every check; the best: {result.built[0][1]}")
    elif good:
        stops = [f"{failures[k][0]} {what}: {_nearest_miss(failures[k])}" for k, what in (
            ("fast path", "fail a check of the fast path with the brackets derived"),
            ("rollers", "leave neighbouring rollers too near")) if k in failures]
        result.reason = (f"{len(good)} of {samples} designs pass the closed forms; of the {fast} nearest the goal, "
                         + "; ".join(stops))
    else:
        key, (n, miss, msg) = max(failures.items(), key=lambda kv: kv[1][0])
        result.reason = f"no design passes the closed forms; {key} stops {n} of {samples}: {msg}"
    if relax:
        found = _relaxed(base, stated, result, FREE_KEYS + ("wheel.pairs",), say,
                         lambda moved: _search(moved, stated, goal, samples, tries, seed, say, relax=False))
        if found is not None:
            return found
        if not result.nearest:  # no step of a stated key passes either
            result.nearest = _nearest(base, stated, goal, samples, tries, seed, say)
    return result


RELAX_STEP = 0.15  # a length the nearest miss names is tried this share smaller and larger
RELAX_TRIES = 3  # the moved keys searched whole, nearest first


def _relaxed(base, stated, result: DesignResult, searched: tuple[str, ...], say,
             search: Callable[[Any], DesignResult]) -> DesignResult | None:
    """Where a search found nothing: the design with one key its nearest miss names moved a
    step (`_relax`), if one passes and the user left that key to the design (it is written
    so); else None, with `result.nearest` naming a stated key's step that would pass."""
    relaxed = _relax(base, result, searched, say, search)
    if relaxed is None:
        return None
    found, key, value = relaxed
    if key not in stated:  # a size the design chose for the wheel: it may choose another
        found.active.append(f"{key} = {value:g}, moved from {base.get(key):g}: {result.reason}")
        return found
    result.nearest = f"the nearest that passes has {key} = {value:g}"
    return None


def _relax(base, result: DesignResult, searched: tuple[str, ...], say, search):
    """The search again with one key the nearest miss names moved a step (the keys the search
    moves itself, `searched`, left out): each step first tried on that miss alone, by the
    fast path; those it brings nearest searched whole.  (result, key, value) of the first
    that passes, else None."""
    from omniwheel.wheel.spec import JUDGING

    if result.miss is None:
        return None
    shortfall, keys, nearest = result.miss
    spec: Any = nearest.spec
    trials = []
    for key in keys:
        if key in searched or key in JUDGING:  # a check's limit is a requirement: never loosened to pass
            continue
        for value in _steps(key, base.get(key)):
            try:
                moved = spec.replace(**{key.replace(".", "__"): value})
            except (SpecError, ValueError):
                continue
            _, miss, _ = fast_miss(moved)
            trials.append((miss, key, value))
    trials.sort(key=lambda t: t[0])
    for miss, key, value in trials[:RELAX_TRIES]:
        if miss >= shortfall:  # no nearer than as it was
            break
        say(f"trying {key} = {value:g} ({'passes' if miss == 0 else f'{100 * miss:.3g} % short'} "
            "on the nearest miss)")
        found = search(_with(base, key, value))
        if found.spec is not None:
            return found, key, value
    return None


def _steps(key: str, value) -> list:
    """The values a key is tried at when it binds: a whole millimetre either way for an
    axle (the bearings come in whole bores), else RELAX_STEP smaller and larger to 0.05 mm."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return []
    if key == "axle.diameter":
        return [value - 1.0, value + 1.0]
    if isinstance(value, int):
        return [value - 1, value + 1]
    return sorted({round(value * (1 + s) / 0.05) * 0.05 for s in (-RELAX_STEP, RELAX_STEP)} - {value})


def _nearest_miss(failure: tuple[int, float, str]) -> str:
    n, miss, message = failure
    if math.isfinite(miss):
        return f"the nearest miss ({100 * miss:.3g} % short) {message}"
    return f"the first {message}"


def _nearest(base, stated, goal, samples, tries, seed, say) -> str:
    """The nearest requirement that would pass: a pair fewer or more, a thinner axle; else why each fails."""
    options = []
    if "wheel.pairs" in stated:
        options += [("wheel.pairs", base.wheel.pairs - 1), ("wheel.pairs", base.wheel.pairs + 1)]
    if "axle.diameter" in stated:
        options.append(("axle.diameter", base.axle.diameter - 1))
    tried = []
    for key, value in options:
        try:
            spec = _with(base, key, value)
        except SpecError as exc:
            tried.append(f"{key} = {value:g}: {exc}")
            continue
        say(f"trying {key} = {value:g}")
        r = _search(spec, stated, goal, samples, tries, seed, say, relax=False)
        if r.spec is not None:
            return f"the nearest that passes has {key} = {value:g}"
        tried.append(f"{key} = {value:g}: {r.reason}")
    return "nor does any neighbouring requirement: " + "; ".join(tried) if tried else ""


def _with(base, key: str, value):
    """The requirements with one stated key changed, unchecked against the others (as `load_spec(geometry=False)`)."""
    from dataclasses import replace as copy

    table, name = key.split(".")
    return copy(base, **{table: copy(getattr(base, table), **{name: value})})


def stated_keys(path: str | None, overrides: list[str]) -> frozenset[str]:
    """The keys a user stated, in their spec file and on the command line (the rest is free)."""
    from omniwheel.wheel.spec import parse_override

    stated = {parse_override(o)[0] for o in overrides}
    if path:
        from omniwheel.wheel.spec import read_toml

        def keys(data, prefix=""):
            for k, v in data.items():
                yield from keys(v, f"{prefix}{k}.") if isinstance(v, dict) else [f"{prefix}{k}"]

        stated |= set(keys(read_toml(path)))
    return frozenset(stated)


DESIGN_MOST_BYTES = 1 << 20  # a design's TOML is some 10 kB: a larger file there is not one omniwheel wrote
DESIGN_ROOM_BYTES = 1 << 16  # what the folder must take before the search starts


def _digest(body: str) -> str:
    import hashlib

    return hashlib.sha256(body.encode()).hexdigest()


def _ours(out: Path) -> bool:
    """Whether `out` is a design omniwheel wrote and nobody has changed since: its first line
    carries the digest of the rest.  Read without following a link, opening anything but a
    regular file, or reading more than a design's size."""
    import stat

    st = os.lstat(out)
    if not stat.S_ISREG(st.st_mode) or st.st_size > DESIGN_MOST_BYTES:
        return False
    try:
        with open(out, "rb") as f:
            raw = f.read(DESIGN_MOST_BYTES + 1)
    except OSError:
        return False
    if len(raw) > DESIGN_MOST_BYTES:
        return False
    text = raw.decode("utf-8", errors="replace")
    head, _, body = text.partition("\n")
    return head.startswith(HEADER) and head.endswith(f"; sha256 {_digest(body)}")


def check_out(out: str | Path) -> None:
    """Refuse, before any work, an --out omniwheel may not or cannot write: a folder, a link,
    anything but a regular file, a file it did not write (or one it wrote that has been
    changed since), or a place it cannot write a design (no folder, read-only, no room, a
    name too long)."""
    from omniwheel.core.errors import OutputError

    out = Path(out)
    try:
        if out.is_symlink():
            raise OutputError(out, "is a link; name the design's TOML file itself")
        if out.is_dir():
            raise OutputError(out, "is a folder; name the design's TOML file")
        if os.path.lexists(out) and not _ours(out):
            raise OutputError(out, "a file omniwheel did not write is there (or one it wrote and that has been "
                              "changed since); name another")
        if not out.parent.is_dir():
            raise OutputError(out, "its folder does not exist")
    except OSError as exc:
        raise OutputError(out, f"cannot be used: {exc.strerror or exc}") from None
    probe = _tmp_name(out, "probe")
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    except OSError as exc:
        raise OutputError(out, f"no design can be written there: {exc.strerror or exc}") from None
    try:
        try:
            os.posix_fallocate(fd, 0, DESIGN_ROOM_BYTES)
        except (AttributeError, OSError) as exc:
            if getattr(exc, "errno", None) == 28:  # ENOSPC: the search would end on a full disk
                raise OutputError(out, "its folder has no room for the design") from None
    finally:
        os.close(fd)
        os.unlink(probe)


def _tmp_name(out: Path, what: str = "tmp") -> Path:
    return out.with_name(f".{out.name[:200]}.{os.getpid()}.{what}")


def write_design(result: DesignResult, out: str | Path) -> Path:
    """The design's spec as TOML at `out`, written whole or not at all; a file there that
    omniwheel did not write, or has been changed since it wrote it, is left as it is."""
    from omniwheel.core.errors import OutputError
    from omniwheel.wheel.spec import spec_to_toml

    out = Path(out)
    body = spec_to_toml(result.spec)
    text = f"{HEADER} ({result.goal}); free: {', '.join(result.free)}; sha256 {_digest(body)}\n" + body
    tmp = _tmp_name(out)
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)  # never through a link or a file there
        with os.fdopen(fd, "w") as f:
            f.write(text)
        check_out(out)  # again at the last moment: the search took a while
        os.replace(tmp, out)
    except OSError as exc:
        raise OutputError(out, f"the design could not be written: {exc.strerror or exc}") from None
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)
    return out
