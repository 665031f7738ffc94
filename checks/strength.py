"""Strength by hand calculation: every load path from the floor to the motor
shaft, each as a safety factor against its material (`omniwheel.wheel.materials`).

The load: the wheel's share of the robot's weight, W = m g / 3 (a base of four
wheels or more: m g / 2, `omniwheel.wheel.loads`), times
`checks.dynamic_factor` (2.5 by default: a kerb or a door sill met at walking
speed), all of it on the one roller at the contact, wherever over a revolution the
contact loads the roller's supports most (`omniwheel.wheel.loads`: out at the end,
the near support carries more than the load), with the floor's traction mu F along
the roller's axis (mu = `sim.friction`), which one support and one bracket take
whole.  Static checks take that dynamic load against yield; fatigue checks take the
rolling load W, applied and removed each time a roller passes the contact (a
pulsating stress, Goodman), against the fatigue strength.  Stresses are nominal (no
notch factors): the safety factor asked for holds the notches.

- axle (or pin): bending and shear at the seat's mouth, the near bearing's load at
  its middle (a cantilever from the seat, arm = gap + half the bearing);
- the roller's body, its cup's lip included: a beam on its two supports, the load anywhere
  along it out to the contact's reach (beyond a support, the lip a cantilever from it);
- bearing: static rating C0 against the static equivalent load (ISO 76, the near
  bearing's radial load with the traction), L10 life at the rolling load;
- bracket finger: the plate as a cantilever from each seat to its clamped
  base, cut across every 0.5 mm along the way; each cut's chord carries the
  moment, the normal and the shear force (von Mises), the worst cut reported;
  and the axle's bearing pressure in the seat;
- the bracket base: its dowel (single shear: it is pressed into the lower plate and
  stops short of the upper) carrying the near seat's load and the whole traction; the
  bolt's clamp holding the traction's couple about the dowel by friction, without
  slipping (`omniwheel.wheel.bolting`), and the pressure under its washers;
- the lower hub plate round the dowel: hole bearing pressure and tear-out to the rim;
- the drive (a key, or a D-flat) in the boss: bearing pressure at the design torque.
"""

from __future__ import annotations

import math

import numpy as np

from omniwheel.bracket.parts import StructureDesign
from omniwheel.bracket.strength import finger_stress
from omniwheel.checks.report import Check, _at_least, _info
from omniwheel.wheel.bolting import ALPHA_A, MU_FACES, MU_THREAD, PRESSURE_LIMIT_MPA
from omniwheel.wheel.fasteners import fasteners
from omniwheel.wheel.layout import Layout
from omniwheel.wheel.loads import (
    design_torque,
    dynamic_equivalent,
    heaviest,
    roller_loads,
    static_equivalent,
    wheel_loads,
)
from omniwheel.wheel.materials import (
    ALUMINIUM_5754_H22,
    ALUMINIUM_6082_T6,
    AXLE_STEEL,
    STEEL_8_8,
    Material,
)


