"""``report.html`` opened in a real headless browser (Debian's chromium via its driver).

Run locally with ``apt-get install chromium chromium-driver`` and
``python -m pytest tests/report``. Without a browser the test skips with a loud message,
unless ``WHEELISO_REQUIRE_BROWSER=1`` (set by ``.ci/run`` once it has installed one).
"""

from __future__ import annotations

import os
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from wheeliso.cli import main

ROOT = Path(__file__).resolve().parents[2]
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--window-size=1280,2000")


def _driver(profile: Path):
    missing = [b for b in ("chromium", "chromedriver") if shutil.which(b) is None]
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:  # pragma: no cover - selenium is in [test]
        missing.append("selenium")
    if missing:
        message = (f"BROWSER TEST SKIPPED: {', '.join(missing)} not found; install Debian's "
                   "chromium and chromium-driver to open report.html in a real browser")
        if os.environ.get("WHEELISO_REQUIRE_BROWSER") == "1":
            pytest.fail(message)
        warnings.warn(message, stacklevel=2)
        pytest.skip(message)
    opts = webdriver.ChromeOptions()
    opts.binary_location = shutil.which("chromium") or ""
    for flag in (*FLAGS, f"--user-data-dir={profile}"):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=opts, service=Service(shutil.which("chromedriver")))


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("html") / "out"
    cfg = ROOT / "examples" / "zhou_li_2012.toml"
    assert main(["analyze", str(cfg), "--out", str(out), "--quiet"]) == 0
    return out / "report.html"


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_report_renders_in_a_real_browser(report, tmp_path):
    from matplotlib.image import imread

    driver = _driver(tmp_path / "profile")
    try:
        driver.get(report.as_uri())
        shot = tmp_path / "shot.png"
        assert driver.save_screenshot(str(shot))
        pixels = imread(shot)[..., :3]
        # not blank: text and figures give many distinct grey levels, a blank page one
        assert pixels.std() > 0.05 and np.unique(pixels.round(2)).size > 20
        # inline SVG figures: each laid out with a size, and its text (fonttype "none":
        # text elements, rendered by the browser's fonts) rendered with a size too
        figures = driver.execute_script(
            "return Array.from(document.querySelectorAll('figure svg.figure')).map(s => "
            "[s.getAttribute('aria-label'), s.getBoundingClientRect().width, "
            "s.getBoundingClientRect().height, s.querySelectorAll('text').length, "
            "Math.max(...Array.from(s.querySelectorAll('text')).map("
            "t => t.getBBox().width))]);")
        assert [f[0] for f in figures] == ["campbell", "transmission_static",
                                           "transmission_dynamic"]
        for label, width, height, n_text, text_width in figures:
            assert width > 0 and height > 0 and n_text > 0 and text_width > 0, label
            assert 0.2 < height / width < 1.0, label  # the viewBox's aspect, not squashed
        links = driver.execute_script(
            "return Array.from(document.querySelectorAll('nav a')).map(a => "
            "[a.getAttribute('href'), document.getElementById("
            "a.getAttribute('href').slice(1)) !== null]);")
        assert len(links) >= 6
        assert all(ok for _, ok in links), links
        errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert errors == []
    finally:
        driver.quit()
