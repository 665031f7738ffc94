"""`omniwheel`: the command line, a thin layer over `omniwheel.pipeline`."""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

from omniwheel.core import interrupts, parallel
from omniwheel.core.errors import OmniwheelError, SpecError, printable
from omniwheel.core.outdir import Entry

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3
# `build --without/--only`: omniwheel.outputs.GROUPS's names, here so that --help imports no exporter
FILE_GROUPS = ("step", "drawings", "laser", "turning", "print", "pictures", "report", "sim", "sequence")
# `build --only` also takes these bundles of groups (omniwheel.outputs.BUNDLES)
FILE_BUNDLES = ("shop", "proofs")
# design's bounds: a sample's closed forms take milliseconds and a try is a whole build, so these keep
# its work to minutes (a billion samples once asked for 44.7 GiB before any work)
DESIGN_SAMPLES_MOST, DESIGN_TRIES_MOST = 65_536, 64
NOTE_CHARS = 240  # of a failed check's note on its line: what failed and where


def _command(sub, name: str, help: str, out: str | None = None, out_help: str = "") -> argparse.ArgumentParser:
    """A subcommand taking a spec (--spec, --set), --quiet, and an output folder if `out`."""
    p = sub.add_parser(name, help=help)
    _spec_args(p)
    if out is not None:
        p.add_argument("--out", metavar="DIR", default=out, help=f"output folder (default: ./{out}){out_help}")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors and results asked for")
    p.add_argument("--no-cache", action="store_true", help="make every result again instead of taking the ones "
                   "kept by the content that made them (omniwheel cache info)")
    return p


def _scheduler_arg(p) -> None:
    p.add_argument("--scheduler", metavar="ADDRESS", help="run the tolerance Monte Carlo's seeded chunks on Dask: "
                   "local (a cluster on this machine's cores), local:N, or a scheduler's address such as "
                   "tcp://10.0.0.5:8786; the samples, and so the percentiles, are the same as in one process")


