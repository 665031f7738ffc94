"""Brackets, hub plates and axles as shop parts."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from omniwheel.bracket.axles import AxleDesign, axle_design
from omniwheel.bracket.hub import HubDesign, hub_contours, hub_design, hub_plate_solid, hub_plate_volume
from omniwheel.bracket.plate import TURN_OVER, BracketDesign, bracket_solid, design_bracket
from omniwheel.bracket.spider import SpiderDesign, row_spider, spider_half_solid, spider_half_volume
from omniwheel.core.csg import to_trimesh
from omniwheel.core.part import FIT_PROBE_MM, Part
from omniwheel.rollers.solids import RollerDesign
from omniwheel.wheel.fasteners import NUT_CLASS, NUTS, fasteners
from omniwheel.wheel.layout import Layout
from omniwheel.wheel.materials import AXLE_STEEL, STAINLESS_1_4305
from omniwheel.wheel.springs import DENSITY_G_CM3 as SPRING_DENSITY
from omniwheel.wheel.springs import MATERIAL as SPRING_MATERIAL

if TYPE_CHECKING:
    from omniwheel.bracket.side_plate import SidePlateDesign
    from omniwheel.rollers.clearance import Prism

PART_NUMBERS = {"bracket": "OW-201", "hub_plate": "OW-202", "axle_big": "OW-301", "axle_small": "OW-302",
                "pin_small": "OW-303", "spacer": "OW-401", "bearing": "OW-501",
                "bolt": "OW-901", "dowel": "OW-903", "nut": "OW-905", "boss": "OW-203", "boss_bolt": "OW-906",
                "boss_spacer": "OW-404", "boss_tube": "OW-405", "side_plate": "OW-204", "axle_mecanum": "OW-301",
                "axle_nut": "OW-907", "set_screw": "OW-908", "threadlocker": "OW-909",
                "pin_spring": "OW-904", "key": "OW-902",
                "washer": "OW-910", "spider": "OW-205",
                "spider_tube": "OW-406"}  # the set screw, threadlocker and key: bought, not modelled


@dataclass(frozen=True)
class StructureDesign:
    """The fixed parts' designs, which exporters (DXF, drilling table) read: the brackets
    and hub plates of an in-plane wheel, or a mecanum wheel's side plates (`side`, whose
    disc is `hub`)."""

    bracket: BracketDesign | None
    hub: HubDesign
    axles: dict[str, AxleDesign]
    side: SidePlateDesign | None = None
    spider: SpiderDesign | None = None  # a spider's whole part, where `bracket` is its finger


def design_structure(layout: Layout, rollers: dict[str, RollerDesign]) -> StructureDesign:
    """The fixed parts, from the rollers' exact designs alone: no mesh is needed to derive them."""
    axles = {k: axle_design(layout, k, rollers[k].segments) for k in layout.kinds}
    return layout.wheel_type.structure(layout, rollers, axles)


def bracket_structure(layout: Layout, rollers: dict[str, RollerDesign],
                      axles: dict[str, AxleDesign]) -> StructureDesign:
    """Brackets between hub plates: the bracket's outline from the rollers' free space."""
    return StructureDesign(bracket=design_bracket(layout, rollers, 0), hub=hub_design(layout), axles=axles)


def spider_structure(layout: Layout, rollers: dict[str, RollerDesign],
                     axles: dict[str, AxleDesign]) -> StructureDesign:
    """A row's spider as the wheel's structure: its finger stands where a bracket would (the
    clearance, the seats' walls and the fingers' strength read it), its disc as the hub."""
    spider = row_spider(layout)  # from the same designs as `rollers`, kept for the assembly
    return StructureDesign(bracket=spider.finger, hub=spider.hub, axles=axles, spider=spider)


