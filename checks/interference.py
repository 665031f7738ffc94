"""Interference over all pairs of bodies, measured on the meshes with python-fcl.

Rollers are solids of revolution about their own axes, so a roller occupies the
same space however it spins: one static check of the assembly covers every
roller angle.  Rules per pair:

- a spinning roller and a fixed part: at least `bracket.clearance` apart;
- two rollers, or two fixed parts that are not joined: not touching (> 0);
- parts joined by design (an axle in its bore and its two seats, a bracket
  between the hub plates) may share surfaces but not volume: an axle shrunk
  by 1 um all round must touch neither its roller nor its brackets (fcl);
  parts whose boxes meet only in a face share no volume; any other joint's
  overlap (manifold boolean) must stay under 0.1 % of the smaller part.

Pairs whose bounding boxes are farther apart than `FAR_MM` are not measured
with fcl: the box distance is a lower bound and is reported as such.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import fcl
import numpy as np
import trimesh

from omniwheel.assembly.wheel import Body
from omniwheel.checks import coaxial
from omniwheel.core import csg
from omniwheel.core.errors import DesignError
from omniwheel.core.memo import remember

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
    method: str  # "fcl", "meridian" (two solids of revolution on one axis, `omniwheel.checks.coaxial`),
    # "aabb" (lower bound), "boolean", "probe"
    passed: bool

    def describe(self) -> str:
        if self.rule == "fit":
            if self.method == "probe":
                return f"{self.a} / {self.b}: fit, {'overlaps deeper than 1 um' if not self.passed else 'no overlap'}"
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


class Measurer:
    """Measures pairs of meshes at a relative pose, each distinct question once.

    The wheel repeats itself every two roller pitches, so most pairs are the
    same two meshes at the same relative pose as another pair: their answer is
    the same, and is looked up rather than measured again (the nearest points
    are kept in the first body's frame and placed for each pair).  BVHs and
    manifolds are built once per mesh.  One Measurer may serve several checks
    (the rollers alone, then the whole assembly).
    """

    def __init__(self) -> None:
        self._bvh: dict[int, tuple[trimesh.Trimesh, fcl.BVHModel]] = {}
        self._solid: dict[int, tuple[trimesh.Trimesh, csg.Manifold]] = {}
        self._answers: dict[tuple, tuple] = {}

    def copy(self) -> Measurer:
        """A measurer that knows the answers this one knows now, and shares its BVHs and solids."""
        other = Measurer()
        other._bvh, other._solid, other._answers = self._bvh, self._solid, dict(self._answers)
        return other

    def _key(self, kind: str, a: Body, b: Body, rel: np.ndarray) -> tuple:
        return (kind, id(a.mesh), id(b.mesh), (np.round(rel[:3], 7) + 0.0).tobytes())

    # the meshes are held beside what was made of them: a key is a mesh's id, which a mesh
    # made later could take once the first was freed (a swept body is a temporary)
    def bvh(self, mesh: trimesh.Trimesh) -> fcl.BVHModel:
        if id(mesh) not in self._bvh:
            model = fcl.BVHModel()
            model.beginModel(len(mesh.vertices), len(mesh.faces))
            model.addSubModel(np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int32))
            model.endModel()
            self._bvh[id(mesh)] = (mesh, model)
        return self._bvh[id(mesh)][1]

    def solid(self, mesh: trimesh.Trimesh) -> csg.Manifold:
        if id(mesh) not in self._solid:
            self._solid[id(mesh)] = (mesh, csg.from_trimesh(mesh))
        return self._solid[id(mesh)][1]

    def overlap(self, a: Body, b: Body) -> float:
        """Volume the two bodies share (manifold boolean)."""
        rel = np.linalg.inv(a.pose) @ b.pose
        key = self._key("overlap", a, b, rel)
        if key not in self._answers:
            self._answers[key] = ((self.solid(a.mesh) ^ self.solid(b.mesh).transform(rel[:3, :])).volume(),)
        return self._answers[key][0]

    def touches(self, probe: trimesh.Trimesh, a: Body, b: Body) -> bool:
        """Whether `probe` (a's shrunk stand-in, at a's pose) collides with b."""
        rel = np.linalg.inv(a.pose) @ b.pose
        key = ("touch", id(probe), id(b.mesh), (np.round(rel[:3], 7) + 0.0).tobytes())
        if key not in self._answers:
            exact = coaxial.probe_touches(a, b, rel)  # solids of revolution on one axis: their half-sections
            if exact is not None:
                self._answers[key] = (exact,)
                return exact
            res = fcl.CollisionResult()
            fcl.collide(fcl.CollisionObject(self.bvh(probe), fcl.Transform()),
                        fcl.CollisionObject(self.bvh(b.mesh), fcl.Transform(rel[:3, :3], rel[:3, 3])),
                        fcl.CollisionRequest(), res)
            self._answers[key] = (bool(res.is_collision),)
        return self._answers[key][0]

    def _fcl_distance(self, a: Body, b: Body, rel: np.ndarray, request) -> tuple[float, fcl.DistanceResult]:
        """fcl's distance between the two meshes, b at `rel` in a's frame (0 when they touch)."""
        res = fcl.DistanceResult()
        d = fcl.distance(fcl.CollisionObject(self.bvh(a.mesh), fcl.Transform()),
                         fcl.CollisionObject(self.bvh(b.mesh), fcl.Transform(rel[:3, :3], rel[:3, 3])), request, res)
        return max(float(d), 0.0), res

    def gap(self, a: Body, b: Body) -> float:
        """Least distance (0 when touching or overlapping), without the nearest points: what
        a sweep's stops need, each a fifth quicker in fcl (the same number as `distance`'s)."""
        rel = np.linalg.inv(a.pose) @ b.pose
        key = self._key("distance", a, b, rel)
        if key in self._answers:
            return self._answers[key][0]
        gkey = self._key("gap", a, b, rel)
        if gkey not in self._answers:
            exact = coaxial.distance(a, b, rel)
            d = exact[0] if exact is not None else self._fcl_distance(a, b, rel, fcl.DistanceRequest())[0]
            self._answers[gkey] = (d,)
        return self._answers[gkey][0]

    def _measured(self, a: Body, b: Body, rel: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        exact = coaxial.distance(a, b, rel)  # solids of revolution on one axis: their half-sections
        if exact is not None:
            return exact
        d, res = self._fcl_distance(a, b, rel, fcl.DistanceRequest(enable_nearest_points=True,
                                                                   enable_signed_distance=True))
        return d, np.array(res.nearest_points[0]), np.array(res.nearest_points[1])

    def distance(self, a: Body, b: Body) -> tuple[float, np.ndarray, np.ndarray]:
        """Least distance (0 when touching or overlapping) and nearest points, wheel frame."""
        rel = np.linalg.inv(a.pose) @ b.pose
        key = self._key("distance", a, b, rel)
        if key not in self._answers:
            self._answers[key] = self._measured(a, b, rel)
        d, pa, pb = self._answers[key]
        R, t = a.pose[:3, :3], a.pose[:3, 3]
        return d, R @ pa + t, R @ pb + t


    def measure_beside(self, pairs: list[tuple[Body, Body]]) -> Callable[[bool], None]:
        """Start learning the distances of these pairs on the other core, and return what
        finishes it: this process takes its share of what is left once the caller has done its
        own work between, then gathers the other's answers (finish(True) stops the other core
        instead, for a caller whose work failed).  The questions go in small tasks,
        those of the largest meshes first (each BVH then mostly built in one process), to
        whichever process is free.  The same answers as asking them all here."""
        from omniwheel.core.parallel import Tasks, beside, can_fork

        todo: dict[tuple, tuple[Body, Body, np.ndarray]] = {}
        for a, b in pairs:
            rel = np.linalg.inv(a.pose) @ b.pose
            key = self._key("distance", a, b, rel)
            if key not in self._answers:
                todo.setdefault(key, (a, b, rel))
        if len(todo) < 2 * TASK_QUERIES or not can_fork():
            def here(cancel: bool = False) -> None:  # too few to share, or nothing to share them with
                if not cancel:
                    self._answers.update((k, self._measured(*q)) for k, q in todo.items())

            return here
        faces = {id(m): len(m.faces) for a, b, _ in todo.values() for m in (a.mesh, b.mesh)}
        keys = sorted(todo, key=lambda k: (-max(faces[id(todo[k][0].mesh)], faces[id(todo[k][1].mesh)]),
                                           -min(faces[id(todo[k][0].mesh)], faces[id(todo[k][1].mesh)])))
        tasks = [keys[n:n + TASK_QUERIES] for n in range(0, len(keys), TASK_QUERIES)]
        queue = Tasks(len(tasks))

        def drain() -> dict[int, list]:
            done = {}
            while (n := queue.take()) is not None:
                done[n] = [self._measured(*todo[k]) for k in tasks[n]]
            return done

        other = beside(drain)

        def finish(cancel: bool = False) -> None:
            if cancel:
                other.kill()
                queue.close()
                return
            try:
                found = drain()
                found.update(other.result())
            except BaseException:
                other.kill()
                raise
            finally:
                queue.close()
            for n, chunk in enumerate(tasks):
                answers = found.get(n) or [self._measured(*todo[k]) for k in chunk]  # a failed worker's task
                self._answers.update(zip(chunk, answers))

        return finish


TASK_QUERIES = 4  # distances a task holds: small enough for both processes to finish together


def _aabb(mesh: trimesh.Trimesh, pose: np.ndarray) -> np.ndarray:
    v = mesh.vertices @ pose[:3, :3].T + pose[:3, 3]
    return np.array([v.min(axis=0), v.max(axis=0)])


def check_interference(bodies: tuple[Body, ...], clearance: float,
                       measurer: Measurer | None = None, slack: float = 0.0) -> InterferenceReport:
    """Measure every pair of bodies; `clearance` is what a roller must keep from a fixed part,
    on the meshes within `slack` (their tolerance: the exact clearance is the verdict).  Kept by
    the bodies' content (`omniwheel.core.memo`); the measurer only lends and learns distances."""
    return remember("interference", (tuple(bodies), float(clearance), float(slack)),
                    lambda: _check_interference(bodies, clearance, measurer, slack))


