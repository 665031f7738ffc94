"""The report page: what it carries (checked against the files and the geometry
beside it), and the page itself opened from disk in headless Chromium."""

from __future__ import annotations

import base64
import csv
import io
import json
import os
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
import trimesh
from browser import browser as start_browser
from browser import chart_rows, errors, open_page, wait

BLOCK = re.compile(r'<script type="application/(json|octet-stream)" id="([\w-]+)">(.*?)</script>', re.DOTALL)


def blocks(page: str) -> dict[str, str]:
    return {name: text for _, name, text in BLOCK.findall(page)}


@pytest.fixture(scope="module")
def page(default_out) -> str:
    return (default_out / "report.html").read_text(encoding="utf-8")


def test_the_page_carries_report_json_whole(default_out, page):
    data = json.loads(blocks(page)["omniwheel-data"])
    assert data == json.loads((default_out / "report.json").read_text())


def test_the_page_needs_no_network_and_is_a_few_mb(page):
    assert len(page.encode()) < 5e6
    # no element of the page loads anything: no script, stylesheet, image or frame from a file or elsewhere
    markup = re.sub(r"(<script[^>]*>).*?</script>", r"\1", page, flags=re.DOTALL)
    assert not re.search(r"<(script|link|img|iframe)[^>]+(src|href)=", markup)
    # the page, its data, its geometry, the GLB, the charts' and the 3D view's libraries, its code
    assert markup.count("<script") == 7


def test_a_page_that_draws_no_wheel_in_3d_holds_no_three_js():
    """three.js is 0.68 MB of the 1.56 MB of libraries: the compare, sweep and validation pages,
    which have no GLB, leave it out (their charts are drawn in Chromium by their own tests)."""
    from omniwheel.export.page import _asset, page_html

    three, charts = _asset("libs-3d.min.js"), _asset("libs-charts.min.js")
    plain, wheel = page_html("t", {"checks": []}), page_html("t", {"checks": []}, glb=b"glTF")
    assert charts in plain and charts in wheel
    assert three not in plain and three in wheel
    assert len(plain) < len(wheel) - len(three) + 1000


def test_the_display_glb_is_the_assembly_decimated(default_out, default_build, page):
    glb = base64.b64decode(blocks(page)["omniwheel-glb"])
    shown = trimesh.load(io.BytesIO(glb), file_type="glb")
    full = trimesh.load(default_out / "assembly" / "wheel.glb")
    placements = {pl.name for pl in default_build.assembly.placements}
    nodes = {n for n in shown.graph.nodes_geometry}
    assert nodes == placements
    assert sum(len(g.faces) for g in shown.geometry.values()) < 0.25 * sum(len(g.faces) for g in full.geometry.values())
    # each shown part lies where the shop's does: the same placed bounds within the preview's tolerance
    for name in ("roller_big_cover_00", "bracket_03", "hub_plate_a"):
        a = shown.geometry[shown.graph[name][1]].bounds
        b = full.geometry[full.graph[name][1]].bounds
        assert np.allclose(a, b, atol=0.2), name


def test_the_least_clearance_marker_spans_the_least_clearance(default_build, page):
    data = json.loads(blocks(page)["omniwheel-data"])
    lc = data["viewer"]["least_clearance"]
    least = min(default_build.clearance.pairs, key=lambda p: p.distance_mm)
    assert (lc["roller"], lc["part"]) == (least.roller, least.part)
    a, b = (np.array(lc["points_mm"][k]) for k in ("roller", "part"))
    # the two points: the plate's from the exact check, the roller's from fcl on its mesh
    assert np.linalg.norm(a - b) == pytest.approx(least.distance_mm, abs=2 * default_build.spec.mesh.tolerance)
    # the plate's point is on the plate's surface
    body = default_build.assembly.body(lc["part"])
    local = np.linalg.inv(body.pose) @ np.r_[b, 1.0]
    assert trimesh.proximity.signed_distance(body.mesh, [local[:3]])[0] == pytest.approx(0, abs=0.02)


def test_the_height_chart_keeps_every_dip(default_build, page):
    s = json.loads(blocks(page)["omniwheel-data"])["series"]
    rep = default_build.report
    R = default_build.layout.running_radius_mm
    for name, h in (("exact", rep.trace.height_mm), ("mesh", rep.mesh_height_mm), ("sharp", rep.sharp.height_mm)):
        assert min(s["height"][name]["lo_um"]) == pytest.approx((h.min() - R) * 1000, abs=1e-4)
        assert max(s["height"][name]["hi_um"]) == pytest.approx((h.max() - R) * 1000, abs=1e-4)
    t = s["tolerance"]
    assert sum(t["counts"]) == rep.tolerance.samples
    assert t["bin_edges_um"][0] == pytest.approx(rep.tolerance.ripple_um.min(), abs=1e-4)


def test_each_part_carries_the_parts_list_and_its_checks(default_out, page):
    data = json.loads(blocks(page)["omniwheel-data"])
    with open(default_out / "parts.csv", newline="") as f:
        bom = {r["name"]: r for r in csv.DictReader(f)}
    assert sorted(p["name"] for p in data["parts"]) == sorted(bom)  # every row of parts.csv, the bought too
    for p in data["parts"]:
        row = bom[p["name"]]
        assert (p["part_number"], p["material"]) == (row["part_number"], row["material"])
        if row["mass_each_g"]:
            assert p["mass_g"] == pytest.approx(float(row["mass_each_g"]), abs=0.05)
        else:  # bought and not modelled
            assert p["mass_g"] is None and row["stock"] == "purchased"
    by = {p["name"]: set(p["checks"]) for p in data["parts"]}
    assert {"bracket_least_web", "bracket_finger_static", "running_clearance"} <= by["bracket"]
    assert {"bearing_static", "bearing_life_L10"} <= by["bearing_big"] & by["bearing_small"]
    assert "wheel_mass" not in by["bracket"]