def _spec_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--spec", metavar="FILE", help="TOML spec file (default: the APR wheel)")
    p.add_argument("--set", metavar="KEY=VALUE", action="append", default=[], dest="overrides",
                   help="override one key, e.g. --set rollers.big.length=67.5 (repeatable)")


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line, like every other refusal (exit 2)."""

    def error(self, message: str):
        sys.stderr.write(f"omniwheel: {printable(message, 300)} (see '{self.prog} --help')\n")
        sys.exit(EXIT_BAD_INPUT)


class _Version(argparse.Action):
    """`--version` with the libraries' releases beside omniwheel's: what a bug report needs."""

    def __call__(self, parser, namespace, values, option_string=None):
        from omniwheel.core.versions import version_text

        print(version_text())
        parser.exit()


def parser() -> argparse.ArgumentParser:
    ap = _Parser(
        prog="omniwheel",
        description="Parametric CAD, manufacturing and verification of omnidirectional wheels. "
                    "Defaults: the 300 mm wheel of the Assistant Personal Robot (APR).")
    ap.add_argument("--version", action=_Version, nargs=0,
                    help="print the versions of omniwheel, Python and the libraries it runs on, and exit")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    sub.add_parser("spec", help="print the spec as TOML (loads back to the same spec)")
    _spec_args(sub.choices["spec"])
    kept = sub.add_parser("cache", help="the results kept by the content that made them (pictures, drawings, "
                          "proofs, MuJoCo runs): 'info' says where and how much, 'clear' deletes them and nothing else")
    kept.add_argument("action", choices=["info", "clear"])
    p = _command(sub, "build", "build the wheel, check it and write every file to DIR", out="out",
                 out_help="; it must be new, empty, or one omniwheel wrote, and only omniwheel's own files "
                          "in it are replaced, once the build has succeeded")
    _scheduler_arg(p)
    groups = FILE_GROUPS
    p.add_argument("--without", choices=groups, action="append", default=[], metavar="GROUP",
                   help="leave a group of files out (repeatable): " + ", ".join(groups) + "; its files an "
                        "earlier build wrote in DIR are removed, so none is left stale (docs/shop-files.md)")
    p.add_argument("--only", choices=groups + FILE_BUNDLES, action="append", default=[], metavar="GROUP",
                   help="write only these groups (repeatable), besides the files in none; or a bundle: shop "
                        "(step, drawings, laser, turning, print), proofs (report, pictures)")
    p = _command(sub, "bench", "time every stage, check and export at three mesh tolerances; print the "
                 "table and the speed budgets")
    p.add_argument("--repeat", type=int, default=3, metavar="N", help="best of N runs for the fast stages")
    p.add_argument("--fast", type=int, metavar="N", help="instead: time the fast path over N designs round the "
                   "APR's, in this process and on Dask with 1 and 2 workers (designs per second per core, speed-up)")
    p.add_argument("--budgets", action="store_true", help="instead: measure only the speed budgets, beside the "
                   "floor processes (a minute or two)")
    p.add_argument("--scaling", action="store_true", help="instead: time and peak memory of the build against its "
                   "triangles, at three mesh tolerances and for 7 to 12 pairs (a few minutes)")
    p.add_argument("--check", action="store_true", help="with the budgets only: exit 1 when one is missed by more "
                   "than 20 %% (scaled to this machine by its floor)")
    p.add_argument("--quick", action="store_true", help="with --check: one run of each, and fail only a budget "
                   "missed twice over or, while it is missed, twice as far as last recorded (CI)")
    p.add_argument("--page", nargs="?", const="", metavar="DIR", help="instead: time opening DIR/report.html (a "
                   "fresh default build's without DIR) in headless Chromium, --repeat times in one browser "
                   "(needs chromium, chromium-driver and selenium)")
    p = _command(sub, "export", "write one group of files: 'sim' writes DIR/sim (MJCF, URDF, SDF, a ROS 2 "
                 "description package, a Gazebo model, OpenUSD, collision hulls, wheel.json), replacing only "
                 "omniwheel's files there", out="out")
    p.add_argument("what", choices=["sim"], help="what to export")
    p = _command(sub, "check", "run every check and write report.json and report.html to DIR; exit 0 when "
                 "all pass, 1 when one fails, 2 for bad input", out="report")
    p.add_argument("--speed", metavar="SPEED", help="wheel speed for the vibration figures, e.g. 45rpm or "
                   "0.7m/s (default: checks.wheel_speed_rpm)")
    _scheduler_arg(p)
    p = _command(sub, "simulate", "run the paper's experiments in MuJoCo (8 straight runs of 1000 mm, a "
                 "rotation, 8 curved runs) through its encoders and PI loops, measure what each collision "
                 "model (sim.collision) costs, and write DIR/simulation (validation.json, README.md, pictures); "
                 "exit 1 when a run misses the paper's bounds", out="out",
                 out_help="; only omniwheel's files in DIR/simulation are replaced")
    p.add_argument("--experiment", choices=["validation", "rotation", "curve", "collision", "all"], default="all",
                   help="which runs (default: all)")
    p = _command(sub, "compare", "compare the wheel types of the paper's Fig. 1 (alternating, single-row, "
                 "double-row, mecanum) at the spec's diameter by their 3-D contact traces, and write DIR/compare "
                 "(compare.md, compare.json, traces.png)", out="out",
                 out_help="; only omniwheel's files in DIR/compare are replaced")
    p.add_argument("--types", metavar="LIST", default="alternating,single-row,double-row,mecanum",
                   help="comma-separated types to compare (default: all four)")
    p.add_argument("--no-mujoco", action="store_true", help="leave out the chassis vibration in MuJoCo")
    p = _command(sub, "slice", "slice the build's print plates in PrusaSlicer at the spec's printer settings "
                 "(print.*) and write DIR/slicing (README.md with the slicer's time and filament a plate, "
                 "slicing.json, the G-code)", out="out",
                 out_help="; only omniwheel's files in DIR/slicing are replaced")
    p.add_argument("--slicer", metavar="PATH", help="PrusaSlicer's command (default: prusa-slicer on PATH)")
    p = _command(sub, "design", "find the roller sizes left free (the big and small rollers' diameters and lengths, "
                 "the cups' radius and depth; for wheel.type=mecanum or double-row the sizes that type declares) "
                 "for the keys stated with --set or --spec: a fast search without meshing, then whole builds; write "
                 "the design as a spec to FILE, or say which constraint stops it and the nearest requirement that "
                 "passes (exit 1)")
    p.add_argument("--out", metavar="FILE", default="design.toml", help="where the design's spec goes (default: "
                   "./design.toml); a file there that omniwheel did not write is left as it is")
    p.add_argument("--goal", choices=("ripple", "gap", "mass"), default="ripple",
                   help="what the design makes least: the ripple (default), the rim gap, or the rollers' mass")
    p.add_argument("--samples", type=int, default=256, metavar="N", help="points of the fast search (default 256)")
    p.add_argument("--tries", type=int, default=8, metavar="N",
                   help="candidates built at most before the search gives up (default 8)")
    p = _command(sub, "sweep", "evaluate every design of a grid (or a sample of it) on Dask workers, by the fast "
                 "path (every check that needs no mesh) or by the whole build (--full), and write DIR/sweep.csv (a row per design: inputs, every check, pass or fail, the "
                 "active constraint) and DIR/sweep.html (feasibility map, Pareto front); exit 0 when it ran",
                 out="sweep", out_help="; only sweep.csv and sweep.html are replaced")
    p.add_argument("--grid", metavar="KEY=START:STOP:STEP|a,b,c", action="append", default=[],
                   help="a swept key (repeatable), e.g. --grid wheel.pairs=6,7,8 --grid rollers.big.length=60:70:2")
    p.add_argument("--samples", type=int, metavar="N", help="evaluate N designs drawn from the grid (seeded by "
                   "tolerances.seed) instead of all of them")
    p.add_argument("--scheduler", metavar="ADDRESS", default="local", help="local (default: a cluster on this "
                   "machine's cores), local:N, or a Dask scheduler's address such as tcp://10.0.0.5:8786")
    p.add_argument("--full", action="store_true", help="evaluate each design by the whole build (meshes, "
                   "interference, the assembly sequence: seconds a design) instead of the fast path")
    return ap


def console() -> None:
    """The `omniwheel` command: main(), then an exit that no late signal can turn
    into a traceback (the files and the messages are done by then)."""
    interrupts.install()
    code = main()
    interrupts.hold()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (OSError, ValueError):  # a closed pipe: the exit code still tells
        code = code or EXIT_INTERNAL
    # every file is closed and every worker reaped; the interpreter's own
    # teardown would restore the default handlers and could be killed half-way
    os._exit(code)


# Dask's loggers at ERROR (distributed.config's defaults set "distributed.client" and
# "distributed.gc" apart from "distributed"; a dotted name can only be given as a literal)
DASK_QUIET = {"DASK_LOGGING": repr({"distributed": "error", "distributed.client": "error", "distributed.gc": "error"})}


def main(argv: list[str] | None = None) -> int:
    previous = interrupts.install()  # first: an interrupt from here on is never lost
    state = _State()
    try:
        args = parser().parse_args(argv)
        if getattr(args, "quiet", False):
            warnings.simplefilter("ignore")  # numerical warnings are not results
            # nor are Dask's own log lines, here or in its workers (which read the
            # environment when they import it)
            os.environ.update(DASK_QUIET)
        return _run(args, state)
    except KeyboardInterrupt as exc:
        return _interrupted(getattr(exc, "signum", signal.SIGINT), state)
    except OmniwheelError as exc:
        if interrupts.received():  # the error came of the interrupt (a file cut short, say)
            return _interrupted(interrupts.received(), state)
        print(f"omniwheel: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # a bug, not bad input: one line, the traceback on request
        if interrupts.received():  # e.g. a library that turned the interrupt into an ImportError
            return _interrupted(interrupts.received(), state)
        if os.environ.get("OMNIWHEEL_DEBUG"):
            raise
        print(f"omniwheel: internal error ({exc.__class__.__name__}: {printable(str(exc), 200)}); "
              f"{state.outcome()}. Set OMNIWHEEL_DEBUG=1 to see where.", file=sys.stderr)
        return EXIT_INTERNAL
    finally:
        parallel.stop_all()
        interrupts.restore(previous)


def _design(args: argparse.Namespace, spec, say) -> int:
    from omniwheel.design import check_out, design, stated_keys, write_design

    for name, most in (("samples", DESIGN_SAMPLES_MOST), ("tries", DESIGN_TRIES_MOST)):
        if not 1 <= getattr(args, name) <= most:
            raise SpecError(f"--{name}", getattr(args, name), f"must be a whole number from 1 to {most}")
    check_out(args.out)  # refused before any work
    result = design(spec, stated_keys(args.spec, args.overrides), args.goal, args.samples, args.tries, progress=say)
    if result.spec is None:
        print(f"omniwheel: no design found: {result.reason}; {result.nearest}", file=sys.stderr)
        return EXIT_CHECK_FAILED
    path = write_design(result, args.out)
    for key in result.free:
        print(f"{key} = {result.spec.get(key):g}")
    print(f"{result.goal}: {result.goal_value:.4g}; active: {'; '.join(result.active) or 'none'}")
    print(f"design in  {_shown(path)}")
    return EXIT_OK


def _shown(path: object) -> str:
    """A path as a message or a summary shows it: its control and bidirectional characters
    escaped, so that a folder's name cannot drive the terminal or forge a line."""
    return printable(str(path), PATH_CHARS)


