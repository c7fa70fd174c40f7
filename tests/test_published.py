"""Self-consistency of the paper's published numbers (``paper_tables/published/*.csv``).

These tests read only the transcribed CSVs and check the paper against itself: the summary
tables (Tables 1-5) against the full appendix tables (Tables 8-39), the ``Avg`` rows of the
trial tables (Tables 20-24) and the ``Average`` column of the PPO tables (Tables 36, 39)
recomputed from their own cells, and a few invariants every per-agent table must satisfy.

Where the paper contradicts itself, the disagreeing cells are listed in
``KNOWN_CONTRADICTIONS`` (also in ``paper_tables/published/contradictions.md``). Every
comparison asserts that exactly the known cells in its scope disagree, so a transcription
error (a new disagreement) or a fixed cell (a known one that disappears) both fail.
"""

from __future__ import annotations

import csv
import re
from collections.abc import Callable, Iterator
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

import pytest

PUBLISHED = Path(__file__).resolve().parents[1] / "paper_tables" / "published"

AGENTS = [
    "Random",
    "TD-Learning (Train)",
    "TD-Learning (Test)",
    "Q-Learning (Train)",
    "Q-Learning (Test)",
    "Go-Explore",
    "Go-Explore GDIR",
    "Go-Explore-Count",
    "Go-Explore-Count GDIR",
    "Explore-Count",
    "Explore-Count GDIR",
]
GO_EXPLORE_AGENTS = AGENTS[5:]
AGENT_COLUMNS = ["Solve Rate", "First Solve Run", "Memory Size", "Avg", "Min", "Max"]
TRIALS = [str(i) for i in range(1, 11)]
SETS = [str(i) for i in range(1, 11)]

DISCRETE_COLUMNS = [
    "Unwalled 10",
    "Unwalled 20",
    "Unwalled 100",
    "Walled 10",
    "Walled 20",
    "Walled 100",
    "Hanoi 3",
    "Hanoi 7",
    "Nim 11",
    "Nim 21",
    "Nim 1001",
]
# Table 1/2 column -> full results table (Sections E, F, G, H).
DISCRETE_SOURCE = dict(zip(DISCRETE_COLUMNS, [8, 9, 10, 14, 15, 16, 25, 26, 27, 28, 29]))

CONTINUOUS_COLUMNS = [
    "Cart Pole 50",
    "Cart Pole 50R",
    "Cart Pole 100",
    "Cart Pole 100R",
    "Cart Pole 175",
    "Cart Pole 175R",
    "Mountain Car Normal",
    "Mountain Car Repeat",
]
# Table 3 column -> full results table (Sections I, J).
CONTINUOUS_SOURCE = dict(zip(CONTINUOUS_COLUMNS, [30, 31, 32, 33, 34, 35, 37, 38]))
# Table 3 PPO cell -> (table, row) whose "Average" it reports.
PPO_SOURCE = {
    ("PPO (Discretized State)", "Cart Pole 50"): (36, "50 (Discrete)"),
    ("PPO (Discretized State)", "Cart Pole 50R"): (36, "50 (Discrete)"),
    ("PPO (Discretized State)", "Cart Pole 100"): (36, "100 (Discrete)"),
    ("PPO (Discretized State)", "Cart Pole 100R"): (36, "100 (Discrete)"),
    ("PPO (Discretized State)", "Cart Pole 175"): (36, "175 (Discrete)"),
    ("PPO (Discretized State)", "Cart Pole 175R"): (36, "175 (Discrete)"),
    ("PPO (Discretized State)", "Mountain Car Normal"): (39, "Discrete (Normal)"),
    ("PPO (Discretized State)", "Mountain Car Repeat"): (39, "Discrete (Repeated)"),
    ("PPO (Continuous State)", "Cart Pole 50"): (36, "50 (Continuous)"),
    ("PPO (Continuous State)", "Cart Pole 50R"): (36, "50 (Continuous)"),
    ("PPO (Continuous State)", "Cart Pole 100"): (36, "100 (Continuous)"),
    ("PPO (Continuous State)", "Cart Pole 100R"): (36, "100 (Continuous)"),
    ("PPO (Continuous State)", "Cart Pole 175"): (36, "175 (Continuous)"),
    ("PPO (Continuous State)", "Cart Pole 175R"): (36, "175 (Continuous)"),
    ("PPO (Continuous State)", "Mountain Car Normal"): (39, "Continuous (Normal)"),
    ("PPO (Continuous State)", "Mountain Car Repeat"): (39, "Continuous (Repeated)"),
}

