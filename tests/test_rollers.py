"""Roller solids against the exact geometry: volumes, closure, sizes, deviation."""

import math
from dataclasses import dataclass

import numpy as np
import pytest
from reference import OTHER_SPECS, profile, swept_volume, winding_number

from omniwheel.pipeline import build
from omniwheel.rollers import roller_solids
from omniwheel.rollers.parts import roller_parts
from omniwheel.wheel import compute_layout, load_spec

CASES = {"default": [], **OTHER_SPECS}


@dataclass
class Rollers:
    """The roller stage alone: a spec whose brackets cannot be built still has rollers."""

    spec: object
    layout: object
    parts: list
    rollers: dict

    def part(self, name):
        return next(p for p in self.parts if p.name == name)


@pytest.fixture(params=list(CASES), scope="module")
def result(request):
    layout = compute_layout(load_spec(overrides=CASES[request.param]))
    solids = {k: roller_solids(layout, k) for k in ("big", "small")}
    return Rollers(layout.spec, layout, roller_parts(layout, solids), solids)


def _dims(spec, kind):
    R = spec.wheel.diameter / 2
    r = getattr(spec.rollers, kind)
    d = R - spec.wheel.cover - r.diameter / 2
    return R, R - spec.wheel.cover, d, r.length / 2, spec.rollers.edge_fillet


def exact_volumes(spec, kind, design):
    """(metal, cover) volume: integral of pi r^2 dx less the cups, the bearing seats
    and the relief bore between them (their sizes as the design states them)."""
    R, Rm, d, h, f = _dims(spec, kind)
    metal = swept_volume(Rm, d, h, f)
    depth = spec.rollers.big.cup_depth if kind == "big" else 0.0
    if depth > 0:
        metal -= 2 * math.pi * spec.rollers.big.cup_radius**2 * depth
    face = h - depth
    seat = design.seat_depth
    metal -= 2 * math.pi * design.seat_radius**2 * seat + math.pi * design.relief_radius**2 * 2 * (face - seat)
    cover = swept_volume(R, d, h, f) - swept_volume(Rm, d, h, f)
    return metal, cover


@pytest.mark.parametrize("kind", ["big", "small"])
def test_volumes_within_0p1_percent_of_exact(result, kind):
    metal, cover = exact_volumes(result.spec, kind, result.rollers[kind].design)
    assert result.part(f"roller_{kind}").volume_mm3 == pytest.approx(metal, rel=1e-3)
    assert result.part(f"roller_{kind}_cover").volume_mm3 == pytest.approx(cover, rel=1e-3)
    # and the code's own exact figure is the integral to machine precision
    assert result.part(f"roller_{kind}").exact_volume_mm3 == pytest.approx(metal, rel=1e-9)
    assert result.part(f"roller_{kind}_cover").exact_volume_mm3 == pytest.approx(cover, rel=1e-9)


def test_every_part_is_a_closed_oriented_manifold(result):
    for p in result.parts:
        m = p.mesh
        assert m.is_watertight, p.name
        assert m.is_winding_consistent, p.name
        assert m.volume > 0, p.name
        # each roller and each sleeve is a ring: one handle, Euler characteristic 0
        assert m.euler_number == 0, p.name
        assert len(m.split(only_watertight=False)) == 1, p.name


@pytest.mark.parametrize("kind", ["big", "small"])
def test_bounding_boxes(result, kind):
    R, Rm, d, h, f = _dims(result.spec, kind)
    tol = result.spec.mesh.tolerance
    for name, outer in ((f"roller_{kind}", Rm - d), (f"roller_{kind}_cover", R - d)):
        lo, hi = result.part(name).mesh.bounds
        assert hi[2] - lo[2] == pytest.approx(2 * h, abs=1e-4)
        assert hi[:2] == pytest.approx([outer, outer], abs=tol + 1e-5)
        assert lo[:2] == pytest.approx([-outer, -outer], abs=tol + 1e-5)


@pytest.mark.parametrize("kind", ["big", "small"])
def test_running_surface_within_tolerance_of_the_exact_barrel(result, kind):
    """Sample every facet (centroid and edge midpoints) of the cover's outside on
    the barrel arc and measure its distance to the exact surface of revolution."""
    R, Rm, d, h, f = _dims(result.spec, kind)
    _, xt = profile(R, d, h, f)
    m = result.part(f"roller_{kind}_cover").mesh
    tri = m.vertices[m.faces]
    samples = np.concatenate([tri.mean(axis=1), (tri[:, 0] + tri[:, 1]) / 2, (tri[:, 1] + tri[:, 2]) / 2])
    x, rho = samples[:, 2], np.hypot(samples[:, 0], samples[:, 1])
    outside = (np.abs(x) < xt - 0.05) & (rho > Rm - d + 0.4)
    dev = R - np.hypot(x[outside], rho[outside] + d)  # distance to the arc about the wheel centre
    tol = result.spec.mesh.tolerance
    assert outside.sum() > 1000
    assert dev.min() >= -1e-5  # never outside the exact surface
    assert dev.max() <= tol * 1.0001
    assert dev.max() >= tol * 0.25  # and the tolerance is used, not wasted


