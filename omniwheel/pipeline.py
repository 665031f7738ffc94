"""The pipeline as a small public API: spec -> layout -> parts -> assembly -> checks.

`build(spec)` makes everything in memory and writes nothing; `write(result, dir)`
puts it in place at once, touching nothing in dir that omniwheel did not write.
The command line is a thin layer over these.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from omniwheel.core.errors import DesignError
from omniwheel.core.interrupts import checkpoint
from omniwheel.core.outdir import OutputFolder, Scope
from omniwheel.core.parallel import beside
from omniwheel.export.scopes import (
    COMPARE_FOLDER,
    SIM_FOLDER,
    SIMULATION_FOLDER,
    SLICING_FOLDER,
    build_scope,
    compare_scope,
    report_scope,
    sim_scope,
    simulation_scope,
    slicing_scope,
    sweep_scope,
)
from omniwheel.wheel.layout import compute_layout  # light: the build's heavy libraries come later
from omniwheel.wheel.spec import Spec
from omniwheel.workload import refuse_oversized

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult
    from omniwheel.sim.model import BaseDescription
    from omniwheel.wheel.layout import Layout

Progress = Callable[[str], None]


def build(spec: Spec, progress: Progress | None = None, strict: bool = True, simulated: bool = True,
          scheduler: str | None = None, swept: bool = True) -> BuildResult:
    """Build and check the whole wheel; a `DesignError` names what cannot be built.

    With simulated=True the chassis ripple is also measured in MuJoCo on the
    simulator files' own model and checked against the contact trace's (about a
    second and a half; studies of many designs may leave it out).  With swept=False
    the assembly sequence is neither planned nor swept (about two seconds of CPU):
    the build then has no sequence, no instructions and no check of it (for a build
    that writes neither them nor the report, `build --only shop`).

    With strict=False (what `omniwheel check` runs) a design that cannot be
    built is reported rather than raised: interference between any parts is a
    failing check, and rollers that interpenetrate each other, or brackets that
    cannot be designed, leave a wheel of rollers alone whose report says why.

    With a Dask `scheduler` (`omniwheel.distributed`: local, local:N or an address)
    the tolerance Monte Carlo's chunks run on its workers, with the same samples.

    Everything is made from `spec.measured()` (the limits that only judge at their
    defaults) and kept by it (`omniwheel.core.memo`; not with a scheduler), then judged
    against `spec`'s own limits: a build that differs in those limits alone is not made
    again."""
    say = _progress(progress)
    measured = spec.measured()
    if scheduler is not None:  # the samples run elsewhere: nothing to keep
        return judged(_measure(measured, say, strict, simulated, scheduler, swept), spec)
    from omniwheel.core.memo import remember

    made = remember("build", (measured, bool(strict), bool(simulated), bool(swept)),
                    lambda: _measure(measured, say, strict, simulated, None, swept),
                    found=lambda: say("the parts, assembly and measurements kept from a build of the same spec, "
                                      "its limits aside"))
    return judged(made, spec)


def judged(result: BuildResult, spec: Spec) -> BuildResult:
    """A build made from `spec.measured()`, judged against `spec`'s own limits."""
    return replace(result, spec=spec, layout=replace(result.layout, spec=spec), report=result.report.judged(spec))


