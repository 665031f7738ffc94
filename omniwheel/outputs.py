"""Everything `omniwheel build` writes, made in the output folder's staging
folder and put in place only when complete (see `omniwheel.core.outdir`), so that a
failed run leaves no partial output and replaces nothing but its own files."""

from __future__ import annotations

import functools
import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from omniwheel.checks.integrity import assert_sound_file
from omniwheel.checks.report import PAPER_MASS_KG
from omniwheel.core.errors import OutputError
from omniwheel.core.interrupts import checkpoint
from omniwheel.core.outdir import Entry, OutputFolder
from omniwheel.core.parallel import Tasks, beside
from omniwheel.export.guide import output_readme
from omniwheel.export.prepared import Prepared
from omniwheel.export.render import pyplot

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult
    from omniwheel.export.report import ReportPage


def layout_json(result: BuildResult) -> str:
    doc = {"spec": result.spec.to_dict(), "layout": result.layout.to_dict(),
           "parts": [{"name": p.name, "part_number": p.part_number, "title": p.title,
                      "material": p.material, "quantity": p.quantity,
                      "file": f"parts/{p.name}.stl", "triangles": len(p.mesh.faces),
                      "volume_mm3": round(p.volume_mm3, 4),
                      "exact_volume_mm3": round(p.exact_volume_mm3, 4)} for p in result.parts]}
    return json.dumps(doc, indent=2) + "\n"


def assembly_json(result: BuildResult) -> str:
    """Every placed part with its pose and mass properties, the wheel's totals,
    and every pair the interference check measured."""
    asm = result.assembly
    wheel = asm.mass_properties()
    doc = {
        "units": {"pose": "mm (4x4, part frame to wheel frame)", "mass": "kg", "com": "m", "inertia": "kg m^2"},
        "wheel": {**wheel.to_dict(), "paper_mass_kg": PAPER_WHEEL_MASS_KG},
        "hub": {"plate_radius_mm": result.structure.hub.plate_radius,
                "nearest_roller_at_plate_face_mm": result.structure.hub.nearest_roller_mm},
        **result.layout.wheel_type.carrier_json(result.structure),
        "axles": {k: {"diameter_mm": a.diameter, "length_mm": a.length, "split": a.split}
                  for k, a in result.structure.axles.items()},
        "rotation": {k: rotation_dict(a.rotation) for k, a in result.structure.axles.items()},
        "placements": [{"name": pl.name, "part": pl.part.name, "part_number": pl.part.part_number,
                        "material": pl.part.material, "body": pl.body,
                        "pose": [[round(float(c), 9) for c in row] for row in pl.pose],
                        **asm.placement_mass(pl).to_dict()} for pl in asm.placements],
        "interference": result.interference.to_dict(),
    }
    return json.dumps(doc, indent=1) + "\n"


PAPER_WHEEL_MASS_KG = PAPER_MASS_KG


def rotation_dict(r) -> dict:
    """A roller's bearing, spacer, fits and axial chains, as assembly.json holds them."""
    b = r.bearing
    return {"bearing": None if b is None else {"name": b.name, "designation": b.designation, "d_mm": b.d,
                                               "D_mm": b.D, "B_mm": b.B, "C_kN": b.C_kN, "C0_kN": b.C0_kN},
            "seat": {"face_x_mm": r.face_x, "diameter_mm": 2 * r.seat_radius, "depth_mm": r.seat_depth,
                     "relief_diameter_mm": 2 * r.relief_radius},
            "spacer": {"bore_mm": r.spacer.bore, "outside_mm": r.spacer.outside, "thickness_mm": r.spacer.thickness},
            "face_gap_mm": r.face_gap,
            "fits": [f.to_dict() for f in r.fits],
            "chains": [c.to_dict() for c in (r.play, r.face_clearance, r.axle_float) if c is not None]}


PART_PICTURES = ("views/rollers.png", "views/wheel.png", "views/bracket.png", "views/side_plate.png", "views/section.png",
                 "views/base.png",
                 "assembly/exploded.png",
                 *(f"assembly/step_{k}.png" for k in range(1, 10)))
PAGE_FILES = ("report.json", "report.html")
HEAVY_PICTURES = {"assembly/exploded.png", "assembly/step_4.png", "assembly/step_5.png", "views/base.png"}


