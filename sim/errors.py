"""What a built robot has that its model does not, for `omniwheel simulate`'s second set of runs.

The model's odometry knows its robot exactly: the wheels' rolling radius, a floor
that is a plane, pulses timed to the simulator's step.  So its runs say how far the
firmware's odometry drifts through slip and quantisation alone.  A robot on a real
floor is wrong three more ways, each set by the spec:

- *the encoders' noise*: each pulse's capture time is off by a normal draw whose
  3 sigma is `sim.encoder_jitter_us` (the speed loop sees it; the counts, and so
  the odometry, do not: a pulse is late, never lost);
- *the rolling radii*: each wheel's running surface lies off its nominal by the
  tolerance model's worst, the roller's diameter (half of
  `tolerances.roller_diameter`), the cover (`tolerances.cover_thickness`) and the
  roller axis's place (`tolerances.axis_position`) all one way, outward or inward
  by a draw of `tolerances.seed`; the odometry assumes the nominal.  The simulated
  wheel is the nominal one, so its odometry is given the nominal radius over the
  built wheel's: odometry against truth is then off by the same share as the built
  robot's (the true path is the model's, a built robot's would be longer or shorter
  by that share too);
- *the floor*: heights drawn independently every `sim.floor_cell`, scaled to
  `sim.floor_roughness` RMS about a mean of zero, which MuJoCo meshes as a height
  field of triangles between them, over every run's reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLOOR_BASE_M = 0.05  # the height field's solid depth under its lowest point
FLOOR_MARGIN_M = 0.5  # how far past a run's planned reach the rough floor goes


@dataclass(frozen=True)
class RobotErrors:
    jitter_s: float  # each encoder pulse's capture time, +- (3 sigma)
    radius_mm: tuple[float, ...]  # each wheel's running surface off its nominal radius (built - nominal)
    nominal_radius_mm: float
    floor_rms_m: float  # 0: the plane
    floor_cell_m: float
    floor_half_m: float  # the rough floor's half width, about the start
    seed: int

    @classmethod
    def of(cls, spec, wheels: int) -> RobotErrors:
        t, s = spec.tolerances, spec.sim
        worst = t.roller_diameter / 2 + t.cover_thickness + t.axis_position
        signs = np.random.default_rng([t.seed, 2]).choice((-1.0, 1.0), wheels)
        reach = s.run_distance / 1000 + spec.base.radius / 1000 + spec.wheel.diameter / 2000
        return cls(jitter_s=s.encoder_jitter_us * 1e-6, radius_mm=tuple(float(k * worst) for k in signs),
                   nominal_radius_mm=spec.wheel.diameter / 2, floor_rms_m=s.floor_roughness / 1000,
                   floor_cell_m=s.floor_cell / 1000, floor_half_m=reach + FLOOR_MARGIN_M, seed=t.seed)

    @property
    def odometry_scale(self) -> tuple[float, ...]:
        """Per wheel, the radius the odometry assumes over the simulated (nominal) wheel's: the
        nominal over the built."""
        return tuple(self.nominal_radius_mm / (self.nominal_radius_mm + e) for e in self.radius_mm)

    def encoder_rng(self, wheel: int) -> np.random.Generator:
        return np.random.default_rng([self.seed, 3, wheel])

    def floor_heights(self) -> np.ndarray:
        """(n, n) heights, m, row by row from -y to +y, each from -x to +x."""
        n = int(np.ceil(2 * self.floor_half_m / self.floor_cell_m)) + 1
        h = np.random.default_rng([self.seed, 5]).normal(size=(n, n))
        h -= h.mean()
        return h * (self.floor_rms_m / np.sqrt(np.mean(h * h)))

    def floor_mjcf(self, friction: float) -> tuple[str, str] | None:
        """(asset, geom) of the rough floor, in place of the plane; None for a flat one."""
        if self.floor_rms_m <= 0:
            return None
        h = self.floor_heights()
        lo, hi = float(h.min()), float(h.max())
        n = len(h)
        # MuJoCo reads an elevation's rows from +y down, each from -x, and scales them to [0, 1]
        data = ((h[::-1] - lo) / (hi - lo)).ravel()
        half = (n - 1) * self.floor_cell_m / 2
        asset = (f'  <asset><hfield name="floor" nrow="{n}" ncol="{n}" size="{half:.9g} {half:.9g} '
                 f'{hi - lo:.9g} {FLOOR_BASE_M:g}" elevation="{" ".join(f"{v:.7g}" for v in data)}"/></asset>')
        geom = (f'    <geom name="floor" type="hfield" hfield="floor" pos="0 0 {lo:.9g}" contype="1" '
                f'conaffinity="2" condim="3" friction="{friction:g} 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>')
        return asset, geom

    def to_dict(self) -> dict:
        return {"encoder_jitter_3sigma_us": round(self.jitter_s * 1e6, 6),
                "rolling_radius_error_mm": [round(e, 6) for e in self.radius_mm],
                "nominal_rolling_radius_mm": self.nominal_radius_mm,
                "floor_roughness_rms_mm": round(self.floor_rms_m * 1000, 6),
                "floor_cell_mm": round(self.floor_cell_m * 1000, 6),
                "floor_half_width_m": round(self.floor_half_m, 6), "seed": self.seed,
                "note": "the runs again with the encoders' noise, the rolling radii at the tolerances' worst "
                        "(the odometry assumes the nominal) and a rough floor (omniwheel.sim.errors)"}
