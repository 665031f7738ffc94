"""The running clearance on the exact geometry: every roller against every plate.

Each roller is its exact solid of revolution and each plate its designed
outline (the brackets) or true circles (the hub plates), measured by
`omniwheel.rollers.clearance`; nothing here depends on how finely the meshes
are cut.  The wheel repeats itself, so a roller and a plate at the same
relative pose as an earlier pair are not measured again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bracket.parts import StructureDesign, structure_prisms
from ..rollers.clearance import Meridian, Prism, plate_clearance
from ..rollers.solids import RollerSolids
from ..wheel.layout import Layout

REACH_MM = 5.0  # pairs whose bounding spheres are farther apart than this are reported by that bound
LOOP_REACH_MM = 40.0  # a plate's loops farther than this from a roller do not tell its pairs apart


@dataclass(frozen=True)
class ExactPair:
    roller: str  # body names, as in the assembly: "roller_03"
    part: str  # "bracket_03", "hub_plate_a"
    distance_mm: float
    point: tuple[float, float, float] | None  # nearest point on the plate, wheel frame (None: bound only)
    method: str  # "exact" or "bound"


@dataclass(frozen=True)
class ExactClearance:
    pairs: tuple[ExactPair, ...]

    def least(self) -> ExactPair:
        return min(self.pairs, key=lambda p: p.distance_mm)

    def pair(self, roller: str, part: str) -> ExactPair:
        return next(p for p in self.pairs if p.roller == roller and p.part == part)

    def to_dict(self) -> dict:
        return {"method": "exact solids of revolution against the designed plate outlines",
                "pairs": [p.__dict__ for p in self.pairs]}


def exact_clearance(layout: Layout, rollers: dict[str, RollerSolids], structure: StructureDesign) -> ExactClearance:
    prisms = structure_prisms(layout, structure)
    meridians = {kind: Meridian.of(rs.design) for kind, rs in rollers.items()}
    spheres = {name: _sphere(p) for name, p in prisms.items()}
    seen: dict[tuple, tuple[float, np.ndarray]] = {}
    pairs = []
    for r in layout.rollers:
        pose = r.pose()
        centre = np.array(r.centre_mm)
        radius = float(np.hypot(r.length_mm / 2, r.running_diameter_mm / 2))
        for name, prism in prisms.items():
            pc, pr = spheres[name]
            gap = float(np.linalg.norm(centre - pc)) - radius - pr
            body = f"roller_{r.index:02d}"
            if gap > REACH_MM:
                pairs.append(ExactPair(body, name, gap, None, "bound"))
                continue
            # loops far from this roller (a hub plate's bore) are left out of the key;
            # an answer found for a pair alike in every near loop holds if it is nearer
            # than the far loops can be
            near_loops, far_bound = _near_loops(prism, centre, radius)
            key = (r.kind, prism.z, _relative(np.linalg.inv(pose) @ prism.pose, near_loops))
            if key not in seen or seen[key][0] > far_bound:
                found = plate_clearance(meridians[r.kind], pose, prism)
                seen[key] = (found.distance_mm, np.linalg.inv(pose) @ np.append(found.point, 1.0))
            d, local = seen[key]
            point = (pose @ local)[:3]
            pairs.append(ExactPair(body, name, d, tuple(float(c) for c in point), "exact"))
    return ExactClearance(tuple(sorted(pairs, key=lambda p: p.distance_mm)))


def _near_loops(prism: Prism, centre: np.ndarray, radius: float) -> tuple[Prism, float]:
    """The plate with only its loops within LOOP_REACH_MM of a roller's bounding
    sphere, and a lower bound on the distance from the roller to every loop left out."""
    def gap(xy: np.ndarray) -> float:  # sphere to the loop's box (in the plate's plane, over its heights)
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        flip = 1.0 if prism.pose[2, 2] > 0 else -1.0
        local = np.linalg.inv(prism.pose) @ np.append(centre, 1.0)
        c2, cz = local[:2], local[2] * flip
        d2 = np.maximum(np.maximum(lo - c2, c2 - hi), 0.0)
        dz = max(prism.z[0] - cz, cz - prism.z[1], 0.0)
        return float(np.hypot(np.linalg.norm(d2), dz)) - radius

    polys, circles, far = [], [], np.inf
    for loop, p in zip(prism.loops, prism.polygons):
        g = gap(p)
        if g <= LOOP_REACH_MM:
            polys.append(loop)
        else:
            far = min(far, g)
    for cx, cy, rr in prism.circles:
        g = gap(np.array([[cx - rr, cy - rr], [cx + rr, cy + rr]]))
        if g <= LOOP_REACH_MM:
            circles.append((cx, cy, rr))
        else:
            far = min(far, g)
    return Prism(tuple(polys), tuple(circles), prism.pose, prism.z), far


def _relative(to_roller: np.ndarray, prism: Prism) -> bytes:
    """The plate as the roller sees it, rounded to a nanometre: equal for every
    pair that the wheel's symmetry makes alike (a hub plate's bolt holes are a
    set, so their order does not matter)."""
    def place(xy: np.ndarray) -> np.ndarray:
        return np.column_stack([xy, np.zeros(len(xy)), np.ones(len(xy))]) @ to_roller.T

    parts = [np.round(np.column_stack([place(p[:, :2])[:, :3], p[:, 2]]), 6) + 0.0 for p in prism.loops]
    if prism.circles:
        c = np.array(prism.circles)
        centres = np.round(place(c[:, :2])[:, :3], 6) + 0.0
        rows = np.column_stack([centres, np.round(c[:, 2], 6)])
        parts.append(rows[np.lexsort(rows.T[::-1])])
    parts.append(np.round(to_roller[:3, 2], 9) + 0.0)
    return b"".join(p.tobytes() for p in parts)


def _sphere(prism: Prism) -> tuple[np.ndarray, float]:
    """A sphere holding the plate, wheel frame."""
    pts = [p for p in prism.polygons]
    pts += [np.array([[cx - r, cy - r], [cx + r, cy + r]]) for cx, cy, r in prism.circles]
    xy = np.vstack(pts)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    mid = (lo + hi) / 2
    z = (prism.z[0] + prism.z[1]) / 2
    flip = 1.0 if prism.pose[2, 2] > 0 else -1.0
    centre = (prism.pose @ np.array([mid[0], mid[1], z * flip, 1.0]))[:3]
    radius = float(np.hypot(np.linalg.norm(hi - lo) / 2, (prism.z[1] - prism.z[0]) / 2))
    return centre, radius