# the groups of files a build may leave out (`omniwheel build --without G`, or keep alone with
# `--only G`), by the start of their paths (a file in two groups is left out with either); what
# is in no group (the layout and assembly JSON, the parts' STL and list, the assembly's 3MF and
# GLB, the folder's guide) is always written
GROUPS: dict[str, tuple[str, ...]] = {
    "step": ("step/",),
    "drawings": ("drawings/",),
    "laser": ("laser/",),
    "turning": ("turning/",),
    "print": ("print/",),
    "pictures": ("views/", "assembly/exploded.png", "assembly/step_", "report_"),
    "report": ("report.json", "report.html"),
    "sim": ("sim/",),
    "sequence": ("assembly/assembly.md", "assembly/steps.json", "assembly/exploded.png", "assembly/step_"),
}


# the files that show the verdicts or the limits that only judge (`Spec.measured`): the rest of a
# build's files are the same for every value of those limits (tests/test_memo.py holds this)
JUDGED = ("layout.json", "report.json", "report.html", "report_tolerance.png")


# what `--only` may also name: the files a shop makes the wheel from, and those that show the proofs
BUNDLES: dict[str, tuple[str, ...]] = {"shop": ("step", "drawings", "laser", "turning", "print"),
                                       "proofs": ("report", "pictures", "sequence")}


def without_groups(without: tuple[str, ...] = (), only: tuple[str, ...] = ()) -> tuple[str, ...]:
    """The groups to leave out: `without`'s, or every group but `only`'s (a bundle its groups)."""
    named = {g for name in only for g in BUNDLES.get(name, (name,))}
    return tuple(g for g in GROUPS if g not in named) if only else tuple(without)


def write_outputs(result: BuildResult, folder: OutputFolder,
                  progress: Callable[[str], None] | None = None, without: tuple[str, ...] = (),
                  kept: dict[str, bytes] | None = None) -> Path:
    """Write the files of a build that the folder was opened for (its scope), less the
    groups `without` names, and put them in place only once every one of them is made
    and sound (which removes the left-out groups' files an earlier run wrote); a file
    in `kept` is written from the bytes given there."""
    say = progress or (lambda _msg: None)
    stage = folder.stage()
    skip = tuple(prefix for g in without for prefix in GROUPS[g])
    chosen = [(name, make) for name, make in all_files(result, skip, kept) if folder.scope(name)]
    for _, make in chosen:  # a page links to the files written with it
        if hasattr(make, "beside"):
            make.beside(tuple(n for n, _ in chosen))
    made = [(name, make) for name, make in chosen if not isinstance(make, Kept)]
    # forked workers make what takes longest while this process writes the other files, each
    # taking the next task of a list when it is free: first those that need nothing made here
    # (the STEP files, OCCT imported there; the drawings' PDF and SVG; the assembly's 3MF and
    # GLB), so that they start at once; then, once the pictures' geometry is made here
    # (manifold3d may not run in a forked worker) and matplotlib imported for all, the
    # pictures, the plots and the page (with the exploded view, whose layout it shares).
    # This process takes tasks of both lists once its own files are written; a task a
    # failed worker took is made here at the end.
    early, late = _tasks(made)
    pooled = {n for task in (*early, *late) for n, _ in task}
    lists: list[tuple[Tasks, list]] = []
    workers: list = []
    try:
        for tasks, prepared in ((early, False), (late, True)):
            if prepared:
                for _, make in made:
                    if isinstance(make, Prepared):
                        make.prepare()
                if late:
                    pyplot()
            queue = Tasks(len(tasks))
            lists.append((queue, tasks))
            workers += [beside(_drain, queue, tasks, stage) for _ in range(min(WORKERS, len(tasks)))]
        written = _write([f for f in chosen if f[0] not in pooled], stage, say)
        if late:
            say(f"drawing {sum(len(t) for t in late)} pictures and pages")
        for queue, tasks in reversed(lists):
            written.update(_drain(queue, tasks, stage))
        for w in workers:
            written.update(w.result())
        missing = [f for task in (*early, *late) for f in task if f[0] not in written]
        written.update(_write(missing, stage, say))
    except BaseException:
        for w in workers:
            w.kill()  # before the staging folder goes: no worker may write into it after
        raise
    finally:
        for queue, _ in lists:
            queue.close()
    checkpoint()
    say(f"putting {len(written)} files in place")
    folder.commit(written)
    return folder.path