def spider_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    """The spiders' halves (two a row), their bolts, nuts and washers, and every roller's solid
    axle, spacers and bearings."""
    s = layout.spec
    spider = design.spider
    assert spider is not None
    making = layout.making
    mesh = to_trimesh(spider_half_solid(spider))
    lo, hi = mesh.bounds
    how = making.process(s, "bracket")
    drive = (f"a {spider.hub.key.width:g} JS9 keyway {spider.hub.key.hub_depth:g} deep (DIN 6885)" if spider.hub.key
             else f"a {spider.hub.flat_depth:g} mm flat")
    parts = [Part(name="spider", part_number=PART_NUMBERS["spider"],
                  title=f"spider half (a row's hub and its {len(layout.rows[0].indices)} fingers in one, split at "
                        f"the mid-plane; two a row, the lower turned over), {how}, {len(spider.seats)} seat "
                        f"half-grooves, D{spider.hub.bore_diameter:g} bore with {drive}, {len(spider.bolt_angles)} "
                        f"bolt holes", material=making.material(s, "bracket").name,
                  density_g_cm3=making.density(s, "bracket"), quantity=2 * len(layout.rows), mesh=mesh,
                  exact_volume_mm3=spider_half_volume(spider),
                  stock=making.stock(s, "bracket", (spider.half, hi[0] - lo[0], hi[1] - lo[1])))]
    return parts + spider_hardware_parts(layout, design)


def spider_hardware_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    """A spider wheel's parts other than its halves: axles, spacers, bearings, bolts, nuts,
    washers, the tubes between rows and the boss (quick to mesh)."""
    assert design.spider is not None
    parts = [p for kind, axle in design.axles.items() for p in _turning_parts(layout, kind, axle)]
    return parts + _spider_fastener_parts(layout, design.spider) + _boss_parts(layout, design.spider.hub,
                                                                               only=("boss",))


def spider_stack(layout: Layout, spider: SpiderDesign) -> tuple[float, float]:
    """(the top row's upper face, the bottom row's lower face), z: what the bolts clamp."""
    zs = [row.z_mm for row in layout.rows]
    return max(zs) + spider.half, min(zs) - spider.half


def spider_bolt(layout: Layout, spider: SpiderDesign):
    """The fasteners that clamp the spiders' halves (and the tubes between rows): a bolt long
    enough for the stack, two washers and the nut, to a standard length."""
    f = fasteners(layout.spec)
    top, bottom = spider_stack(layout, spider)
    boss = spider.hub.boss
    need = top - bottom + (boss.flange if boss is not None else f.washer[2]) + f.washer[2] + f.nut[1] + 1.0
    length = next((L for L in (6, 8, 10, 12, 16, 20, 25, 30, 35, 40, 45, 50, 60, 70, 80) if L >= need),
                  10 * math.ceil(need / 10))
    return replace(f, bolt_length=float(length))


def spider_tube(layout: Layout, spider: SpiderDesign) -> tuple[float, float, float]:
    """(bore, outside, length) of the tube each bolt passes between two rows' spiders."""
    f = fasteners(layout.spec)
    bore = spider.bolt_hole
    return bore, f.washer[1], layout.ring.spacing - spider.thickness