PATH_CHARS = 300  # longest path a message shows whole


def _interrupted(signum: int, state: _State) -> int:
    print(f"omniwheel: interrupted by {signal.Signals(signum).name}; {state.outcome()}", file=sys.stderr)
    return 128 + signum


class _State:
    """What a run has done to its output folder, so that a message about an
    interrupt or an error can say truthfully what the folder now holds."""

    def __init__(self) -> None:
        self.folder = None

    def outcome(self) -> str:
        f = self.folder
        if f is None:
            return "nothing written"
        if f.committed:
            return f"{_shown(f.given)} holds the complete new files (they were in place before it stopped)"
        if f.partial:
            return f"{_shown(f.given)} holds some new files beside old ones, all listed in its manifest: run again"
        return f"nothing written: {_shown(f.given)} is as it was"


def _cache(action: str) -> int:
    from omniwheel.core import memo

    if action == "clear":
        n, size = memo.clear()
        print(f"{n} kept results deleted ({size / 1e6:.1f} MB) from {_shown(memo.cache_dir())}")
    else:
        found = memo.entries()
        size = sum(p.stat().st_size for p in found)
        print(f"{len(found)} kept results, {size / 1e6:.1f} MB, in {_shown(memo.cache_dir())} (at most "
              f"{memo.cap_mb():g} MB; {'off' if not memo.enabled() else 'on'})")
    return EXIT_OK


