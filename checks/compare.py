"""The paper's Fig. 1 argument in numbers: the four wheel types at one diameter,
compared by their three-dimensional contact traces (`omniwheel compare`).

For each type: the vertical ripple of the wheel centre and the line of its
spectrum at the type's transition order; the contact's lateral excursion from
the mid-plane and the roll moment it swings the wheel's share of the robot's
weight through (load x the largest lateral offset, about the wheel's rolling
direction: what the hub bearing and the chassis take); the transitions per
revolution; the widest gap a row shows the floor; the roller count; and whether
the base's translation is isotropic (the singular values of its wheel-speed map).
These come from the running surfaces alone; the parts and mass, of the types
the pipeline builds (`wheel.type`), from their builds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from omniwheel.checks.trace3d import Trace3D, trace3d
from omniwheel.wheel.registry import WHEEL_TYPES, wheel_type
from omniwheel.wheel.spec import Spec
from omniwheel.wheel.types import WheelSurfaces, ring_surfaces

G = 9.81


@dataclass(frozen=True)
class TypeResult:
    type: str
    wheel: WheelSurfaces
    trace: Trace3D
    load_n: float
    mujoco: object | None = None  # omniwheel.sim.types_base.TypeVibration, the chassis on this type in MuJoCo
    scene: tuple | None = None  # (MJCF text, mesh files by name) of the base MuJoCo ran, for compare/mujoco
    parts: int | None = None  # for the types the pipeline builds: every part, bought ones included
    mass_kg: float | None = None  # the built wheel's modelled mass

    @property
    def line_um(self) -> float:
        order, amp = self.trace.spectrum()
        k = self.trace.transitions_per_rev
        return float(amp[k]) * 1000 if k < len(amp) else 0.0

    @property
    def roll_moment_n_m(self) -> float:
        return self.load_n * float(abs(self.trace.lateral_mm).max()) * 1e-3

    @property
    def isotropy(self) -> tuple[float, str]:
        """(ratio of the translation map's singular values, how the base is laid out)."""
        return wheel_type(self.type).base.isotropy(self.wheel)

    def to_dict(self) -> dict:
        t = self.trace
        ratio, how = self.isotropy
        return {"type": self.type, "rollers": len(self.wheel.rollers),
                "vertical_ripple_um": round(t.ripple_mm * 1000, 4),
                "line_at_transition_order_um": round(self.line_um, 4),
                "lateral_excursion_mm": round(t.lateral_excursion_mm, 4),
                "largest_lateral_offset_mm": round(float(abs(t.lateral_mm).max()), 4),
                "roll_moment_N_m": round(self.roll_moment_n_m, 4), "load_N": round(self.load_n, 3),
                "transitions_per_rev": t.transitions_per_rev, "largest_gap_mm": round(self.wheel.largest_gap_mm, 4),
                "isotropy_ratio": round(ratio, 6), "isotropic": abs(ratio - 1) < 1e-9, "base": how,
                "parts": self.parts, "mass_kg": None if self.mass_kg is None else round(self.mass_kg, 4),
                "note": self.wheel.note,
                "mujoco": None if self.mujoco is None else {
                    "chassis_vertical_um": round(self.mujoco.vertical_um, 3),
                    "chassis_sideways_speed_rms_mm_s": round(self.mujoco.horizontal_mm_s, 4),
                    "speed_rpm": self.mujoco.speed_rpm, "wheels": self.mujoco.wheels}}


def type_surfaces(spec: Spec, kind: str) -> WheelSurfaces:
    if kind in WHEEL_TYPES:  # the wheels the pipeline builds: the spec's own
        from omniwheel.rollers.solids import roller_design
        from omniwheel.wheel.layout import compute_layout

        layout = compute_layout(spec.replace(wheel__type=kind))
        return ring_surfaces(layout, {k: roller_design(layout, k) for k in layout.kinds})
    raise ValueError(f"wheel type must be one of {WHEEL_TYPES}, not {kind!r}")


def compare_types(spec: Spec, types: Sequence[str] = WHEEL_TYPES, progress=None) -> list[TypeResult]:
    """Each type by its contact trace (`omniwheel.pipeline.compare` adds the MuJoCo runs)."""
    say = progress or (lambda _m: None)
    load = spec.base.robot_mass / 3 * G
    out = []
    for kind in types:
        say(f"contact trace of the {kind} wheel")
        w = type_surfaces(spec, kind)
        out.append(TypeResult(kind, w, trace3d(w, spec.checks.trace_step_deg), load))
    return out


def compare_table(results: list[TypeResult]) -> str:
    """The types side by side, a Markdown table (what was not measured: -)."""
    rows = ["| type | rollers | vertical ripple | its line | lateral excursion | roll moment | transitions / rev | "
            "largest gap | isotropic translation | parts | mass | MuJoCo: chassis vertical | sideways speed |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in results:
        d = r.to_dict()
        mj = d["mujoco"]
        shaken = (f"{mj['chassis_vertical_um']:.1f} um | {mj['chassis_sideways_speed_rms_mm_s']:.2f} mm/s rms"
                  if mj else "- | -")
        rows.append(f"| {r.type} | {d['rollers']} | {d['vertical_ripple_um']:.2f} um | "
                    f"{d['line_at_transition_order_um']:.3f} um | {d['lateral_excursion_mm']:.2f} mm | "
                    f"{d['roll_moment_N_m']:.2f} N m | {d['transitions_per_rev']} | {d['largest_gap_mm']:.2f} mm | "
                    f"{'yes' if d['isotropic'] else 'no, ' + format(d['isotropy_ratio'], '.3f')} | "
                    f"{d['parts'] if d['parts'] is not None else '-'} | "
                    f"{format(d['mass_kg'], '.3f') + ' kg' if d['mass_kg'] is not None else '-'} | {shaken} |")
    return "\n".join(rows)


def compare_md(results: list[TypeResult], spec: Spec) -> str:
    return (f"# The four wheel types at {spec.wheel.diameter:g} mm (the paper's Fig. 1)\n\n"
            "Made by `omniwheel compare` from each type's running surfaces: the wheel centre's height and the "
            "contact's lateral offset over a revolution (three-dimensional contact trace). The roll moment is "
            f"the wheel's share of the robot's weight ({results[0].load_n:.1f} N) at the contact's largest "
            "lateral offset. MuJoCo: each type's running surfaces as solid aluminium rollers on the APR's hubs, "
            "drive and mass, three wheels driving sideways (mecanum: four of opposed hands, straight ahead) "
            "with the leading wheel at checks.wheel_speed_rpm; the chassis's height, peak to peak, and its speed "
            "across its path, rms, over four revolutions, orders below 3 per revolution removed (see "
            "omniwheel.sim.types_base). "
            "Parts (bought ones included) and mass are those of the built wheels (`omniwheel build --set "
            "wheel.type=...`).\n\n"
            + compare_table(results) + "\n\n![wheels](wheels.png)\n\n![traces](traces.png)\n")