RANDOM_RANGES = ["[-1,0]", "[-5,0]", "[-10,0]", "[-20,0]", "[-50,0]"]
# Table 4 random-range column -> trial table (Section F.3).
RANDOM_SOURCE = dict(zip(RANDOM_RANGES, [20, 21, 22, 23, 24]))
TABLE4_ROWS = ["First Solve", "Solve Rate", "Memory Size", "Min Steps"]
# Table 4 row -> column of the full/trial tables it summarises.
TABLE4_ATTRIBUTE = {
    "First Solve": "First Solve Run",
    "Solve Rate": "Solve Rate",
    "Memory Size": "Memory Size",
    "Min Steps": "Min",
}

TABLE5_ROWS = [
    "Go-Explore-Count",
    "Go-Explore-Count*",
    "Go-Explore-Count GDIR",
    "Go-Explore-Count GDIR*",
    "Explore-Count",
    "Explore-Count*",
    "Explore-Count GDIR",
    "Explore-Count GDIR*",
]
TABLE36_ROWS = [
    "50 (Discrete)",
    "100 (Discrete)",
    "175 (Discrete)",
    "50 (Continuous)",
    "100 (Continuous)",
    "175 (Continuous)",
]
TABLE39_ROWS = [
    "Discrete (Normal)",
    "Continuous (Normal)",
    "Discrete (Repeated)",
    "Continuous (Repeated)",
]

FULL_AGENT_TABLES = [8, 9, 10, 14, 15, 16, *range(25, 36), 37, 38]
NO_REPLAY_TABLES = [11, 12, 13, 17, 18, 19]  # same environments as 8, 9, 10, 14, 15, 16
TRIAL_TABLES = [20, 21, 22, 23, 24]
ALL_TABLES = [1, 2, 3, 4, 5, *range(8, 40)]

LAYOUT: dict[int, tuple[list[str], list[str]]] = {
    1: (AGENTS, DISCRETE_COLUMNS),
    2: (AGENTS, DISCRETE_COLUMNS),
    3: (
        ["PPO (Discretized State)", "PPO (Continuous State)", *GO_EXPLORE_AGENTS],
        CONTINUOUS_COLUMNS,
    ),
    4: (TABLE4_ROWS, ["Manhattan", "0", *RANDOM_RANGES]),
    5: (TABLE5_ROWS, AGENT_COLUMNS),
    36: (TABLE36_ROWS, [*SETS, "Average"]),
    39: (TABLE39_ROWS, [*SETS, "Average"]),
}
LAYOUT.update({n: (AGENTS, AGENT_COLUMNS) for n in FULL_AGENT_TABLES})
LAYOUT.update({n: (GO_EXPLORE_AGENTS, AGENT_COLUMNS) for n in NO_REPLAY_TABLES})
LAYOUT.update({n: ([*TRIALS, "Avg"], AGENT_COLUMNS) for n in TRIAL_TABLES})

Cell = tuple[int, str, str]  # (table, row, column)

# Cells where the paper disagrees with itself. Key: the cell of the summary (or recomputed)
# side; the full appendix table / the recomputation from printed cells is authoritative.
KNOWN_CONTRADICTIONS: dict[Cell, str] = {
    (3, "Explore-Count GDIR", "Mountain Car Normal"): (
        "Table 3 prints 7; Table 37 First Solve Run is 3 (7 is Table 37's solve rate 7/100)"
    ),
    (4, "Min Steps", "[-5,0]"): "Table 4 prints 557; Table 21 Avg row Min is 557.2",
    (24, "Avg", "Solve Rate"): ("printed 4/100; mean of trials is 4.0/100 (format only: one decimal elsewhere)"),
    (24, "Avg", "Min"): ("printed 561; mean of solved trials (532.0, 590.0) is 561.0 (format only)"),
    (24, "Avg", "Max"): ("printed 8695; mean of solved trials (7972.0, 9418.0) is 8695.0 (format only)"),
}

VALUE = re.compile(r"-|\d+(\.\d+)?(/100)?")
ONE_DECIMAL = Decimal("0.1")


def load(table: int) -> list[dict[str, str]]:
    """The CSV rows of one table, in file order."""
    with open(PUBLISHED / f"table_{table:02d}.csv", newline="") as f:
        return list(csv.DictReader(f))


def grid(table: int) -> dict[str, dict[str, str]]:
    """``grid(n)[row][column]`` -> printed value."""
    cells: dict[str, dict[str, str]] = {}
    for r in load(table):
        cells.setdefault(r["row"], {})[r["column"]] = r["value"]
    return cells


def number(value: str) -> Decimal | None:
    """A printed value as a number ('-' -> None; '99.3/100' -> 99.3; '54' == '54.0')."""
    if value == "-":
        return None
    return Decimal(value.removesuffix("/100"))