def _run(args: argparse.Namespace, state: _State) -> int:
    from omniwheel.core import memo
    from omniwheel.wheel.spec import load_spec, spec_digest, spec_to_toml

    memo.check_settings()
    if args.command == "cache":
        return _cache(args.action)
    if getattr(args, "no_cache", False) or args.command == "bench":  # the bench times what is made
        memo.disable()
    spec = load_spec(args.spec, args.overrides, geometry=args.command != "design")
    if args.command == "spec":
        sys.stdout.write(spec_to_toml(spec))
        return EXIT_OK

    from omniwheel import pipeline  # every import holds an interrupt until it is done (omniwheel.core.interrupts)

    interrupts.checkpoint()  # a library may have swallowed an interrupt while it was imported
    say = (lambda _m: None) if args.quiet else (lambda m: print(f"  .. {m}", file=sys.stderr))
    if args.command == "bench":
        from omniwheel.bench import format_tables, run_bench

        if args.repeat < 1:
            raise SpecError("--repeat", args.repeat, "must be a whole number >= 1")
        if args.fast is not None:
            from omniwheel.bench import fast_throughput, format_throughput

            if not 2 <= args.fast <= 75:
                raise SpecError("--fast", args.fast, "must be a whole number of designs from 2 to 75")
            print(format_throughput(fast_throughput(args.spec, tuple(args.overrides), args.fast, say=say)))
            return EXIT_OK
        if args.page is not None:
            from omniwheel.bench import page_open_seconds

            try:
                page, size, times, painted = page_open_seconds(Path(args.page) if args.page else None, args.repeat,
                                                               say=say)
            except (OSError, TimeoutError, RuntimeError) as exc:
                raise SpecError("--page", args.page or "(a default build)", str(exc)) from None
            print(f"{page.name}: {size / 1e6:.2f} MB; opened and drawn in headless Chromium in "
                  + ", ".join(f"{t:.2f}" for t in times) + f" s (best {min(times):.2f} s, median "
                  f"{sorted(times)[len(times) // 2]:.2f} s); first paint after "
                  + ", ".join(f"{t:.2f}" for t in painted) + f" s (median {sorted(painted)[len(painted) // 2]:.2f} s)")
            return EXIT_OK
        if args.scaling:
            from omniwheel.bench import format_scaling, run_scaling

            print(format_scaling(run_scaling(say=say)))
            return EXIT_OK
        if args.budgets or args.check:
            from omniwheel.bench import GROSS, SLACK, budgets_missed, format_budgets, run_budgets

            quick = args.quick and args.check  # one run of each: a gross regression shows anyway
            floors, results = run_budgets(args.spec, tuple(args.overrides), repeat=1 if quick else min(args.repeat, 2),
                                          say=say)
            print(format_budgets(floors, results))
            missed = budgets_missed(results, quick=args.quick)
            if args.check and missed:
                for r in missed:
                    slack = GROSS * max(1.0, r.budget.recorded) if args.quick else SLACK
                    print(f"omniwheel: budget missed: {r.budget.name}, {r.ratio:.2f} x what this machine's floor "
                          f"allows (more than {slack:g} x)", file=sys.stderr)
                return EXIT_CHECK_FAILED
            return EXIT_OK
        print(format_tables(run_bench(spec, repeat=args.repeat, say=say)))
        return EXIT_OK

    if args.command == "design":
        return _design(args, spec, say)
    if args.command == "build" and args.only and args.without:
        raise SpecError("--only", ",".join(args.only), "cannot be given with --without: name the groups to write "
                        "or the groups to leave out")
    from omniwheel.outputs import without_groups

    scheduler = getattr(args, "scheduler", None)
    if scheduler is not None:
        from omniwheel.distributed import check_address

        check_address(scheduler)
    if args.command == "check" and args.speed is not None:
        spec = spec.replace(checks__wheel_speed_rpm=_parse_speed(args.speed, spec))
    if args.command == "sweep":
        from omniwheel.sweep import parse_grid

        grid = parse_grid(args.grid)
        if args.samples is not None and args.samples < 1:
            raise SpecError("--samples", args.samples, "must be a whole number >= 1")
    slicer = None
    if args.command == "slice":
        from omniwheel.export.slicing import SLICER, slicer_path

        slicer = slicer_path(args.slicer)
        if slicer is None:
            raise SpecError("--slicer", args.slicer or SLICER, "must be PrusaSlicer's command, on PATH or as a path "
                            "(Debian: apt-get install prusa-slicer)")
    if args.command == "compare":
        from omniwheel.wheel.registry import WHEEL_TYPES

        types = tuple(t.strip() for t in args.types.split(",") if t.strip())
        bad = [t for t in types if t not in WHEEL_TYPES]
        if bad or not types:
            raise SpecError("--types", args.types, f"must be a comma-separated list of {', '.join(WHEEL_TYPES)}")
    scope = {"export": pipeline.sim_scope, "check": pipeline.report_scope, "simulate": pipeline.simulation_scope,
             "compare": pipeline.compare_scope, "sweep": pipeline.sweep_scope,
             "slice": pipeline.slicing_scope}.get(args.command, pipeline.build_scope)
    with pipeline.output_folder(args.out, scope) as folder:  # refused here, before any work
        state.folder = folder
        folder.made_from(spec_digest(spec), replaces_stale=scope is pipeline.build_scope)
        if folder.stale:
            say(f"{len(folder.stale)} files of other commands made from another spec ({_shown(folder.stale[0])}"
                f"{' and more' if len(folder.stale) > 1 else ''}) are dropped with the old build")
        if args.command == "sweep":
            from omniwheel.sweep import run_sweep

            rows = run_sweep(grid, (args.spec, tuple(args.overrides)), args.scheduler, args.samples,
                             spec.tolerances.seed, progress=say, method="build" if args.full else "fast")
            written = pipeline.write_sweep(rows, grid.keys, args.scheduler, folder, progress=say)
            interrupts.checkpoint()
            if not args.quiet:
                passed = sum(bool(r.get("passed")) for r in rows)
                print(f"{len(rows)} designs, {passed} pass; table in {_shown(written / 'sweep.csv')}")
            return EXIT_OK
        if args.command == "compare":
            results = pipeline.compare(spec, types, progress=say, mujoco=not args.no_mujoco)
            written = pipeline.write_compare(results, spec, folder, progress=say)
            interrupts.checkpoint()
            if not args.quiet:
                from omniwheel.checks.compare import compare_md

                print(compare_md(results, spec).split("\n\n")[2])
                print(f"results in  {_shown(written / 'compare.md')}")
            return EXIT_OK
        if args.command == "simulate":
            result = pipeline.build(spec, progress=say, simulated=False)
            experiments = None if args.experiment == "all" else (args.experiment,)
            sim = pipeline.simulate(result, experiments, progress=say)
            written = pipeline.write_simulation(sim, folder, progress=say)
            interrupts.checkpoint()
            if not args.quiet:
                print(simulation_table(sim))
                print(f"results in  {_shown(written / 'validation.json')}")
            for r in sim.runs:
                if r.misses:
                    print(f"omniwheel: {r.plan.name} misses the paper's bounds: {', '.join(r.misses)}",
                          file=sys.stderr)
            for r in sim.real_runs:
                if r.misses:
                    print(f"omniwheel: {r.plan.name}, with a real robot's errors, misses the paper's bounds: "
                          f"{', '.join(r.misses)}", file=sys.stderr)
            if any(m.startswith("position_mm") for r in sim.runs + sim.real_runs for m in r.misses):
                m = sim.description.drive
                print(f"omniwheel: where a run ends: the gearbox's friction holds each wheel up to the paper's "
                      f"PI's dead band, T_c / KI' = {m.dead_band:.3f} rad "
                      f"({m.dead_band * sim.description.wheel_radius_m * 1e3:.0f} mm at the rim), short of its set "
                      f"travel (validation.json: \"stopping\", each run's wheel_shortfall_rad)", file=sys.stderr)
            return EXIT_OK if sim.passed else EXIT_CHECK_FAILED
        if args.command == "slice":  # the plates need the parts, not the sequence's sweep or MuJoCo
            result = pipeline.build(spec, progress=say, simulated=False, swept=False)
            assert slicer is not None  # found before the folder was opened
            sliced = pipeline.slice_plates(result, slicer, progress=say)
            written = pipeline.write_slicing(sliced, spec, folder, progress=say)
            interrupts.checkpoint()
            if not args.quiet:
                from omniwheel.export.slicing import slicing_md

                text = slicing_md([s for s, _ in sliced[1]], spec, sliced[0])
                print(text[text.index("| plate"):].rstrip())
                print(f"G-code in  {_shown(written)}")
            return EXIT_OK
        if args.command == "export":
            result = pipeline.build(spec, progress=say, simulated=False)
            written = pipeline.write_sim(result, folder, progress=say)
            interrupts.checkpoint()
            if not args.quiet:
                print(f"simulator descriptions in {_shown(written)}")
            return EXIT_OK
        if args.command == "check":
            result = pipeline.build(spec, progress=say, strict=False, scheduler=scheduler)
            written = pipeline.write_report(result, folder, progress=say)
            outcome = _outcome(result, written, with_summary=False)
        else:
            written, outcome = _build_command(spec, folder, say, without_groups(tuple(args.without),
                                                                              tuple(args.only)), scheduler)
    return _told(args, written, outcome)