def test_the_section_caps_are_the_mid_plane_cut(default_build, page):
    """The page's filled section (decimated loops less their holes) against manifold's cut
    area of the same part, a second method: the bracket's and the hub plate's cut."""
    import manifold3d as m3

    geo = json.loads(blocks(page)["omniwheel-geometry"])
    z = default_build.layout.rows[0].z_mm + 1e-3

    def area(loop):
        p = np.asarray(loop)
        return 0.5 * abs(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))

    checked = []
    for item in geo["section"]:
        if item["placement"] not in ("bracket_00", "roller_big_00"):
            continue
        checked.append(item["placement"])
        pl = next(p for p in default_build.assembly.placements if p.name == item["placement"])
        m = pl.part.mesh
        solid = m3.Manifold(m3.Mesh(vert_properties=np.asarray(m.vertices, dtype=np.float32),
                                    tri_verts=np.asarray(m.faces, dtype=np.uint32))).transform(pl.pose[:3, :])
        exact = solid.slice(z).area()
        shown = sum(area(s["outer"]) - sum(area(h) for h in s["holes"]) for s in item["shapes"])
        assert shown == pytest.approx(exact, rel=0.01), item["placement"]
    assert sorted(checked) == ["bracket_00", "roller_big_00"]


# --- in a real browser ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def browser():
    driver = start_browser()
    yield driver
    driver.quit()


def _canvas_pixels(driver) -> np.ndarray:
    from PIL import Image

    png = driver.find_element("id", "wheel3d").screenshot_as_png
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def _screenshot(driver, folder: Path, name: str) -> None:
    """The page as the test saw it; with OMNIWHEEL_SCREENSHOTS=DIR also into DIR (the README's pictures)."""
    driver.save_screenshot(str(folder / name))
    if os.environ.get("OMNIWHEEL_SCREENSHOTS"):
        shutil.copy(folder / name, Path(os.environ["OMNIWHEEL_SCREENSHOTS"]) / name)


def test_the_page_opens_from_disk_and_works(browser, default_out, tmp_path):
    from selenium.webdriver.common.action_chains import ActionChains

    open_page(browser, default_out / "report.html")
    assert errors(browser) == []

    # the wheel is drawn: most of the canvas is not its background
    px = _canvas_pixels(browser)
    background = np.array([0xf4, 0xf5, 0xf7])
    drawn = np.abs(px - background).sum(axis=2) > 30
    assert drawn.mean() > 0.2, drawn.mean()
    _screenshot(browser, tmp_path, "report_page.png")

    # a click on the nearest roller's cover names that roller, as parts.csv does
    covers = [f"roller_{k}_cover_{i:02d}" for i, k in ((i, ("big", "small")[i % 2]) for i in range(14))]
    points = {c: browser.execute_script(f"return omniwheel.viewer.screenPoint('{c}')") for c in covers}
    name = min(points, key=lambda c: points[c][2])
    x, y, _ = points[name]
    canvas = browser.find_element("id", "wheel3d")
    rect = browser.execute_script("const r = arguments[0].getBoundingClientRect(); return [r.left, r.top, r.width, r.height]",
                                  canvas)
    ActionChains(browser).move_to_element_with_offset(canvas, int(x - rect[0] - rect[2] / 2),
                                                      int(y - rect[1] - rect[3] / 2)).click().perform()
    picked = browser.execute_script("return omniwheel.state.picked")
    assert picked is not None, "the click picked nothing"
    with open(default_out / "parts.csv", newline="") as f:
        bom = {r["name"]: r for r in csv.DictReader(f)}
    part = picked["part"]
    assert part.startswith("roller_"), picked
    assert browser.find_element("id", "panel-part-number").text == bom[part]["part_number"]
    assert browser.find_element("id", "panel-material").text == bom[part]["material"]
    assert "ripple" in picked["checks"] and "roller_least_wall" in picked["checks"]

    # the exploded view: every part moves by its offset in report.json, and the picture changes
    data = json.loads((default_out / "report.json").read_text())["viewer"]["placements"]
    home = {n: browser.execute_script(f"return omniwheel.viewer.position('{n}')") for n in ("bearing_03_a", "bolt_05", "roller_big_cover_02")}
    browser.find_element("id", "toggle-exploded").click()
    wait(browser, "return omniwheel.state.settled === true")
    for n, p0 in home.items():
        p1 = browser.execute_script(f"return omniwheel.viewer.position('{n}')")
        assert np.allclose(np.subtract(p1, p0), data[n]["exploded_mm"], atol=1e-6), n
    moved = sum(np.linalg.norm(v["exploded_mm"]) > 5 for v in data.values())
    assert moved > 0.8 * len(data)
    _screenshot(browser, tmp_path, "report_page_exploded.png")
    px_exploded = _canvas_pixels(browser)
    assert np.abs(px_exploded - px).sum(axis=2).astype(bool).mean() > 0.05

    # back, then the section: the cut faces are shown
    browser.find_element("id", "toggle-exploded").click()
    wait(browser, "return omniwheel.state.settled === true")
    browser.find_element("id", "toggle-section").click()
    assert browser.execute_script("return omniwheel.state.section && omniwheel.viewer.capsShown() > 0")
    _screenshot(browser, tmp_path, "report_page_section.png")

    # a click on a check's row tints the parts its note names
    browser.find_element("css selector", "#checks tr[data-check='running_clearance']").click()
    body = {n: v["body"] for n, v in data.items()}
    assert {body[n] for n in browser.execute_script("return omniwheel.state.highlighted")} == {"roller_01", "bracket_01"}

    # a row of the parts list tints every placement of that part and names it in the panel
    browser.find_element("css selector", "#parts tr[data-part='bracket']").click()
    tinted = browser.execute_script("return omniwheel.state.highlighted")
    assert sorted(tinted) == sorted(n for n, v in data.items() if v["part"] == "bracket") and len(tinted) == 14
    assert browser.find_element("id", "panel-part-number").text == bom["bracket"]["part_number"]

    # every chart has data and drew marks from it
    charts = chart_rows(browser)
    assert set(charts) == {"height", "height-zoom", "contact", "spectrum", "tolerance"}
    assert all(n > 0 for n in charts.values())
    assert errors(browser) == []