def half_up(x: Decimal) -> Decimal:
    return x.quantize(ONE_DECIMAL, rounding=ROUND_HALF_UP)


# --- comparisons ----------------------------------------------------------------------------
# Each check yields (summary cell, printed value, reference value, agree?).
Comparison = tuple[Cell, str, str, bool]


def check_table1_first_solve() -> Iterator[Comparison]:
    t1 = grid(1)
    for agent in AGENTS:
        for col, src in DISCRETE_SOURCE.items():
            ref = grid(src)[agent]["First Solve Run"]
            got = t1[agent][col]
            yield (1, agent, col), got, f"Table {src} {ref}", number(got) == number(ref)


def check_table2_min_steps() -> Iterator[Comparison]:
    t2 = grid(2)
    for agent in AGENTS:
        for col, src in DISCRETE_SOURCE.items():
            ref = grid(src)[agent]["Min"]
            got = t2[agent][col]
            yield (2, agent, col), got, f"Table {src} {ref}", number(got) == number(ref)


def check_table3_go_explore() -> Iterator[Comparison]:
    t3 = grid(3)
    for agent in GO_EXPLORE_AGENTS:
        for col, src in CONTINUOUS_SOURCE.items():
            ref = grid(src)[agent]["First Solve Run"]
            got = t3[agent][col]
            yield (3, agent, col), got, f"Table {src} {ref}", number(got) == number(ref)


def check_table3_ppo() -> Iterator[Comparison]:
    t3 = grid(3)
    for (row, col), (src, src_row) in PPO_SOURCE.items():
        ref = grid(src)[src_row]["Average"]
        got = t3[row][col]
        yield (3, row, col), got, f"Table {src} {ref}", number(got) == number(ref)


def check_table4_vs_table16() -> Iterator[Comparison]:
    t4, t16 = grid(4), grid(16)
    for col, agent in [("Manhattan", "Explore-Count GDIR"), ("0", "Explore-Count")]:
        for row, attr in TABLE4_ATTRIBUTE.items():
            ref = t16[agent][attr]
            got = t4[row][col]
            yield (4, row, col), got, f"Table 16 {ref}", number(got) == number(ref)


def check_table4_vs_trials() -> Iterator[Comparison]:
    t4 = grid(4)
    for col, src in RANDOM_SOURCE.items():
        avg = grid(src)["Avg"]
        for row, attr in TABLE4_ATTRIBUTE.items():
            ref = avg[attr]
            got = t4[row][col]
            yield (4, row, col), got, f"Table {src} {ref}", number(got) == number(ref)


def check_table5() -> Iterator[Comparison]:
    t5 = grid(5)
    for row in TABLE5_ROWS:
        src = 19 if row.endswith("*") else 16
        ref_row = grid(src)[row.removesuffix("*")]
        for col in AGENT_COLUMNS:
            got, ref = t5[row][col], ref_row[col]
            yield (5, row, col), got, f"Table {src} {ref}", got == ref


def trial_average(table: int) -> dict[str, str]:
    """The ``Avg`` row of a trial table recomputed from its 10 printed trial rows.

    Solve rate averaged over all trials; an unsolved trial counts as first solve run 100;
    memory size and steps averaged over solved trials only; round half up to one decimal.
    """
    g = grid(table)
    trials = [g[t] for t in TRIALS]
    solved = [t for t in trials if t["First Solve Run"] != "-"]
    rate = sum(Decimal(t["Solve Rate"].removesuffix("/100")) for t in trials) / len(trials)
    runs = [Decimal(100) if t["First Solve Run"] == "-" else Decimal(t["First Solve Run"]) for t in trials]
    out = {
        "Solve Rate": f"{half_up(rate)}/100",
        "First Solve Run": str(half_up(sum(runs) / len(runs))),
    }
    for col in ["Memory Size", "Avg", "Min", "Max"]:
        values = [Decimal(t[col]) for t in solved]
        out[col] = str(half_up(sum(values) / len(values))) if values else "-"
    return out


def check_trial_averages() -> Iterator[Comparison]:
    for table in TRIAL_TABLES:
        printed = grid(table)["Avg"]
        for col, ref in trial_average(table).items():
            got = printed[col]
            yield (table, "Avg", col), got, f"recomputed {ref}", got == ref


def check_ppo_averages() -> Iterator[Comparison]:
    for table in (36, 39):
        for row, cells in grid(table).items():
            runs = [Decimal(100) if cells[s] == "-" else Decimal(cells[s]) for s in SETS]
            ref = str(half_up(sum(runs) / len(runs)))
            got = cells["Average"]
            yield (table, row, "Average"), got, f"recomputed {ref}", got == ref