def strength_checks(layout: Layout, structure: StructureDesign, rollers: dict) -> list[Check]:
    s = layout.spec
    need = s.checks.safety_factor
    W, F, mu = wheel_loads(s)
    checks = []

    loads = roller_loads(layout)
    # axles and pins: a cantilever from the seat's mouth, the near bearing's load at its middle
    worst = None
    for kind, axle in structure.axles.items():
        r = axle.rotation
        d = axle.diameter
        arm = r.face_gap + r.seat_depth / 2
        load = loads[kind].near * F
        bend = 32 * load * arm / (math.pi * d**3)
        shear = 4 / 3 * load / (math.pi * d * d / 4)
        vm = math.hypot(bend, math.sqrt(3) * shear)
        sf = AXLE_STEEL.yield_mpa / vm
        if worst is None or sf < worst[0]:
            worst = (sf, kind, bend, shear, arm, load)
    sf, kind, bend, shear, arm, load = worst
    checks.append(_at_least("axle_strength", sf, "", need,
                            f"{'pins' if structure.axles[kind].split else 'axle'} of the {kind} roller: bending "
                            f"{bend:.1f} MPa, shear {shear:.1f} MPa at the seat's mouth ({arm:.2f} mm arm, "
                            f"{load:.0f} N: {loads[kind].where()}); {AXLE_STEEL.name}, yield "
                            f"{AXLE_STEEL.yield_mpa:g} MPa"))

    bearings = [(kind, a.rotation.bearing) for kind, a in structure.axles.items() if a.rotation.bearing is not None]
    if bearings:
        def static(kind, b):
            fr, fa = loads[kind].near * F, loads[kind].axial * F
            p0 = static_equivalent(fr, fa)
            return b.C0_kN * 1000 / p0, kind, b, p0, fr, fa

        s0, kind, b, p0, fr, fa = min(static(k, b) for k, b in bearings)
        checks.append(_at_least("bearing_static", s0, "", 1.0,
                                f"{b.name} in the {kind} roller: C0 {b.C0_kN * 1000:.0f} N against P0 "
                                f"{p0:.0f} N (ISO 76: {fr:.0f} N radial, {fa:.0f} N axial "
                                f"traction) at the dynamic load, {loads[kind].where()}"))

        def life(kind, b):  # million revolutions: the rolling load at the worst position, with its traction
            fr, fa = loads[kind].near * W, loads[kind].axial * W
            p = dynamic_equivalent(fr, fa)
            return (b.C_kN * 1000 / p) ** 3, kind, b, p, fr, fa

        mrev, kind, b, p, fr, fa = min(life(k, b) for k, b in bearings)
        small_r = min(r.running_diameter_mm for r in layout.rollers) / 2000
        hours = mrev * 1e6 / (0.7 / small_r / (2 * math.pi) * 3600)
        checks.append(_info("bearing_life_L10", mrev, "Mrev",
                            f"{b.name} in the {kind} roller at P {p:.0f} N (ISO 281, Y at its largest: {fr:.0f} N "
                            f"radial, the rolling load where it loads the bearing most, and {fa:.0f} N axial "
                            f"traction); {hours:.3g} h of a small roller turning under the robot moving sideways "
                            f"at 0.7 m/s"))

    for kind, a in structure.axles.items():  # a split axle's spring: every rule of EN 13906-1 it must keep
        sp = a.rotation.spring
        if sp is None:
            continue
        margins = sp.margins()
        rule = min(margins, key=margins.__getitem__)
        checks.append(_at_least(f"pin_spring_{kind}", margins[rule], "", 1.0,
                                f"{sp.describe()}; least margin {rule} (stress against {sp.allowed_stress:.0f} MPa, "
                                f"buckling at {sp.buckling_deflection:.2f} mm against {sp.free - sp.working:.2f} "
                                f"working, outside {sp.grown_outside:.2f} at solid in the {sp.bore:g} bore)"))

    # the roller's own body, its cup's lip included, as its way of making makes it (a printed one across its layers)
    body = roller_body_checks(layout, rollers, layout.making.material(s, "roller").across_layers(), F, W, mu, need)
    return checks + layout.wheel_type.carrier_strength_checks(layout, structure, F, W, mu, need) + body


