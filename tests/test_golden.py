"""The committed outputs, regenerated in-process from the committed results.

``paper_tables/table_NN.{md,tex}`` and ``paper_tables/diff.{md,json}`` are computed by the code
from ``results/``; CI re-renders them with Snakemake, this does the same in the fast suite so a
change to the renderer or the gate that alters any printed character fails here, naming the
file.  (A deliberate change re-renders and commits them: ``snakemake -j2 all --forcerun table``.)
"""

from __future__ import annotations

import argparse
import difflib

import pytest
from conftest import REPO, require_file

from gdir.check import main as check_main
from gdir.tables import render, table_data

TABLES = REPO / "paper_tables"
RESULTS = REPO / "results"


def first_difference(name: str, ours: str, committed: str) -> str:
    diff = difflib.unified_diff(committed.splitlines(), ours.splitlines(), f"committed {name}", "regenerated", n=0)
    return "\n".join(list(diff)[:12])


def test_committed_diff_is_what_the_gate_writes(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(REPO)  # the report names result files as `gdir check` run at the root does
    for name in ("diff.md", "diff.json", "expected.json", "deviations.csv"):
        require_file(TABLES / name, f"the committed paper_tables/{name}")
    args = argparse.Namespace(
        results="results",
        published="paper_tables/published",
        expected="paper_tables/expected.json",
        ledger="paper_tables/deviations.csv",
        out_md=str(tmp_path / "diff.md"),
        out_json=str(tmp_path / "diff.json"),
        bless=False,
    )
    assert check_main(args) == 0, capsys.readouterr().out  # the committed gate passes
    out = capsys.readouterr().out
    assert out.rstrip().endswith("gate: pass")
    for name in ("diff.md", "diff.json"):
        ours, committed = (tmp_path / name).read_text(), (TABLES / name).read_text()
        assert ours == committed, first_difference(name, ours, committed)


@pytest.mark.parametrize("number", range(1, 40), ids=lambda n: f"table-{n:02d}")
def test_committed_table_is_what_the_renderer_prints(number):
    data = table_data(number, RESULTS)
    for fmt in ("md", "tex"):
        path = require_file(TABLES / f"table_{number:02d}.{fmt}", f"the committed Table {number} ({fmt})")
        ours, committed = render(data, fmt), path.read_text()
        assert ours == committed, first_difference(path.name, ours, committed)
