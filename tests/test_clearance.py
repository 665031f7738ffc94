"""The exact running clearance against closed forms, brute force and the meshes."""

import math

import numpy as np
import pytest

from omniwheel.rollers.clearance import Meridian, Prism, least_on_segments, plate_clearance
from omniwheel.rollers.solids import roller_design, roller_solids
from omniwheel.wheel import compute_layout, load_spec


@pytest.fixture(scope="module")
def layout():
    return compute_layout(load_spec())


def _along_x() -> np.ndarray:
    """A roller pose with its axis along the wheel's x, its middle at the origin."""
    T = np.eye(4)
    T[:3, :3] = np.column_stack([(0, 1, 0), (0, 0, 1), (1, 0, 0)])  # local x -> y, y -> z, z (axis) -> x
    return T


def _square(cx, cy, half_x, half_y):
    return np.array([(cx - half_x, cy - half_y), (cx + half_x, cy - half_y), (cx + half_x, cy + half_y),
                     (cx - half_x, cy + half_y)], dtype=float)


def test_meridian_distance_against_closed_forms(layout):
    for kind in ("big", "small"):
        d = roller_design(layout, kind)
        m = Meridian.of(d)
        run = d.running
        top = run.max_radius
        assert m.distance(np.array([0.0]), np.array([top + 1.25]))[0] == pytest.approx(1.25, abs=1e-12)
        assert m.distance(np.array([3.0]), np.array([d.relief_radius + 1.0]))[0] == 0.0  # inside the metal
        # in the relief bore, on the axis: the bore's radius away
        assert m.distance(np.array([0.0]), np.array([d.relief_radius / 2]))[0] == pytest.approx(d.relief_radius / 2)
        xc, rc = run.fillet_centre
        f = run.fillet
        q = np.array([xc, rc]) + (f + 0.7) * np.array([math.cos(0.6), math.sin(0.6)])  # out from the fillet
        assert m.distance(q[:1], q[1:])[0] == pytest.approx(0.7, abs=1e-12)
        # past the end face, level with its middle
        h = d.length / 2
        inner = d.cup_radius if d.cup_depth else d.seat_radius
        mid = (inner + rc) / 2
        assert m.distance(np.array([h + 0.3]), np.array([mid]))[0] == pytest.approx(0.3, abs=1e-12)
    big = roller_design(layout, "big")
    m = Meridian.of(big)
    h = big.length / 2
    floor = h - big.cup_depth
    # in the cup, nearer the floor than the wall: the floor's distance
    assert m.distance(np.array([floor + 0.4]), np.array([(big.seat_radius + big.cup_radius) / 2]))[0] == \
        pytest.approx(0.4, abs=1e-12)


def test_a_plate_above_the_axis_keeps_the_barrels_top_radius(layout):
    for kind in ("big", "small"):
        d = roller_design(layout, kind)
        top = d.running.max_radius
        plate = Prism((_square(0, 0, 100, 100),), (), np.eye(4), (top + 0.5, top + 3.5))
        near = plate_clearance(Meridian.of(d), _along_x(), plate)
        assert near.distance_mm == pytest.approx(0.5, abs=2e-5)
        assert np.allclose(near.point, (0, 0, top + 0.5), atol=0.05)


def test_a_plate_beyond_the_end_face_keeps_the_gap(layout):
    d = roller_design(layout, "small")
    h = d.length / 2
    plate = Prism((_square(h + 0.8 + 5, 0, 5, 20),), (), np.eye(4), (-4, 4))
    near = plate_clearance(Meridian.of(d), _along_x(), plate)
    assert near.distance_mm == pytest.approx(0.8, abs=2e-5)


def test_a_hub_disc_keeps_the_gap_to_a_roller_beside_it(layout):
    d = roller_design(layout, "small")
    top = d.running.max_radius
    pose = _along_x()
    pose[:3, 3] = (0.0, 60.0, 0.0)  # the roller 60 mm out along y, its axis along x, in the mid-plane
    disc = Prism((), ((0.0, 0.0, 40.0),), np.eye(4), (2.0, 5.0))
    near = plate_clearance(Meridian.of(d), pose, disc)
    # nearest: the disc's rim (radius 40 at z = 2) to the roller's barrel, in the plane x = 0
    expected = math.hypot(60.0 - 40.0, 2.0) - top
    assert near.distance_mm == pytest.approx(expected, abs=2e-5)