def _check_interference(bodies: tuple[Body, ...], clearance: float, measurer: Measurer | None,
                        slack: float) -> InterferenceReport:
    m = measurer or Measurer()
    box = np.array([_aabb(b.mesh, b.pose) for b in bodies]).reshape(-1, 2, 3)
    i, j = np.triu_indices(len(bodies), 1)  # every pair, in the order of itertools.combinations
    lo, hi = np.maximum(box[i, 0], box[j, 0]), np.minimum(box[i, 1], box[j, 1])
    box_distance = np.linalg.norm(np.maximum(0.0, lo - hi), axis=1)
    moving = np.array([b.moving for b in bodies], dtype=bool)
    limit = np.where(moving[i] != moving[j], clearance, 0.0)
    index = {b.name: k for k, b in enumerate(bodies)}
    joined = np.zeros((len(bodies), len(bodies)), dtype=bool)  # joined by design, either way round
    for k, body in enumerate(bodies):
        for name in body.fits:
            if name in index:
                joined[k, index[name]] = joined[index[name], k] = True
    fits = joined[i, j]
    near = ~fits & (box_distance <= np.maximum(FAR_MM, limit + 1.0))
    # the fits' booleans here while the other core starts on the distances
    finish = m.measure_beside([(bodies[x], bodies[y]) for x, y in zip(i[near], j[near])])
    results: list[PairResult | None] = [None] * len(i)
    try:
        for k in np.flatnonzero(fits | ~near).tolist():
            a, b = bodies[i[k]], bodies[j[k]]
            if fits[k]:
                results[k] = _fit(m, a, b, hi[k] - lo[k])
            else:
                rule = "clearance" if a.moving != b.moving else "apart"
                results[k] = PairResult(a.name, b.name, rule, float(box_distance[k]), float(limit[k]), 0.0, None,
                                        None, "aabb", True)
    except BaseException:
        finish(True)
        raise
    finish(False)
    for k in np.flatnonzero(near).tolist():
        a, b = bodies[i[k]], bodies[j[k]]
        rule = "clearance" if a.moving != b.moving else "apart"
        d, pa, pb = m.distance(a, b)
        overlap = m.overlap(a, b) if d <= 0 else 0.0
        results[k] = PairResult(a.name, b.name, rule, d, float(limit[k]), float(overlap),
                                tuple(float(v) for v in pa), tuple(float(v) for v in pb),
                                "meridian" if coaxial.on_one_axis(a, b, np.linalg.inv(a.pose) @ b.pose) else "fcl",
                                bool(d > 0 and d >= limit[k] - slack - 1e-9))
    done = [r for r in results if r is not None]
    return InterferenceReport(tuple(sorted(done, key=lambda p: (p.passed, p.distance_mm))))


def _fit(m: Measurer, a: Body, b: Body, box_overlap: np.ndarray) -> PairResult:
    """Parts joined by design share surfaces but no volume."""
    if not np.all(box_overlap > 1e-9):  # boxes meeting in a face (plates) or apart share no volume
        return PairResult(a.name, b.name, "fit", 0.0, 0.0, 0.0, None, None, "aabb", True)
    for probe_body, other in ((a, b), (b, a)):
        if probe_body.probe is not None:  # an axle: shrunk by a micrometre it must touch nothing
            touching = m.touches(probe_body.probe, probe_body, other)
            return PairResult(a.name, b.name, "fit", 0.0, 0.0, 0.0, None, None, "probe", not touching)
    overlap = m.overlap(a, b)
    allowed = FIT_OVERLAP * min(a.mesh.volume, b.mesh.volume)
    return PairResult(a.name, b.name, "fit", 0.0, 0.0, float(overlap), None, None, "boolean",
                      bool(overlap <= allowed))
