"""The figure report as a web page: built by Snakemake, opened in headless Chromium.

Marked ``browser`` (not in the default run): ``python -m pytest -q -m browser``.  Needs Debian's
``chromium`` (``apt-get install -y --no-install-recommends chromium``); without it the tests skip,
and under ``CI=true`` they fail.  The report is a JavaScript app, so its text is read from the
DOM after the scripts ran (``--dump-dom`` with a virtual time budget).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO, checkout_env, require

pytestmark = pytest.mark.browser

CATEGORIES = ("discrete", "continuous", "ablations", "robustness")
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


def chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    require(exe is not None, "chromium (apt-get install -y --no-install-recommends chromium)")
    return exe


def chromium_run(exe: str, profile: Path, *args: str) -> subprocess.CompletedProcess:
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
    ]
    return subprocess.run([exe, *flags, *args], capture_output=True, text=True, timeout=180, check=False)


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    exe = chromium()  # skip before building anything
    assert exe
    out = tmp_path_factory.mktemp("report") / "paper_report.html"
    done = subprocess.run(
        [SNAKEMAKE, "--report", str(out), "figures"], cwd=REPO, env=checkout_env(), capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert out.stat().st_size > 100_000  # figures are embedded
    return out


def test_report_screenshot_is_not_blank(report, tmp_path):
    from matplotlib.image import imread

    shot = tmp_path / "report.png"
    done = chromium_run(
        chromium(), tmp_path / "profile", f"--screenshot={shot}", "--window-size=1280,900",
        "--virtual-time-budget=10000", report.as_uri(),
    )  # fmt: skip
    assert shot.exists(), done.stderr[-2000:]
    pixels = imread(shot)[..., :3]
    assert pixels.shape[:2] == (900, 1280)
    assert pixels.std() > 0.05  # not one flat colour
    background = np.median(pixels.reshape(-1, 3), axis=0)
    differs = np.abs(pixels - background).max(axis=2) > 0.1
    assert differs.mean() > 0.01  # at least 1 % of the page is drawn on


def test_report_page_lists_the_figure_categories(report, tmp_path):
    done = chromium_run(chromium(), tmp_path / "profile", "--dump-dom", "--virtual-time-budget=10000", report.as_uri())
    assert done.returncode == 0, done.stderr[-2000:]
    rendered = _without_scripts(done.stdout)
    assert not any(f"<span>{c}</span>" in _without_scripts(report.read_text()) for c in CATEGORIES)
    for category in CATEGORIES:  # menu entries that only the report's JavaScript creates
        assert f"<span>{category}</span>" in rendered, category


def _without_scripts(page: str) -> str:
    return re.sub(r"(?is)<(script|style)\b.*?</\1>", "", page)