def _measure(spec: Spec, say: Progress, strict: bool, simulated: bool, scheduler: str | None,
             swept: bool = True) -> BuildResult:
    """Everything `build` makes, from a spec whose judging limits are at their defaults (its
    libraries imported here: a build taken from the cache needs none of them)."""
    from omniwheel.checks.report import analyse_contact

    say("layout")
    layout = compute_layout(spec)
    say(f"expected: {refuse_oversized(layout).describe()} (omniwheel.workload)")  # refused here if it cannot fit
    # the contact trace, vibration and tolerance analysis need the layout alone: forked before
    # trimesh, manifold3d and python-fcl are imported, they run while this process imports them
    contact = beside(analyse_contact, layout, False if scheduler else None)
    from omniwheel.assembly.wheel import build_assembly, ring_assembly, roller_bodies
    from omniwheel.bracket.parts import design_structure, structure_parts
    from omniwheel.checks.axial import axial_checks
    from omniwheel.checks.clearance import exact_clearance
    from omniwheel.checks.integrity import assert_sound_parts
    from omniwheel.checks.interference import Measurer, check_interference
    from omniwheel.checks.manufacture import manufacturability_checks
    from omniwheel.checks.report import run_checks
    from omniwheel.checks.result import BuildResult
    from omniwheel.checks.sequence import plan, sequence_check, sequenced, split_plan, sweep_steps
    from omniwheel.checks.strength import strength_checks
    from omniwheel.rollers.parts import roller_parts
    from omniwheel.rollers.solids import roller_solids

    workers = [contact]
    proof = None
    try:
        say("rollers")
        rollers = {kind: roller_solids(layout, kind) for kind in layout.kinds}
        designs = {kind: rs.design for kind, rs in rollers.items()}
        parts = roller_parts(layout, rollers)
        ring = roller_bodies(layout, {kind: rs.body for kind, rs in rollers.items()},
                             {kind: rs.body_profile for kind, rs in rollers.items()})
        say("interference between the rollers")
        measurer = Measurer()  # the ring's answers serve the whole assembly's check again
        interference = check_interference(ring, spec.bracket.clearance, measurer, spec.mesh.tolerance)
        structure, unbuilt, exact, extra, sequence, refused = None, None, None, [], None, None
        if not interference.passed:
            if strict:
                interference.raise_if_failed()
            unbuilt = "not designed: the rollers interpenetrate, so no bracket can be placed between them"
            refused = DesignError("interference", "the rollers interpenetrate, so no bracket can be placed "
                                  f"between them: {interference.failures[0].describe()}")
        else:
            say("brackets, hub plates, axles")
            try:
                structure = design_structure(layout, designs)
            except DesignError as exc:
                if strict:
                    raise
                unbuilt, refused = str(exc), exc
        if structure is None:
            assembly = ring_assembly(layout, parts, ring)
        else:
            parts += structure_parts(layout, structure)
            assembly = build_assembly(layout, parts, ring)
            say(f"interference over all pairs of {len(assembly.bodies)} bodies")
            interference = check_interference(assembly.bodies, spec.bracket.clearance, measurer, spec.mesh.tolerance)
            if strict:
                interference.raise_if_failed()
            # the assembly sequence is swept on the other core while this one does the rest; its
            # last group here once the rest is done, each part from the answers known now
            if swept:
                head, tail = split_plan(plan(assembly))
                proof = beside(sweep_steps, assembly, head, 1, measurer.copy())
                tail_measurer = measurer.copy()
                workers.append(proof)
            say("running clearance on the exact geometry")
            exact = exact_clearance(layout, designs, structure)
            say("manufacturability, axial play, strength")
            extra = (manufacturability_checks(layout, structure, designs)
                     + axial_checks(structure, layout, designs, measurer) + strength_checks(layout, structure, designs))
        assert_sound_parts(assembly)
        say(f"contact trace at {spec.checks.trace_step_deg:g} deg, vibration, "
            f"{spec.tolerances.samples} tolerance samples")
        analysis = contact.result()
        if scheduler:
            analysis = _distributed_tolerance(layout, analysis, scheduler, say)
        report = run_checks(layout, assembly, interference, analysis, progress=say, unbuilt=unbuilt,
                            exact=exact, extra=extra)
        result = BuildResult(spec=spec, layout=layout, rollers=rollers, structure=structure,
                             assembly=assembly, interference=interference, clearance=exact, report=report,
                             refused=refused)
        simulation = None
        if simulated and structure is not None:  # MuJoCo here while the sequence is swept on the other core
            say(f"chassis ripple in MuJoCo at {spec.checks.wheel_speed_rpm:g} rpm")
            simulation = _simulated_ripple(result)
        if proof is not None:
            last = sweep_steps(assembly, tail, len(head) + 1, tail_measurer)
            sequence = sequenced(assembly, proof.result() + last)
            say(f"assembly sequence: {len(sequence.steps)} moves swept")
            # the sequence's check is the last of `extra`, as run_checks lists them
            report = replace(report, checks=report.checks + (sequence_check(sequence),))
    except BaseException:
        for w in workers:
            w.kill()
        raise
    left: list[tuple[str, str]] = []  # what this build left out, beside what run_checks could not check
    if not simulated:
        left.append(("sim_ripple", "MuJoCo was not run for this report"))
    elif structure is None:
        left.append(("sim_ripple", "no wheel to simulate: its fixed parts could not be designed"))
    if structure is not None and not swept:
        left.append(("assembly_sequence", "the sequence was not swept for this report"))
    report = replace(report, not_evaluated=report.not_evaluated + tuple(left))
    result = replace(result, report=report, sequence=sequence)
    if simulation is not None:
        checks, collision = simulation
        result = replace(result, report=replace(result.report, checks=result.report.checks + checks),
                         collision=collision)
    return result