WORKERS = 2  # forked for each of the two lists of tasks: with this process, more than the cores measured, none idle


def _tasks(made: list) -> tuple[list[list], list[list]]:
    """The files made by whichever process is free, as tasks (files made together), dearest
    first: those that need nothing prepared here, and those that do."""
    named = dict(made)

    def task(*names: str) -> list:
        return [(n, named[n]) for n in names if n in named]

    step = task(*(n for n in named if n.startswith("step/")))
    rendered = task(*(n for n in named if n.startswith("drawings/") and n.endswith((".pdf", ".svg"))))
    early = [t for t in (step, rendered, task("assembly/wheel.3mf"), task("assembly/wheel.glb")) if t]
    pictures = [n for n in PART_PICTURES if n in named and n != "assembly/exploded.png"]
    pictures.sort(key=lambda n: n not in HEAVY_PICTURES)  # the wheel-sized first
    plots = task(*(n for n in named if n.endswith(".png") and n not in PART_PICTURES))
    late = [t for t in (task("assembly/exploded.png", *PAGE_FILES), plots, *(task(n) for n in pictures)) if t]
    return early, late


def _drain(queue: Tasks, tasks: list, stage: Path) -> dict[str, Entry]:
    """Tasks of `tasks` taken from `queue` until none is left, written into `stage`."""
    written: dict[str, Entry] = {}
    while (k := queue.take()) is not None:
        written.update(_write(tasks[k], stage, None))
    return written


def write_files(files, folder: OutputFolder, progress: Callable[[str], None] | None = None) -> Path:
    """Write (name, maker) pairs into the folder's staging area, then put them in place together."""
    written = _write(files, folder.stage(), progress or (lambda _msg: None))
    checkpoint()
    folder.commit(written)
    return folder.path


class Kept:
    """A file's bytes as an earlier build made them, sound then (`assert_sound_file`)."""

    def __init__(self, data: bytes) -> None:
        self.data = data

    def __call__(self) -> bytes:
        return self.data


def _write(files, stage: Path, say) -> dict[str, Entry]:
    written = {}
    for name, make in files:
        if say:
            say(f"writing {name}")
        path = stage / name
        path.parent.mkdir(parents=True, exist_ok=True)
        data = make()
        data = data if isinstance(data, bytes) else data.encode("utf-8")
        if not isinstance(make, Kept):
            assert_sound_file(name, data)
        try:
            path.write_bytes(data)
        except OSError as exc:
            raise OutputError(stage.parent.parent, f"cannot write {name}: {exc.strerror or exc}; nothing was "
                              "changed") from None
        written[name] = Entry.of(data)
    return written


def all_files(result: BuildResult, skip: tuple[str, ...] = (),
              kept: dict[str, bytes] | None = None) -> list[tuple[str, Callable[[], bytes | str]]]:
    """(relative path, function making its bytes) of every file a build writes, in order,
    less those under the folders in `skip`; with `kept` (every file but the JUDGED ones, as a
    build of the same measured spec and `skip` made them), those and the judged ones made anew."""
    if kept:
        return [(n, Kept(b)) for n, b in kept.items()] + [(n, make) for n, make in judged_files(result)
                                                            if not n.startswith(skip)]
    files = [(n, make) for n, make in _files(result) if not n.startswith(skip)]
    names = [n for n, _ in files] + ["README.md"]
    return files + [("README.md", lambda: output_readme(names))]


