"""report.json and report.html: every check, readable without the code, and the
page that shows them beside the wheel in 3D.

report.json is the one home of the page's numbers: the page carries it whole in
a JSON block and draws its charts and panels from it, so nothing is typed twice.
Beside the checks it holds the series the charts draw (decimated so that every
dip survives), each part's shop data and the checks that concern it, and what
the 3D view needs: which placed part is which, the exploded view's offsets and
the least running clearance's two nearest points.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from omniwheel.core.versions import versions
from omniwheel.export.prepared import Prepared
from omniwheel.wheel.making import PLATE_PARTS

if TYPE_CHECKING:
    from omniwheel.checks.result import BuildResult

PLOTS = (("report_height.png", "Wheel-centre height h(psi)"), ("report_contact.png", "Contact trace"),
         ("report_spectrum.png", "Vibration spectrum"), ("report_tolerance.png", "Tolerance Monte Carlo"))
OVERVIEW_BINS = 720  # a revolution's chart: per half degree, the least and the most height
ZOOM_DEG = 1.5  # either side of the first transition, every sample
CONTACT_POINTS = 1440
TOLERANCE_BINS = 60

# Which parts a check is about, by part-name prefix (a check on the whole wheel names none);
# the page lists a clicked part's checks from this, and the bodies a check's note names too
CHECK_PARTS = (
    (("rim_gap", "running_gap", "ripple", "transitions_per_rev", "lateral_offset", "rolling_radius", "fundamental",
      "velocity_jump", "pivot_acceleration", "roller_least_wall", "roller_neighbour", "contact_margin"), ("roller_",)),
    (("running_clearance",), ("roller_", *PLATE_PARTS)),
    (("bracket_",), ("bracket", "spider")),
    (("bolt_edge_distance", "laser_least_segment"), PLATE_PARTS),
    (("axial_play", "roller_face_clearance"), ("roller_", "bearing", "spacer", "bracket")),
    (("axle_",), ("axle_",)),
    (("pin_",), ("pin_",)),
    (("bearing_",), ("bearing",)),
    (("hub_",), ("hub_plate",)),
    (("side_plate",), ("side_plate",)),
    (("base_fastener",), ("bolt", "dowel", "bracket")),
    (("drive_",), ("boss",)),
)


def check_parts(name: str) -> list[str]:
    """The part-name prefixes a check concerns (empty: the whole wheel)."""
    return sorted({p for checks, parts in CHECK_PARTS if name.startswith(checks) for p in parts})


def _r(values, digits: int = 6) -> list:
    return [round(float(v), digits) for v in values]


def envelope(x: np.ndarray, y: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per bin of x (every sample in one, the bins as even as the count allows): its
    mean x, the least and the most y."""
    bins = min(bins, len(x))  # a coarse trace: a sample a bin
    starts = np.linspace(0, len(x), bins + 1).astype(int)[:-1]
    counts = np.diff(np.r_[starts, len(x)])
    return (np.add.reduceat(x, starts) / counts, np.minimum.reduceat(y, starts), np.maximum.reduceat(y, starts))


def type_trace(r, bins: int = OVERVIEW_BINS) -> dict:
    """A wheel type's trace (`checks.compare.TypeResult`) as the compare page draws it: per
    half degree of the wheel's angle, the least and the most height less R and lateral
    offset, so that no dip or swing is lost."""
    t = r.trace
    deg = np.degrees(t.psi_rad)
    psi, h_lo, h_hi = envelope(deg, (t.height_mm - r.wheel.running_radius_mm) * 1000, bins)
    _, l_lo, l_hi = envelope(deg, t.lateral_mm, bins)
    return {"psi_deg": _r(psi, 3), "height_lo_um": _r(h_lo, 4), "height_hi_um": _r(h_hi, 4),
            "lateral_lo_mm": _r(l_lo, 4), "lateral_hi_mm": _r(l_hi, 4)}


