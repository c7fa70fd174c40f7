"""Tables 1-5 against the paper: rendered from results that print the paper's appendix tables.

Every appendix row the summary tables read (Tables 8-39) is written as a valid result whose
runs print exactly the published values; Tables 1-5 built from them must then print the
published Tables 1-5, cell for cell, except where the paper contradicts itself
(``paper_tables/published/contradictions.md``), where they print the appendix's value.  The
expectation is the paper, not a second run of the code under test.
"""

from __future__ import annotations

import csv
import json
from decimal import Decimal
from pathlib import Path

import pytest
from conftest import REPO

from gdir import experiments as ex
from gdir.summary import SCHEMA, summarise
from gdir.tables import table_data

PUBLISHED = REPO / "paper_tables" / "published"
APPENDIX = [8, 9, 10, 14, 15, 16, 19, *range(20, 40)]
#: The paper's self-contradictions in Tables 1-5: cell -> (printed, what the appendix gives).
CONTRADICTIONS = {
    (3, "Explore-Count GDIR", "Mountain Car Normal"): ("7", "3"),
    (4, "Min Steps", "[-5,0]"): ("557", "557.2"),
}


def published(table: int) -> dict[tuple[str, str], str]:
    with open(PUBLISHED / f"table_{table:02d}.csv", newline="") as fh:
        return {(r["row"], r["column"]): r["value"] for r in csv.DictReader(fh) if int(r["table"]) == table}


def steps_for(k: int, avg: str, mn: int, mx: int) -> list[int]:
    """``k`` whole step counts with min ``mn``, max ``mx`` and a mean that prints as ``avg``."""
    if k == 1:
        assert mn == mx and f"{mn:.1f}" == avg
        return [mn]
    lo, hi = mn * (k - 1) + mx, mn + mx * (k - 1)
    total = next(t for t in range(lo, hi + 1) if f"{t / k:.1f}" == avg)
    steps = [mn] * (k - 1) + [mx]
    extra = total - sum(steps)
    for i in range(1, k - 1):
        add = min(extra, mx - mn)
        steps[i] += add
        extra -= add
    assert extra == 0 and sum(steps) == total
    return steps


def runs_printing(values: list[str]) -> list[dict]:
    """100 runs whose summary prints ``values`` (Solve Rate, First Solve Run, Memory, Avg, Min, Max)."""
    rate, first, memory, avg, mn, mx = values
    k = int(rate.removesuffix("/100"))
    runs = [{"solved": False, "steps": 1000, "memory": None} for _ in range(100)]
    if k == 0:
        assert first == memory == avg == mn == mx == "-"
        return runs
    f = int(first)
    assert f - 1 + k <= 100
    mem = None if memory == "-" else int(memory)
    for i, s in enumerate(steps_for(k, avg, int(Decimal(mn)), int(Decimal(mx)))):
        runs[f - 1 + i] = {"solved": True, "steps": s, "memory": mem}
    return runs


def ppo_runs(value: str) -> list[dict]:
    """A PPO set: unsolved runs until the first solve (``-``: 100 unsolved runs)."""
    if value == "-":
        return [{"solved": False, "steps": 60, "memory": None}] * 100
    n = int(value)
    return [{"solved": False, "steps": 60, "memory": None}] * (n - 1) + [{"solved": True, "steps": 80, "memory": None}]


def write(root: Path, cell: ex.Cell, runs: list[dict]) -> None:
    doc = {
        "schema": SCHEMA,
        "cell": {
            "id": cell.id,
            "env": cell.env,
            "agent": cell.agent,
            "replay": cell.replay,
            "trial": cell.trial,
            "runs": len(runs),
        },
        "fidelity": "paper",
        "summary": summarise(runs),
        "runs_detail": runs,
        "provenance": {"code_hash": "0123456789abcdef"},
    }
    path = root / f"{cell.id}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))


@pytest.fixture(scope="module")
def paper_root(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("paper")
    written: dict[str, list] = {}
    for t in APPENDIX:
        pub = published(t)
        if t in ex.PPO_TABLES:
            rows = ex.table_rows(t)
            for label, _, _ in ex.PPO_TABLES[t]:
                cells = [c for lab, c in rows if lab == label]
                for k, cell in enumerate(cells):
                    written[cell.id] = ppo_runs(pub[(label, str(k + 1))])
            continue
        columns = ["Solve Rate", "First Solve Run", "Memory Size", "Avg", "Min", "Max"]
        for label, cell in ex.table_rows(t):
            runs = runs_printing([pub[(label, c)] for c in columns])
            assert written.setdefault(cell.id, runs) == runs, f"{cell.id} is in two tables with different values"
    for cid, runs in written.items():
        write(root, ex.parse_cell(cid), runs)
    return root


def same_number(a: str, b: str) -> bool:
    """Equal as numbers: ``3`` and ``3.0``, ``4/100`` and ``4.0/100``; ``-`` only equals ``-``."""
    if "-" in (a, b) and not (a.startswith("-") and a != "-"):
        return a == b
    return Decimal(a.removesuffix("/100")) == Decimal(b.removesuffix("/100"))


def test_appendix_tables_print_as_published(paper_root):
    """The synthetic results print the appendix tables themselves (the fixture is right)."""
    for t in (14, 16, 21, 36, 37):
        ours = {(row, col): v for row, col, v in table_data(t, paper_root).items()}
        pub = published(t)
        assert set(ours) == set(pub)
        wrong = {k: (v, pub[k]) for k, v in ours.items() if not same_number(v, pub[k])}
        assert not wrong, f"Table {t}: {wrong}"


@pytest.mark.parametrize("table", [1, 2, 3, 4, 5])
def test_summary_table_prints_the_published_one(paper_root, table):
    ours = {(row, col): v for row, col, v in table_data(table, paper_root).items()}
    pub = published(table)
    assert set(pub) <= set(ours), f"Table {table}: the paper's rows/columns are not all printed"
    if table != 3:  # Table 3 of the paper leaves out the agents without Go-Explore's archive
        assert set(ours) == set(pub)
    wrong = {}
    for key, printed in pub.items():
        v = ours[key]
        if (table, *key) in CONTRADICTIONS:
            assert printed == CONTRADICTIONS[(table, *key)][0]
            printed = CONTRADICTIONS[(table, *key)][1]
        if not same_number(v, printed):
            wrong[key] = (v, printed)
    assert not wrong, f"Table {table}: ours vs published {wrong}"


#: Exact strings of a few cells (format included), read off the paper.
PINNED = [
    (1, "Explore-Count GDIR", "Walled 100", "1"),
    (1, "Random", "Hanoi 7", "-"),
    (2, "Explore-Count GDIR", "Walled 10", "34"),
    (3, "PPO (Discretized State)", "Cart Pole 50", "3.7"),
    (3, "Explore-Count GDIR", "Mountain Car Normal", "3"),
    (4, "Min Steps", "[-5,0]", "557.2"),
    (4, "Solve Rate", "Manhattan", "100/100"),
    (5, "Explore-Count GDIR*", "Solve Rate", "34/100"),
]


@pytest.mark.parametrize(("table", "row", "column", "value"), PINNED)
def test_pinned_cells(paper_root, table, row, column, value):
    assert table_data(table, paper_root).cell(row, column) == value
