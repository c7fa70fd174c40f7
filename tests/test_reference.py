"""Exactness against the authors' own runs.

Two sources of truth:

- the authors' traces, ``<repository root>/../shared/reference/notebook-traces.json`` (the
  folder can be overridden with ``GDIR_REFERENCE``): cell id -> ``{runs: [[solved, steps], ...],
  first_solve_memory}``, one pair per run of the notebooks;
- the committed result JSONs ``results/<cell id>.json``: every recomputed cell must give the
  committed ``runs_detail`` exactly.

Either one missing fails the test under ``CI=true`` (naming the file) and skips it elsewhere
(``conftest.require_file``).  Every comparison is exact (the computation is deterministic: no
tolerance).  The default run covers a fast subset (all cells of Nim 11, Hanoi 3, Walled Maze
10 and 20, Unwalled Maze 10 and two random-intrinsic trials); ``-m slow`` runs every cell of
the discrete and continuous grids.  Finally the published tables are re-rendered from results
and compared as printed.
"""

from __future__ import annotations

import csv
import json
from functools import cache
from pathlib import Path

import pytest
from conftest import TRACES, require, require_file
from synthetic import with_provenance

from gdir import experiments as ex
from gdir.check import equal_as_printed
from gdir.evaluate import run_cell
from gdir.results import load_result, result_path, summarise, write_json_atomic
from gdir.tables import MISSING, table_data

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
PUBLISHED = ROOT / "paper_tables" / "published"

FAST_ENVS = ("nim-11", "hanoi-3", "walled-maze-10", "unwalled-maze-10", "walled-maze-20")
FAST_CELLS = [c.id for c in ex.discrete_cells() if c.env in FAST_ENVS] + [
    "walled-maze-100/explore-count-random-1/replay/trial-0",
    "walled-maze-100/explore-count-random-1/replay/trial-1",
]
ALL_CELLS = [c.id for c in ex.discrete_cells() + ex.continuous_cells()]
#: Tables whose every cell is in the fast subset: recomputed in the default run.
FAST_TABLES = (8, 11, 14, 15, 17, 18, 25, 27)


@cache
def _traces() -> dict:
    return json.loads(TRACES.read_text())


def traces() -> dict:
    """The reference traces (fails under CI=true, else skips, when the file is missing)."""
    require_file(TRACES, "the authors' reference traces (set GDIR_REFERENCE to their folder)")
    return _traces()


@cache
def computed(cid: str) -> dict:
    return run_cell(ex.parse_cell(cid))


def first_difference(ours: list, theirs: list) -> str:
    for i, (a, b) in enumerate(zip(ours, theirs)):
        if a != b:
            return f"run {i + 1}: ours {a}, reference {b}"
    return f"lengths differ: {len(ours)} vs {len(theirs)}"


def check_trace(cid: str) -> None:
    data = traces()
    assert cid in data, f"{cid} has no reference trace"
    doc = computed(cid)
    ours = [[r["solved"], r["steps"]] for r in doc["runs_detail"]]
    ref = data[cid]["runs"]
    assert ours == ref, f"{cid}: first mismatch at {first_difference(ours, ref)}"
    assert doc["summary"]["first_solve_memory"] == data[cid]["first_solve_memory"]


def check_committed(cid: str) -> None:
    path = require_file(result_path(RESULTS, cid), "a committed result")
    committed = load_result(path, cid)
    doc = computed(cid)
    assert committed["fidelity"] == "paper"
    assert committed["cell"] == doc["cell"]
    assert doc["runs_detail"] == committed["runs_detail"], (
        f"{cid}: first mismatch at {first_difference(doc['runs_detail'], committed['runs_detail'])}"
    )
    assert committed["summary"] == summarise(committed["runs_detail"])


def cell_label(cid: str) -> str:
    """``walled-maze-10/explore-count-gdir`` (+ ``/no-replay``, ``/trial-k`` when not the default)."""
    env, agent, replay, trial = cid.split("/")
    label = f"{env}/{agent}"
    if replay == "no-replay" and ex.agent_has_replay(agent):
        label += "/no-replay"
    if trial != "trial-0" or ex.Cell(env, agent, True).random_range is not None:
        label += f"/{trial}"
    return label


@pytest.mark.parametrize("cid", FAST_CELLS, ids=cell_label)
def test_fast_cell_matches_trace(cid):
    check_trace(cid)


@pytest.mark.parametrize("cid", FAST_CELLS, ids=cell_label)
def test_fast_cell_matches_committed_result(cid):
    check_committed(cid)


@pytest.mark.slow
@pytest.mark.parametrize("cid", ALL_CELLS, ids=cell_label)
def test_every_cell_matches_trace(cid):
    check_trace(cid)


@pytest.mark.slow
@pytest.mark.parametrize("cid", ALL_CELLS, ids=cell_label)
def test_every_cell_matches_committed_result(cid):
    check_committed(cid)


def test_fast_subset_is_what_it_claims():
    assert len(FAST_CELLS) == len(set(FAST_CELLS))
    # Tables 8, 14, 25, 27 (11 agents each), 15 (11 agents), 17, 18 and 11 (6 variants each)
    assert len(FAST_CELLS) == 11 * 5 + 6 * 3 + 2
    assert set(FAST_CELLS) <= set(ALL_CELLS)
    for t in FAST_TABLES:
        assert {c.id for _, c in ex.table_rows(t)} <= set(FAST_CELLS)


def test_traces_cover_the_grid():
    data = traces()
    assert set(data) == set(ALL_CELLS)
    for cid, rec in data.items():
        assert len(rec["runs"]) == ex.RUNS, cid


# --- published tables ------------------------------------------------------------------------------


def published(table: int) -> dict[tuple[str, str], str]:
    with open(PUBLISHED / f"table_{table:02d}.csv", newline="") as fh:
        return {(r["row"], r["column"]): r["value"] for r in csv.DictReader(fh) if int(r["table"]) == table}


def compare_with_published(table: int, root) -> None:
    data = table_data(table, root)
    pub = published(table)
    printed = {(row, col): v for row, col, v in data.items()}
    assert set(printed) == set(pub), f"Table {table}: rows/columns differ from the published table"
    wrong = [
        f"{row} / {col}: published {pub[(row, col)]}, regenerated {v}"
        for (row, col), v in printed.items()
        if not equal_as_printed(pub[(row, col)], v)
    ]
    assert not wrong, f"Table {table}:\n" + "\n".join(wrong)


@pytest.mark.parametrize("table", [14, 8, 25, 27], ids=lambda t: f"table-{t}")
def test_published_table_from_committed_results(table):
    data = table_data(table, RESULTS)
    missing = [f"{row} / {col}" for row, col, v in data.items() if v == MISSING]
    require(not missing, f"committed results of Table {table} under {RESULTS} ({len(missing)} cells print '?')")
    compare_with_published(table, RESULTS)


@pytest.mark.parametrize("table", FAST_TABLES, ids=lambda t: f"table-{t}")
def test_published_table_recomputed(table, tmp_path):
    """The same, from cells recomputed here (so CI checks the tables without committed results)."""
    for _, cell in ex.table_rows(table):
        write_json_atomic(result_path(tmp_path, cell.id), with_provenance(computed(cell.id)))
    compare_with_published(table, tmp_path)