def _spider_fastener_parts(layout: Layout, spider: SpiderDesign) -> list[Part]:
    from omniwheel.core import csg

    f = spider_bolt(layout, spider)
    tol = layout.spec.mesh.tolerance
    n = len(spider.bolts)
    out = []
    tubes = n * (len(layout.rows) - 1)  # one on each bolt between two rows
    if tubes:
        from omniwheel.core.meshing import circle_segments

        bore, outside, length = spider_tube(layout, spider)
        seg = circle_segments(outside / 2, tol)
        solid = (csg.Manifold.cylinder(length, outside / 2, outside / 2, seg)
                 - csg.Manifold.cylinder(length, bore / 2, bore / 2, seg))
        mesh = to_trimesh(solid)
        out.append(Part(name="spider_tube", part_number=PART_NUMBERS["spider_tube"],
                        title=f"spacer tube D{bore:g} x D{outside:g} x {length:g} between the rows' spiders",
                        material="aluminium 6082-T6", density_g_cm3=layout.spec.materials.aluminium_density,
                        quantity=tubes, mesh=mesh,
                        exact_volume_mm3=math.pi * ((outside / 2) ** 2 - (bore / 2) ** 2) * length,
                        stock="aluminium tube, cut"))
    for name, solid, title, material, count in (
            ("bolt", f.bolt_solid(tol), f"socket head cap screw {f.bolt_designation}, clamps the spiders' halves",
             f"steel {f.grade}", n),
            ("nut", f.nut_solid(tol), f"hexagon nut {f.nut_designation}", f"steel {NUT_CLASS[f.grade]}", n),
            ("washer", f.washer_solid(tol), f"plain washer {f.washer_designation}, under each nut (and each bolt's "
             "head on aluminium)", "steel, hardened 300 HV", n if spider.hub.boss is not None else 2 * n)):
        mesh = to_trimesh(solid)
        out.append(Part(name=name, part_number=PART_NUMBERS[name], title=title, material=material,
                        density_g_cm3=7.85, quantity=count, mesh=mesh, exact_volume_mm3=float(mesh.volume),
                        stock="purchased"))
    return out


def side_plate_structure(layout: Layout, axles: dict[str, AxleDesign]) -> StructureDesign:
    """Two bent side plates, whose disc is the hub."""
    from omniwheel.bracket.side_plate import side_plate_design

    side = side_plate_design(layout)
    return StructureDesign(bracket=None, hub=side.hub, axles=axles, side=side)


def structure_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    """The fixed parts as shop parts, as the wheel's type holds its rollers."""
    return layout.wheel_type.structure_parts(layout, design)


def bracket_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    """An in-plane wheel's: the brackets, hub plates, axles or pins, spacers, bearings, fasteners, boss."""
    s = layout.spec
    tol = s.mesh.tolerance
    making = layout.making
    n = len(layout.rollers)
    bracket = to_trimesh(bracket_solid(design.bracket))
    lo, hi = bracket.bounds
    hub = to_trimesh(hub_plate_solid(design.hub, tol))
    plate = 2 * design.hub.plate_radius
    how = making.process(s, "hub_plate")
    parts = [
        Part(name="bracket", part_number=PART_NUMBERS["bracket"],
             title=f"roller bracket, {making.process(s, 'bracket')}, 2 edge holes (alternate junctions turned over)",
             material=making.material(s, "bracket").name, density_g_cm3=making.density(s, "bracket"), quantity=n,
             mesh=bracket, exact_volume_mm3=float(bracket.volume),
             stock=making.stock(s, "bracket", (s.bracket.thickness, hi[0] - lo[0], hi[1] - lo[1]))),
        Part(name="hub_plate", part_number=PART_NUMBERS["hub_plate"],
             title=(f"hub side plate, {how}, D{design.hub.bore_diameter:g} bore with a {design.hub.key.width:g} JS9 "
                    f"keyway {design.hub.key.hub_depth:g} deep (DIN 6885)" if design.hub.key else
                    f"hub side plate, {how}, D{design.hub.bore_diameter:g} bore with a "
                    f"{design.hub.flat_depth:g} mm flat"), material=making.material(s, "hub_plate").name,
             density_g_cm3=making.density(s, "hub_plate"), quantity=2 * len(layout.rows),
             mesh=hub, exact_volume_mm3=hub_plate_volume(design.hub),
             stock=making.stock(s, "hub_plate", (s.hub.plate_thickness, plate, plate))),
    ]
    return parts + hardware_parts(layout, design)


def hardware_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    """An in-plane wheel's parts other than its plates: axles, pins, spacers, bearings,
    fasteners and the boss (small solids of revolution and prisms, quick to mesh)."""
    parts = []
    for kind, axle in design.axles.items():
        parts += _turning_parts(layout, kind, axle)
    return parts + _fastener_parts(layout) + _boss_parts(layout, design.hub)


