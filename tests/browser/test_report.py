"""report.html in a real browser: headless Chromium (Debian's /usr/bin/chromium) driven
by Playwright loads each report from a file:// URL.

Reference: issue 17, item 5 — the report "renders with no console error and no network
request, the key numbers of summary.json appear in it, a screenshot is saved; print to
PDF works". The expected numbers are read from the run's own machine outputs
(summary.json, critical_speeds.csv, both SI) and formatted here by the rule the report
documents (docs/report.md; src/report/html/format.rs): forces in kN to 0.1, torques in
kN·m to 0.01, speeds in rpm to 0.1 (three significant digits below 1 rpm), the number
and the unit joined by a no-break space. So this test checks that the page shows the
same numbers as the contract files, in the right rows, as a browser renders them.

The reports are made by tests/browser/run (the two paper cases and the Friswell rotor):
DRILLSTRING_REPORTS names the folder holding one sub-folder a case.
"""

import csv
import json
import math
import os
import re
from pathlib import Path

import pytest
from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"
# The flags that keep Chromium off the (closed) network by itself: no component
# updates, no sync, no background requests (docs/report.md).
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
CASES = ["paper_s_well", "paper_3d_well", "friswell_5_9_1"]
NBSP = "\u00a0"


def reports_dir() -> Path:
    d = os.environ.get("DRILLSTRING_REPORTS")
    if not d:
        pytest.fail("DRILLSTRING_REPORTS is not set: run tests/browser/run")
    return Path(d)


def kn(newtons: float) -> str:
    return f"{newtons / 1e3 + 0.0:.1f}{NBSP}kN"


def knm(newton_metres: float) -> str:
    return f"{newton_metres / 1e3 + 0.0:.2f}{NBSP}kN·m"


def rpm(speed: float) -> str:
    if speed == 0.0 or abs(speed) >= 1.0:
        text = f"{speed:.1f}"
    else:
        digits = int(min(max(2.0 - math.floor(math.log10(abs(speed))), 1.0), 12.0))
        text = f"{speed:.{digits}f}"
    return f"{text}{NBSP}rpm"


def expected_key_results(case_dir: Path) -> dict:
    """Row heading of the key-results table -> the text its value must start with."""
    s = json.loads((case_dir / "summary.json").read_text())
    rows = {
        "Hook load": kn(s["hook_load"]),
        "Surface torque": knm(s["surface_torque"]),
    }
    if s["critical_wob"] is not None:
        rows["Critical WOB"] = kn(s["critical_wob"])
    else:
        rows["Critical WOB"] = f"none ({s['critical_wob_reason']})"
    onset = s["instability_onset_rpm"]
    rows["Instability"] = f"UNSTABLE from {rpm(onset)}" if onset is not None else "stable from"
    with open(case_dir / "critical_speeds.csv", newline="") as f:
        speeds = [float(r["speed_rpm"]) for r in csv.DictReader(f)]
    rows["Lowest critical speed"] = rpm(min(speeds)) if speeds else "none in the speed range"
    return rows


@pytest.fixture(scope="module")
def browser():
    assert Path(CHROMIUM).exists(), "no /usr/bin/chromium: run scripts/install-chromium"
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


@pytest.mark.parametrize("case", CASES)
def test_report_renders_offline_with_its_numbers(browser, case):
    case_dir = reports_dir() / case
    page_path = (case_dir / "report.html").resolve()
    url = page_path.as_uri()
    context = browser.new_context(viewport={"width": 1200, "height": 1600})
    page = context.new_page()
    errors, requests = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(url, wait_until="load")
    page.wait_for_load_state("networkidle")

    assert errors == [], f"console errors: {errors}"
    assert requests == [url], f"requests other than the page itself: {requests}"

    # Key numbers, each in its own row of the key-results table.
    for heading, value in expected_key_results(case_dir).items():
        row = page.locator("#key-results tr", has=page.locator("th", has_text=heading))
        assert row.count() == 1, heading
        shown = row.locator("td").inner_text()
        assert shown.startswith(value), f"{heading}: shown {shown!r}, expected {value!r}"
    # And in the sections below (the same numbers, not only in the summary box).
    body = page.locator("body").inner_text()
    summary = json.loads((case_dir / "summary.json").read_text())
    assert kn(summary["hook_load"]) in page.locator("#statics").inner_text()
    assert summary["case"] in body

    # Every figure is drawn inline and takes room on the page.
    figures = page.locator("figure svg")
    assert figures.count() == 7
    for i in range(figures.count()):
        box = figures.nth(i).bounding_box()
        assert box is not None and box["width"] > 300 and box["height"] > 200, (i, box)

    shot = case_dir / "report.png"
    page.screenshot(path=str(shot))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert shot.stat().st_size > 20_000

    pdf = case_dir / "report.pdf"
    page.pdf(path=str(pdf), format="A4", print_background=True)
    data = pdf.read_bytes()
    assert data[:5] == b"%PDF-"
    pages = len(re.findall(rb"/Type\s*/Page(?!s)", data))
    # The print style breaks the page before each of the six later sections.
    assert pages >= 7, f"{pages} pages"
    context.close()