@dataclass(frozen=True)
class _Outcome:
    """What a build or check prints and how it exits: all a kept build needs of its result."""

    summary: str  # the parts table and gaps, less the line naming the folder
    table: str
    failures: tuple[str, ...]
    passed: bool


def _outcome(result, written: Path, with_summary: bool) -> _Outcome:
    fails = tuple(f"omniwheel: check failed: {c.name} = {c.value:g} {c.unit} (limit {c.limit})"
                  + (f": {printable(c.note, NOTE_CHARS)}" if c.note else "") for c in result.report.failures)
    body = summary(result, written).rsplit("\n", 1)[0] if with_summary else ""
    return _Outcome(body, check_table(result.report), fails, result.report.passed)


def _told(args: argparse.Namespace, written: Path, outcome: _Outcome) -> int:
    interrupts.checkpoint()
    if not args.quiet:
        if outcome.summary:
            print(f"{outcome.summary}\nwritten to  {_shown(written)}")
            print()
        print(outcome.table)
        if (written / "report.html").is_file():  # not with --only shop, say
            print(f"report in   {_shown(written / 'report.html')}")
    for line in outcome.failures:
        print(line, file=sys.stderr)
    return EXIT_OK if outcome.passed else EXIT_CHECK_FAILED


def _build_command(spec, folder, say, without: tuple[str, ...], scheduler) -> tuple[Path, _Outcome]:
    """`omniwheel build`: its files and what it prints are kept whole by the spec and the
    groups left out (`omniwheel.core.memo`), so that the same spec again writes the kept
    files without building; the files that show no verdict (all but `outputs.JUDGED`) are
    kept by the spec less its judging limits too, so that a new limit makes only those
    again.  Under OMNIWHEEL_CACHE=verify it builds and compares."""
    from omniwheel import pipeline
    from omniwheel.core import memo
    from omniwheel.wheel.spec import spec_to_toml

    path = memo.entry_path("build-command", (spec_to_toml(spec), without, scheduler))
    unjudged_path = memo.entry_path("build-files", (spec_to_toml(spec.measured()), without, scheduler))
    kept = memo.lookup(path) if path is not None else memo.MISSING
    unjudged = memo.lookup(unjudged_path) if unjudged_path is not None else memo.MISSING
    if kept is not memo.MISSING and unjudged is not memo.MISSING and not memo.verifying():
        from omniwheel.outputs import Kept, write_files

        files = {**unjudged, **kept[0]}
        say(f"every file kept from a build of the same spec ({len(files)} files)")
        return write_files([(n, Kept(b)) for n, b in files.items()], folder, say), kept[1]
    # the chassis ripple in MuJoCo judges the simulator files' own model: a build that writes neither
    # them nor the report (`--only shop`) leaves it out, as `export sim` and `simulate` do
    simulated = not {"sim", "report"} <= set(without)
    if not simulated:
        say("the chassis ripple in MuJoCo left out: neither the simulator files nor the report are written")
    # the assembly sequence's sweep proves its instructions and the report's check: a build that
    # writes neither (`--only shop`) plans no sequence, and says so
    swept = not {"sequence", "report"} <= set(without)
    if not swept:
        say("the assembly sequence left out: neither its instructions nor the report are written")
    result = pipeline.build(spec, progress=say, scheduler=scheduler, simulated=simulated, swept=swept)
    reuse = unjudged if unjudged is not memo.MISSING and not memo.verifying() else None
    if reuse:
        say(f"{len(reuse)} files kept from a build that differs in its judging limits alone")
    written = pipeline.write(result, folder, progress=say, without=without, kept=reuse)
    outcome = _outcome(result, written, with_summary=True)
    if path is None or unjudged_path is None:
        return written, outcome
    files = {}
    for rel, entry in folder.manifest.files.items():  # what this build wrote, read back as it stands
        if not folder.scope(rel):
            continue
        data = (written / rel).read_bytes()
        if Entry.of(data) != entry:
            return written, outcome  # changed since: not kept
        files[rel] = data
    # the files that show no verdict kept once for every value of the judging limits, the rest by the spec
    from omniwheel.outputs import JUDGED

    alike = {n: b for n, b in files.items() if not n.startswith(JUDGED)}
    judged_files = {n: b for n, b in files.items() if n.startswith(JUDGED)}
    if reuse is None and unjudged is not memo.MISSING and not memo.same(alike, unjudged):  # verifying
        raise memo.StaleResult("the kept files differ from the ones made again with other judging limits")
    if kept is not memo.MISSING and not memo.same((judged_files, outcome), kept):
        raise memo.StaleResult("the kept build's files differ from the ones made again")
    if reuse is None:
        memo.keep(unjudged_path, alike)
    memo.keep(path, (judged_files, outcome))
    return written, outcome