def bracket_volume(design: BracketDesign) -> float:
    """The bracket's volume from its design, mm3: the outline with its holes through the
    plate, less both seats drilled (the bore over its depth; the spot faces' few mm3 left in)."""
    return design.outline.area() * design.thickness - sum(math.pi * (seat.bore / 2) ** 2 * seat.depth
                                                          for seat in design.seats)


ISO4762_LONGEST = {2: 20, 2.5: 25, 3: 30, 4: 40, 5: 50, 6: 60, 8: 80}  # mm, the standard's longest length by size


def side_plate_parts(layout: Layout, design: StructureDesign) -> list[Part]:
    """A mecanum wheel's: the side plates, each roller's axle, nut, spacers and bearings, the boss."""
    from omniwheel.bracket.side_plate import SIDE_PLATE_MATERIAL, side_plate_solid

    s = layout.spec
    side = design.side
    plate = to_trimesh(side_plate_solid(side, s.mesh.tolerance))
    d = 2 * side.hub.plate_radius
    parts = [Part(name="side_plate", part_number=PART_NUMBERS["side_plate"],
                  title=f"side plate, laser cut, {side.count} tabs bent {math.degrees(side.tab.angle):g} deg, "
                        f"D{side.hub.bore_diameter:g} bore" + (f" with a {side.hub.key.width:g} JS9 keyway"
                                                              if side.hub.key else ""),
                  material=SIDE_PLATE_MATERIAL, density_g_cm3=s.materials.aluminium_density, quantity=2, mesh=plate,
                  exact_volume_mm3=float(plate.volume),
                  stock=f"{side.thickness:g} mm aluminium 5754 sheet, blank {math.ceil(d + 4)} x {math.ceil(d + 4)} mm")]
    for kind, axle in design.axles.items():
        parts += _turning_parts(layout, kind, axle)
    f = fasteners(s)
    sh = next(iter(design.axles.values())).rotation.shoulder
    nut = replace(f, size=sh.thread, nut=NUTS[sh.thread], shank=float(sh.thread))  # its bore at the nominal size
    mesh = to_trimesh(nut.nut_solid(s.mesh.tolerance))
    parts.append(Part(name="axle_nut", part_number=PART_NUMBERS["axle_nut"],
                      title=f"hexagon nut ISO 4032 M{sh.thread}, self-locking, on each roller axle's end",
                      material="steel 8", density_g_cm3=7.85, quantity=len(layout.rollers), mesh=mesh,
                      exact_volume_mm3=float(mesh.volume), stock="purchased"))
    boss_bolts = len(side.hub.boss.bolt_angles)
    mesh = to_trimesh(f.nut_solid(s.mesh.tolerance))
    parts.append(Part(name="nut", part_number=PART_NUMBERS["nut"], title=f"hexagon nut {f.nut_designation}",
                      material=f"steel {NUT_CLASS[f.grade]}", density_g_cm3=7.85, quantity=boss_bolts, mesh=mesh,
                      exact_volume_mm3=float(mesh.volume), stock="purchased"))
    mesh = to_trimesh(f.washer_solid(s.mesh.tolerance))
    parts.append(Part(name="washer", part_number=PART_NUMBERS["washer"],
                      title=f"plain washer {f.washer_designation}, hardened, under each boss nut",
                      material="steel, hardened 300 HV", density_g_cm3=7.85, quantity=boss_bolts,
                      mesh=mesh, exact_volume_mm3=float(mesh.volume), stock="purchased"))
    return parts + _boss_parts(layout, side.hub)