def roller_body_checks(layout: Layout, rollers: dict, material: Material, F: float, W: float, mu: float,
                       need: float) -> list[Check]:
    """Each roller's body as a beam on its two supports, the floor's load anywhere along it out
    to the contact's reach: at a section between the supports, the load right there (a simply
    supported beam's worst, F (s^2 - x^2) / 2s, or one out at the reach bending it back);
    beyond them, the load at the reach (F (reach - x)); the traction's couple mu F rho added
    whole, and its mu F along the axis.  The stress runs along the axis: across a printed
    roller's layers and its halves' bond, which `material` carries (the bond taken as strong
    as the layers).  Sections from the designs: the barrel's radius out, the bore, seats and
    cups in."""
    loads = roller_loads(layout)
    worst = None
    for kind, d in rollers.items():
        ld = loads[kind]
        reach = min(ld.x, d.length / 2)
        x = np.linspace(0.0, reach, 401)
        ro = np.asarray(d.metal.radius(x), dtype=float)
        ri = np.asarray(d.inner_radius(x), dtype=float)
        s_ = ld.span
        beyond = max(reach - s_, 0.0)  # a load out at the reach also bends the span, hogging
        inside = np.maximum((s_ * s_ - x * x) / (2 * s_), beyond * (s_ + x) / (2 * s_))
        moment = np.where(x <= s_, inside, np.maximum(reach - x, 0.0)) + mu * ld.radius
        area = math.pi * (ro**2 - ri**2)
        modulus = math.pi * (ro**4 - ri**4) / (4 * ro)
        sigma = moment / modulus + mu / area  # per newton of the floor's load
        k = int(np.argmax(sigma))
        if worst is None or sigma[k] > worst[0]:
            worst = (float(sigma[k]), kind, float(x[k]), float(ro[k]), float(ri[k]))
    assert worst is not None  # a wheel has rollers
    per_n, kind, at, ro_k, ri_k = worst
    peak, rolling = per_n * F, per_n * W
    goodman = 1 / ((rolling / 2) / material.fatigue_mpa + (rolling / 2) / material.tensile_mpa)
    section = (f"the {kind} roller {at:.1f} mm from its middle (R{ro_k:.2f} out, R{ri_k:.2f} in), the stress along "
               f"its axis; {material.name}")
    return [
        _at_least("roller_body_static", material.yield_mpa / peak, "", need,
                  f"{peak:.1f} MPa at the dynamic load: {section}, {material.yield_mpa:.3g} MPa"),
        _at_least("roller_body_fatigue", goodman, "", need,
                  f"0 to {rolling:.1f} MPa each time it rolls over the floor: {section}, fatigue "
                  f"{material.fatigue_mpa:.3g} MPa (Goodman)"),
    ]


def bracket_strength_checks(layout: Layout, structure: StructureDesign, F: float, W: float, mu: float,
                            need: float) -> list[Check]:
    """The bracket's fingers, static and in fatigue, its seats, the base's fasteners, the hub plates
    round them and their spokes, and the drive."""
    s = layout.spec
    checks = _finger_checks(layout, structure, F, W, mu, need)

    # the bracket base: the dowel takes the force, the bolt's clamp the couple; the plates round them
    force, moment, lever = _base_loads(layout, structure, F, mu)
    hub = structure.hub
    dowel_d = hub.hole_fits[0].nominal
    tau = force / (math.pi * dowel_d**2 / 4)  # single shear: the dowel reaches into the lower plate alone
    checks.append(_at_least("base_fastener_shear", 0.577 * STEEL_8_8.yield_mpa / tau, "", need,
                            f"the dowel of a bracket base: {force:.0f} N (its roller's near support and the whole "
                            f"traction), {tau:.1f} MPa in single shear (it is in the lower plate alone); hardened "
                            f"pin, taken as 8.8"))
    joint = fasteners(s).joint
    held = joint.slip_torque(lever)
    checks.append(_at_least("base_slip", held / moment, "", need,
                            f"the bolt's clamp holds {held / 1000:.1f} N m about the dowel, {lever:.1f} mm away, "
                            f"against {moment / 1000:.1f} N m (the traction at the rim): M{joint.size} {joint.grade} "
                            f"at {joint.torque():.1f} N m, least preload {joint.preload_min() / 1000:.2f} kN "
                            f"(VDI 2230: {joint.preload_max() / 1000:.2f} kN at mu {MU_THREAD[0]:g}, alpha_A "
                            f"{ALPHA_A:g}, less {joint.embedding() * 1000:.0f} um of embedding), mu {MU_FACES:g} "
                            f"on {joint.faces} faces"))
    pressure = joint.washer_pressure()
    plate = layout.making.material(s, "hub_plate")
    limit, whose = ((PRESSURE_LIMIT_MPA, "VDI 2230's limit for 6082-T6") if plate is ALUMINIUM_6082_T6 else
                    (plate.yield_mpa, f"{plate.name}'s strength"))
    checks.append(_at_least("base_surface_pressure", limit / pressure, "", 1.0,
                            f"{pressure:.0f} MPa under a washer at the greatest preload, "
                            f"{joint.preload_max() / 1000:.2f} kN; {whose} {limit:g} MPa"))
    t = hub.plate_thickness
    bearing_p = force / (dowel_d * t)
    edge = hub.plate_radius - hub.bolt_radii[0]
    tear = force / (2 * (edge - dowel_d / 2) * t)
    sf_plate = min(plate.yield_mpa / bearing_p, 0.577 * plate.yield_mpa / tear)
    checks.append(_at_least("hub_plate_at_bolts", sf_plate, "", need,
                            f"the lower {t:g} mm plate, which the dowels are pressed in, round a dowel: hole "
                            f"bearing {bearing_p:.1f} MPa, tear-out to the rim {tear:.1f} MPa ({edge:.2f} mm edge "
                            f"distance)"))

    if hub.windows is not None:
        inner, outer, n, width = hub.windows
        length, mid = outer - inner, (inner + outer) / 2
        force = design_torque(layout) / (n * mid)  # each spoke's share of the torque, all in one plate
        sigma = 6 * force * length / 2 / (t * width**2) + (F / 2) / (t * width)
        checks.append(_at_least("hub_spokes", plate.yield_mpa / sigma, "", need,
                                f"{n} spokes {width:g} x {t:g} mm, {length:.1f} mm long: {sigma:.0f} MPa carrying "
                                f"the design torque in one plate (bending, both ends held) and half the wheel's "
                                f"load along one spoke"))
    return checks + _drive_checks(layout, hub, need)