def _distributed_tolerance(layout, analysis, scheduler: str, say: Progress):
    from dataclasses import replace

    from omniwheel.checks.report import layout_tolerance
    from omniwheel.checks.tolerance import CHUNK
    from omniwheel.distributed import dask_map
    from omniwheel.wheel.contact import SupportModel

    with dask_map(scheduler, say, what=f"tolerance chunks of {CHUNK} samples") as mapper:
        tol = layout_tolerance(layout, SupportModel.from_layout(layout), analysis.trace, mapper)
    return replace(analysis, tolerance=tol)


def _simulated_ripple(result: BuildResult) -> tuple[tuple, object]:
    """The MuJoCo ripple's checks and the collision model it ran on (it reads the
    layout, the parts and the vibration alone)."""
    from omniwheel.checks.report import Check, _at_most
    from omniwheel.sim.files import simulator
    from omniwheel.sim.ripple import chassis_ripple, ripple_limit_um

    s = result.spec
    # the wheel's ripple on the paper's three-wheel base, whatever `base.wheels`: more wheels on a
    # rigid base rock over two of them where rollers hand over (34.7 um on four APR wheels against
    # 14.9 on three), the base's doing and not the wheel's
    three = s.base.wheels == 3
    sim = simulator(result if three else replace(result, spec=s.replace(base__wheels=3)), drive="speed")
    measured = chassis_ripple(sim, s.checks.wheel_speed_rpm)
    base = "" if three else " (on the paper's three wheels: a rigid base of more rocks over two as rollers hand over)"
    v = result.report.vibration
    geometric = v.ripple_pp_um
    facets = ripple_limit_um(geometric, s.sim.hull_tolerance, 0.0)  # the trace and a facet low under two rollers
    k = v.transitions_per_rev
    line = float(np.interp(k, v.spectrum_order, v.spectrum_um))
    checks: tuple[Check, ...] = (
        _at_most("sim_ripple", measured.ripple_pp_um, "um", s.checks.sim_ripple_allowance_um,
                 f"chassis height in MuJoCo, the base turning in place at {measured.speed_rpm:g} rpm a wheel{base}; "
                 f"limit, fixed before the run: the contact trace's {geometric:.3g} um, twice the hull tolerance "
                 f"and the soft contacts' allowance (checks.sim_ripple_allowance_um); the contacts stand "
                 f"{measured.static_drop_um:.3g} um deep, their time constant "
                 f"{1000 * measured.contact_timeconst_s:.3g} ms" + _shared_contacts(result.layout),
                 "checks.sim_ripple_allowance_um", facets),
        Check(f"sim_ripple_{k}_per_rev", measured.amplitude_at(k), "um", None, True,
              f"amplitude of the {k}-per-revolution line in MuJoCo; the contact trace's is {line:.3g} um"),
    )
    if geometric > 0:  # a double row's rows overlap: no geometric ripple to compare with
        checks = checks[:1] + (Check("sim_ripple_ratio", measured.ripple_pp_um / geometric, "", None, True,
                                     "simulated over geometric ripple"),) + checks[1:]
    return checks, sim.description.collision


def _shared_contacts(layout: Layout) -> str:
    """What the simulated ripple's limit leaves out where two rollers touch the floor at once."""
    if layout.running_gap_mm >= 0:
        return ""
    where = layout.wheel_type.shared_contact_note(layout)
    return f"; not in the limit: the floor contacts at each hand-over {where}"


