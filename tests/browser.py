"""Headless Chromium for the tests that open a page (Debian's chromium and
chromium-driver through Selenium); a test is skipped, saying why, where there is none."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
# as a machine with no GPU and a closed network needs it: software WebGL, nothing fetched in the background
ARGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-dev-shm-usage", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--window-size=1280,1400", "--hide-scrollbars")


def browser():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.skip("selenium is not installed (pip install '.[test]')")
    if not (CHROMIUM and DRIVER):
        pytest.skip("no headless Chromium here: install Debian's chromium and chromium-driver (.ci/run does)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ARGS:
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=options, service=Service(DRIVER))


def open_page(driver, path: Path, seconds: float = 60) -> None:
    """Open a page from disk and wait until it has drawn everything (window.omniwheel.ready)."""
    driver.get(path.resolve().as_uri())
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        state = driver.execute_script("return document.body.dataset.ready || null")
        if state:
            assert state == "yes", driver.get_log("browser")
            return
        time.sleep(0.05)
    raise AssertionError(f"the page did not finish drawing in {seconds:g} s")


def errors(driver) -> list[dict]:
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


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
