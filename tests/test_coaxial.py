"""Solids of revolution on one axis measured in their meridian plane, against closed
forms and against fcl on the meshes they are revolved into."""

import math
from types import SimpleNamespace

import fcl
import numpy as np
import pytest

from omniwheel.checks import coaxial
from omniwheel.checks.interference import Measurer, check_interference


def _body(profile, probe_profile=None):
    return SimpleNamespace(profile=tuple(profile), probe_profile=probe_profile)


def _pose(z=0.0, flip=False, turn=0.0, x=0.0):
    c, s = math.cos(turn), math.sin(turn)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    if flip:
        R = R @ np.diag([1.0, -1.0, -1.0])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, (x, 0.0, z)
    return T


def _tube(x0, x1, ri, ro):
    return [(x0, ri), (x0, ro), (x1, ro), (x1, ri)]


def test_nested_and_stacked_tubes_are_their_closed_forms():
    bore = _body(_tube(-10, 10, 2.6, 8))  # a bore of radius 2.6
    pin = _body(_tube(0, 30, 0, 2.5))  # a pin of radius 2.5
    # the pin in the bore, however it is turned about the axis or flipped end for end
    for rel in (_pose(-5), _pose(-5, turn=1.3), _pose(25, flip=True)):
        d, pa, pb = coaxial.distance(bore, pin, rel)
        assert d == pytest.approx(0.1, abs=1e-12)
        assert pa[0] == pytest.approx(2.6) and pb[0] == pytest.approx(2.5)
    # a tube beside another along the axis: the gap between their faces
    assert coaxial.distance(bore, _body(_tube(0, 5, 3, 6)), _pose(12.5))[0] == pytest.approx(2.5, abs=1e-12)
    # a tube past the other's end and outside it: the corner to corner diagonal
    assert coaxial.distance(bore, _body(_tube(0, 5, 9, 10)), _pose(13))[0] == pytest.approx(math.hypot(3, 1))
    # overlapping, or one inside the other's wall: 0
    assert coaxial.distance(bore, _body(_tube(0, 2, 3, 4)), _pose(-1))[0] == 0.0
    assert coaxial.distance(bore, _body(_tube(0, 30, 0, 2.7)), _pose(-5))[0] == 0.0
    # off the axis, or tilted: not answered here
    assert coaxial.distance(bore, pin, _pose(-5, x=0.01)) is None
    tilted = _pose(-5)
    tilted[:3, :3] = np.array([[1, 0, 0], [0, math.cos(0.01), -math.sin(0.01)], [0, math.sin(0.01), math.cos(0.01)]])
    assert coaxial.distance(bore, pin, tilted) is None


def test_a_probe_touches_what_shares_volume_and_not_what_shares_a_face():
    seat = _body(_tube(-5, 5, 2.5, 8))
    exact = _body(_tube(0, 10, 0, 2.5))  # a shaft on size: it shares the seat's surface
    large = _body(_tube(0, 10, 0, 2.502))  # 2 um too large: it shares volume
    within = _body(_tube(0, 10, 0, 2.5005))  # 0.5 um: within the probe's micrometre
    # the seat at `rel` in the shaft's frame, its middle over the shaft's
    assert coaxial.probe_touches(exact, seat, _pose(5)) is False
    assert coaxial.probe_touches(large, seat, _pose(5)) is True
    assert coaxial.probe_touches(large, seat, _pose(5, flip=True, turn=0.4)) is True
    assert coaxial.probe_touches(within, seat, _pose(5)) is False
    assert coaxial.probe_touches(large, seat, _pose(20)) is False  # moved clear along the axis
    # the shrunk half-section lies FIT_PROBE_MM inside the section all round
    (loop,) = coaxial.shrunk(exact.profile)
    pts = np.array(loop)
    assert pts[:, 1].max() == pytest.approx(2.5 - 1e-3, abs=1e-9)
    assert pts[:, 0].min() == pytest.approx(1e-3, abs=1e-9) and pts[:, 0].max() == pytest.approx(10 - 1e-3, abs=1e-9)


def test_every_pair_on_one_axis_of_the_default_wheel_agrees_with_fcl_on_its_meshes(default_build):
    """The meridian answer for each coaxial pair against fcl's on the two meshes (their
    vertices on the half-sections, their facets within the chordal tolerance inside), and
    each fitted probe against fcl's collision of the probe meshes: the same verdict."""
    bodies = default_build.assembly.bodies
    tol = default_build.spec.mesh.tolerance
    by_name = {b.name: b for b in bodies}
    m = Measurer()
    checked = touched = 0
    for a in bodies:
        for b in bodies:
            if a.name >= b.name:
                continue
            rel = np.linalg.inv(a.pose) @ b.pose
            if coaxial.on_one_axis(a, b, rel) is None:
                continue
            d, _, _ = coaxial.distance(a, b, rel)
            mesh, _ = m._fcl_distance(a, b, rel, fcl.DistanceRequest())
            if d > 0.05:  # far apart: fcl's answer on meshes within the tolerance of the exact solids
                continue
            assert mesh == pytest.approx(d, abs=2 * tol), (a.name, b.name)
            checked += 1
            for p, o in ((a, b), (b, a)):
                if p.probe is not None and o.name in p.fits:
                    r = np.linalg.inv(p.pose) @ o.pose
                    res = fcl.CollisionResult()
                    fcl.collide(fcl.CollisionObject(m.bvh(p.probe), fcl.Transform()),
                                fcl.CollisionObject(m.bvh(o.mesh), fcl.Transform(r[:3, :3], r[:3, 3])),
                                fcl.CollisionRequest(), res)
                    assert coaxial.probe_touches(p, o, r) == bool(res.is_collision), (p.name, o.name)
                    touched += 1
    assert checked > 50 and touched > 20
    assert "roller_00" in by_name and by_name["roller_00"].profile is not None


def test_the_interference_check_keeps_every_verdict_with_the_meridian_answers(default_build, monkeypatch):
    bodies = default_build.assembly.bodies
    clearance = default_build.spec.bracket.clearance
    new = check_interference(bodies, clearance, Measurer())
    monkeypatch.setattr(coaxial, "distance", lambda *a: None)
    monkeypatch.setattr(coaxial, "probe_touches", lambda *a: None)
    monkeypatch.setattr(coaxial, "on_one_axis", lambda *a: None)
    monkeypatch.setenv("OMNIWHEEL_NO_CACHE", "1")  # made again, not taken from the first's
    old = check_interference(bodies, clearance, Measurer())
    pairs = {(p.a, p.b): p for p in old.pairs}
    assert len(pairs) == len(new.pairs)
    meridian = [p for p in new.pairs if p.method == "meridian"]
    assert len(meridian) > 50
    for p in new.pairs:
        o = pairs[(p.a, p.b)]
        assert p.passed == o.passed and p.rule == o.rule
        assert p.distance_mm == pytest.approx(o.distance_mm, abs=2 * default_build.spec.mesh.tolerance)