def check_no_replay_first_solve() -> Iterator[Comparison]:
    """Sections E.2/F.2: replay only acts after the first solve, so run and memory agree."""
    for table, src in zip(NO_REPLAY_TABLES, [8, 9, 10, 14, 15, 16]):
        g, ref_g = grid(table), grid(src)
        for agent in GO_EXPLORE_AGENTS:
            for col in ["First Solve Run", "Memory Size"]:
                got, ref = g[agent][col], ref_g[agent][col]
                yield (table, agent, col), got, f"Table {src} {ref}", got == ref


CHECKS: dict[str, Callable[[], Iterator[Comparison]]] = {
    "table-1-vs-appendix-first-solve-run": check_table1_first_solve,
    "table-2-vs-appendix-min-steps": check_table2_min_steps,
    "table-3-vs-tables-30-38-first-solve-run": check_table3_go_explore,
    "table-3-ppo-vs-tables-36-39-average": check_table3_ppo,
    "table-4-vs-table-16": check_table4_vs_table16,
    "table-4-vs-tables-20-24-avg": check_table4_vs_trials,
    "table-5-vs-tables-16-19": check_table5,
    "tables-20-24-avg-recomputed": check_trial_averages,
    "tables-36-39-average-recomputed": check_ppo_averages,
    "tables-11-13-17-19-first-solve-vs-replay": check_no_replay_first_solve,
}


@pytest.mark.parametrize("name", list(CHECKS))
def test_paper_agrees_with_itself(name: str) -> None:
    comparisons = list(CHECKS[name]())
    assert comparisons, "a check that compares nothing cannot fail"
    compared = {cell for cell, *_ in comparisons}
    disagree = {cell: (got, ref) for cell, got, ref, ok in comparisons if not ok}
    for cell, (got, ref) in sorted(disagree.items()):
        note = KNOWN_CONTRADICTIONS.get(cell, "NEW, not in KNOWN_CONTRADICTIONS")
        print(f"contradiction Table {cell[0]} / {cell[1]} / {cell[2]}: printed {got} vs {ref} -- {note}")
    expected = {cell for cell in KNOWN_CONTRADICTIONS if cell in compared}
    assert set(disagree) == expected


def test_every_known_contradiction_is_compared() -> None:
    compared = {cell for check in CHECKS.values() for cell, *_ in check()}
    assert set(KNOWN_CONTRADICTIONS) <= compared


def test_contradictions_md_lists_every_known_contradiction() -> None:
    text = (PUBLISHED / "contradictions.md").read_text()
    for table, row, column in KNOWN_CONTRADICTIONS:
        line = f"| {table} | {row} | {column} |"
        assert line in text, line


# --- layout and invariants ------------------------------------------------------------------


@pytest.mark.parametrize("table", ALL_TABLES, ids=lambda n: f"table-{n}")
def test_table_layout(table: int) -> None:
    path = PUBLISHED / f"table_{table:02d}.csv"
    assert path.exists()
    with open(path, newline="") as f:
        assert next(csv.reader(f)) == ["table", "row", "column", "value"]
    rows, columns = LAYOUT[table]
    records = load(table)
    assert len(records) == len(rows) * len(columns)
    assert [(r["row"], r["column"]) for r in records] == [(r, c) for r in rows for c in columns]
    assert all(r["table"] == str(table) for r in records)
    for r in records:
        assert VALUE.fullmatch(r["value"]), r


def test_no_stray_files() -> None:
    names = {p.name for p in PUBLISHED.glob("table_*.csv")}
    assert names == {f"table_{n:02d}.csv" for n in ALL_TABLES}


@pytest.mark.parametrize(
    "table",
    [*FULL_AGENT_TABLES, *NO_REPLAY_TABLES, *TRIAL_TABLES],
    ids=lambda n: f"table-{n}",
)
def test_agent_rows_are_coherent(table: int) -> None:
    for row, cells in grid(table).items():
        if row == "Avg":
            continue
        solves = int(cells["Solve Rate"].removesuffix("/100"))
        if solves == 0:
            assert all(cells[c] == "-" for c in AGENT_COLUMNS[1:]), row
            continue
        run = int(cells["First Solve Run"])
        assert 1 <= run <= 100 and solves <= 101 - run, row
        avg, low, high = (Decimal(cells[c]) for c in ["Avg", "Min", "Max"])
        assert low <= avg <= high, row
        if solves == 1:
            assert low == avg == high, row
        # Only the random agent keeps no memory.
        assert (cells["Memory Size"] == "-") == (row == "Random"), row
