"""The regression gate ``gdir check`` on temporary copies of results and published tables.

The committed ``results/`` is copied to a temporary directory; the cells of Tables 14 (Walled
Maze 10x10) and 27 (Nim 11) that it lacks are computed there (about a second), and the gate
runs against a published directory holding only ``table_14.csv`` and ``table_27.csv``.
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import mann_whitney_two_sided, require, run_gdir

from gdir import experiments as ex
from gdir.check import cell_name, equal_as_printed, ppo_row_test

ROOT = Path(__file__).resolve().parents[1]
PUBLISHED = ROOT / "paper_tables" / "published"
TABLES = (14, 27)
TAMPERED = "walled-maze-10/explore-count-gdir/replay/trial-0"


# --- unit: equal as printed, the PPO row test --------------------------------------------------


@pytest.mark.parametrize(
    ("published", "regenerated", "equal"),
    [
        ("561", "561.0", True),
        ("561.0", "561", True),
        ("4/100", "4.0/100", True),
        ("99.3/100", "99.3/100", True),
        ("-", "-", True),
        ("-", "0", False),
        ("0", "-", False),
        ("-", "?", False),
        ("?", "?", False),
        ("557", "557.2", False),
        ("34.3", "34.2", False),
        ("4/100", "4/50", False),
        ("4/100", "4", False),
    ],
)
def test_equal_as_printed(published, regenerated, equal):
    assert equal_as_printed(published, regenerated) is equal


def test_ppo_row_test_identical_lists():
    sets = ["17", "3", "5", "5", "1", "2", "6", "3", "3", "15"]
    t = ppo_row_test(sets, list(sets))
    assert 0.0 <= t["p"] <= 1.0
    assert t["p"] > 0.05
    assert t["mean_ours"] == t["mean_paper"] == 6.0
    lo, hi = t["mean_diff_ci95"]
    assert lo <= 0.0 <= hi


def test_ppo_row_test_dash_counts_as_100_and_detects_a_shift():
    t = ppo_row_test(["-"] * 10, ["1", "2", "1", "3", "2", "1", "2", "1", "2", "1"])
    assert t["mean_paper"] == 100.0
    assert 0.0 <= t["p"] < 0.05
    assert t["mean_diff_ci95"][1] < 0
    assert ppo_row_test(["-"] * 10, ["-"] * 10)["p"] > 0.05


# --- the CLI on temporary copies ---------------------------------------------------------------


@pytest.fixture(scope="module")
def base(tmp_path_factory) -> Path:
    """Results (committed copy + computed Table 14/27 cells) and a two-table published dir."""
    from gdir.compute import timed_compute_cell
    from gdir.results import result_path, write_json_atomic

    base = tmp_path_factory.mktemp("check-base")
    results = base / "results"
    if (ROOT / "results").is_dir():
        # temporary files of writers running concurrently may vanish mid-copy: leave them out
        shutil.copytree(ROOT / "results", results, ignore=shutil.ignore_patterns(".*.tmp"))
    for t in TABLES:
        for _, cell in ex.table_rows(t):
            if not result_path(results, cell.id).exists():
                write_json_atomic(result_path(results, cell.id), timed_compute_cell(cell))
    published = base / "published"
    published.mkdir()
    for t in TABLES:
        shutil.copy(PUBLISHED / f"table_{t:02d}.csv", published)
    return base


@pytest.fixture
def work(base, tmp_path) -> Path:
    """A private copy of the base: the published dir and the result files its tables read."""
    shutil.copytree(base / "published", tmp_path / "published")
    for t in TABLES:
        for _, cell in ex.table_rows(t):
            dst = tmp_path / "results" / f"{cell.id}.json"
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(base / "results" / f"{cell.id}.json", dst)
    return tmp_path


def gdir_check(work: Path, *extra: str) -> subprocess.CompletedProcess:
    cmd = [
        "check",
        "--results",
        str(work / "results"),
        "--published",
        str(work / "published"),
        "--expected",
        str(work / "expected.json"),
        "--ledger",
        str(work / "deviations.csv"),
        "--out-md",
        str(work / "diff.md"),
        "--out-json",
        str(work / "diff.json"),
        *extra,
    ]
    return run_gdir(*cmd, cwd=work)


def bless(work: Path) -> None:
    p = gdir_check(work, "--bless")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "blessed" in p.stdout


def records(work: Path) -> dict[tuple[int, str, str], dict]:
    doc = json.loads((work / "diff.json").read_text())
    return {(r["table"], r["row"], r["column"]): r for r in doc["records"]}


def tamper_result(work: Path, cid: str, run: int, **fields) -> None:
    """Edit one run of a result and recompute its summary: a valid file with other numbers.

    In the Walled Maze 10x10 Explore-Count GDIR cell, run 0 solves in 60 steps with memory 62
    and the other 99 runs in 34: steps=61 changes only the printed Max (the average stays
    34.3), memory=63 only the Memory Size.
    """
    from gdir.summary import summarise

    path = work / "results" / f"{cid}.json"
    doc = json.loads(path.read_text())
    doc["runs_detail"][run].update(fields)
    doc["summary"] = summarise(doc["runs_detail"])
    path.write_text(json.dumps(doc))


TAMPERED_FILE = f"{TAMPERED}.json"


def write_ledger(work: Path, rows: list[tuple]) -> None:
    with open(work / "deviations.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["table", "row", "column", "cause", "evidence"])
        w.writerows(rows)


def test_blessed_copy_passes(work):
    bless(work)
    expected = json.loads((work / "expected.json").read_text())
    assert len(expected) == 2 * 11 * 6
    assert set(expected.values()) == {"exact"}
    p = gdir_check(work)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "table 14: exact 66" in p.stdout and "table 27: exact 66" in p.stdout
    assert p.stdout.strip().endswith("gate: pass")
    assert {r["class"] for r in records(work).values()} == {"exact"}
    assert "Gate: pass" in (work / "diff.md").read_text()


def test_tampered_result_fails_and_names_the_cell(work):
    bless(work)
    published_max = records_published(work, 14, "Explore-Count GDIR", "Max")
    assert published_max == "60.0"
    tamper_result(work, TAMPERED, 0, steps=61)
    p = gdir_check(work)
    assert p.returncode != 0
    path = work / "results" / TAMPERED_FILE
    assert f"FAIL 14/Explore-Count GDIR/Max: mismatch (published 60.0, regenerated 61.0) in {path}" in p.stdout
    assert "gate: FAIL" in p.stdout
    recs = records(work)
    assert recs[(14, "Explore-Count GDIR", "Max")]["class"] == "mismatch"
    assert recs[(14, "Explore-Count GDIR", "Max")]["regenerated"] == "61.0"
    assert recs[(14, "Explore-Count GDIR", "Max")]["files"] == [str(path)]
    assert sum(r["class"] != "exact" for r in recs.values()) == 1
    assert all("files" not in r for r in recs.values() if r["class"] == "exact")
    md = (work / "diff.md").read_text()
    assert "| Explore-Count GDIR | Max | 60.0 | 61.0 | mismatch |  |" in md
    assert f"- 14/Explore-Count GDIR/Max: mismatch (published 60.0, regenerated 61.0) in {path}" in md
    assert "Gate: FAIL (1 failures)" in md


def records_published(work: Path, table: int, row: str, column: str) -> str:
    with open(work / "published" / f"table_{table:02d}.csv", newline="") as fh:
        for rec in csv.DictReader(fh):
            if (int(rec["table"]), rec["row"], rec["column"]) == (table, row, column):
                return rec["value"]
    raise KeyError((table, row, column))


def test_tampered_published_number_fails_and_names_it(work):
    bless(work)
    path = work / "published" / "table_27.csv"
    lines = path.read_text().splitlines()
    # Nim 11, Explore-Count GDIR, First Solve Run: change the printed value
    i = next(k for k, ln in enumerate(lines) if ln.startswith("27,Explore-Count GDIR,First Solve Run,"))
    old = lines[i].rsplit(",", 1)[1]
    new = str(int(old) + 7)
    lines[i] = f"27,Explore-Count GDIR,First Solve Run,{new}"
    path.write_text("\n".join(lines) + "\n")
    p = gdir_check(work)
    assert p.returncode != 0
    assert f"FAIL 27/Explore-Count GDIR/First Solve Run: mismatch (published {new}, regenerated {old})" in p.stdout
    rec = records(work)[(27, "Explore-Count GDIR", "First Solve Run")]
    assert (rec["class"], rec["published"], rec["regenerated"]) == ("mismatch", new, old)


def test_deleted_result_is_missing_and_fails_the_blessed_gate(work):
    bless(work)
    (work / "results" / f"{TAMPERED}.json").unlink()
    p = gdir_check(work)
    assert p.returncode != 0
    recs = records(work)
    for column in ("Solve Rate", "First Solve Run", "Memory Size", "Avg", "Min", "Max"):
        assert recs[(14, "Explore-Count GDIR", column)]["class"] == "missing"
        assert recs[(14, "Explore-Count GDIR", column)]["regenerated"] == "?"
        assert f"FAIL 14/Explore-Count GDIR/{column}: missing but blessed exact" in p.stdout
        assert f"regenerated ?) in {work / 'results' / TAMPERED_FILE}" in p.stdout
    assert sum(r["class"] == "missing" for r in recs.values()) == 6
    failures = json.loads((work / "diff.json").read_text())["failures"]
    assert len(failures) == 6
    # a cell never blessed may be missing without failing the gate
    (work / "expected.json").unlink()
    assert gdir_check(work).returncode == 0


def test_ledger_entry_turns_a_difference_into_a_known_deviation(work):
    bless(work)
    tamper_result(work, TAMPERED, 0, steps=61)
    write_ledger(work, [(14, "Explore-Count GDIR", "Max", "tampered by the test", "tests/test_check.py")])
    # blessed exact: a known deviation is worse, so the gate still fails ...
    p = gdir_check(work)
    assert p.returncode != 0
    assert "FAIL 14/Explore-Count GDIR/Max: known deviation but blessed exact" in p.stdout
    assert f"in {work / 'results' / TAMPERED_FILE}" in p.stdout
    rec = records(work)[(14, "Explore-Count GDIR", "Max")]
    assert rec["class"] == "known deviation" and rec["cause"] == "tampered by the test"
    # ... blessed as a known deviation, it passes
    bless(work)
    assert json.loads((work / "expected.json").read_text())["14/Explore-Count GDIR/Max"] == "known deviation"
    p = gdir_check(work)
    assert p.returncode == 0, p.stdout
    assert "table 14: exact 65, known deviation 1" in p.stdout
    assert (
        "| Explore-Count GDIR | Max | 60.0 | 61.0 | known deviation | tampered by the test |"
        in (work / "diff.md").read_text()
    )
    # and fixing the cell again is fine (exact is better than the blessed class)
    tamper_result(work, TAMPERED, 0, steps=60)
    assert gdir_check(work).returncode == 0
    assert records(work)[(14, "Explore-Count GDIR", "Max")]["class"] == "exact"


def test_ledger_star_covers_the_whole_row(work):
    tamper_result(work, TAMPERED, 0, steps=61, memory=63)
    write_ledger(work, [(14, "Explore-Count GDIR", "*", "whole row", "")])
    bless(work)
    p = gdir_check(work)
    assert p.returncode == 0, p.stdout
    recs = records(work)
    assert recs[(14, "Explore-Count GDIR", "Memory Size")]["class"] == "known deviation"
    assert recs[(14, "Explore-Count GDIR", "Max")]["class"] == "known deviation"
    assert recs[(14, "Explore-Count GDIR", "Avg")]["class"] == "exact"


def test_bless_refuses_a_mismatch(work):
    bless(work)
    before = (work / "expected.json").read_text()
    tamper_result(work, TAMPERED, 0, steps=61)
    p = gdir_check(work, "--bless")
    assert p.returncode != 0
    assert "cannot bless 14/Explore-Count GDIR/Max: mismatch" in p.stdout
    assert (work / "expected.json").read_text() == before


def test_ppo_rows_are_tested_as_distributions(base, tmp_path):
    """Table 36 against the committed PPO sets: a complete row is 'consistent' iff p > 0.05
    (else a mismatch), with U and p recomputed here by hand from the result files and the
    published sets; an incomplete row is 'missing'."""
    from gdir.check import classify, load_published

    published = load_published(PUBLISHED)
    t36 = {k: v for k, v in published.items() if k[0] == 36}
    recs = classify(t36, base / "results", {})
    by_row: dict[str, list[dict]] = {}
    for r in recs:
        by_row.setdefault(r["row"], []).append(r)
    complete = 0
    for row, rs in by_row.items():
        cells = [c for label, c in ex.table_rows(36) if label == row]
        have = all((base / "results" / f"{c.id}.json").exists() for c in cells)
        classes = {r["class"] for r in rs}
        require(have, f"every committed PPO set of Table 36 row {row!r} under {base / 'results'}")
        if not have:
            assert classes == {"missing"}, row
            continue
        complete += 1
        # the expectation, by hand from the files: first solve run of each set, unsolved = 100
        ours = []
        for c in cells:
            first = json.loads((base / "results" / f"{c.id}.json").read_text())["summary"]["first_solve_run"]
            ours.append(100.0 if first is None else float(first))
        paper = [100.0 if t36[(36, row, str(k))] == "-" else float(t36[(36, row, str(k))]) for k in range(1, 11)]
        u, p = mann_whitney_two_sided(ours, paper)
        assert rs[0]["test"]["U"] == u and rs[0]["test"]["p"] == pytest.approx(p, rel=1e-9), row
        assert classes == {"consistent" if p > 0.05 else "mismatch"}, row
    require(complete > 0, "a complete committed PPO row of Table 36")


# --- the gate names the result files behind a failing cell ---------------------------------------


@pytest.fixture(scope="module")
def synthetic_root(tmp_path_factory) -> Path:
    """Valid synthetic results of every cell of the paper's grid."""
    from synthetic import write_result

    root = tmp_path_factory.mktemp("synthetic") / "results"
    for cell in ex.all_cells():
        if cell.family == "ppo":
            write_result(root, cell, 1, 5, None, 50.0, 50, 50, runs=5)
        else:
            write_result(root, cell, 100, 1, 5, 10.0, 10, 10)
    return root


