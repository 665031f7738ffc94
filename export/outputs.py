"""Everything `omniwheel build` writes, staged in a sibling folder and moved into
place only when complete, so that a failed run leaves no partial output and an
existing output folder is replaced only by a finished one."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable, TYPE_CHECKING

from .pictures import rollers_png
from .stl import stl_bytes

if TYPE_CHECKING:
    from ..pipeline import BuildResult


def layout_json(result: "BuildResult") -> str:
    doc = {"spec": result.spec.to_dict(), "layout": result.layout.to_dict(),
           "parts": [{"name": p.name, "part_number": p.part_number, "title": p.title,
                      "material": p.material, "quantity": p.quantity,
                      "file": f"parts/{p.name}.stl", "triangles": len(p.mesh.faces),
                      "volume_mm3": round(p.volume_mm3, 4),
                      "exact_volume_mm3": round(p.exact_volume_mm3, 4)} for p in result.parts]}
    return json.dumps(doc, indent=2) + "\n"


def write_outputs(result: "BuildResult", out_dir: Path,
                  progress: Callable[[str], None] | None = None) -> Path:
    say = progress or (lambda _msg: None)
    out_dir = out_dir.resolve()
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", suffix=".partial", dir=out_dir.parent))
    try:
        (stage / "parts").mkdir()
        say("writing layout.json")
        (stage / "layout.json").write_text(layout_json(result), encoding="utf-8")
        for p in result.parts:
            say(f"writing parts/{p.name}.stl")
            (stage / "parts" / f"{p.name}.stl").write_bytes(stl_bytes(p.mesh, p.name))
        say("rendering rollers.png")
        (stage / "rollers.png").write_bytes(rollers_png(result))
        _replace_dir(stage, out_dir)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    return out_dir


def _replace_dir(stage: Path, target: Path) -> None:
    os.chmod(stage, 0o755)
    if target.exists():
        old = target.with_name(f".{target.name}.old-{os.getpid()}")
        os.rename(target, old)
        os.rename(stage, target)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.rename(stage, target)
