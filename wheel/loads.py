"""The loads the wheel is designed for, from the spec, and where on a roller the floor
puts them: the one home of the wheel's share of the robot's weight, its dynamic load,
the drive's torque and the load cases every part that holds a roller is sized for.

A roller runs on two supports (its bearings, or a plain bore's lands), `span` either
side of its middle.  The floor's load F meets it where the contact trace says, x from
its middle and rho from its axis, anywhere over a revolution (out to the end's fillet);
the floor's grip adds a traction of up to mu F along the roller's axis (the wheel's
drive, or the robot pushed against a held wheel), at rho from the axis.  The support
near the contact then carries F (span + |x| + mu rho) / (2 span): more than F when the
contact is outside the span (a big roller's cups put its bearings 15.75 mm from its
middle and the contact reaches 33.4 mm), and the traction goes into one support and
one bracket whole.  Every check of what holds a roller reads its kind's worst case
here, and says where that is.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from omniwheel.wheel.layout import Layout
from omniwheel.wheel.spec import Spec

G = 9.81  # m/s^2


def wheel_loads(spec: Spec) -> tuple[float, float, float]:
    """(W, F, mu): the wheel's share of the robot's weight and its dynamic load
    (`checks.dynamic_factor` times W), N; the floor's friction (`sim.friction`).

    Three wheels share the weight in thirds whatever the floor.  More are statically
    indeterminate: a rigid base on a floor that is not flat stands on three of them, and
    one wheel may then carry up to half the weight (two opposite wheels, the base tipping
    between them), so that is the share a base of four or more is designed for."""
    W = spec.base.robot_mass * G / (3 if spec.base.wheels == 3 else 2)
    return W, spec.checks.dynamic_factor * W, spec.sim.friction


def design_torque(layout: Layout) -> float:
    """The torque the drive must carry, N mm: the floor's grip under the wheel's dynamic load."""
    _, F, mu = wheel_loads(layout.spec)
    return mu * F * layout.running_radius_mm


@dataclass(frozen=True)
class RollerLoads:
    """The worst case for one kind of roller's supports, per newton of the floor's load."""

    kind: str
    x: float  # the governing contact's distance along the roller from its middle, mm
    radius: float  # its distance from the roller's axis, mm
    span: float  # each support's distance from the roller's middle, mm
    mu: float  # the traction along the axis, per newton of load
    end: bool  # whether the governing contact is on the end's fillet (else on the barrel)

    @property
    def near(self) -> float:
        """The near support's radial load, per newton (the traction's moment on the same side)."""
        return (self.span + self.x + self.mu * self.radius) / (2 * self.span)

    @property
    def far(self) -> float:
        """The far support's, per newton (negative: it is pulled the other way)."""
        return (self.span - self.x - self.mu * self.radius) / (2 * self.span)

    @property
    def axial(self) -> float:
        """The traction along the axis, per newton: one support and one bracket take it whole."""
        return self.mu

    def where(self) -> str:
        on = "its end" if self.end else "its running surface"
        return (f"contact {self.x:.2f} mm from the {self.kind} roller's middle on {on}, {self.radius:.2f} mm "
                f"from its axis; supports +-{self.span:.2f} mm")


# the trace's step for the load cases: the worst position is at a hand-over (found exactly) unless
# the traction's moment peaks inside a roller's stretch, where a smooth peak sampled this finely is
# within 1e-4 mm of its top
LOAD_STEP_DEG = 0.1


@functools.lru_cache(maxsize=16)
def roller_loads(layout: Layout) -> dict[str, RollerLoads]:
    """Each kind's worst case over a revolution: the contact position, over the trace's
    samples and its hand-overs (found exactly), that loads the near support most."""
    from omniwheel.wheel.contact import contact_trace
    from omniwheel.wheel.rotation import rotation_design

    _, _, mu = wheel_loads(layout.spec)
    model = layout.wheel_type.support_model(layout, None)
    trace = contact_trace(model, LOAD_STEP_DEG)
    psi = np.concatenate([trace.psi_rad, [t.psi_rad for t in trace.transitions for _ in (0, 1)]])
    roller = np.concatenate([trace.roller, [r for t in trace.transitions for r in t.rollers]]).astype(int)
    alpha = model.alpha(psi)[np.arange(len(psi)), roller]
    x = np.abs(model.contact_x(alpha, roller))
    rho = model.contact_radius(alpha, roller)
    on_end = np.abs(alpha) > model.beta[roller]
    kinds = np.array([r.kind for r in layout.rollers])[roller]
    out = {}
    for kind in layout.kinds:
        rot = rotation_design(layout, kind)
        span = rot.face_x - rot.seat_depth / 2
        mine = np.flatnonzero(kinds == kind)
        k = mine[int(np.argmax(x[mine] + mu * rho[mine]))]
        out[kind] = RollerLoads(kind=kind, x=float(x[k]), radius=float(rho[k]), span=float(span), mu=float(mu),
                                end=bool(on_end[k]))
    return out


def heaviest(layout: Layout) -> RollerLoads:
    """The kind of roller whose near support the floor loads most: what a part holding
    either kind (a bracket's seat, its base) is sized for."""
    return max(roller_loads(layout).values(), key=lambda r: r.near)


def static_equivalent(radial: float, axial: float) -> float:
    """A deep groove ball bearing's static equivalent load (ISO 76): 0.6 Fr + 0.5 Fa, at least Fr."""
    return max(radial, 0.6 * radial + 0.5 * axial)


# ISO 281 for single row deep groove ball bearings, Fa / Fr > e: P = 0.56 Fr + Y Fa, where Y
# falls from 2.30 (e = 0.19, at the least relative axial load f0 Fa / C0 = 0.172 of its table) to
# 1.00 (e = 0.44); below e, P = Fr
LIFE_X, LIFE_Y_MOST = 0.56, 2.30


def dynamic_equivalent(radial: float, axial: float) -> float:
    """A deep groove ball bearing's dynamic equivalent load (ISO 281), bounded from above without
    the bearing's factor f0: the table's largest Y with its X where the axial load counts, Fr
    where it does not.  Whatever f0 is, the true P is either Fr or 0.56 Fr + Y Fa with Y <= 2.30."""
    return max(radial, LIFE_X * radial + LIFE_Y_MOST * axial)