def _progress(progress: Progress | None) -> Progress:
    """Progress messages double as the places where a swallowed interrupt is raised again."""
    def say(message: str) -> None:
        checkpoint()
        if progress:
            progress(message)
    return say


def output_folder(out_dir: str | Path | OutputFolder, scope: Scope = build_scope) -> OutputFolder:
    """The output folder, checked and locked before any work (see `omniwheel.core.outdir`):
    it must be new, empty, or hold nothing but what omniwheel wrote."""
    return out_dir if isinstance(out_dir, OutputFolder) else OutputFolder.open(out_dir, scope)


def write(result: BuildResult, out_dir: str | Path | OutputFolder, progress: Progress | None = None,
          without: tuple[str, ...] = (), kept: dict[str, bytes] | None = None) -> Path:
    """Write every output into out_dir, replacing only omniwheel's own files there,
    and those only once all the new ones are made.  `without` leaves groups of files
    out (`omniwheel.outputs.GROUPS`); their files from an earlier build are removed.  `kept`
    gives the bytes of files made already (by a build of the same measured spec)."""
    from omniwheel.outputs import write_outputs

    if result.structure is None:
        raise DesignError("structure", result.report.check("structure").note)
    return _into(out_dir, build_scope, lambda folder: write_outputs(result, folder, _progress(progress), without,
                                                                    kept))


def write_report(result: BuildResult, out_dir: str | Path | OutputFolder, progress: Progress | None = None) -> Path:
    """Write the check report alone (report.json, report.html, its plots), leaving
    every other file in out_dir as it is."""
    from omniwheel.outputs import write_outputs

    return _into(out_dir, report_scope, lambda folder: write_outputs(result, folder, _progress(progress)))


def write_sim(result: BuildResult, out_dir: str | Path | OutputFolder, progress: Progress | None = None) -> Path:
    """Write the simulator descriptions alone into out_dir/sim, replacing only
    omniwheel's files there and leaving the rest of out_dir as it is."""
    from omniwheel.outputs import write_outputs

    if result.structure is None:
        raise DesignError("structure", result.report.check("structure").note)
    folder = _into(out_dir, sim_scope, lambda folder: write_outputs(result, folder, _progress(progress)))
    return folder / SIM_FOLDER.rstrip("/")


def simulate(result: BuildResult, experiments: tuple[str, ...] | None = None,
             progress: Progress | None = None) -> SimulationResult:
    """Run the paper's experiments on the built wheel in MuJoCo (in memory), and with
    "collision" measure every collision model of `sim.collision` on it."""
    from omniwheel.sim.experiments import EXPERIMENTS, plans, run_experiments
    from omniwheel.sim.files import simulator

    if result.structure is None:
        raise DesignError("structure", result.report.check("structure").note)
    say = _progress(progress)
    say("setting up the MuJoCo model")
    sim = simulator(result)
    s = result.spec.sim
    chosen = tuple(experiments or (*EXPERIMENTS, "collision"))
    runs = run_experiments(sim, plans(sim.description, s.run_speed, s.run_distance, s.curve_rate,
                                      tuple(e for e in chosen if e in EXPERIMENTS)), say)
    errors, real = None, []
    odometry = tuple(e for e in chosen if e in EXPERIMENTS and e != "rotation")  # the runs whose odometry is judged
    if s.robot_errors == "on" and odometry:
        from omniwheel.sim.errors import RobotErrors

        errors = RobotErrors.of(result.spec, len(sim.description.wheels))
        say("the runs again with a real robot's errors")
        real = run_experiments(replace(sim, errors=errors),
                               plans(sim.description, s.run_speed, s.run_distance, s.curve_rate, odometry), say)
    fidelity = []
    if "collision" in chosen:
        from omniwheel.sim.fidelity import measure

        fidelity = measure(result, say)
    settings = {"experiments": list(chosen), "run_speed_m_s": s.run_speed, "run_distance_mm": s.run_distance,
                "curve_rate": s.curve_rate}
    return SimulationResult(result, sim.description, runs, settings, fidelity, errors, real)