def _boss_parts(layout: Layout, hub: HubDesign, only: tuple[str, ...] = ()) -> list[Part]:
    """The boss, its bolts and its spacer tubes (`only` those named, if any)."""
    boss = hub.boss
    if boss is None:
        return []
    tol = layout.spec.mesh.tolerance
    f = fasteners(layout.spec)
    need = boss.grip(hub.plate_thickness) + f.washer[2] + f.nut[1] + 2  # a washer under the nut
    length = next((L for L in (20, 25, 30, 35, 40, 45, 50, 60, 70, 80, 90, 100) if L >= need), 10 * math.ceil(need / 10))
    bolt = replace(f, bolt_length=float(length))
    # past ISO 4762's longest for the size the bolt is cut from threaded rod, a nut for its head
    rod = length > ISO4762_LONGEST.get(f.size, 0)
    what = (f"threaded rod DIN 976-1 M{f.size} x {length:g} with a nut for a head (no ISO 4762 screw is this long)"
            if rod else f"socket head cap screw {bolt.bolt_designation}")
    al = layout.spec.materials.aluminium_density
    tubes = [
        ("boss_tube", lambda: boss.spacer_solid(tol, boss.tube_length), f"spacer tube D{boss.bolt_diameter:g} x "
         f"D{boss.spacer_outside:g} x {boss.tube_length:g} between the rows' hubs", "aluminium 6082-T6", al)
    ] if boss.tubes else []
    out = []
    for name, solid, title, material, density in (
            ("boss", lambda: boss.solid(tol), f"hub boss, turned: D{boss.sleeve_diameter:g} sleeve, "
             f"D{boss.flange_diameter:g} x {boss.flange:g} flange, {boss.length:g} long, bore D{hub.bore_diameter:g} "
             "H7 with " + (f"the {hub.key.width:g} JS9 keyway" if hub.key else f"a {hub.flat_depth:g} mm flat"),
             "steel S355", 7.85),
            ("boss_bolt", lambda: bolt.bolt_solid(tol), f"{what}, boss to {boss.plates}",
             f"steel {f.grade}", 7.85),
            ("boss_spacer", lambda: boss.spacer_solid(tol), f"spacer tube D{boss.bolt_diameter:g} x "
             f"D{boss.spacer_outside:g} x {boss.spacer_length:g} between the plates", "aluminium 6082-T6", al),
            *tubes):
        if only and name not in only:
            continue
        mesh = to_trimesh(solid())
        count = {"boss": 1, "boss_spacer": boss.rows, "boss_tube": boss.tubes}.get(name, 1) * (
            1 if name == "boss" else len(boss.bolt_angles))
        out.append(Part(name=name, part_number=PART_NUMBERS[name], title=title, material=material,
                        density_g_cm3=density, quantity=count, mesh=mesh,
                        exact_volume_mm3=float(mesh.volume), stock="steel bar, turned" if name == "boss" else
                        ("purchased" if name == "boss_bolt" else "aluminium tube, cut")))
    return out


def _fastener_parts(layout: Layout) -> list[Part]:
    s = layout.spec
    f = fasteners(s)
    tol = s.mesh.tolerance
    n = len(layout.junctions)
    boss_bolts = 4  # the boss's, which have nuts too
    out = []
    for name, solid, title, material in (
            ("bolt", f.bolt_solid(tol), f"socket head cap screw {f.bolt_designation}, clamps a bracket base",
             f"steel {f.grade}"),
            ("nut", f.nut_solid(tol), f"hexagon nut {f.nut_designation}", f"steel {NUT_CLASS[f.grade]}"),
            ("washer", f.washer_solid(tol), f"plain washer {f.washer_designation}, hardened, under each bolt's "
             f"head and each nut on aluminium", "steel, hardened 300 HV"),
            ("dowel", f.dowel_solid(tol), f"dowel pin {f.dowel_designation}: locates a bracket base on the lower "
             f"hub plate, pressed in flush with its outer face, short of the upper (holes reamed "
             f"{f.dowel_diameter:g} H7)", "steel, hardened")):
        mesh = to_trimesh(solid)
        out.append(Part(name=name, part_number=PART_NUMBERS[name], title=title, material=material,
                        density_g_cm3=7.85, quantity={"nut": n + boss_bolts, "washer": 2 * n + boss_bolts}.get(name, n),
                        mesh=mesh,
                        exact_volume_mm3=float(mesh.volume), stock="purchased"))
    return out