def test_placed_running_surfaces_stay_inside_the_wheel_sphere(result):
    """The barrel is the wheel circle revolved about the axis, so every point of
    a placed roller is within R of the wheel centre and the widest reach R."""
    R = result.spec.wheel.diameter / 2
    tol = result.spec.mesh.tolerance
    for placement in result.layout.rollers[:2]:
        mesh = result.part(f"roller_{placement.kind}_cover").mesh
        v = mesh.vertices @ placement.rotation().T + placement.centre_mm
        reach = np.linalg.norm(v, axis=1)
        assert reach.max() <= R + 1e-5
        assert reach.max() >= R - tol


def test_big_roller_has_cups_the_small_has_none(default_build):
    spec = default_build.spec
    big = default_build.part("roller_big").mesh
    h = spec.rollers.big.length / 2
    c = spec.rollers.big.cup_radius
    depth = spec.rollers.big.cup_depth
    # a point inside the cup is outside the metal; just past the cup bottom it is inside
    probe = np.array([[c * 0.7, 0, h - depth / 2], [c * 0.7, 0, h - depth - 0.5],
                      [c * 0.7, 0, -(h - depth / 2)], [c * 0.7, 0, -(h - depth - 0.5)]])
    inside = winding_number(big.vertices, big.faces, probe) > 0.5
    assert inside.tolist() == [False, True, False, True]
    small = default_build.part("roller_small").mesh
    hs = spec.rollers.small.length / 2
    seat = default_build.rollers["small"].design.seat_radius  # the bearing seat's wall, just inside the end face
    assert winding_number(small.vertices, small.faces, [[seat + 0.5, 0, hs - 0.5]])[0] > 0.5
    assert winding_number(small.vertices, small.faces, [[seat - 0.5, 0, hs - 0.5]])[0] < 0.5


@pytest.mark.slow
def test_tessellation_follows_the_tolerance():
    coarse = build(load_spec(overrides=["mesh.tolerance=0.04"]), simulated=False)
    fine = build(load_spec(overrides=["mesh.tolerance=0.01"]), simulated=False)
    n_coarse = len(coarse.part("roller_big").mesh.faces)
    n_fine = len(fine.part("roller_big").mesh.faces)
    # triangles scale as 1/tolerance: 4x finer tolerance gives about 4x the triangles
    assert 3.0 < n_fine / n_coarse < 5.0
    err_c = abs(coarse.part("roller_big").volume_error)
    err_f = abs(fine.part("roller_big").volume_error)
    assert 3.0 < err_c / err_f < 5.0  # inscribed mesh: volume error proportional to tolerance


def test_a_section_swept_along_its_axis_is_its_minkowski_sum_with_the_segment():
    """A rectangle and a triangle swept +-f along x: areas in closed form (a rectangle grows by
    2f times its height; a triangle with one side along r becomes a trapezoid-and-triangle
    whose area is its own plus 2f times its extent in r)."""
    from omniwheel.rollers.solids import swept_section

    f = 0.3
    rect = np.array([[-5.0, 2.0], [5.0, 2.0], [5.0, 6.0], [-5.0, 6.0]])  # (x, r)
    assert swept_section(rect, f).area() == pytest.approx(10 * 4 + 2 * f * 4, rel=1e-12)
    tri = np.array([[0.0, 1.0], [4.0, 1.0], [0.0, 4.0]])
    assert swept_section(tri, f).area() == pytest.approx(0.5 * 4 * 3 + 2 * f * 3, rel=1e-12)
    # a cup (a notch cut into an end, 1 mm deep in r): its rows swept each by their own extent
    notch = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.0, 1.0], [1.0, 2.0], [4.0, 2.0], [4.0, 3.0],
                      [0.0, 3.0]])
    assert swept_section(notch, 2.0).area() == pytest.approx(8 + (1 + 4) + 8, rel=1e-12)


