"""The one web page every report is written as: self-contained (its JavaScript,
styles, numbers and display meshes inline), so that it opens from the file system
with no network.  The page draws its sections from what its data holds:
`build` and `check` give report.json (checks, series, parts, the 3D view),
`compare` its types, `sweep` its rows.

The libraries are bundled from the npm registry by web/vendor/build.sh: Vega-Lite into
web/libs-charts.min.js, which every page holds, and three.js into web/libs-3d.min.js, which
only a page that draws the wheel in 3D holds; their licences are in web/LICENSES.txt.
"""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Sequence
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
              pictures: Sequence[tuple[str, bytes]] = (), provenance: dict | None = None) -> str:
    """The page: `data` drawn as its sections, `glb` the wheel to show in 3D (with
    `geometry`: what the view draws beside it), `pictures` (caption, PNG bytes) to show
    under it, inline (a page copied on its own keeps them), `provenance` what the page
    was made from (its spec, the spec's hash, the files beside it) for its header.

    What needs neither JavaScript nor WebGL is in the HTML itself: the wheel's mid-plane
    section as an SVG (the 3D view replaces it where WebGL draws) and, for a browser
    without JavaScript, the checks as a plain table."""
    page = {"title": title, "subtitle": subtitle,
            "pictures": [[f"omniwheel-picture-{k}", caption] for k, (caption, _) in enumerate(pictures)],
            "provenance": provenance or {}}
    blocks = _json_block("omniwheel-page", page) + _json_block("omniwheel-data", data)
    for k, (_, png) in enumerate(pictures):  # as the wheel's GLB is: bytes, not numbers
        blocks += (f'<script type="application/octet-stream" id="omniwheel-picture-{k}">'
                   f'{base64.b64encode(png).decode("ascii")}</script>\n')
    if glb is not None:
        blocks += _json_block("omniwheel-geometry", geometry or {})
        blocks += (f'<script type="application/octet-stream" id="omniwheel-glb">'
                   f'{base64.b64encode(glb).decode("ascii")}</script>\n')
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>{html.escape(title)}</title>
<style>{_asset("page.css")}</style></head>
<body><header id="head"></header><main id="main">{_noscript(title, subtitle, data)}{_still(geometry, _failing(data))}</main>
{blocks}<script>{_asset("libs-charts.min.js")}</script>
{f'<script>{_asset("libs-3d.min.js")}</script>' if glb is not None else ""}
<script>{_asset("page.js")}</script>
</body></html>
"""


def _failing(data: dict) -> set[str]:
    """The placements whose bodies a failing check names in its note (as the page's script
    finds them: the body's name as a whole word)."""
    import re

    notes = [c.get("note") or "" for c in data.get("checks") or [] if c.get("limit") is not None and not c["passed"]]
    placements = (data.get("viewer") or {}).get("placements") or {}
    return {name for name, p in placements.items()
            if any(re.search(rf"\b{re.escape(p['body'])}\b", note) for note in notes)}


def _still(geometry: dict | None, failing: frozenset[str] | set[str] = frozenset()) -> str:
    """The wheel's mid-plane section (wheel frame, mm, y up) as an inline SVG: what the
    page shows of the wheel where no WebGL draws it, the parts a failing check names in red."""
    items = (geometry or {}).get("section") or []
    points = [xy for item in items for shape in item["shapes"] for xy in shape["outer"]]
    if not points:
        return ""
    xs, ys = [x for x, _ in points], [y for _, y in points]
    pad = 0.02 * max(max(xs) - min(xs), max(ys) - min(ys))
    x0, y0, w, h = min(xs) - pad, -max(ys) - pad, max(xs) - min(xs) + 2 * pad, max(ys) - min(ys) + 2 * pad

    def loop(p: list) -> str:  # to 0.05 mm: far under a pixel of the picture
        return "M" + " L".join(f"{x:.2f} {-y:.2f}".replace(".00", "") for x, y in p) + " Z"

    def path(item: dict) -> str:
        d = " ".join(loop(p) for shape in item["shapes"] for p in [shape["outer"], *shape["holes"]])
        bad = item["placement"] in failing
        look = 'fill="#e5534b" class="failing"' if bad else f'fill="{html.escape(item["colour"])}"'
        return f'<path d="{d}" {look} data-placement="{html.escape(item["placement"])}"/>'

    paths = "".join(path(item) for item in items)
    return (f'<figure id="still"><svg xmlns="http://www.w3.org/2000/svg" viewBox="{x0:.3f} {y0:.3f} {w:.3f} {h:.3f}" '
            f'role="img" aria-label="the wheel cut at its mid-plane" fill-rule="evenodd" stroke="#1f2328" '
            f'stroke-width="{w / 1500:.4f}">{paths}</svg>'
            '<figcaption>The wheel cut at its mid-plane, every part in its place (the 3D view draws here where '
            'the browser has WebGL).</figcaption></figure>\n')


def _noscript(title: str, subtitle: str, data: dict) -> str:
    """The checks as a plain table, for a browser that runs no JavaScript."""
    checks = data.get("checks") or []
    rows = "".join(
        f'<tr class="{"info" if c.get("limit") is None else "pass" if c["passed"] else "fail"}">'
        f'<td>{html.escape(c["name"])}</td><td class="num">{html.escape(_number(c.get("value")))}</td>'
        f'<td>{html.escape(str(c.get("unit") or ""))}</td><td>{html.escape(str(c.get("limit") or ""))}</td>'
        f'<td>{"" if c.get("limit") is None else "pass" if c["passed"] else "FAIL"}</td>'
        f'<td class="note">{html.escape(str(c.get("note") or ""))}</td></tr>'
        for c in sorted(checks, key=lambda c: bool(c["passed"])))
    rows += "".join(f'<tr class="skipped"><td>{html.escape(c["checks"])}</td><td></td><td></td><td></td>'
                    f'<td>not evaluated</td><td class="note">{html.escape(c["why"])}</td></tr>'
                    for c in data.get("not_evaluated") or [])
    table = ("<table><thead><tr><th>check</th><th>value</th><th>unit</th><th>limit</th><th></th><th>what it is"
             f"</th></tr></thead><tbody>{rows}</tbody></table>") if checks else ""
    said = "here are its checks, and its numbers are in report.json beside it" if checks else \
        "its numbers are in the JSON file beside it"
    return (f"<noscript><h1>{html.escape(title)}</h1><p>{html.escape(subtitle)}</p><p>This page draws its 3D view "
            f"and charts with JavaScript; {said}.</p>{table}</noscript>\n")


def _number(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else "" if value is None else str(value)