def _turning_parts(layout: Layout, kind: str, axle: AxleDesign) -> list[Part]:
    """A roller's axle (or pins), spacers and, once per wheel, its bearing."""
    s = layout.spec
    r = axle.rotation
    pairs = layout.ring.per_kind
    first = kind == layout.kinds[0]
    last = kind == layout.kinds[-1]  # one spacer serves every kind, and a bearing part every kind on it
    steel = AXLE_STEEL.name
    out = []
    mesh = to_trimesh(axle.solid())
    if r.shoulder is not None:
        sh = r.shoulder
        out.append(Part(
            name=f"axle_{kind}", part_number=PART_NUMBERS["axle_big"],
            title=f"roller axle: head D{sh.head_diameter:g} x {sh.head_length:g}, shank D{s.axle.diameter:g} "
                  f"{r.shaft_class} x {2 * sh.face:.2f} mm through both tabs, M{sh.thread} end", material=steel,
            density_g_cm3=s.materials.axle_density, quantity=pairs, mesh=mesh, exact_volume_mm3=axle.volume,
            stock=f"stainless rod D{sh.head_diameter + 1:g}, turned, the end threaded M{sh.thread}",
            profile=_section(axle.profile())))
    elif r.pin is None:
        out.append(Part(
            name=f"axle_{kind}", part_number=PART_NUMBERS["axle_big" if first else "axle_small"],
            title=f"{kind} roller axle D{s.axle.diameter:g} {r.shaft_class} x {r.axle_length:.2f} mm", material=steel,
            density_g_cm3=s.materials.axle_density, quantity=pairs, mesh=mesh,
            exact_volume_mm3=axle.volume,
            stock=f"stainless rod D{s.axle.diameter:g} h8, cut to {r.axle_length:.2f} +/-0.05 mm, ends faced and "
                  "chamfered", profile=_section(axle.profile())))
    else:
        p = r.pin
        out.append(Part(
            name=f"pin_{kind}", part_number=PART_NUMBERS["pin_small"],
            title=f"{kind} roller axle pin D{s.axle.diameter:g} {r.shaft_class} x {p.length:.2f} mm, collar "
                  f"D{p.collar_diameter:g} x {p.collar_length:g}", material=steel,
            density_g_cm3=s.materials.axle_density, quantity=2 * pairs, mesh=mesh, exact_volume_mm3=axle.volume,
            stock=f"stainless rod D{p.collar_diameter + 1:g}, turned", profile=_section(axle.profile())))
        spring, envelope = r.spring, axle.spring_solid()
        if spring is not None and envelope is not None:  # bought: modelled as its envelope, its mass the wire's
            mesh = to_trimesh(envelope)
            out.append(Part(
                name="pin_spring", part_number=PART_NUMBERS["pin_spring"],
                title=f"compression spring EN 13906-1, {spring.describe()}: between the collars of a {kind} "
                      f"roller's two axle pins, pushing them into their seats", material=SPRING_MATERIAL,
                density_g_cm3=SPRING_DENSITY, quantity=pairs, mesh=mesh, exact_volume_mm3=float(mesh.volume),
                stock="purchased", catalogue_mass_kg=spring.wire_volume * SPRING_DENSITY * 1e-6,
                profile=_section(axle.spring_profile())))
    sp = r.spacer
    if last:  # one spacer for every kind: the thinnest their chains allow, no larger than the least inner ring
        out.append(Part(
            name="spacer", part_number=PART_NUMBERS["spacer"],
            title=f"spacer D{sp.bore:g} x D{sp.outside:g} x {sp.thickness:.2f} mm",
            material=STAINLESS_1_4305.name,
            density_g_cm3=s.materials.axle_density, quantity=2 * len(layout.rollers), mesh=to_trimesh(axle.spacer_solid()),
            exact_volume_mm3=math.pi * ((sp.outside / 2) ** 2 - (sp.bore / 2) ** 2) * sp.thickness,
            stock=f"stainless shim, ground to {sp.thickness:.2f} +/-0.01 mm", profile=_section(axle.spacer_profile())))
    b = r.bearing
    if b is not None:
        name = bearing_part_name(layout, kind)
        kinds = [k for k in layout.kinds if bearing_part_name(layout, k) == name]
        if kind == kinds[-1]:  # one part for every kind that runs on the same bearing
            ring = to_trimesh(axle.bearing_solid())
            assert r.bearing_rings is not None  # a bearing's rings, at their ISO 492 means: its modelled envelope
            bore, outside = r.bearing_rings
            count = sum(1 for roller in layout.rollers if roller.kind in kinds)
            out.append(Part(
                name=name, part_number=BEARING_NUMBERS[layout.kinds.index(kinds[0])],
                title=f"deep groove ball bearing {b.name} ({b.designation}), {b.d:g} x {b.D:g} x {b.B:g} mm",
                material="bearing steel", density_g_cm3=7.8, quantity=2 * count, mesh=ring,
                exact_volume_mm3=math.pi * ((outside / 2) ** 2 - (bore / 2) ** 2) * b.B, stock="purchased",
                catalogue_mass_kg=b.mass_kg, probe=to_trimesh(axle.bearing_probe(FIT_PROBE_MM)),
                profile=_section(axle.bearing_profile()),
                probe_profile=_section(axle.bearing_probe_profile(FIT_PROBE_MM))))
    return out