def test_the_neighbours_swept_bodies_are_as_near_as_the_nearest_shift_of_the_rollers():
    """Second method: the two rollers' unswept meshes shifted along their axes over a grid of
    the floats (fcl at each point).  The swept bodies' distance is no more than the least found
    on the grid (plus both meshes' tolerance) and no less than it less the grid's half step."""
    from dataclasses import replace as dc_replace

    from omniwheel.assembly.wheel import roller_bodies
    from omniwheel.checks.interference import Measurer
    from omniwheel.rollers.solids import body_solid, roller_design, swept_body

    spec = load_spec(None, ["mesh.tolerance=0.01"])
    layout = compute_layout(spec)
    designs = {k: roller_design(layout, k) for k in layout.kinds}
    reach = 0.3
    swept = roller_bodies(layout, {k: swept_body(layout, d, reach) for k, d in designs.items()})
    plain = roller_bodies(layout, {k: body_solid(layout, d) for k, d in designs.items()})
    m = Measurer()
    n = 5
    shifts = np.linspace(-reach, reach, n)
    half_step = reach / (n - 1)

    def shifted(body, s):
        pose = body.pose.copy()
        pose[:3, 3] += s * pose[:3, 2]
        return dc_replace(body, pose=pose)

    for i, j in ((0, 1), (1, 2)):
        on_grid = min(m.gap(shifted(plain[i], x), shifted(plain[j], y)) for x in shifts for y in shifts)
        d = m.gap(swept[i], swept[j])
        assert d <= on_grid + 4 * spec.mesh.tolerance
        assert d >= on_grid - 2 * half_step - 4 * spec.mesh.tolerance
        assert d < m.gap(plain[i], plain[j])  # floating brings them nearer than centred


def test_neighbours_that_touch_fail_their_clearance(monkeypatch):
    """A mesh distance reads 0 when two bodies touch or overlap: the neighbours' check must fail
    there, where a limit of '>= 0' passed it.  The rollers are floated over twice the axial
    room they have (a float no chain allows), so that their swept bodies overlap."""
    from types import SimpleNamespace

    import omniwheel.checks.axial as axial
    from omniwheel.checks.axial import _neighbour_clearance, neighbour_check
    from omniwheel.checks.interference import Measurer
    from omniwheel.rollers.solids import roller_design
    from omniwheel.wheel.rotation import rotation_design

    layout = compute_layout(load_spec(None, ["mesh.tolerance=0.01"]))
    designs = {k: roller_design(layout, k) for k in layout.kinds}
    value, _ = _neighbour_clearance(layout, designs, {k: 3.0 for k in designs}, Measurer())
    assert value == 0.0  # they overlap, and fcl says 0
    monkeypatch.setattr(axial, "_neighbour_clearance", lambda *a: (value, "roller_00 / roller_01"))
    structure = SimpleNamespace(axles={k: SimpleNamespace(rotation=rotation_design(layout, k)) for k in designs})
    check = neighbour_check(structure, layout, designs)
    assert check.limit == "> 0" and not check.passed


@pytest.mark.parametrize("overrides", [[], ["rollers.small.length=60.9", "rollers.big.cup_radius=16.55"],
                                       ["wheel.pairs=8", "wheel.diameter=340"]])
def test_the_neighbours_kept_triangles_give_the_whole_meshes_distance(overrides):
    """The neighbour check measures only the triangles of each swept body that its bound keeps
    (`checks.axial._neighbour_clearance`).  Second method: fcl on the whole swept meshes, with
    a Measurer of its own.  And the bound itself: at every vertex of one body it is no more than
    that vertex's distance to the other body's mesh, by trimesh's closest points."""
    import trimesh

    from omniwheel.checks import axial
    from omniwheel.checks.interference import Measurer
    from omniwheel.core.csg import to_trimesh
    from omniwheel.rollers.clearance import Meridian
    from omniwheel.rollers.solids import roller_design, swept_body

    spec = load_spec(None, ["mesh.tolerance=0.01", *overrides])
    layout = compute_layout(spec)
    designs = {k: roller_design(layout, k) for k in layout.kinds}
    reach = {"big": 0.29, "small": 0.29}
    kept, pair = axial._neighbour_clearance(layout, designs, reach, Measurer())
    assert kept < axial.NEAR_MM  # else the whole meshes were measured, and the test shows nothing
    meshes = {k: to_trimesh(swept_body(layout, designs[k], reach[k])) for k in designs}
    whole = Measurer()
    from omniwheel.assembly.wheel import Body

    def body(r) -> Body:
        return Body(r.body, "roller", True, meshes[r.kind], r.pose(), frozenset())

    a, b, c = layout.rollers[:3]
    assert kept == min(whole.gap(body(a), body(b)), whole.gap(body(b), body(c)))
    # the bound at a's vertices in b's frame, against the distance to b's mesh
    rel = np.linalg.inv(b.pose()) @ a.pose()
    v = trimesh.transform_points(meshes[a.kind].vertices, rel)
    near = np.flatnonzero(np.abs(v[:, 2]) < designs[b.kind].length / 2 + 5)[::7]
    bound = (Meridian.of(designs[b.kind]).distance(v[near, 2], np.hypot(v[near, 0], v[near, 1]))
             - reach[b.kind] - axial.BOUND_SLACK * spec.mesh.tolerance)
    _, dist, _ = trimesh.proximity.closest_point(meshes[b.kind], v[near])
    inside = meshes[b.kind].contains(v[near])
    assert not inside.any() or kept == 0.0
    assert np.all(bound <= dist + 1e-9), float((bound - dist).max())