def _finger_checks(layout: Layout, structure: StructureDesign, F: float, W: float, mu: float,
                   need: float) -> list[Check]:
    """Each seat's finger, static and in fatigue, cut across on the way to where the hub holds
    it (a bracket's clamped base, a spider's disc), and the axle on its seat."""
    s = layout.spec
    checks: list[Check] = []
    material = layout.making.material(s, "bracket")  # flat on the bed, if printed: its stresses along the layers
    b = structure.bracket
    sigma, where, seat = finger_stress(layout, b.plate, b.seats, b.junction, structure.hub, b.thickness, F, mu)
    rolling = (sigma * W / F, where, seat)  # the stresses are linear in the load
    checks.append(_at_least("bracket_finger_static", material.yield_mpa / sigma, "", need,
                            f"{material.name}: {sigma:.1f} MPa at the {seat} seat's finger, {where:.1f} mm from "
                            f"the seat, its roller's near support's load and the whole traction at the dynamic "
                            f"load; yield {material.yield_mpa:g} MPa"))
    peak, where_f, seat_f = rolling
    goodman = 1 / ((peak / 2) / material.fatigue_mpa + (peak / 2) / material.tensile_mpa)
    fails = "" if goodman >= need else (" - it breaks there in fatigue, where the paper's printed brackets broke"
                                        if material.layers_mpa is not None or s.materials.bracket == "abs"
                                        else " - it breaks there in fatigue")
    checks.append(_at_least("bracket_finger_fatigue", goodman, "", need,
                            f"{material.name}: 0 to {peak:.1f} MPa each time its roller rolls over the floor, at "
                            f"the {seat_f} seat's finger {where_f:.1f} mm from the seat; fatigue strength "
                            f"{material.fatigue_mpa:g} MPa (Goodman){fails}"))
    e = s.bracket.engagement
    near = heaviest(layout)
    p_seat = near.near * F / (s.axle.diameter * e)
    checks.append(_at_least("bracket_seat_pressure", material.yield_mpa / p_seat, "", need,
                            f"the axle on its seat: {p_seat:.1f} MPa over {s.axle.diameter:g} x {e:g} mm "
                            f"({near.near * F:.0f} N: {near.where()})"))
    return checks


def spider_strength_checks(layout: Layout, structure: StructureDesign, F: float, W: float, mu: float,
                           need: float) -> list[Check]:
    """A spider's fingers as a bracket's, and the shaft's drive: on its boss, where its own bore
    is too short for it (`omniwheel.bracket.spider`), else on that bore."""
    from omniwheel.bracket.boss import BOSS_YIELD_MPA, KEY_PRESSURE_FRACTION
    from omniwheel.bracket.spider import own_drive

    checks = _finger_checks(layout, structure, F, W, mu, need)
    hub = structure.hub
    if hub.boss is not None:
        return checks + _drive_checks(layout, hub, need)
    torque = design_torque(layout)
    material = layout.making.material(layout.spec, "bracket")
    safety = own_drive(layout, hub)
    p = KEY_PRESSURE_FRACTION * min(material.yield_mpa, BOSS_YIELD_MPA) / safety
    what = (f"{hub.key.designation} bearing on the spider's keyway" if hub.key else
            f"the shaft's {hub.flat_depth:g} mm flat on the spider's bore")
    checks.append(_at_least("drive_pressure", safety, "", need,
                            f"{what}: {p:.0f} MPa at {torque / 1000:.2f} N m (the floor's grip under the dynamic "
                            f"load) over its {hub.plate_thickness:g} mm; allowed {KEY_PRESSURE_FRACTION:g} x "
                            f"{material.name}'s yield"))
    return checks