def _section(profile) -> tuple[tuple[float, float], ...] | None:
    return None if profile is None else tuple((float(x), float(r)) for x, r in profile)


BEARING_NUMBERS = (PART_NUMBERS["bearing"], "OW-502")  # the first kind's bearing, the second's where it differs


def bearing_part_name(layout: Layout, kind: str) -> str:
    """The part a `kind` of roller's bearings are: "bearing" while every kind runs on the
    same one, else "bearing_<kind>"."""
    from omniwheel.wheel.rotation import rotation_design

    bearings = (rotation_design(layout, k).bearing for k in layout.kinds)
    names = {b.name for b in bearings if b is not None}
    return "bearing" if len(names) <= 1 else f"bearing_{kind}"


def structure_prisms(layout: Layout, design: StructureDesign) -> dict[str, Prism]:
    """The exact shapes of the plates, by placement name, for the exact clearance:
    each bracket's designed outline and the hub plates' true circles."""
    from omniwheel.rollers.clearance import Prism

    t = layout.spec.bracket.thickness
    b = design.bracket
    contours = tuple(np.array(c) for c in b.contours)
    holes = tuple((x, y, d / 2) for (x, y), d in zip(b.bolt_holes, b.hole_diameters))
    out = {}
    for j in layout.junctions:
        pose = j.pose() if j.hand > 0 else j.pose() @ TURN_OVER
        out[f"bracket_{j.index:02d}"] = Prism(contours, holes, pose, (-t / 2, t / 2))
    hub = design.hub
    circles = ((0.0, 0.0, hub.plate_radius), *((x, y, d / 2) for x, y, d in hub.all_holes()))
    loops = tuple(np.array(c) for c in hub_contours(hub))
    pt = hub.plate_thickness
    for row in layout.rows:
        upper, lower = row.plates
        out[upper] = Prism(loops, circles, row.pose(), (t / 2, t / 2 + pt))
        out[lower] = Prism(loops, circles, row.pose(), (-t / 2 - pt, -t / 2))
    return out