def test_failing_checks_come_first_and_in_red(browser, default_out, tmp_path):
    from omniwheel.export.page import page_html

    data = json.loads((default_out / "report.json").read_text())
    last = data["checks"][-5]
    last.update(passed=False)
    data["passed"] = False
    path = tmp_path / "failing.html"
    path.write_text(page_html("a failing report", data), encoding="utf-8")
    open_page(browser, path)
    first = browser.find_element("css selector", "#checks tbody tr")
    assert first.get_attribute("data-check") == last["name"]
    assert first.get_attribute("class") == "fail"
    r, g, b = (int(v) for v in re.findall(r"\d+", first.value_of_css_property("background-color"))[:3])
    assert r > g + 10 and r > b + 10  # reddish
    assert "1 check(s) fail" in browser.find_element("id", "verdict").text
    assert errors(browser) == []


def test_a_wheel_without_plates_shows_its_rollers_and_no_toggle_it_cannot_honour(browser, default_out, tmp_path):
    """As `check` writes it for a design with no room for its plates: no sequence to explode
    along, no running clearance to mark."""
    from omniwheel.export.page import page_html

    page = (default_out / "report.html").read_text(encoding="utf-8")
    data = json.loads(blocks(page)["omniwheel-data"])
    viewer = data["viewer"]
    viewer.pop("least_clearance")
    for p in viewer["placements"].values():
        p["exploded_mm"] = [0.0, 0.0, 0.0]
    path = tmp_path / "rollers.html"
    path.write_text(page_html("rollers only", data, glb=base64.b64decode(blocks(page)["omniwheel-glb"]),
                              geometry={"section": []}), encoding="utf-8")
    open_page(browser, path)
    buttons = {b.get_attribute("id"): b for b in browser.find_elements("css selector", ".toolbar button")}
    assert not buttons["toggle-exploded"].is_enabled() and not buttons["toggle-least"].is_enabled()
    assert buttons["toggle-section"].is_enabled()
    assert "assembly sequence" in buttons["toggle-exploded"].get_attribute("title")
    assert browser.execute_script("return omniwheel.state.least") is False
    assert errors(browser) == []


def test_the_charts_envelope_keeps_every_sample():
    """Per bin the least and the most, against a loop over the bins; a count the bins do not divide included."""
    from omniwheel.export.report import envelope

    rng = np.random.default_rng(3)
    for n in (7200, 7211, 721):
        x, y = np.arange(n) * 0.05, rng.normal(size=n)
        mid, lo, hi = envelope(x, y, 720)
        edges = np.linspace(0, n, 721).astype(int)
        assert len(lo) == 720 and edges[-1] == n
        for k in range(720):
            seg = slice(edges[k], edges[k + 1])
            assert (lo[k], hi[k]) == (y[seg].min(), y[seg].max())
            assert mid[k] == pytest.approx(x[seg].mean())
    mid, lo, hi = envelope(np.arange(360.0), np.arange(360.0), 720)  # fewer samples than bins: one a bin
    assert list(lo) == list(hi) == list(mid) == list(np.arange(360.0))


