"""Real-browser test of the committed report: headless Chromium opens reports/paper/index.html,
takes a screenshot and dumps the DOM; the page must render (not blank), show every figure, and
log no console message at all (the page has no JavaScript, so any console message — a failed
resource, a parse error — is a defect).

Chromium is Debian's `chromium` package. Without it the test is skipped locally, but under CI
(env var CI set) a missing Chromium is a failure.
"""

import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest
from PIL import Image, ImageStat

ROOT = Path(__file__).resolve().parent.parent
REPORT = ROOT / "reports" / "paper" / "index.html"


def figure_ids() -> list[str]:
    """The figures of the committed page, read from its source. Which figures the report has
    is toolkit/tests/report_page.rs's check, and that the committed page is the report's is
    scripts/check-report's; this test checks that the browser draws each of them."""
    return re.findall(r'<figure id="([^"]+)">', REPORT.read_text(encoding="utf-8"))


# A page of text, tables and plots has a grey-level standard deviation of tens; a blank or
# single-colour page has 0. 20 (out of 255) is far from both.
MIN_STDDEV = 20.0

# Chromium logs every console message (any level) as "...:INFO:CONSOLE:<line>] ..." (older
# versions: "CONSOLE(<line>)]").
CONSOLE = re.compile(r":CONSOLE(?::\d+|\(\d+\))\]")


def chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed but CI is set: install Debian's `chromium`")
        pytest.skip("chromium not installed (apt-get install chromium); CI unset, so skipping")
    return exe


def run_chromium(page: Path, *extra: str) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as profile:
        return subprocess.run(
            [
                chromium(),
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--disable-background-networking",
                f"--user-data-dir={profile}",
                "--enable-logging=stderr",
                "--v=0",
                *extra,
                page.as_uri(),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )


def console_messages(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if CONSOLE.search(line)]


def test_report_renders(tmp_path: Path) -> None:
    assert REPORT.is_file(), f"{REPORT} missing: run `elsync report --out reports/paper`"
    shot = tmp_path / "shot.png"
    result = run_chromium(
        REPORT, f"--screenshot={shot}", "--window-size=1280,4000", "--hide-scrollbars"
    )
    assert shot.is_file(), f"no screenshot; chromium said:\n{result.stderr[-2000:]}"
    assert console_messages(result.stderr) == []
    with Image.open(shot) as image:
        assert image.size == (1280, 4000)
        stddev = ImageStat.Stat(image.convert("L")).stddev[0]
    assert stddev > MIN_STDDEV, f"page looks blank (grey-level stddev {stddev:.2f})"


def test_every_figure_in_dom() -> None:
    result = run_chromium(REPORT, "--dump-dom")
    dom = result.stdout
    assert console_messages(result.stderr) == []
    figures = figure_ids()
    assert figures, f"{REPORT} has no <figure id=...>"
    for fig in figures:
        match = re.search(rf'<figure id="{fig}">(.*?)</figure>', dom, re.S)
        assert match, f"figure {fig} missing from the DOM"
        body = match.group(1)
        assert "<svg" in body, f"figure {fig} has no <svg>"
        drawn = len(re.findall(r"<(?:path|polyline|polygon|rect|circle|line)\b", body))
        assert drawn >= 10, f"figure {fig} draws only {drawn} shapes"
        assert "<text" in body, f"figure {fig} has no text (axis labels, legend)"
    assert dom.count("<figure id=") == len(figures)


def test_console_detector_sees_errors(tmp_path: Path) -> None:
    """The console check above can fail: a page with a script error is caught."""
    page = tmp_path / "bad.html"
    page.write_text(
        "<!DOCTYPE html><html><body><script>console.error('boom'); nosuch();</script></body></html>"
    )
    result = run_chromium(page, "--dump-dom")
    assert any("boom" in line for line in console_messages(result.stderr)), result.stderr[-2000:]