@pytest.mark.slow
def test_branch_and_bound_against_brute_force(layout):
    rng = np.random.default_rng(3)
    d = roller_design(layout, "big")
    m = Meridian.of(d)
    a = rng.uniform(-40, 40, (60, 3))
    b = a + rng.uniform(-15, 15, (60, 3))
    found = least_on_segments(m, a, b)
    t = np.linspace(0, 1, 10001)
    pts = a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]
    x, rho = pts[..., 2], np.hypot(pts[..., 0], pts[..., 1])
    brute = m.distance(x.ravel(), rho.ravel()).min()
    step = float(np.linalg.norm(b - a, axis=1).max()) / 10000
    assert brute - step / 2 - 1e-9 <= found.distance_mm <= brute + 1e-12


def test_the_default_wheel_keeps_its_clearance_exactly_and_the_meshes_agree(default_build):
    r = default_build
    c = r.spec.bracket.clearance
    exact = r.clearance.least()
    assert exact.distance_mm >= c
    check = r.report.check("running_clearance")
    assert check.value == exact.distance_mm and check.passed
    # the meshes, a second method: within the tolerance of both parts of a pair
    agree = r.report.check("running_clearance_mesh")
    assert agree.passed and agree.value <= 2 * r.spec.mesh.tolerance * 1000
    fcl = {(p.a, p.b): p.distance_mm for p in r.interference.pairs if p.method == "fcl"}
    near = r.clearance.pair(exact.roller, exact.part)
    mesh = fcl.get((exact.roller, exact.part), fcl.get((exact.part, exact.roller)))
    assert abs(mesh - near.distance_mm) <= r.spec.mesh.tolerance


@pytest.mark.slow
def test_at_the_finest_mesh_the_exact_clearance_holds_and_the_mesh_agrees():
    """mesh.tolerance = 5e-4 mm, the finest allowed: the meshes' error no longer hides a design that
    misses the limit."""
    import fcl
    import trimesh

    from omniwheel.bracket.parts import design_structure, structure_parts
    from omniwheel.bracket.plate import TURN_OVER
    from omniwheel.checks.clearance import exact_clearance
    from omniwheel.core.csg import to_trimesh

    lay = compute_layout(load_spec(overrides=["mesh.tolerance=0.0005"]))
    rollers = {k: roller_solids(lay, k) for k in ("big", "small")}
    designs = {k: rs.design for k, rs in rollers.items()}
    structure = design_structure(lay, designs)
    exact = exact_clearance(lay, designs, structure)
    c = lay.spec.bracket.clearance
    assert exact.least().distance_mm >= c
    bracket = next(p for p in structure_parts(lay, structure) if p.name == "bracket")
    j = lay.junctions[0]
    for index in j.rollers:
        r = lay.rollers[index]
        body = to_trimesh(rollers[r.kind].body)
        pose_b = j.pose() if j.hand > 0 else j.pose() @ TURN_OVER

        def obj(mesh: trimesh.Trimesh, pose: np.ndarray):
            bvh = fcl.BVHModel()
            bvh.beginModel(len(mesh.vertices), len(mesh.faces))
            bvh.addSubModel(mesh.vertices, mesh.faces)
            bvh.endModel()
            return fcl.CollisionObject(bvh, fcl.Transform(pose[:3, :3], pose[:3, 3]))

        res = fcl.DistanceResult()
        d = fcl.distance(obj(body, r.pose()), obj(bracket.mesh, pose_b), fcl.DistanceRequest(), res)
        e = exact.pair(f"roller_{index:02d}", "bracket_00").distance_mm
        assert abs(d - e) <= lay.spec.mesh.tolerance, (index, d, e)