@dataclass(frozen=True)
class SimulationResult:
    build: BuildResult
    description: BaseDescription
    runs: list
    settings: dict
    fidelity: list  # omniwheel.sim.fidelity.Fidelity of each collision model, when measured
    errors: object = None  # omniwheel.sim.errors.RobotErrors of the runs again, when run
    real_runs: list = field(default_factory=list)  # the straight and curved runs with those errors

    @property
    def passed(self) -> bool:
        """Every run within the paper's bounds, the model's and those with a real robot's errors."""
        return all(r.within_bounds for r in self.runs + self.real_runs)


def write_simulation(sim: SimulationResult, out_dir: str | Path | OutputFolder,
                     progress: Progress | None = None) -> Path:
    """Write DIR/simulation (validation.json, its README and pictures), leaving every
    other file in out_dir as it is."""
    from omniwheel.outputs import write_files
    from omniwheel.sim.files import simulation_files

    folder = _into(out_dir, simulation_scope,
                   lambda folder: write_files(simulation_files(sim), folder, _progress(progress)))
    return folder / SIMULATION_FOLDER.rstrip("/")


def slice_plates(result: BuildResult, slicer: str, progress: Progress | None = None) -> tuple[str, list]:
    """Every print plate of the build through PrusaSlicer (`omniwheel.export.slicing`):
    (the slicer's name and release, [(figures, G-code)] a plate each)."""
    from omniwheel.export.printing import plan_plates, plate_3mf
    from omniwheel.export.slicing import slice_plate, slicer_version

    say = _progress(progress)
    version = slicer_version(slicer)
    out = []
    for plate in plan_plates(result):
        say(f"slicing {plate.file_name} ({len(plate.objects)} objects) in {version}")
        checkpoint()
        mesh_cm3 = sum(float(o.part.mesh.volume) for o in plate.objects) / 1000
        out.append(slice_plate(plate.file_name, plate_3mf(plate, result), plate.filament, len(plate.objects),
                               mesh_cm3, result.spec, slicer))
    return version, out


def write_slicing(sliced: tuple[str, list], spec: Spec, out_dir: str | Path | OutputFolder,
                  progress: Progress | None = None) -> Path:
    """Write DIR/slicing (README.md, slicing.json, a G-code a plate), leaving every other file as it is."""
    from omniwheel.export.slicing import slicing_json, slicing_md
    from omniwheel.outputs import write_files

    version, plates = sliced
    figures = [s for s, _ in plates]
    files: list[tuple[str, Callable[[], bytes]]] = [(f"{SLICING_FOLDER}{s.gcode}", partial(bytes, g))
                                                    for s, g in plates]
    files += [(f"{SLICING_FOLDER}slicing.json", partial(slicing_json, figures, version)),
              (f"{SLICING_FOLDER}README.md", lambda: slicing_md(figures, spec, version).encode())]
    folder = _into(out_dir, slicing_scope, lambda folder: write_files(files, folder, _progress(progress)))
    return folder / SLICING_FOLDER.rstrip("/")


BASE_TYPE = "alternating"  # every type of the comparison rides the APR's base: its hubs, drive and mass


def compare(spec: Spec, types: tuple[str, ...] | None = None, progress: Progress | None = None,
            mujoco: bool = True) -> list:
    """The wheel types of the paper's Fig. 1 at the spec's diameter, by their contact traces
    and, with mujoco=True, by their chassis's vibration in MuJoCo on the APR's base."""
    from dataclasses import replace

    from omniwheel.checks.compare import compare_types
    from omniwheel.wheel.registry import WHEEL_TYPES

    say = _progress(progress)
    results = compare_types(spec, tuple(types or WHEEL_TYPES), say)
    builds = {}
    for kind in WHEEL_TYPES:  # the types the pipeline builds: their parts and mass
        if kind in (types or WHEEL_TYPES) or (mujoco and kind == BASE_TYPE):
            say(f"building the {kind} wheel")
            made = build(spec.replace(wheel__type=kind), progress=say, strict=False, simulated=False)
            if made.refused is not None:  # a wheel of rollers alone: its parts and mass would be a part of it
                why = made.refused
                raise DesignError(f"the {kind} wheel", f"compare cannot weigh or simulate it, since it cannot be "
                                  f"built: {why.constraint}: {why.detail}", why.keys, why.shortfall)
            builds[kind] = made
    results = [replace(r, parts=sum(p.quantity for p in builds[r.type].parts),
                       mass_kg=builds[r.type].assembly.mass_properties().mass_kg) if r.type in builds else r
               for r in results]
    if not mujoco:
        return results
    from omniwheel.sim.files import simulator
    from omniwheel.sim.types_base import type_base, vibration

    base = simulator(builds[BASE_TYPE]).description
    shaken = []
    for r in results:
        say(f"the {r.type} wheels on a base in MuJoCo")
        scene = type_base(r.wheel, base)
        shaken.append(replace(r, scene=scene[:2],
                              mujoco=vibration(r.wheel, base, spec.checks.wheel_speed_rpm, scene)))
    return shaken