def _drive_checks(layout: Layout, hub, need: float) -> list[Check]:
    checks = []
    if hub.boss is not None:
        from omniwheel.bracket.boss import BOSS_YIELD_MPA, KEY_PRESSURE_FRACTION, drive_pressure

        torque = design_torque(layout)
        p = drive_pressure(hub, hub.boss.length, torque)
        what = f"{hub.key.designation} bearing on the boss's keyway" if hub.key else \
            f"the shaft's {hub.flat_depth:g} mm flat on the boss's bore"
        checks.append(_at_least("drive_pressure", KEY_PRESSURE_FRACTION * BOSS_YIELD_MPA / p, "", need,
                                f"{what}: {p:.0f} MPa at {torque / 1000:.1f} N m (the floor's grip under the dynamic "
                                f"load) over {hub.boss.length:g} mm; allowed {KEY_PRESSURE_FRACTION:g} x the S355 "
                                f"boss's yield"))
    return checks


def side_plate_strength_checks(layout: Layout, structure: StructureDesign, F: float, W: float, mu: float,
                               need: float) -> list[Check]:
    """A mecanum wheel's: the side plates' tabs at their bends, and the drive."""
    return _tab_checks(layout, structure, F, W, mu, need) + _drive_checks(layout, structure.hub, need)


def _tab_checks(layout: Layout, structure: StructureDesign, F: float, W: float, mu: float,
                need: float) -> list[Check]:
    """A mecanum side plate's tab at its bend line: its roller's near support's load in the
    tab's plane, along the bend line, e from it (in-plane bending of the w x t section), and
    the traction along the roller's axis, mu F sin(gamma) on one tab, square to it (bending
    of the sheet about the bend line)."""
    from omniwheel.bracket.side_plate import tab_stress

    tab, t = structure.side.tab, structure.side.thickness
    w = tab.rho[1] - tab.rho[0]
    e = tab.hole_e

    loads = roller_loads(layout)[layout.kinds[0]]

    def stress(load: float, axial: float) -> float:
        return tab_stress(tab, t, loads.near * load, axial)

    sin_g = math.sin(tab.angle)
    peak, rolling = stress(F, mu * F * sin_g), stress(W, mu * W * sin_g)
    m = ALUMINIUM_5754_H22
    goodman = 1 / ((rolling / 2) / m.fatigue_mpa + (rolling / 2) / m.tensile_mpa)
    section = f"{w:g} x {t:g} mm at the bend, the hole {e:.2f} mm from it; {m.name}"
    return [
        _at_least("tab_static", m.yield_mpa / peak, "", need,
                  f"{peak:.1f} MPa under {loads.near * F:.0f} N along the bend line and {mu * F * sin_g:.0f} N "
                  f"along the roller's axis ({loads.where()}); {section}, yield {m.yield_mpa:g} MPa"),
        _at_least("tab_fatigue", goodman, "", need,
                  f"Goodman, the rolling load's {loads.near * W:.0f} N applied and removed at each pass "
                  f"({rolling:.1f} MPa peak); fatigue {m.fatigue_mpa:g} MPa"),
    ]


def _base_loads(layout: Layout, structure: StructureDesign, F: float, mu: float) -> tuple[float, float, float]:
    """(force on the dowel N, the couple about it N mm, the bolt's lever about it mm): the near
    support's load of the roller whose end the contact is at and the whole traction (which one
    bracket takes), the traction tangential at the rim; the radial load passes the dowel."""
    hub = structure.hub
    R = layout.running_radius_mm
    dowel, bolt = hub.bolt_radii
    force = math.hypot(heaviest(layout).near * F, mu * F)
    return force, mu * F * (R - dowel), abs(dowel - bolt)
