"""Headless Chromium for the tests that open a page (omniwheel.core.browser); a test is
skipped, saying why, where there is none."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from omniwheel.core import browser as chromium
from omniwheel.core.browser import open_page


def browser():
    why = chromium.missing()
    if why:
        pytest.skip(why + " (.ci/run installs them)")
    return chromium.start()


def errors(driver) -> list[dict]:
    """What the browser logged as an error or a warning (a GPU driver's own performance notes aside)."""
    return [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "WARNING")
            and "GL Driver Message" not in e["message"]]


def wait(driver, script: str, seconds: float = 20) -> None:
    deadline = time.monotonic() + seconds
    while not driver.execute_script(script):
        assert time.monotonic() < deadline, script
        time.sleep(0.05)


def chart_rows(driver) -> dict[str, int]:
    """Each chart the page drew: how many data rows it has, after checking that it drew marks from them."""
    rows = driver.execute_script(
        "return Object.fromEntries(Object.entries(omniwheel.charts).map(([k, v]) => [k, v.rows]))")
    for chart in rows:
        marks = driver.execute_script(f"return document.querySelectorAll('#chart-{chart} .role-mark path, "
                                      f"#chart-{chart} .role-mark line, #chart-{chart} .role-mark rect').length")
        assert marks > 0, f"chart {chart} drew nothing"
    return rows


def check_page(path: Path, charts: set[str]) -> dict[str, int]:
    """Open a page, and assert that it has no console errors and draws these charts with data."""
    driver = browser()
    try:
        open_page(driver, path)
        rows = chart_rows(driver)
        assert set(rows) == charts and all(n > 0 for n in rows.values()), rows
        assert errors(driver) == []
        return rows
    finally:
        driver.quit()


def pictures_alone(path: Path, folder: Path) -> list[tuple[int, int]]:
    """Copy the page alone into `folder`, open it there, and give each picture's drawn size
    (natural width and height: 0 where an image did not load)."""
    import shutil

    folder.mkdir(parents=True, exist_ok=True)
    alone = folder / path.name
    shutil.copyfile(path, alone)
    driver = browser()
    try:
        open_page(driver, alone)
        wait(driver, "return [...document.querySelectorAll('#pictures img')].every(i => i.complete)")
        return [tuple(s) for s in driver.execute_script(
            "return [...document.querySelectorAll('#pictures img')].map(i => [i.naturalWidth, i.naturalHeight])")]
    finally:
        driver.quit()
