"""Contact trace of a rigid wheel on a flat floor, from the exact geometry.

The floor direction in the wheel frame is psi; the wheel centre's height is
the support function of the covered rollers in that direction, h(psi).  Each
roller is a solid of revolution whose axis lies in the wheel plane, so its
support in an in-plane direction making angle alpha with its radial direction
is reached in the wheel plane, on its profile:

- on the barrel (|alpha| <= beta, beta the angle where the fillet begins):
  h = R, the running circle, touching at x = R sin(alpha);
- beyond it, on the fillet of radius f centred at (xc, rc) in the roller's
  half-plane: h = xc |sin a| + (rc + d) cos a + f (f = 0: the sharp edge).

h(psi) is the largest roller support; between two rollers it dips to where
the two cross, which is found exactly (bisection), not on the grid.  The
contact stays in its roller's row plane: a single-plane wheel has no lateral
motion, a double row's contact steps between its rows' planes.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from omniwheel.wheel.layout import Layout


class Angles:
    """Floor directions from each roller's radial direction (alpha), with the sines and
    cosines the support functions take of them made once: two models of one ring (the
    filleted and the sharp reference) read the same ones."""

    def __init__(self, alpha: np.ndarray) -> None:
        self.alpha = np.asarray(alpha)

    @functools.cached_property
    def sin(self) -> np.ndarray:
        return np.sin(self.alpha)

    @functools.cached_property
    def abs_sin(self) -> np.ndarray:
        return np.abs(self.sin)

    @functools.cached_property
    def cos(self) -> np.ndarray:
        return np.cos(self.alpha)

    @functools.cached_property
    def abs(self) -> np.ndarray:
        return np.abs(self.alpha)


@dataclass(frozen=True)
class SupportModel:
    """Per-roller arrays of what the support function needs (mm, rad)."""

    R: float
    theta: np.ndarray  # roller centre angles
    d: np.ndarray  # axis distances
    half: np.ndarray  # half lengths
    f: float  # fillet radius
    xc: np.ndarray  # fillet centre, axial
    rc: np.ndarray  # fillet centre, radial from the axis
    beta: np.ndarray  # |alpha| up to which the barrel carries the contact
    z: np.ndarray  # the rollers' row planes, where their contacts lie

    # the pairs of (on its barrel?, on its barrel?) two neighbours may cross on, in the
    # order the tolerance Monte Carlo tries them (`omniwheel.checks.tolerance`)
    pairings: ClassVar[tuple[tuple[bool, bool], ...]] = ((False, False), (True, False), (False, True), (True, True))

    @classmethod
    def from_layout(cls, layout: Layout, fillet: float | None = None) -> SupportModel:
        """The covered running surfaces; `fillet` overrides the spec's (0: sharp reference)."""
        return layout.wheel_type.support_model(layout, fillet)

    @classmethod
    def in_plane(cls, layout: Layout, fillet: float | None = None) -> SupportModel:
        """Rollers in the wheel's planes: each a barrel whose support is closed form."""
        R = layout.running_radius_mm
        f = layout.spec.rollers.edge_fillet if fillet is None else fillet
        theta = np.array([r.angle_rad for r in layout.rollers])
        d = np.array([r.axis_distance_mm for r in layout.rollers])
        half = np.array([r.length_mm / 2 for r in layout.rollers])
        xc = half - f
        rc = np.sqrt((R - f) ** 2 - xc**2) - d
        beta = np.arcsin(xc / (R - f))
        z = np.array([r.centre_mm[2] for r in layout.rollers])
        return cls(R=R, theta=theta, d=d, half=half, f=f, xc=xc, rc=rc, beta=beta, z=z)

    def alpha(self, psi: np.ndarray) -> np.ndarray:
        """(n_psi, n_rollers) angle of the floor direction from each roller's radial direction."""
        a = np.asarray(psi)[..., None] - self.theta
        return (a + math.pi) % (2 * math.pi) - math.pi

    def roller_support(self, alpha: np.ndarray | Angles) -> np.ndarray:
        """Each roller's support in direction alpha (same shape as alpha, rollers last)."""
        a = alpha if isinstance(alpha, Angles) else Angles(alpha)
        s, c = a.abs_sin, a.cos
        edge = self.xc * s + (self.rc + self.d) * c + self.f
        h = np.where(a.abs <= self.beta, self.R, edge)
        return np.where(c > 0, h, -np.inf)

    def support_of(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        """Roller `roller`'s support in direction alpha, elementwise."""
        s, c = np.abs(np.sin(alpha)), np.cos(alpha)
        edge = self.xc[roller] * s + (self.rc[roller] + self.d[roller]) * c + self.f
        return np.where(np.abs(alpha) <= self.beta[roller], self.R, edge)

    def contact_x(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        """Axial position of the contact point on the given rollers, from their middles."""
        on_barrel = self.R * np.sin(alpha)
        on_fillet = np.sign(alpha) * (self.xc[roller] + self.f * np.abs(np.sin(alpha)))
        return np.where(np.abs(alpha) <= self.beta[roller], on_barrel, on_fillet)

    def contact_radius(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        """The contact point's distance from its roller's axis: R cos(alpha) - d on the barrel,
        rc + f cos(alpha) on the fillet (the point the support is reached at, centre + f u)."""
        on_barrel = self.R * np.cos(alpha) - self.d[roller]
        on_fillet = self.rc[roller] + self.f * np.cos(alpha)
        return np.where(np.abs(alpha) <= self.beta[roller], on_barrel, on_fillet)

    def lateral(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        """The contact's offset from the mid-plane: its roller's row plane."""
        return self.z[roller]

    def closed_ripple_mm(self) -> float | None:
        """The trace's ripple in closed form.  A roller carries the contact at height R over
        |alpha| <= beta; past it its end's fillet, a circle of radius f whose centre lies R - f
        from the wheel's centre at angle beta, carries it at (R - f) cos(psi - centre) + f.  So
        where no barrel carries the floor, the two fillets either side of the gap meet at its
        middle, and the centre sinks by (R - f)(1 - cos(gap / 2)) in the widest gap (none where
        the barrels' spans overlap all round)."""
        lo = np.mod(self.theta - self.beta, 2 * math.pi)
        order = np.argsort(lo)
        lo = lo[order]
        hi = lo + 2 * self.beta[order]
        reach = np.maximum.accumulate(hi)  # the farthest any span so far reaches
        gaps = np.append(lo[1:] - reach[:-1], lo[0] + 2 * math.pi - reach[-1])
        widest = float(max(gaps.max(), 0.0))
        return (self.R - self.f) * (1 - math.cos(widest / 2))


@dataclass(frozen=True)
class MecanumSupport(SupportModel):
    """Mecanum rollers: each touches the wheel's cylinder wherever its spheres reach, over
    |alpha| <= beta = atan(s_e sin(gamma) / d), where the support is R and the contact
    lies on the sphere at s = d tan(alpha) / sin(gamma), at z = s cos(gamma); beyond, the
    end rim's circle (radius r_e, at x = +-h along the axis a = cos(g) z + sin(g) t)
    carries it: h = d cos a + h sin(g) |sin a| + r_e sqrt(1 - sin^2(g) sin^2 a)."""

    gamma: float = 0.0
    r_end: float = 0.0  # the covered end rim's radius
    station: float = 0.0  # s_e

    pairings = ((True, True),)  # neighbours cross where both touch the cylinder

    @classmethod
    def of(cls, layout: Layout) -> MecanumSupport:
        from omniwheel.wheel import geometry as g

        R = layout.running_radius_mm
        k = layout.ring.kinds[0]
        gamma = math.radians(k.lean_deg)
        n = len(layout.rollers)
        d = layout.rollers[0].axis_distance_mm
        half = k.length / 2
        station = g.mecanum_contact_station(layout.spec.wheel.width, gamma)
        r_end = float(g.canal_point(R, d, gamma, station)[1])
        full = np.ones(n)
        return cls(R=R, theta=np.array([r.angle_rad for r in layout.rollers]), d=d * full, half=half * full, f=0.0,
                   xc=half * full, rc=r_end * full, beta=g.mecanum_reach(d, gamma, station) * full,
                   z=np.zeros(n), gamma=gamma, r_end=r_end, station=station)

    def closed_ripple_mm(self) -> float | None:
        """None: a leaning roller's end rim is no circle in the floor's plane; the trace measures it."""
        return None

    def support_of(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        sa = np.sin(alpha)
        sg = math.sin(self.gamma)
        rim = (self.d[roller] * np.cos(alpha) + self.half[roller] * sg * np.abs(sa)
               + self.r_end * np.sqrt(1 - (sg * sa) ** 2))
        return np.where(np.abs(alpha) <= self.beta[roller], self.R, rim)

    def roller_support(self, alpha: np.ndarray | Angles) -> np.ndarray:
        a = alpha if isinstance(alpha, Angles) else Angles(alpha)
        cols = np.broadcast_to(np.arange(len(self.theta)), np.shape(a.alpha))
        h = self.support_of(a.alpha, cols)
        return np.where(a.cos > 0, h, -np.inf)

    def _station(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        s = self.d[roller] * np.tan(np.clip(alpha, -self.beta[roller], self.beta[roller])) / math.sin(self.gamma)
        return np.clip(s, -self.station, self.station)

    def contact_x(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        from omniwheel.wheel.geometry import canal_point

        s = self._station(alpha, roller)
        return canal_point(self.R, float(self.d[0]), self.gamma, s)[0]

    def contact_radius(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        from omniwheel.wheel.geometry import canal_point

        return canal_point(self.R, float(self.d[0]), self.gamma, self._station(alpha, roller))[1]

    def lateral(self, alpha: np.ndarray, roller: np.ndarray) -> np.ndarray:
        return self._station(alpha, roller) * math.cos(self.gamma)


@dataclass(frozen=True)
class Transition:
    psi_rad: float  # floor direction where the contact passes from one roller to the next
    rollers: tuple[int, int]
    height_mm: float  # wheel-centre height there: the bottom of the dip


@dataclass(frozen=True)
class ContactTrace:
    psi_rad: np.ndarray  # floor direction in the wheel frame, one revolution
    height_mm: np.ndarray  # wheel-centre height above the floor
    roller: np.ndarray  # index of the roller in contact
    contact_x_mm: np.ndarray  # where along that roller (from its middle)
    lateral_mm: np.ndarray  # contact's offset from the mid-plane (0: the contact is where the
    # plane through the roller's axis and the floor normal, the wheel plane, meets its profile)
    transitions: tuple[Transition, ...]
    shared_deg: float  # total angle over which a second roller is within 1 um of the contact

    @property
    def h_max(self) -> float:
        return max(float(self.height_mm.max()), max(t.height_mm for t in self.transitions))

    @property
    def h_min(self) -> float:
        return min(float(self.height_mm.min()), min(t.height_mm for t in self.transitions))

    @property
    def ripple_mm(self) -> float:
        return self.h_max - self.h_min


def floor_angles(model: SupportModel, step_deg: float) -> Angles:
    """The trace's floor directions from each roller, every `step_deg` round a revolution."""
    n = int(round(360.0 / step_deg))
    return Angles(model.alpha(np.arange(n) * (2 * math.pi / n)))


def contact_trace(model: SupportModel, step_deg: float = 0.01, angles: Angles | None = None) -> ContactTrace:
    """`angles`: `floor_angles` of a model of the same ring at the same step, made once for both."""
    n = int(round(360.0 / step_deg))
    psi = np.arange(n) * (2 * math.pi / n)
    angles = angles or floor_angles(model, step_deg)
    a = angles.alpha
    h_all = model.roller_support(angles)
    winner = np.argmax(h_all, axis=1)
    rows = np.arange(n)
    h = h_all[rows, winner]
    x = model.contact_x(a[rows, winner], winner)
    part = np.partition(h_all, -2, axis=1)
    shared = (part[:, -1] - part[:, -2]) < 1e-3 * 1e-3  # 1 um in mm
    changes = np.nonzero(winner != np.roll(winner, 1))[0]
    transitions = _refine(model, psi[(changes - 1) % n], psi[changes], winner[(changes - 1) % n], winner[changes])
    return ContactTrace(psi_rad=psi, height_mm=h, roller=winner, contact_x_mm=x,
                        lateral_mm=model.lateral(a[rows, winner], winner), transitions=transitions,
                        shared_deg=float(shared.sum() * step_deg))


def _refine(model: SupportModel, p0: np.ndarray, p1: np.ndarray, i: np.ndarray, j: np.ndarray
            ) -> tuple[Transition, ...]:
    """Bisect h_i = h_j between two grid points (the crossing is the bottom of the dip), every
    transition at once."""
    lo, hi = p0, np.where(p1 < p0, p1 + 2 * math.pi, p1)
    k = np.arange(len(lo))
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        hs = model.roller_support(model.alpha(mid))
        first = hs[k, i] >= hs[k, j]
        lo2, hi2 = np.where(first, mid, lo), np.where(first, hi, mid)
        if np.array_equal(lo2, lo) and np.array_equal(hi2, hi):
            break  # every bracket as narrow as doubles go: the steps left would change nothing
        lo, hi = lo2, hi2
    psi = 0.5 * (lo + hi)
    hs = model.roller_support(model.alpha(psi))
    return tuple(Transition(psi_rad=float(p % (2 * math.pi)), rollers=(int(a), int(b)), height_mm=float(max(ha, hb)))
                 for p, a, b, ha, hb in zip(psi, i, j, hs[k, i], hs[k, j]))