def write_compare(results: list, spec: Spec, out_dir: str | Path | OutputFolder,
                  progress: Progress | None = None) -> Path:
    """Write DIR/compare (compare.md, compare.json, compare.html, traces.png, wheels.png, and mujoco/<type>/ with
    the scene each type's base ran in), leaving every other file as it is."""
    import functools
    import json

    from omniwheel.checks.compare import compare_md
    from omniwheel.export.page import page_html
    from omniwheel.export.plots import wheel_types_png
    from omniwheel.export.report import type_trace
    from omniwheel.export.type_pictures import wheel_types_picture
    from omniwheel.outputs import write_files

    doc = {"diameter_mm": spec.wheel.diameter, "width_mm": spec.wheel.width,
           "types": [{**r.to_dict(), "trace": type_trace(r)} for r in results]}
    page = (f"{spec.wheel.diameter:g} mm wheels, {spec.wheel.width:g} mm wide: " + ", ".join(r.type for r in results)
            + "; the numbers are compare.json's, the method compare.md's")
    traces = functools.cache(lambda: wheel_types_png({r.type: (r.wheel, r.trace) for r in results}))
    wheels = functools.cache(lambda: wheel_types_picture({r.type: r.wheel for r in results}))
    files = [("compare/compare.json", lambda: json.dumps(doc, indent=1) + "\n"),
             ("compare/compare.md", lambda: compare_md(results, spec)),
             ("compare/compare.html", lambda: page_html("omniwheel: the wheel types compared", doc, page, pictures=[
                 ("each type's contact trace, height and spectrum", traces()), ("the wheels", wheels())])),
             ("compare/traces.png", traces),
             ("compare/wheels.png", wheels)]
    for r in results:  # the bases MuJoCo ran, to open in its viewer or drive from one's own code
        if r.scene is not None:
            xml, meshes = r.scene
            files.append((f"compare/mujoco/{r.type}/scene.xml", lambda xml=xml: xml))
            files += [(f"compare/mujoco/{r.type}/{name}", lambda m=m: m) for name, m in meshes.items()]
    folder = _into(out_dir, compare_scope, lambda folder: write_files(files, folder, _progress(progress)))
    return folder / COMPARE_FOLDER.rstrip("/")


def write_sweep(rows: list[dict], keys: tuple[str, ...], scheduler: str, out_dir: str | Path | OutputFolder,
                progress: Progress | None = None) -> Path:
    """Write DIR/sweep.csv (one row per design) and DIR/sweep.html, leaving every other file as it is."""
    from omniwheel.export.sweep_page import sweep_csv, sweep_html
    from omniwheel.outputs import write_files

    files = [("sweep.csv", lambda: sweep_csv(rows)), ("sweep.html", lambda: sweep_html(rows, keys, scheduler))]
    return _into(out_dir, sweep_scope, lambda folder: write_files(files, folder, _progress(progress)))


def _into(out_dir, scope: Scope, work: Callable[[OutputFolder], Path]) -> Path:
    if isinstance(out_dir, OutputFolder):
        if out_dir.scope is not scope:
            raise ValueError("the output folder was opened for another command's files")
        return work(out_dir)
    with OutputFolder.open(out_dir, scope) as folder:
        return work(folder)
