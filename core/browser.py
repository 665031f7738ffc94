"""Headless Chromium, driven by Selenium, to open the report pages as a user's
browser does: the tests assert what the page shows, `omniwheel bench --page`
times its opening.  Both need Debian's chromium and chromium-driver (or the same
on the PATH) and the selenium package (the test extra)."""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path

# as a machine with no GPU and a closed network needs it: software WebGL, nothing fetched in the background
ARGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-dev-shm-usage", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--window-size=1280,1400", "--hide-scrollbars")


def _chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def missing() -> str | None:
    """Why no browser can be started here, or None."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install 'omniwheel[test]')"
    if not _chromium() or not shutil.which("chromedriver"):
        return "no headless Chromium here: install Debian's chromium and chromium-driver"
    return None


def start(extra: tuple[str, ...] = (), size: tuple[int, int] | None = None, mobile: bool = False):
    """A headless Chromium session (selenium's WebDriver) that keeps the browser's console log;
    `extra` Chromium's switches beside ARGS (say "--disable-webgl"), `size` the window's, and
    `mobile` a phone's touch screen and viewport (`size` its CSS pixels)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    binary = _chromium()
    if binary:
        options.binary_location = binary
    for arg in ARGS + tuple(extra):
        sized = f"--window-size={size[0]},{size[1]}" if size and arg.startswith("--window-size=") else arg
        options.add_argument(sized)
    if mobile and size:
        options.add_experimental_option("mobileEmulation", {"deviceMetrics": {
            "width": size[0], "height": size[1], "pixelRatio": 2, "touch": True}})
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # the browser's profile, settings and caches (Chromium's, dconf's) in a folder of its own,
    # removed when the session quits: nothing is left in the user's home
    home = tempfile.mkdtemp(prefix="omniwheel-chromium-")
    options.add_argument(f"--user-data-dir={home}/profile")
    env = {**os.environ, "HOME": home, "XDG_CONFIG_HOME": f"{home}/config", "XDG_CACHE_HOME": f"{home}/cache",
           "XDG_DATA_HOME": f"{home}/data"}

    class Session(webdriver.Chrome):
        def quit(self) -> None:
            try:
                super().quit()
            finally:
                shutil.rmtree(home, ignore_errors=True)

    try:
        return Session(options=options, service=Service(shutil.which("chromedriver"), env=env))
    except BaseException:
        shutil.rmtree(home, ignore_errors=True)
        raise


def open_page(driver, path: Path, seconds: float = 60) -> float:
    """Open a page from disk and wait until it has drawn everything; the seconds that took."""
    t0 = time.perf_counter()
    driver.get(Path(path).resolve().as_uri())
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        state = driver.execute_script("return document.body.dataset.ready || null")
        if state:
            if state != "yes":
                raise RuntimeError(f"the page failed to draw: {driver.get_log('browser')}")
            return time.perf_counter() - t0
        time.sleep(0.02)
    raise TimeoutError(f"the page did not finish drawing in {seconds:g} s")