@pytest.mark.slow
def test_the_coarsest_trace_allowed_gives_a_whole_report(tmp_path):
    """checks.trace_step_deg at its bound (1 deg: fewer samples than the charts' bins) once made
    the height plot fail; the report and its page are written, a sample a bin."""
    from omniwheel.pipeline import build, write_report
    from omniwheel.wheel.spec import load_spec

    result = build(load_spec(overrides=["checks.trace_step_deg=1.0", "tolerances.samples=200"]), simulated=False)
    out = write_report(result, tmp_path / "r")
    doc = json.loads((out / "report.json").read_text())
    assert doc["series"]["height"]["psi_deg"] == pytest.approx(list(np.arange(360.0)), abs=1e-9)
    assert (out / "report_height.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads(blocks((out / "report.html").read_text())["omniwheel-data"]) == doc


# --- where the page degrades: no WebGL, no JavaScript, a phone, a failing design ---------------

def _other_browser(**options):
    from omniwheel.core import browser as chromium

    why = chromium.missing()
    if why:
        pytest.skip(why + " (.ci/run installs them)")
    return chromium.start(**options)


def test_without_webgl_the_page_shows_its_checks_charts_and_the_wheel_as_a_picture(default_out, tmp_path):
    doc = json.loads((default_out / "report.json").read_text())
    driver = _other_browser(extra=("--disable-webgl", "--disable-3d-apis"))
    try:
        open_page(driver, default_out / "report.html")
        assert driver.execute_script("return omniwheel.state.view") == "still"
        assert "no WebGL" in driver.find_element("id", "no-webgl").text
        rows = driver.find_elements("css selector", "#checks tbody tr[data-check]")
        assert [r.get_attribute("data-check") for r in rows if r.get_attribute("class") == "fail"] == []
        assert len(rows) == len(doc["checks"])
        assert set(chart_rows(driver)) == {"height", "height-zoom", "contact", "spectrum", "tolerance"}
        # the picture is the mid-plane section: a path for every part the plane cuts, drawn on the page
        still = driver.find_element("id", "still")
        assert still.is_displayed() and still.size["width"] > 600 and still.size["height"] > 300
        cut = {p.get_attribute("data-placement") for p in still.find_elements("css selector", "path")}
        section = json.loads(blocks((default_out / "report.html").read_text())["omniwheel-geometry"])["section"]
        assert cut == {item["placement"] for item in section} and len(cut) > 14
        assert errors(driver) == []
        _screenshot(driver, tmp_path, "report_page_no_webgl.png")
    finally:
        driver.quit()


def test_without_javascript_the_page_lists_every_check(default_out):
    doc = json.loads((default_out / "report.json").read_text())
    driver = _other_browser(extra=("--blink-settings=scriptEnabled=false",))
    try:
        driver.get((default_out / "report.html").resolve().as_uri())
        rows = driver.find_elements("css selector", "noscript tbody tr, main > table tbody tr")
        if not rows:  # Chromium shows <noscript>'s content as elements when scripts are off
            rows = driver.find_elements("css selector", "tbody tr")
        names = [r.find_element("css selector", "td").text for r in rows]
        assert sorted(names) == sorted(c["name"] for c in doc["checks"])
        assert driver.find_element("id", "still").is_displayed()
        assert "report.json" in driver.find_element("tag name", "main").text
    finally:
        driver.quit()


def test_on_a_phone_the_view_fills_the_width_and_nothing_runs_off_the_side(default_out, tmp_path):
    driver = _other_browser(size=(390, 844), mobile=True)
    try:
        open_page(driver, default_out / "report.html")
        width = driver.execute_script("return window.innerWidth")
        assert width == 390
        assert driver.execute_script("return document.documentElement.scrollWidth") <= width
        assert driver.execute_script("return omniwheel.state.view") == "3d"
        canvas = driver.find_element("id", "wheel3d")
        assert canvas.size["width"] >= 0.9 * (width - 20)  # the part panel goes under it, not beside it
        panel = driver.find_element("id", "part-panel")
        assert panel.location["y"] >= canvas.location["y"] + canvas.size["height"]
        assert errors(driver) == []
        _screenshot(driver, tmp_path, "report_page_phone.png")
    finally:
        driver.quit()


@pytest.mark.slow
def test_a_failing_design_shows_what_was_not_evaluated_and_where_it_fails(tmp_path):
    """Big rollers without cups: the rollers interpenetrate, so nothing else can be designed.  Each
    big roller, with no cup, reaches into both its neighbours: every adjacent pair of the 14 overlaps."""
    from omniwheel.pipeline import build, write_report
    from omniwheel.wheel.spec import load_spec

    result = build(load_spec(overrides=["rollers.big.cup_depth=0", "tolerances.samples=200"]), strict=False)
    out = write_report(result, tmp_path / "r")
    doc = json.loads((out / "report.json").read_text())
    left = [c["checks"] for c in doc["not_evaluated"]]
    for what in ("assembly_sequence", "sim_ripple", "the strength checks", "contact_margin"):
        assert any(what in c for c in left), (what, left)
    pairs = {tuple(sorted(p)) for p in re.findall(r"(roller_\d\d) / (roller_\d\d)", doc["checks"][
        [c["name"] for c in doc["checks"]].index("interference")]["note"])}
    assert pairs == {tuple(sorted((f"roller_{i:02d}", f"roller_{(i + 1) % 14:02d}"))) for i in range(14)}
    # with no WebGL the page still shows what was built, the rollers alone, each one red
    still = re.search(r'<figure id="still">.*?</figure>', (out / "report.html").read_text(), re.DOTALL).group()
    drawn = set(re.findall(r'data-placement="([^"]+)"', still))
    red = set(re.findall(r'class="failing" data-placement="([^"]+)"', still))
    bodies = {name: p["body"] for name, p in doc["viewer"]["placements"].items()}
    assert drawn and red == drawn and {bodies[n] for n in red} == {f"roller_{i:02d}" for i in range(14)}
    driver = _other_browser()
    try:
        open_page(driver, out / "report.html")
        verdict = driver.find_element("id", "verdict").text
        assert "2 check(s) fail" in verdict and f"{len(left)} not evaluated" in verdict
        skipped = driver.find_elements("css selector", "#checks tr.skipped")
        assert [r.get_attribute("data-not-evaluated") for r in skipped] == left
        assert all("not evaluated" in r.text for r in skipped)
        # every roller an overlap names is tinted on load, and none other
        assert driver.execute_script("return omniwheel.state.failing") == [f"roller_{i:02d}" for i in range(14)]
        # each failing pair marked where the check found it; the view framed on the one overlapping most,
        # its point inside both rollers' boxes (their meshes where the assembly places them)
        clashes = doc["viewer"]["interference"]
        assert {tuple(sorted((c["a"], c["b"]))) for c in clashes} == pairs
        assert driver.execute_script("return omniwheel.state.interferenceMarks") == 14
        framed = driver.execute_script("return omniwheel.state.framed")
        worst = max(clashes, key=lambda c: c["overlap_mm3"])
        assert set(framed["pair"]) == {worst["a"], worst["b"]} and framed["point_mm"] == worst["point_mm"]
        for body in framed["pair"]:
            for pl in (p for p in result.assembly.placements if p.body == body):
                if pl.part.name.startswith("roller") and not pl.part.name.endswith("cover"):
                    lo, hi = pl.part.mesh.copy().apply_transform(pl.pose).bounds
                    assert np.all(np.array(worst["point_mm"]) >= lo - 0.5) and np.all(
                        np.array(worst["point_mm"]) <= hi + 0.5), (body, lo, hi)
        x, y = driver.execute_script(f"return omniwheel.viewer.screenOf({worst['point_mm']})")
        cx, cy = driver.execute_script("const r = document.getElementById('wheel3d').getBoundingClientRect(); "
                                       "return [r.left + r.width / 2, r.top + r.height / 2]")
        assert abs(x - cx) < 2 and abs(y - cy) < 2
        assert "roller" in driver.title or "report" in driver.title
        assert errors(driver) == []
        _screenshot(driver, tmp_path, "report_page_failing.png")
    finally:
        driver.quit()


def test_the_page_says_what_it_was_built_from(default_out, default_build):
    from omniwheel.wheel.spec import spec_to_toml

    page = (default_out / "report.html").read_text(encoding="utf-8")
    header = json.loads(blocks(page)["omniwheel-page"])
    text = spec_to_toml(default_build.spec)
    assert header["provenance"]["spec_toml"] == text
    import hashlib

    assert header["provenance"]["spec_sha256"] == hashlib.sha256(text.encode()).hexdigest()
    # every link is to a file or folder written beside the page
    for href, _ in header["provenance"]["files"]:
        assert (default_out / href).exists(), href
    assert {"report.json", "parts.csv", "step/", "drawings/"} <= {h for h, _ in header["provenance"]["files"]}
    # two specs, two titles
    assert "alternating wheel, 300 mm" in re.search(r"<title>(.*?)</title>", page).group(1)


def test_the_header_says_when_the_page_was_written_and_how_to_build_it_again(default_out, default_build):
    """The minute it was written (SOURCE_DATE_EPOCH's where set: the tests set 2027-01-01), and a link
    that saves the spec shown as spec.toml beside the command that builds it: the saved text loads
    back as the build's spec."""
    import tomllib
    from urllib.parse import unquote

    from omniwheel.wheel.spec import spec_from_dict

    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        assert driver.find_element("id", "written").text == "written 2027-01-01 00:00 UTC"
        link = driver.find_element("id", "save-spec")
        assert link.get_attribute("download") == "spec.toml"
        href = link.get_attribute("href")
        assert href.startswith("data:application/toml;charset=utf-8,")
        saved = unquote(href.split(",", 1)[1])
        assert spec_from_dict(tomllib.loads(saved)) == default_build.spec
        assert driver.find_element("id", "command").text == "omniwheel build --spec spec.toml"
        assert errors(driver) == []
    finally:
        driver.quit()


def test_standard_views_and_parts_shown_alone(default_out):
    """Along the axis the wheel's silhouette is round (its drawn box as wide as high, within 8 %);
    edge-on it is a band of the diameter against the width (the APR's 300 against 46: wider than 3
    to 1 in perspective). A part shown alone leaves every placement of it drawn and no other, as
    report.json lists them; hidden parts are not picked; every part comes back."""
    doc = json.loads((default_out / "report.json").read_text())
    placements = doc["viewer"]["placements"]
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        wait(driver, "return omniwheel.state.view === '3d'")
        driver.execute_script("omniwheel.viewer.setLeast(false)")  # its marker and label are drawn over all

        def silhouette() -> float:
            px = _canvas_pixels(driver)[6:-6, 6:-6]  # inside the canvas's border
            drawn = np.abs(px - np.array([0xf4, 0xf5, 0xf7])).sum(axis=2) > 30
            rows, cols = np.flatnonzero(drawn.any(axis=1)), np.flatnonzero(drawn.any(axis=0))
            return (cols[-1] - cols[0] + 1) / (rows[-1] - rows[0] + 1)

        driver.find_element("id", "view-axis").click()
        assert abs(driver.execute_script("return omniwheel.viewer.cameraDirection()")[1]) > 0.999
        assert silhouette() == pytest.approx(1.0, rel=0.08)
        driver.find_element("id", "view-edge").click()
        assert abs(driver.execute_script("return omniwheel.viewer.cameraDirection()")[1]) < 1e-3
        assert silhouette() > 3.0
        driver.find_element("id", "part-tree").click()  # open it
        driver.find_element("id", "alone-bracket").click()
        brackets = sorted(n for n, p in placements.items() if p["part"] == "bracket")
        assert len(brackets) == 14
        assert driver.execute_script("return omniwheel.viewer.shown()") == brackets
        assert driver.execute_script("return omniwheel.state.hidden") == sorted(
            {p["part"] for p in placements.values()} - {"bracket"})
        assert not driver.find_element("id", "shown-hub_plate").is_selected()
        driver.find_element("id", "show-all").click()
        assert driver.execute_script("return omniwheel.viewer.shown()") == sorted(placements)
        assert errors(driver) == []
    finally:
        driver.quit()


def test_a_thin_line_of_a_chart_shows_its_tooltip_a_few_pixels_off(default_out):
    """The spectrum's lines are 2 px wide and the tolerance chart's percentile rules 2 px: the pointer
    5 px beside one (past the line itself) still shows what it is."""
    from selenium.webdriver.common.action_chains import ActionChains

    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        # the drawn layer's marks: the spectrum's bars, the tolerance chart's rules (over its bins)
        for chart, drawn, words in (("spectrum", ".layer_0_marks path", "order per revolution"),
                                    ("tolerance", ".layer_1_marks line", "p50 =")):
            el = driver.find_element("id", f"chart-{chart}")
            driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", el)
            x, y, width = driver.execute_script(  # the tallest of them (of the rules, all as tall: the first, p50)
                f"const ms = [...arguments[0].querySelectorAll('{drawn}')].map(m => m.getBoundingClientRect());"
                "const m = ms.reduce((a, b) => (b.height > a.height ? b : a));"
                "return [m.left + m.width / 2, m.top + m.height / 2, m.width]", el)
            assert width <= 3
            centre = driver.execute_script("const r = arguments[0].getBoundingClientRect(); "
                                           "return [r.left + r.width / 2, r.top + r.height / 2]", el)
            ActionChains(driver).move_to_element_with_offset(el, int(x + 5 - centre[0]), int(y - centre[1])).perform()
            wait(driver, "const t = document.getElementById('vg-tooltip-element');"
                         "return !!t && t.classList.contains('visible')", seconds=5)
            assert words in driver.find_element("id", "vg-tooltip-element").text, chart
            ActionChains(driver).move_to_element_with_offset(el, 0, -int(centre[1]) + 5).perform()  # away
        assert errors(driver) == []
    finally:
        driver.quit()


def test_a_second_click_on_a_cover_picks_the_barrel_under_it(default_out):
    """The nearest roller's cover, clicked, names the cover; clicked again at the same spot, the
    part under it along the ray: its barrel, a different part of the same roller."""
    from selenium.webdriver.common.action_chains import ActionChains

    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        wait(driver, "return omniwheel.state.view === '3d'")
        driver.execute_script("omniwheel.viewer.setLeast(false)")
        covers = [f"roller_{k}_cover_{i:02d}" for i, k in ((i, ("big", "small")[i % 2]) for i in range(14))]
        points = {c: driver.execute_script(f"return omniwheel.viewer.screenPoint('{c}')") for c in covers}
        name = min(points, key=lambda c: points[c][2])
        x, y, _ = points[name]
        canvas = driver.find_element("id", "wheel3d")
        left, top, w, h = driver.execute_script(
            "const r = arguments[0].getBoundingClientRect(); return [r.left, r.top, r.width, r.height]", canvas)
        picks = []
        for _ in range(2):
            ActionChains(driver).move_to_element_with_offset(canvas, int(x - left - w / 2), int(y - top - h / 2)
                                                             ).click().perform()
            picks.append(driver.execute_script("return omniwheel.state.picked"))
        first, second = picks
        assert first["part"].endswith("_cover"), first
        assert second["part"] == first["part"].removesuffix("_cover"), second
        assert errors(driver) == []
    finally:
        driver.quit()


def _five(value: float) -> str:
    """As the page prints a length: 5 significant digits, no trailing zeros."""
    return repr(float(f"{value:.5g}"))


def test_the_measure_tool_reads_points_off_the_parts_surfaces(default_out):
    """The boss alone, seen along the axis: clicks 20 px either side of its centre and 20 px above it
    land on its surface where a ray down the axis meets parts/boss.stl, placed as assembly.json places
    it, at the same x and y (an independent reading, on the exact mesh); the distance shown is the
    first two points' own, and the circle through all three, seen square on, has half that for its
    radius (the first two span its diameter)."""
    from selenium.webdriver.common.action_chains import ActionChains
    from trimesh.ray.ray_triangle import RayMeshIntersector

    asm = json.loads((default_out / "assembly.json").read_text())
    pose = np.array(next(p for p in asm["placements"] if p["name"] == "boss")["pose"])
    boss = trimesh.load(default_out / "parts" / "boss.stl", force="mesh").apply_transform(pose)
    rays = RayMeshIntersector(boss)

    def top(p) -> float:  # the highest face over (x, y): what a view from above sees first
        hits, _, _ = rays.intersects_location([[p[0], p[1], 1000.0]], [[0.0, 0.0, -1.0]])
        return float(hits[:, 2].max())
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        wait(driver, "return omniwheel.state.view === '3d'")
        driver.execute_script("omniwheel.viewer.setLeast(false); omniwheel.viewer.isolate('boss'); "
                              "omniwheel.viewer.view('axis')")
        driver.find_element("id", "toggle-measure").click()
        assert driver.find_element("id", "toggle-measure").get_attribute("aria-pressed") == "true"
        canvas = driver.find_element("id", "wheel3d")
        x, y, _ = driver.execute_script("return omniwheel.viewer.screenPoint('boss')")
        left, top_px, w, h = driver.execute_script(
            "const r = arguments[0].getBoundingClientRect(); return [r.left, r.top, r.width, r.height]", canvas)
        for dx, dy in ((-20, 0), (20, 0), (0, -20)):
            ActionChains(driver).move_to_element_with_offset(canvas, int(x + dx - left - w / 2),
                                                             int(y + dy - top_px - h / 2)).click().perform()
        m = driver.execute_script("return omniwheel.state.measure")
        a, b, c = (np.array(p) for p in m["points"])
        assert c[2] == pytest.approx(top(c), abs=0.01)
        # the third click on the circle whose diameter the first two span, seen square on: its radius
        assert m["radius_mm"] == pytest.approx(m["distance_mm"] / 2, rel=0.02)
        assert driver.find_element("id", "measure-radius").text == f"{_five(m['radius_mm'])} mm"
        assert a[2] == pytest.approx(top(a), abs=0.01) and b[2] == pytest.approx(top(b), abs=0.01)
        assert m["distance_mm"] == pytest.approx(float(np.linalg.norm(a - b)), rel=1e-9) and m["distance_mm"] > 5
        assert driver.find_element("id", "measure-distance").text == f"{_five(m['distance_mm'])} mm"
        assert errors(driver) == []
    finally:
        driver.quit()


def test_each_check_shows_how_far_inside_its_limit_it_stands(default_out):
    """The margin column: (value - limit) / |limit| for a lower limit, (limit - value) / |limit| for
    an upper one, as a percentage; in the check's unit where the limit is nought; every check of a
    passing wheel inside its limit (>= 0), worked out here from report.json, shown to 3 significant digits."""
    import re as regex

    doc = json.loads((default_out / "report.json").read_text())
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        rows = {r.get_attribute("data-check"): r
                for r in driver.find_elements("css selector", "#checks tr[data-check]")}
        seen = 0
        for c in doc["checks"]:
            m = regex.match(r"^(<=|>=|<|>|=) (-?[\d.eE+-]+)$", c["limit"] or "")
            cell = rows[c["name"]].find_element("css selector", "td.margin") if m else None
            if m is None:
                continue
            op, limit = m.group(1), float(m.group(2))
            d = c["value"] - limit if op[0] == ">" else limit - c["value"] if op[0] == "<" else -abs(c["value"] - limit)
            expected = 100 * d / abs(limit) if limit else d
            shown = float(regex.match(r"^(-?[\d.eE+-]+)", cell.text).group(1))
            assert shown == pytest.approx(float(f"{expected:.3g}"), rel=1e-9, abs=1e-12), (c["name"], cell.text)
            assert cell.text.endswith("%") == (limit != 0)
            assert shown >= 0  # a wheel whose every check passes
            seen += 1
        assert seen >= 30
        assert errors(driver) == []
    finally:
        driver.quit()


def test_the_section_plane_moves_along_the_axis_and_turns_through_a_rollers_axis(default_out):
    """Turned through roller_00, the plane holds that roller's axis (its centre and a point 10 mm
    along it, from assembly.json's pose) and the wheel's axis; moved to z = 10 it is square to the
    axis there, and the mid-plane's filled cut faces show only at the mid-plane."""
    from selenium.webdriver.support.ui import Select

    asm = json.loads((default_out / "assembly.json").read_text())
    pose = np.array(next(p for p in asm["placements"]
                         if p["body"] == "roller_00" and p["part"] == "roller_big")["pose"])
    centre, axis = pose[:3, 3], pose[:3, 2]
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        wait(driver, "return omniwheel.state.view === '3d'")
        Select(driver.find_element("id", "section-roller")).select_by_value("roller_00")
        plane = driver.execute_script("return omniwheel.state.sectionPlane")
        n, q = np.array(plane["normal"]), np.array(plane["point_mm"])
        assert abs(np.linalg.norm(n) - 1) < 1e-9 and abs(n[2]) < 1e-9  # it holds the wheel's axis
        for p in (centre, centre + 10 * axis):
            assert abs(n @ (p - q)) < 1e-6
        assert driver.execute_script("return omniwheel.state.section") is True
        assert not driver.execute_script("return omniwheel.viewer.capsShown()")
        driver.execute_script("omniwheel.viewer.setSectionPlane({z_mm: 10})")
        plane = driver.execute_script("return omniwheel.state.sectionPlane")
        assert np.allclose(np.abs(plane["normal"]), [0, 0, 1]) and plane["point_mm"][2] == 10
        assert not driver.execute_script("return omniwheel.viewer.capsShown()")
        mid = doc_mid = json.loads((default_out / "report.json").read_text())["viewer"]["section_z_mm"]
        driver.execute_script(f"omniwheel.viewer.setSectionPlane({{z_mm: {doc_mid}}})")
        assert driver.execute_script("return omniwheel.viewer.capsShown()") and mid == doc_mid
        assert errors(driver) == []
    finally:
        driver.quit()


def test_the_page_paints_before_webgl_starts_follows_a_dark_setting_and_prints_without_its_controls(default_out):
    """The browser's first contentful paint comes before the page makes its WebGL renderer (the text,
    checks and parts are there without it); under prefers-color-scheme: dark the page is dark (its
    background's luminance under 0.2), and as print media the view's controls are not laid out."""
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        wait(driver, "return omniwheel.state.view === '3d'")
        fcp = driver.execute_script("const p = performance.getEntriesByName('first-contentful-paint')[0]; "
                                    "return p ? p.startTime : null")
        timing = driver.execute_script("return omniwheel.timing")
        assert fcp is not None and fcp < timing["renderer"] <= timing["wheel drawn"], (fcp, timing)

        def luminance() -> float:
            rgb = driver.execute_script("return getComputedStyle(document.body).backgroundColor")
            r, g, b = (int(v) / 255 for v in re.findall(r"\d+", rgb)[:3])
            return 0.2126 * r + 0.7152 * g + 0.0722 * b

        assert luminance() > 0.8
        driver.execute_cdp_cmd("Emulation.setEmulatedMedia",
                               {"features": [{"name": "prefers-color-scheme", "value": "dark"}]})
        assert luminance() < 0.2
        driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": "print", "features": []})
        shown = driver.execute_script("return [...document.querySelectorAll('.toolbar, #part-panel, #part-tree')]"
                                      ".map(e => getComputedStyle(e).display)")
        assert shown and all(d == "none" for d in shown), shown
        assert errors(driver) == []
    finally:
        driver.quit()


def test_the_section_view_shows_the_whole_wheel_on_a_wide_low_canvas(default_out):
    """At 1440 x 900 the view's canvas is wide and low: toggled to the section, the wheel seen from above
    keeps off every edge of it (no part drawn within 4 px of the border)."""
    driver = _other_browser(size=(1440, 900))
    try:
        open_page(driver, default_out / "report.html")
        wait(driver, "return omniwheel.state.view === '3d'")
        driver.execute_script("omniwheel.viewer.setLeast(false)")
        driver.find_element("id", "toggle-section").click()
        driver.execute_script("document.getElementById('wheel3d').scrollIntoView({block: 'center'})")
        px = _canvas_pixels(driver)[3:-3, 3:-3]  # inside the canvas's own border
        drawn = np.abs(px - np.array([0xf4, 0xf5, 0xf7])).sum(axis=2) > 30
        assert drawn.mean() > 0.1
        edge = np.concatenate([drawn[:4].ravel(), drawn[-4:].ravel(), drawn[:, :4].ravel(), drawn[:, -4:].ravel()])
        assert not edge.any(), edge.mean()
        assert errors(driver) == []
    finally:
        driver.quit()


def test_zooming_a_chart_out_stops_at_its_data(default_out):
    """Shift and scroll zoom a chart's scales; out as far as it goes, the spectrum's frequency scale
    stays within the frequencies report.json holds."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.actions.wheel_input import ScrollOrigin
    from selenium.webdriver.common.keys import Keys

    f = json.loads((default_out / "report.json").read_text())["series"]["spectrum"]["frequency_hz"]
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        chart = driver.find_element("id", "chart-spectrum")
        driver.execute_script("arguments[0].scrollIntoView({block: 'center'})", chart)
        for _ in range(12):
            ActionChains(driver).key_down(Keys.SHIFT).scroll_from_origin(
                ScrollOrigin.from_element(chart), 0, 400).key_up(Keys.SHIFT).perform()
        time.sleep(0.3)
        lo, hi = driver.execute_script("return omniwheel.charts.spectrum.view.scale('x').domain()")
        assert min(f) - 1e-9 <= lo < hi <= max(f) + 1e-9, (lo, hi, min(f), max(f))
        assert errors(driver) == []
    finally:
        driver.quit()


def _sig_digits(text: str) -> int:
    digits = re.sub(r"[^0-9]", "", text.split("e")[0]).lstrip("0")
    return len(digits.rstrip("0")) if "." not in text else len(digits)


def test_the_page_is_usable_by_keyboard_and_reads_as_an_engineer_writes(default_out):
    """Toggles say whether they are on (aria-pressed), the view is labelled, every row of the checks and
    parts is reached by Tab and taken by Enter; values at 4 significant digits (the exact value in the
    cell's title), units as printed (µm, not um); zoom stops at limits; a plain scroll over a chart leaves
    its scales alone (shift and scroll zooms)."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.actions.wheel_input import ScrollOrigin
    from selenium.webdriver.common.keys import Keys

    doc = json.loads((default_out / "report.json").read_text())
    driver = _other_browser()
    try:
        open_page(driver, default_out / "report.html")
        least = driver.find_element("id", "toggle-least")
        assert least.get_attribute("aria-pressed") == "true"
        least.click()
        assert least.get_attribute("aria-pressed") == "false"
        assert "orbit" in driver.find_element("id", "wheel3d").get_attribute("aria-label")
        # every check row by Tab, and Enter on the running clearance's tints the parts its note names
        rows = driver.find_elements("css selector", "#checks tbody tr[data-check], #parts tbody tr")
        assert rows and all(r.get_attribute("tabindex") == "0" for r in rows)
        row = driver.find_element("css selector", "#checks tr[data-check='running_clearance']")
        row.send_keys(Keys.ENTER)
        body = {n: v["body"] for n, v in doc["viewer"]["placements"].items()}
        tinted = driver.execute_script("return omniwheel.state.highlighted")
        assert {body[n] for n in tinted} == {"roller_01", "bracket_01"}
        # the numbers: 4 significant digits of the value report.json holds, the whole value in the title
        by_name = {c["name"]: c for c in doc["checks"]}
        for r in driver.find_elements("css selector", "#checks tbody tr[data-check]"):
            c = by_name[r.get_attribute("data-check")]
            cell = r.find_elements("css selector", "td")[1]
            if isinstance(c["value"], float) and not float(c["value"]).is_integer():
                assert _sig_digits(cell.text) <= 4, (c["name"], cell.text)
                assert float(cell.text) == pytest.approx(c["value"], rel=5e-4, abs=1e-12), c["name"]
            assert float(cell.get_attribute("title")) == c["value"]
            unit = r.find_elements("css selector", "td")[2].text
            assert "um" not in unit.split() and not unit.endswith("2"), unit
        assert "µm" in [r.find_elements("css selector", "td")[2].text
                        for r in driver.find_elements("css selector", "#checks tbody tr[data-check]")]
        # zoom limits: a hundred wheel notches in and out end within them
        lo, hi = driver.execute_script("return omniwheel.state.zoomLimits")
        canvas = driver.find_element("id", "wheel3d")
        for dy in (-400, 400):
            for _ in range(25):
                ActionChains(driver).scroll_from_origin(ScrollOrigin.from_element(canvas), 0, dy).perform()
            distance = driver.execute_script("return omniwheel.viewer.cameraDistance()")
            assert lo * 0.999 <= distance <= hi * 1.001, (dy, distance, lo, hi)
        # a chart: a plain scroll leaves its x scale as it was
        chart = driver.find_element("id", "chart-spectrum")
        domain = "return omniwheel.charts.spectrum.view.scale('x').domain()"
        driver.execute_script("arguments[0].scrollIntoView()", chart)
        before = driver.execute_script(domain)
        ActionChains(driver).scroll_from_origin(ScrollOrigin.from_element(chart), 0, 200).perform()
        assert driver.execute_script(domain) == before
        assert errors(driver) == []
    finally:
        driver.quit()