def _parse_speed(text: str, spec) -> float:
    """'45rpm' or '0.7m/s' -> rpm (m/s through the nominal running radius)."""
    from omniwheel.wheel.spec import SPEED_RPM

    allowed = "must be a number followed by rpm or m/s, e.g. 45rpm or 0.7m/s"
    t = text.strip().lower().replace(" ", "")
    try:
        if len(t) > 40:
            raise ValueError
        if t.endswith("rpm"):
            rpm = float(t[:-3])
        elif t.endswith("m/s"):
            rpm = float(t[:-3]) / (spec.wheel.diameter / 2 * 1e-3) * 60 / (2 * math.pi)
        else:
            raise ValueError
    except ValueError:
        raise SpecError("--speed", text, allowed) from None
    if not (math.isfinite(rpm) and SPEED_RPM.admits(rpm)):
        raise SpecError("--speed", text, f"must be a finite speed of {SPEED_RPM.describe()} rpm "
                                          f"({rpm:g} rpm given)")
    return rpm


def simulation_table(sim) -> str:
    """The runs, and those again with a real robot's errors where they were run."""
    def rows(runs) -> list[str]:
        return [f"{r.plan.name:<18} {r.position_error_mm:7.1f} mm {r.odometry_error_mm:6.1f} mm "
                f"{r.heading_error_deg:+6.2f}° {r.odometry_heading_error_deg:+7.2f}°  "
                f"{'yes' if r.within_bounds else 'NO'}" for r in runs]

    out = [f"{'run':<18} {'true-plan':>10} {'odo-true':>9} {'heading':>8} {'odo head':>9}  within", *rows(sim.runs)]
    if sim.real_runs:
        out += ["with a real robot's errors (the encoders' noise, the rolling radii the tolerances allow, "
                "a rough floor: sim.robot_errors):", *rows(sim.real_runs)]
    return "\n".join(out)