def _page(result: BuildResult) -> tuple[Any, Any, Any, ReportPage]:
    """What the report page shares with the pictures: the preview meshes, the section, the
    exploded view's layout (python-fcl, made once for its picture and the page by the worker
    drawing both), and the page itself."""
    from omniwheel.export.assembly_doc import exploded_offsets
    from omniwheel.export.pictures import _preview_meshes, display_meshes, preview_solids
    from omniwheel.export.report import ReportPage
    from omniwheel.export.views import SectionPicture, section_loops

    preview = functools.cache(lambda: preview_solids(result))
    # the page draws the mid-plane's cut of whatever was built (the rollers alone, where no carrier
    # could be designed); the section picture, a close-up of a junction's carrier, needs one
    loops = functools.cache(lambda: section_loops(result))
    section = functools.cache(lambda: SectionPicture(result, loops())) if result.structure is not None else None
    exploded = (functools.cache(lambda: exploded_offsets(result, scale=1.0, meshes={
        n: m for n, (m, _) in _preview_meshes(result, preview()).items()})) if result.sequence is not None else None)
    page = ReportPage(result, lambda: display_meshes(preview()), loops, exploded)
    return preview, section, exploded, page


def _plots(result: BuildResult) -> list[tuple[str, Callable[[], bytes]]]:
    from omniwheel.export.plots import contact_png, height_png, spectrum_png, tolerance_png
    from omniwheel.export.report import PLOTS

    makers: tuple[Callable[[BuildResult], bytes], ...] = (height_png, contact_png, spectrum_png, tolerance_png)
    return [(name, functools.partial(make, result)) for (name, _), make in zip(PLOTS, makers)]


def judged_files(result: BuildResult):
    """The files that show the verdicts (JUDGED): all a build makes when it keeps the rest."""
    _, _, _, page = _page(result)
    yield "layout.json", lambda: layout_json(result)
    yield "report.json", page.json_file
    yield "report.html", page.html_file
    yield from ((n, make) for n, make in _plots(result) if n.startswith(JUDGED))


def _files(result: BuildResult):
    """(relative path, function making its bytes), in the order they are written (each
    exporter imported here: a build whose files are kept needs few of them)."""
    from omniwheel.export.assembly_doc import assembly_md, steps_json
    from omniwheel.export.drawings import drawing_files
    from omniwheel.export.gltf import glb_bytes
    from omniwheel.export.pictures import exploded_scene, group_scene, picture, rollers_scene, wheel_scene
    from omniwheel.export.printing import plan_plates, plate_3mf
    from omniwheel.export.step import step_files
    from omniwheel.export.stl import stl_bytes
    from omniwheel.export.tables import bom_csv
    from omniwheel.export.threemf import threemf_bytes
    from omniwheel.export.views import base_scene
    from omniwheel.sim.files import sim_files

    asm = result.assembly
    st = result.structure
    wtype = result.layout.wheel_type
    yield "layout.json", lambda: layout_json(result)
    yield "assembly.json", lambda: assembly_json(result)
    for p in result.parts:
        yield f"parts/{p.name}.stl", (lambda p=p: stl_bytes(p.mesh, p.name))
    yield from step_files(result)  # OCCT is imported only when one of them is made
    yield from drawing_files(result)
    yield "assembly/wheel.3mf", lambda: threemf_bytes(asm)
    yield "assembly/wheel.glb", lambda: glb_bytes(asm)
    yield from result.layout.making.shop_files(result)  # the laser's and the lathe's files, as its way makes it
    for plate in plan_plates(result):
        yield f"print/{plate.file_name}", (lambda plate=plate: plate_3mf(plate, result))
    yield "parts.csv", lambda: bom_csv(result)
    preview, section, exploded, page = _page(result)
    yield "report.json", page.json_file
    yield "report.html", page.html_file
    yield from _plots(result)
    yield from sim_files(result)
    yield "views/rollers.png", picture(lambda: rollers_scene(result, preview()))
    yield "views/wheel.png", picture(lambda: wheel_scene(result, preview()))
    yield wtype.carrier_view, picture(lambda: wtype.carrier_scene(result, preview()))
    if st is not None:
        yield "views/section.png", picture(section)
        yield "views/base.png", picture(lambda: base_scene(result, preview()))
    if result.sequence is not None:
        yield "assembly/steps.json", lambda: steps_json(result)
        yield "assembly/assembly.md", lambda: assembly_md(result)
        yield "assembly/exploded.png", picture(lambda: exploded_scene(result, preview(), exploded))
        groups = list(dict.fromkeys(s.move.group for s in result.sequence.steps))
        for k, g in enumerate(groups, start=1):
            yield f"assembly/step_{k}.png", picture(lambda g=g: group_scene(result, preview(), g))
