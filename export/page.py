"""The one web page every report is written as: self-contained (its JavaScript,
styles, numbers and display meshes inline), so that it opens from the file system
with no network.  The page draws its sections from what its data holds:
`build` and `check` give report.json (checks, series, parts, the 3D view),
`compare` its types, `sweep` its rows.

The libraries (three.js, Vega-Lite) are bundled from the npm registry into
web/libs.min.js by web/vendor/build.sh; their licences are in web/LICENSES.txt.
"""

from __future__ import annotations

import base64
import html
import json
from functools import cache
from importlib import resources


@cache
def _asset(name: str) -> str:
    text = (resources.files(__package__) / "web" / name).read_text(encoding="utf-8")
    if "</script" in text.lower():  # it could not be inlined in a <script> element
        raise ValueError(f"web/{name} contains '</script'")
    return text


def _json_block(element_id: str, value) -> str:
    # "<" escaped, so that no text in the data can end the element
    text = json.dumps(value, separators=(",", ":")).replace("<", "\\u003c")
    return f'<script type="application/json" id="{element_id}">{text}</script>\n'


def page_html(title: str, data: dict, subtitle: str = "", glb: bytes | None = None, geometry: dict | None = None,
              pictures: list[tuple[str, str]] = ()) -> str:
    """The page: `data` drawn as its sections, `glb` the wheel to show in 3D (with
    `geometry`: what the view draws beside it), `pictures` (relative path, caption)
    the PNGs beside the page to show under it."""
    page = {"title": title, "subtitle": subtitle, "pictures": [list(p) for p in pictures]}
    blocks = _json_block("omniwheel-page", page) + _json_block("omniwheel-data", data)
    if glb is not None:
        blocks += _json_block("omniwheel-geometry", geometry or {})
        blocks += (f'<script type="application/octet-stream" id="omniwheel-glb">'
                   f'{base64.b64encode(glb).decode("ascii")}</script>\n')
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>{html.escape(title)}</title>
<style>{_asset("page.css")}</style></head>
<body><header id="head"></header><main id="main"></main>
<noscript><p>This report draws itself with JavaScript; its numbers are in the JSON block below and beside it.</p></noscript>
{blocks}<script>{_asset("libs.min.js")}</script>
<script>{_asset("page.js")}</script>
</body></html>
"""
