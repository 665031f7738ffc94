"""Nothing broken is ever written: the last gate before files reach a user.

The spec's bounds keep every feature at least `MIN_FEATURE` thick, so a sound
spec gives sound parts; these checks are the second method: on the meshes and
mass properties themselves, and again on the bytes of every file, so that an
empty STL or a NaN in a simulator file cannot slip through whatever its cause.
"""

from __future__ import annotations

import re
import struct

import numpy as np

from omniwheel.assembly.wheel import Assembly
from omniwheel.core.errors import DesignError

_NOT_A_NUMBER = re.compile(rb"(?<![A-Za-z_])[-+]?(?:nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)
# a page's code and its base64 GLB are not numbers; its JSON blocks and its text are
_PAGE_CODE = re.compile(rb"<script(?![^>]*application/json)[^>]*>.*?</script>", re.DOTALL)
_TEXT = (".json", ".xml", ".urdf", ".sdf", ".yaml", ".csv", ".md", ".html", ".dxf", ".obj", ".toml")


def _first_not_a_number(data: bytes) -> re.Match | None:
    """`_NOT_A_NUMBER`'s first match: the pattern tried only where its letters are (a scan
    of every byte by the pattern took most of the check's time on the build's 10 MB)."""
    low = data.lower()
    at = {tok: low.find(tok) for tok in (b"nan", b"inf")}
    while (live := [p for p in at.values() if p >= 0]):
        p = min(live)
        found = _NOT_A_NUMBER.search(data, max(0, p - 1), p + 16)  # a sign before, "infinity" and one after
        if found and found.start() <= p:  # one further on is judged at its own letters
            return found
        for tok, q in at.items():
            if q == p:
                at[tok] = low.find(tok, p + 1)
    return None


def assert_sound_parts(assembly: Assembly) -> None:
    """Every part non-empty, closed and of positive volume; every mass property finite."""
    for p in assembly.parts:
        mesh = p.mesh
        what = f"part {p.name}"
        if len(mesh.faces) == 0:
            raise DesignError(what, "its mesh is empty: a feature of the spec is too small to build")
        if not np.isfinite(mesh.vertices).all():
            raise DesignError(what, "its mesh has coordinates that are not finite numbers")
        if not mesh.is_watertight:
            raise DesignError(what, "its mesh is not closed: a feature of the spec is too small to build")
        if not (mesh.volume > 0 and p.exact_volume_mm3 > 0):
            raise DesignError(what, f"its volume is {p.exact_volume_mm3:.3g} mm3: a feature of the spec is too "
                              "small to build")
    for pl in assembly.placements:
        mp = assembly.placement_mass(pl)
        if not (mp.mass_kg > 0 and np.isfinite(mp.com_m).all() and np.isfinite(mp.inertia_kg_m2).all()):
            raise DesignError(f"part {pl.part.name}", "its mass properties are not finite")


def assert_sound_file(name: str, data: bytes) -> None:
    """A file's bytes before it is written: an STL has triangles with finite
    coordinates, a text file no NaN or infinity where a number should be."""
    if not data:
        raise DesignError(f"file {name}", "would be empty")
    if name.endswith(".stl"):
        if len(data) < 84:
            raise DesignError(f"file {name}", "is not a whole STL file")
        (count,) = struct.unpack_from("<I", data, 80)
        if count == 0 or len(data) != 84 + 50 * count:
            raise DesignError(f"file {name}", f"would hold {count} triangles")
        rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                            offset=84)
        if not np.isfinite(rec["v"]).all():
            raise DesignError(f"file {name}", "would hold coordinates that are not finite numbers")
    elif name.endswith(_TEXT):
        if name.endswith(".html"):
            data = _PAGE_CODE.sub(lambda m: b"\n" * m.group().count(b"\n"), data)  # lines kept for the message
        bad = _first_not_a_number(data)
        if bad:
            line = data.count(b"\n", 0, bad.start()) + 1
            raise DesignError(f"file {name}", f"would hold {bad.group().decode()!r} on line {line} "
                              "where a number should be")
