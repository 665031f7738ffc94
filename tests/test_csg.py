"""The manifold3d adapter: what the project relies on from the kernel, in closed forms,
so that a release that changes one of them silently fails here rather than in a part."""

import math

import numpy as np
import pytest
import trimesh

from omniwheel.core import csg


def _ring_count(mesh: trimesh.Trimesh, z: float) -> int:
    return int(np.count_nonzero(np.isclose(mesh.vertices[:, 2], z, atol=1e-9)))


@pytest.mark.parametrize("segments", [7, 13, 64, 101])
def test_revolve_cuts_exactly_the_segments_asked_for(segments):
    """A revolved rectangle r 2..3, axis 0..5: `segments` vertices on each ring, every one
    on its exact circle, and the volume of the inscribed prism ring in closed form."""
    section = csg.CrossSection([np.array([[2.0, 0.0], [3.0, 0.0], [3.0, 5.0], [2.0, 5.0]])])
    mesh = csg.to_trimesh(csg.revolve(section, segments))
    assert _ring_count(mesh, 0.0) == 2 * segments and _ring_count(mesh, 5.0) == 2 * segments
    r = np.hypot(mesh.vertices[:, 0], mesh.vertices[:, 1])
    assert np.all(np.isclose(r, 2.0) | np.isclose(r, 3.0))
    prism = 0.5 * segments * math.sin(2 * math.pi / segments) * (3.0**2 - 2.0**2) * 5.0
    assert mesh.volume == pytest.approx(prism, rel=1e-6)
    assert mesh.is_watertight and mesh.is_winding_consistent


def test_to_trimesh_reads_positions_only():
    """manifold3d 4 may carry normals in property channels 3-5: the bridge keeps x, y, z."""
    mesh = csg.to_trimesh(csg.Manifold.cube([1.0, 2.0, 3.0]))
    assert mesh.vertices.shape[1] == 3
    assert mesh.volume == pytest.approx(6.0, rel=1e-12)
    assert mesh.bounds.tolist() == [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]


def test_from_trimesh_round_trips_a_closed_mesh():
    box = trimesh.creation.box(extents=(4.0, 2.0, 1.0))
    back = csg.to_trimesh(csg.from_trimesh(box))
    assert back.volume == pytest.approx(8.0, rel=1e-6)
    cut = csg.from_trimesh(box) - csg.Manifold.cube([10.0, 10.0, 10.0]).translate([0.0, -5.0, -5.0])
    assert cut.volume() == pytest.approx(4.0, rel=1e-6)  # the half x < 0 is left


def test_even_odd_makes_a_loop_inside_a_loop_a_hole_whichever_way_it_winds():
    outer = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    inner = np.array([[3.0, 3.0], [7.0, 3.0], [7.0, 7.0], [3.0, 7.0]])  # anticlockwise, like the outer
    assert csg.even_odd([outer, inner]).area() == pytest.approx(100.0 - 16.0, rel=1e-12)
    assert csg.even_odd([outer, inner[::-1]]).area() == pytest.approx(84.0, rel=1e-12)
    # the positive rule fills both anticlockwise loops, and a clockwise loop alone is empty
    assert csg.positive([outer, inner]).area() == pytest.approx(100.0, rel=1e-12)
    assert csg.positive([outer[::-1]]).area() == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("segments", [8, 16, 64])
def test_offset_round_grows_by_delta_with_rounded_corners(segments):
    """A 4 x 3 rectangle grown by 0.7: its sides move out by exactly 0.7, and the four
    corners together make one circle of radius 0.7 within its chords (inscribed: the
    area lies between the polygon's and the circle's)."""
    grown = csg.offset_round(csg.CrossSection.square([4.0, 3.0]), 0.7, segments)
    lo, hi = np.vstack(grown.to_polygons()).min(axis=0), np.vstack(grown.to_polygons()).max(axis=0)
    assert lo == pytest.approx([-0.7, -0.7], abs=1e-6) and hi == pytest.approx([4.7, 3.7], abs=1e-6)
    sides = 4.0 * 3.0 + 2 * 0.7 * (4.0 + 3.0)
    circle = math.pi * 0.7**2
    chords = 0.5 * segments * math.sin(2 * math.pi / segments) * 0.7**2  # the inscribed polygon
    assert sides + chords * (1 - 1e-6) <= grown.area() <= sides + circle * (1 + 1e-9)
    shrunk = csg.offset_round(csg.CrossSection.square([4.0, 3.0]), -0.7, segments)
    assert shrunk.area() == pytest.approx((4.0 - 1.4) * (3.0 - 1.4), rel=1e-9)  # a convex outline shrinks square


def test_union_of_overlapping_cubes_is_their_volume():
    a = csg.Manifold.cube([2.0, 2.0, 2.0])
    u = csg.union([a, a.translate([1.0, 0.0, 0.0]), a.translate([3.0, 0.0, 0.0])])
    assert u.volume() == pytest.approx(2.0 * 2.0 * 5.0, rel=1e-12)
    squares = csg.union_2d([csg.CrossSection.square([1.0, 1.0]).translate((x, 0.0)) for x in (0.0, 0.5, 3.0)])
    assert squares.area() == pytest.approx(2.5, rel=1e-12)


def test_version_names_a_release():
    assert csg.version().split(".")[0] in ("3", "4")


def test_without_slivers_drops_only_loops_under_the_sliver_area():
    """A 10 mm square with a 2 mm square hole and a hole of 1e-5 mm2 (the kind a union of
    nearly tangent outlines leaves): the sliver goes, the real hole stays; a section
    without slivers comes back as it was."""
    outer = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    hole = np.array([[2.0, 2.0], [2.0, 4.0], [4.0, 4.0], [4.0, 2.0]])
    sliver = np.array([[6.0, 6.0], [6.0, 6.001], [6.02, 6.0]])  # area 1e-5 mm2, clockwise
    plain = csg.positive([outer, hole])
    assert csg.without_slivers(plain) is plain
    with_sliver = csg.positive([outer, hole, sliver])
    assert len(with_sliver.to_polygons()) == 3
    cleaned = csg.without_slivers(with_sliver)
    assert len(cleaned.to_polygons()) == 2
    assert cleaned.area() == pytest.approx(100.0 - 4.0, abs=1e-12)