def series(result: BuildResult) -> dict:
    """What the report's charts draw, in the units they are drawn in."""
    rep = result.report
    R = result.layout.running_radius_mm
    deg = np.degrees(rep.trace.psi_rad)
    heights = {"exact": rep.trace.height_mm, "mesh": rep.mesh_height_mm, "sharp": rep.sharp.height_mm}
    overview = {}
    for name, h in heights.items():
        mid, lo, hi = envelope(deg, (h - R) * 1000, OVERVIEW_BINS)
        overview[name] = {"lo_um": _r(lo, 4), "hi_um": _r(hi, 4)}
    t0 = math.degrees(rep.trace.transitions[0].psi_rad)
    zoom = np.abs(deg - t0) <= ZOOM_DEG
    tr = rep.trace
    step = max(1, len(deg) // CONTACT_POINTS)
    keep = np.zeros(len(deg), dtype=bool)
    keep[::step] = True
    change = np.nonzero(tr.roller[1:] != tr.roller[:-1])[0]
    keep[change] = keep[np.minimum(change + 1, len(deg) - 1)] = True  # each stretch's ends
    kinds = np.array([r.kind for r in result.layout.rollers])
    v = rep.vibration
    top = min(len(v.spectrum_um) - 1, 12 * v.transitions_per_rev)
    out = {
        "running_radius_mm": R,
        "height": {"psi_deg": _r(mid, 4), **overview},
        "height_zoom": {"psi_deg": _r(deg[zoom], 5), "transition_deg": round(t0, 6),
                        "rollers": list(rep.trace.transitions[0].rollers),
                        **{name: _r((h[zoom] - R) * 1000, 5) for name, h in heights.items()}},
        "contact": {"psi_deg": _r(deg[keep], 4), "x_mm": _r(tr.contact_x_mm[keep], 5),
                    "roller": [int(i) for i in tr.roller[keep]], "kind": [str(k) for k in kinds[tr.roller[keep]]]},
        "spectrum": {"speed_rpm": v.speed_rpm, "order": [int(o) for o in v.spectrum_order[1:top + 1]],
                     "frequency_hz": _r(v.spectrum_order[1:top + 1] * v.speed_rpm / 60, 6),
                     "amplitude_um": _r(v.spectrum_um[1:top + 1], 6)},
    }
    tol = rep.tolerance
    if tol is not None:
        counts, edges = np.histogram(tol.ripple_um, bins=TOLERANCE_BINS)
        out["tolerance"] = {"samples": tol.samples, "seed": tol.seed, "bin_edges_um": _r(edges, 4),
                            "counts": [int(c) for c in counts],
                            "percentiles_um": {f"p{q}": round(tol.percentile(q), 4) for q in (50, 95, 99)},
                            "limit_p99_um": result.spec.checks.max_ripple_p99_um,
                            "nominal_um": round(rep.trace.ripple_mm * 1000, 4)}
    return out


def parts(result: BuildResult) -> list[dict]:
    """Each part as the parts list gives it, and the checks that concern it; then the bought
    items the assembly does not model (a key, a set screw, threadlocker), as parts.csv lists
    them, with no mass."""
    from omniwheel.export.tables import purchased_extras

    names = [c.name for c in result.report.checks]
    made = [{"name": p.name, "part_number": p.part_number, "title": p.title, "material": p.material,
             "quantity": p.quantity, "mass_g": round(1000 * p.mass_kg, 3),
             "checks": [n for n in names if any(p.name.startswith(pre) for pre in check_parts(n))]}
            for p in result.parts]
    bought: list[dict] = [] if result.structure is None else [
        {"name": e.name, "part_number": e.part_number, "title": e.description, "material": e.material,
         "quantity": e.quantity, "mass_g": None, "checks": [], "modelled": False} for e in purchased_extras(result)]
    return made + bought


def viewer(result: BuildResult, exploded: Callable[[], dict] | None) -> dict:
    """What the 3D view needs beyond the GLB: which placed part is which part and body,
    where the exploded view puts it, the mid-plane it is cut in, and the least running
    clearance's nearest points (the plate's from the exact check, the roller's the
    nearest point of its exact solid to it)."""
    asm = result.assembly
    offsets = exploded() if exploded is not None else {}
    placements = {pl.name: {"part": pl.part.name, "body": pl.body,
                            "exploded_mm": _r(offsets.get(pl.body, np.zeros(3)), 3)} for pl in asm.placements}
    out = {"frame": "GLB nodes are the placements; millimetres in the wheel frame (Z the wheel's axis)",
           "placements": placements, "section_z_mm": result.layout.rows[0].z_mm}
    if result.clearance is not None:
        least = result.clearance.least()
        points = None
        if least.point is not None:
            points = {"roller": _r(nearest_on_roller(result, least.roller, np.asarray(least.point)), 4),
                      "part": _r(least.point, 4)}
        out["least_clearance"] = {"roller": least.roller, "part": least.part, "distance_mm": least.distance_mm,
                                  "method": least.method, "points_mm": points}
    # every pair the interference check fails, where it found them to meet or come nearest (the
    # view marks each, and frames the one that overlaps most)
    out["interference"] = [{"a": p.a, "b": p.b, "overlap_mm3": round(p.overlap_mm3, 3),
                            "distance_mm": round(p.distance_mm, 4), "point_mm": _r(p.point_a, 3)}
                           for p in result.interference.failures if p.point_a is not None]
    return out


def nearest_on_roller(result: BuildResult, roller: str, point: np.ndarray) -> np.ndarray:
    """The point of a roller's exact solid nearest to a point outside it (wheel frame, mm):
    down the gradient of the meridian's distance field by the distance."""
    from omniwheel.rollers.clearance import Meridian, to_meridian

    r = next(r for r in result.layout.rollers if r.body == roller)
    meridian = Meridian.of(result.designs[r.kind])
    pose = r.pose()
    local = (np.linalg.inv(pose) @ np.r_[point, 1.0])[:3]
    h = 1e-6
    probe = local + np.vstack([np.zeros(3), h * np.eye(3), -h * np.eye(3)])
    d = meridian.distance(*to_meridian(probe))
    grad = (d[1:4] - d[4:7]) / (2 * h)
    q = local - d[0] * grad / np.linalg.norm(grad)
    return (pose @ np.r_[q, 1.0])[:3]


def report_dict(result: BuildResult, exploded: Callable[[], dict] | None = None) -> dict:
    rep = result.report
    v = rep.vibration
    return {
        **rep.to_dict(),
        "transitions": [{"psi_deg": round(t.psi_rad * 180 / 3.141592653589793, 6), "rollers": list(t.rollers),
                         "height_mm": t.height_mm} for t in rep.trace.transitions],
        "harmonics": [{"order": h.order, "frequency_hz": h.frequency_hz, "amplitude_um": h.amplitude_um}
                      for h in v.harmonics],
        "series": series(result),
        "parts": parts(result),
        "viewer": viewer(result, exploded),
        "spec": result.spec.to_dict(),
        "versions": versions(),  # what it was built with: releases change meshes and simulated values
    }


SECTION_POINTS = 240  # a section loop on the page: at most this many points (the drawing's are exact)


def _shapes(loops: list[np.ndarray]) -> list[dict]:
    """Loops as filled shapes: each outer loop (counter-clockwise) with the holes inside it."""
    from omniwheel.core.meshing import inside_loops, polygon_area

    def thin(p):
        return _r2(p[::max(1, -(-len(p) // SECTION_POINTS))])

    outers = [(p, polygon_area(p)) for p in loops if polygon_area(p) > 0]
    shapes = [{"outer": thin(p), "holes": []} for p, _ in outers]
    for hole in (p for p in loops if polygon_area(p) < 0):
        around = [k for k, (p, _) in enumerate(outers) if inside_loops(hole[:1], [p])[0]]
        if around:  # the innermost loop round it: the least area
            shapes[min(around, key=lambda k: outers[k][1])]["holes"].append(thin(hole))
    return shapes


def _r2(p: np.ndarray) -> list:
    return [[round(float(x), 3), round(float(y), 3)] for x, y in p]


class ReportPage:
    """report.json and report.html from one report dict.  prepare() makes what needs
    manifold3d (the display meshes' GLB, the section's faces) in this process; the
    rest may be made by a forked worker, the exploded view's offsets shared with the
    picture that worker also draws."""

    def __init__(self, result: BuildResult, display_meshes: Callable[[], dict] | None = None,
                 section_loops: Callable[[], list] | None = None, exploded: Callable[[], dict] | None = None) -> None:
        self.result = result
        self._display, self._loops, self._exploded = display_meshes, section_loops, exploded
        self._glb: bytes | None = None
        self._section: list | None = None
        self._dict: dict | None = None
        self.beside: tuple[str, ...] = ("report.json",)  # the files written with the page, for its links
        self.json_file = Prepared(self.prepare, lambda _: self.json())
        self.html_file = Prepared(self.prepare, lambda _: self.html())
        self.html_file.beside = self.set_beside  # type: ignore[attr-defined]  # omniwheel.outputs tells it

    def set_beside(self, names: tuple[str, ...]) -> None:
        self.beside = tuple(names)

    def prepare(self) -> None:
        from omniwheel.export.gltf import glb_bytes
        from omniwheel.export.views import _colour

        if self._glb is None and self._display is not None:
            self._glb = glb_bytes(self.result.assembly, self._display())
        if self._section is None and self._loops is not None:
            self._section = [{"placement": name, "part": part, "colour": "#%02x%02x%02x" % tuple(
                int(255 * c) for c in _colour(part)), "shapes": _shapes(loops)} for name, part, loops in self._loops()]

    def data(self) -> dict:
        if self._dict is None:
            self._dict = report_dict(self.result, self._exploded)
        return self._dict

    def json(self) -> str:
        return json.dumps(self.data(), indent=2) + "\n"

    def html(self) -> str:
        from omniwheel.export.page import page_html

        self.prepare()
        lay = self.result.layout
        sub = (f"{2 * lay.running_radius_mm:g} mm wheel, " + " + ".join(f"{lay.ring.per_kind} {k.plural}"
                                                                         for k in lay.ring.kinds)
               + f", {lay.spec.wheel.cover:g} mm cover, {lay.spec.rollers.edge_fillet:g} mm edge fillets; "
               "the numbers are report.json's, the spec it ran on too")
        spec = lay.spec
        title = (f"omniwheel report: {spec.wheel.type} wheel, {2 * lay.running_radius_mm:g} mm, "
                 f"{spec.wheel.making}")
        return page_html(title, self.data(), sub, glb=self._glb, geometry={"section": self._section or []},
                         provenance=provenance(spec, self.beside))


# what the page links to beside it, in this order, where the build wrote them
LINKS = (("README.md", "every file of the build"), ("report.json", "report.json"), ("parts.csv", "parts list"),
         ("layout.json", "layout.json"), ("assembly/assembly.md", "assembly steps"), ("step/", "STEP"),
         ("drawings/", "drawings"), ("sim/README.md", "simulator files"))


def provenance(spec, beside: tuple[str, ...]) -> dict:
    """The page's header facts: the spec's text and its SHA-256 (the hash of that text, so
    that two pages of one spec carry one hash), when it was written, the command that builds
    the spec again, and links to the files written with it."""
    import hashlib

    from omniwheel.wheel.spec import spec_to_toml

    text = spec_to_toml(spec)
    files = [[path, label] for path, label in LINKS
             if any(n == path or (path.endswith("/") and n.startswith(path)) for n in beside)]
    return {"spec_sha256": hashlib.sha256(text.encode()).hexdigest(), "spec_toml": text, "files": files,
            "written_utc": written_utc(), "command": f"omniwheel build --spec {SPEC_FILE}", "spec_file": SPEC_FILE}


SPEC_FILE = "spec.toml"  # what the page saves its spec as, for the command that builds it again


def written_utc() -> str:
    """The minute a page is written, UTC; SOURCE_DATE_EPOCH's where it is set, as reproducible
    builds set it, so that two builds of one spec can write the same bytes."""
    import os
    import time

    epoch = os.environ.get("SOURCE_DATE_EPOCH", "")
    when = int(epoch) if epoch.isdigit() else time.time()
    return time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(when))