def check_table(report) -> str:
    rows = [("check", "value", "unit", "limit", "")]
    for c in report.checks:
        rows.append((c.name, f"{c.value:.6g}", c.unit, c.limit or "", "" if c.limit is None else
                     ("pass" if c.passed else "FAIL")))
    widths = [max(len(r[i]) for r in rows) for i in range(5)]
    lines = ["  ".join(cell.rjust(w) if i == 1 else cell.ljust(w) for i, (cell, w) in enumerate(zip(r, widths)))
             for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    verdict = "all checks pass" if report.passed else f"{len(report.failures)} check(s) FAIL"
    left = [f"not evaluated: {what}: {why}" for what, why in report.not_evaluated]
    if left:
        verdict += f", {len(left)} not evaluated"
    return "\n".join(lines + left + [verdict])


def summary(result, out_dir: Path) -> str:
    lay = result.layout
    rows = [("part", "number", "qty", "triangles", "volume mm3", "exact mm3", "error", "watertight")]
    for p in result.parts:
        rows.append((p.name, p.part_number, str(p.quantity), str(len(p.mesh.faces)),
                     f"{p.volume_mm3:.1f}", f"{p.exact_volume_mm3:.1f}", f"{100 * p.volume_error:+.3f}%",
                     "yes" if p.mesh.is_watertight else "NO"))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths)))
             for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    lines += [
        "",
        f"rim gap     {lay.rim_gap_mm:.3f} mm ({math.degrees(lay.rim_gap_rad):.4f} deg)  "
        "metal end edges, chord on the metal envelope (the paper's 2.5 mm)",
        f"running gap {lay.running_gap_mm:.3f} mm ({math.degrees(lay.running_gap_rad):.4f} deg)  "
        "where the covered surfaces leave the running circle, fillets included",
        f"wheel mass  {result.assembly.mass_properties().mass_kg:.3f} kg (the paper's APR wheel: 2.6 kg)",
        _clearance_line(result),
        f"written to  {out_dir}",
    ]
    return "\n".join(lines)


def _clearance_line(result) -> str:
    rep = result.interference
    fits = [p for p in rep.pairs if p.rule == "fit"]
    verdict = "all pass" if rep.passed else f"{len(rep.failures)} FAIL"
    if result.clearance is None:
        least = rep.least("clearance")
        return (f"clearance   {least.distance_mm:.3f} mm least on the meshes, {least.a} / {least.b}; "
                f"{len(rep.pairs)} pairs, {len(fits)} designed fits, {verdict}")
    e = result.clearance.least()
    return (f"clearance   {e.distance_mm:.4f} mm least, exact, {e.roller} / {e.part} (limit "
            f"{result.spec.bracket.clearance:g} mm); on the meshes {len(rep.pairs)} pairs, "
            f"{len(fits)} designed fits, {verdict}")


if __name__ == "__main__":
    console()
