"""Interference over all pairs of bodies, measured on the meshes with python-fcl.

Rollers are solids of revolution about their own axes, so a roller occupies the
same space however it spins: one static check of the assembly covers every
roller angle.  Rules per pair:

- a spinning roller and a fixed part: at least `bracket.clearance` apart;
- two rollers, or two fixed parts that are not joined: not touching (> 0);
- parts joined by design (an axle in its bore and its two seats, a bracket
  between the hub plates): their meshes may share surfaces but not volume --
  the overlap (manifold boolean) must stay under 0.1 % of the smaller part.

Pairs whose bounding boxes are farther apart than `FAR_MM` are not measured
with fcl: the box distance is a lower bound and is reported as such.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import fcl
import manifold3d as m3
import numpy as np
import trimesh

from ..errors import DesignError
from ..wheel.assembly import Body

FAR_MM = 5.0
FIT_OVERLAP = 1e-3  # of the smaller part's volume


@dataclass(frozen=True)
class PairResult:
    a: str
    b: str
    rule: str  # "clearance", "apart", "fit"
    distance_mm: float  # least distance found (0 when touching or overlapping)
    limit_mm: float  # what the rule asks of the distance (fits: 0)
    overlap_mm3: float  # fits and touching pairs: volume shared
    point_a: tuple[float, float, float] | None  # nearest points, wheel frame, mm
    point_b: tuple[float, float, float] | None
    method: str  # "fcl", "aabb" (lower bound), "boolean"
    passed: bool

    def describe(self) -> str:
        if self.rule == "fit":
            return f"{self.a} / {self.b}: fit, overlap {self.overlap_mm3:.3f} mm3"
        where = "" if self.point_a is None else " at ({:.2f}, {:.2f}, {:.2f})".format(*self.point_a)
        needs = f"needs >= {self.limit_mm:g} mm" if self.limit_mm > 0 else "must not touch"
        if self.overlap_mm3 > 0:
            return f"{self.a} / {self.b}: overlap {self.overlap_mm3:.1f} mm3 near{where[3:]} ({needs})"
        bound = ">= " if self.method == "aabb" else ""
        return f"{self.a} / {self.b}: {bound}{self.distance_mm:.3f} mm{where} ({needs})"


@dataclass(frozen=True)
class InterferenceReport:
    pairs: tuple[PairResult, ...]

    @property
    def failures(self) -> tuple[PairResult, ...]:
        return tuple(p for p in self.pairs if not p.passed)

    @property
    def passed(self) -> bool:
        return not self.failures

    def least(self, rule: str, kinds: tuple[str, str] | None = None) -> PairResult | None:
        """The measured pair under a rule with the least distance."""
        cands = [p for p in self.pairs if p.rule == rule]
        if kinds is not None:
            cands = [p for p in cands if {p.a.split("_")[0], p.b.split("_")[0]} == set(kinds)]
        return min(cands, key=lambda p: p.distance_mm, default=None)

    def raise_if_failed(self) -> None:
        if self.failures:
            worst = self.failures[0]
            more = f" (and {len(self.failures) - 1} more pairs)" if len(self.failures) > 1 else ""
            raise DesignError("interference", worst.describe() + more)

    def to_dict(self) -> dict:
        return {"passed": self.passed, "pairs": [p.__dict__ for p in self.pairs]}


def _bvh(mesh: trimesh.Trimesh) -> fcl.BVHModel:
    model = fcl.BVHModel()
    model.beginModel(len(mesh.vertices), len(mesh.faces))
    model.addSubModel(np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int32))
    model.endModel()
    return model


def _manifold(mesh: trimesh.Trimesh, pose: np.ndarray) -> m3.Manifold:
    solid = m3.Manifold(m3.Mesh(vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
                                tri_verts=np.asarray(mesh.faces, dtype=np.uint32)))
    return solid.transform(pose[:3, :])


def _aabb(mesh: trimesh.Trimesh, pose: np.ndarray) -> np.ndarray:
    v = mesh.vertices @ pose[:3, :3].T + pose[:3, 3]
    return np.array([v.min(axis=0), v.max(axis=0)])


def check_interference(bodies: tuple[Body, ...], clearance: float) -> InterferenceReport:
    """Measure every pair of bodies; `clearance` is what a roller must keep from a fixed part."""
    models: dict[int, fcl.BVHModel] = {}
    objects, boxes = {}, {}
    for b in bodies:
        key = id(b.mesh)
        if key not in models:
            models[key] = _bvh(b.mesh)
        objects[b.name] = fcl.CollisionObject(models[key], fcl.Transform(b.pose[:3, :3], b.pose[:3, 3]))
        boxes[b.name] = _aabb(b.mesh, b.pose)

    results = []
    for a, b in itertools.combinations(bodies, 2):
        if b.name in a.fits or a.name in b.fits:
            results.append(_fit(a, b))
            continue
        rule, limit = ("clearance", clearance) if a.moving != b.moving else ("apart", 0.0)
        gap = np.maximum(0.0, np.maximum(boxes[a.name][0] - boxes[b.name][1], boxes[b.name][0] - boxes[a.name][1]))
        box_distance = float(np.linalg.norm(gap))
        if box_distance > max(FAR_MM, limit + 1.0):
            results.append(PairResult(a.name, b.name, rule, box_distance, limit, 0.0, None, None, "aabb", True))
            continue
        request = fcl.DistanceRequest(enable_nearest_points=True, enable_signed_distance=True)
        res = fcl.DistanceResult()
        d = fcl.distance(objects[a.name], objects[b.name], request, res)
        overlap = 0.0
        if d <= 0:
            overlap = (_manifold(a.mesh, a.pose) ^ _manifold(b.mesh, b.pose)).volume()
            d = 0.0
        passed = bool(d > 0 and d >= limit - 1e-9)
        results.append(PairResult(a.name, b.name, rule, float(d), limit, overlap,
                                  tuple(float(x) for x in res.nearest_points[0]),
                                  tuple(float(x) for x in res.nearest_points[1]), "fcl", passed))
    return InterferenceReport(tuple(sorted(results, key=lambda p: (p.passed, p.distance_mm))))


def _fit(a: Body, b: Body) -> PairResult:
    overlap = (_manifold(a.mesh, a.pose) ^ _manifold(b.mesh, b.pose)).volume()
    allowed = FIT_OVERLAP * min(a.mesh.volume, b.mesh.volume)
    return PairResult(a.name, b.name, "fit", 0.0, 0.0, float(overlap), None, None, "boolean", bool(overlap <= allowed))
