"""The annotated paper (``paper_tables/claims.html``) opened in headless Chromium, from ``file://``.

Marked ``browser`` (not in the default run): ``python -m pytest -q -m browser``.  Needs Debian's
``chromium``; without it the tests skip, and under ``CI=true`` they fail (tests/test_report_browser.py).
The page's panel is built by its script, so the DOM is read after the scripts ran.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from conftest import REPO
from test_report_browser import chromium, chromium_run

from gdir import claims as cl

pytestmark = pytest.mark.browser

PAGE = REPO / "paper_tables" / "claims.html"


def dom(tmp_path: Path, url: str) -> str:
    done = chromium_run(chromium(), tmp_path / "profile", "--dump-dom", "--virtual-time-budget=5000", url)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def test_every_audited_sentence_is_graded_in_the_browser(tmp_path):
    page = dom(tmp_path, PAGE.as_uri())
    entries = cl.coverage.entries()
    graded = re.findall(r'<span class="sentence graded g-(\w+)"[^>]*data-claim="([^"]+)" data-grade="([^"]+)"', page)
    audited = [e for e in entries if e.status == cl.coverage.CLAIM]
    assert len(graded) == len(audited) >= 80
    claims = cl.claims()
    assert [ids.split() for _, ids, _ in graded] == [[c.id for c in cl.coverage.claims_of(e, claims)] for e in audited]
    assert {g for _, _, g in graded} <= set(cl.engine.ORDER)
    assert len(re.findall(r'<span class="sentence ungraded"[^>]*title="not checked: ', page)) == len(entries) - len(
        audited
    )
    assert '<aside id="panel" hidden=""></aside>' in page  # closed until a sentence is clicked


def test_a_claim_opens_its_reading_numbers_and_evidence(tmp_path):
    """``claims.html#C41`` opens C41's panel (as a click does): its reading, its grade per view and
    the link to its evidence page, which exists."""
    page = dom(tmp_path, PAGE.as_uri() + "#C41")
    panel = re.search(r'<aside id="panel">(.*?)</aside>', page, re.S)
    assert panel, "the panel did not open"
    text = panel.group(1)
    c = cl.by_id("C41")
    assert "C41: fails" in text and c.reading[:60] in text
    assert "Published</dt><dd>fails: only Explore-Count GDIR solves: 11 for, 0 tie, 2 against" in text
    link = re.search(r'<a href="([^"]+)">evidence', text).group(1)
    path, anchor = link.split("#")
    assert (PAGE.parent / path).exists() and f"\n## {anchor.upper()}\n" in (PAGE.parent / path).read_text()
    assert 'class="sentence graded g-fails target"' in page


def test_the_annotated_paper_is_a_page_of_the_snakemake_report():
    """The claims rule marks claims.html as a report output with its caption, and the `figures`
    target (`snakemake --report paper_report.html figures`, tests/test_report_browser.py) asks for it."""
    claims = (REPO / "workflow/rules/claims.smk").read_text()
    assert re.search(
        r'html=report\("paper_tables/claims.html", caption="../report/claims.rst", category="audit"\)', claims
    )
    assert (REPO / "workflow/report/claims.rst").read_text().startswith("The paper annotated")
    figures = (REPO / "workflow/rules/figures.smk").read_text().split("rule figures:", 1)[1].split("\nrule ", 1)[0]
    assert '["paper_tables/claims.html"] if DEFAULT else []' in figures