@pytest.mark.parametrize(
    ("table", "row", "column", "files"),
    [
        (15, "Explore-Count GDIR", "Min", "walled-maze-20/explore-count-gdir/replay/trial-0.json"),
        (1, "Explore-Count GDIR", "Walled 20", "walled-maze-20/explore-count-gdir/replay/trial-0.json"),
        (2, "Q-Learning (Test)", "Nim 1001", "nim-1001/q-test/no-replay/trial-0.json"),
        (3, "Go-Explore GDIR", "Cart Pole 100R", "cartpole-100r/go-explore-gdir/replay/trial-0.json"),
        (
            3,
            "PPO (Continuous State)",
            "Mountain Car Repeat",
            "mountaincar-repeat/ppo-continuous/no-replay/trial-{0..9}.json",
        ),
        (4, "Min Steps", "Manhattan", "walled-maze-100/explore-count-gdir/replay/trial-0.json"),
        (4, "Memory Size", "0", "walled-maze-100/explore-count/replay/trial-0.json"),
        (4, "First Solve", "[-20,0]", "walled-maze-100/explore-count-random-20/replay/trial-{0..9}.json"),
        (5, "Explore-Count*", "Avg", "walled-maze-100/explore-count/no-replay/trial-0.json"),
        (5, "Go-Explore-Count", "Avg", "walled-maze-100/go-explore-count/replay/trial-0.json"),
        (22, "3", "Max", "walled-maze-100/explore-count-random-10/replay/trial-2.json"),
        (22, "Avg", "Max", "walled-maze-100/explore-count-random-10/replay/trial-{0..9}.json"),
        (36, "100 (Discrete)", "4", "cartpole-100/ppo-discrete/no-replay/trial-3.json"),
        (39, "Continuous (Normal)", "Average", "mountaincar/ppo-continuous/no-replay/trial-{0..9}.json"),
    ],
)
def test_gate_names_the_files_behind_a_failing_cell(synthetic_root, table, row, column, files):
    from gdir.check import classify, gate, load_published

    # PPO rows are tested against the published sets: give the checker Tables 36 and 39
    published = {k: v for k, v in load_published(PUBLISHED).items() if k[0] in (36, 39)}
    published[(table, row, column)] = "123456"  # nothing regenerates this
    recs = [
        r
        for r in classify(published, synthetic_root, {})
        if (r["table"], r["row"], r["column"]) == (table, row, column)
    ]
    (rec,) = recs
    assert rec["class"] != "exact"
    (failure,) = gate([rec], {cell_name(table, row, column): "exact"})
    assert failure.startswith(f"{table}/{row}/{column}: ")
    expected = f"{synthetic_root}/{files}"
    assert failure.endswith(f"(published 123456, regenerated {rec['regenerated']}) in {expected}"), failure


def test_compact_files():
    from gdir.check import compact_files

    d = "results/nim-11/random/no-replay"
    assert compact_files([f"{d}/trial-{k}.json" for k in (2, 0, 1)]) == f"{d}/trial-{{0..2}}.json"
    assert compact_files([f"{d}/trial-{k}.json" for k in (0, 3)]) == f"{d}/trial-{{0,3}}.json"
    assert compact_files([f"{d}/trial-0.json"]) == f"{d}/trial-0.json"
    assert compact_files([f"{d}/trial-0.json", "results/x/y.json"]) == f"{d}/trial-0.json, results/x/y.json"
    assert compact_files([]) == ""
