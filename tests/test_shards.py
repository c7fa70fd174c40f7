"""Shards (gdir/shards.py, rule `shard`): the cells a target needs travel in a few jobs of many
cells each; every cell in exactly one shard, whoever asks; a target waits only for shards of
cells it reads; a single result file stays a job of its own."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import require, require_file

from gdir import experiments as ex
from gdir.shards import MISSING, STALE, Planner, chunk, read_header, shard_name

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


# --- the partition (pure) ------------------------------------------------------------------------


def test_chunks_are_balanced_deterministic_and_sized_by_the_target():
    cells = [(f"c{i:02d}", float(s)) for i, s in enumerate([5, 1, 1, 3, 2, 8, 1, 4, 2, 3])]  # 30 s
    parts = chunk(cells, target=10, split_above=100)
    assert len(parts) == 3
    assert sorted(c for p in parts for c in p) == sorted(cells)  # every cell once
    sums = [sum(s for _, s in p) for p in parts]
    assert max(sums) - min(sums) <= 8  # longest first into the lightest
    assert chunk(list(reversed(cells)), 10, 100) == parts  # the order it is given in does not matter
    assert all(p == sorted(p) for p in parts)
    assert len(chunk(cells, target=100, split_above=20)) == 2  # a small group on two cores
    assert len(chunk(cells, target=100, split_above=31)) == 1
    assert len(chunk(cells[:2], target=0.1, split_above=0)) == 2  # never more chunks than cells
    assert chunk([], 10, 1) == []


def test_shard_names_are_readable_and_depend_on_the_cells_and_the_salt():
    name = shard_name("hanoi-3", MISSING, ["b", "a"], "results|paper|100")
    assert re.fullmatch(r"hanoi-3\.missing\.2\.[0-9a-f]{10}", name)
    assert shard_name("hanoi-3", MISSING, ["a", "b"], "results|paper|100") == name
    assert shard_name("hanoi-3", MISSING, ["a"], "results|paper|100") != name
    assert shard_name("hanoi-3", MISSING, ["a", "b"], "results-clean-r100|clean|100") != name


def _planner(status, lazy_calls=None, **kw):
    # Two tables sharing cells b and c; a lazy grid that meets the tables in a and d only.
    readers = {"t1": {"e1/a", "e1/b", "e1/c"}, "t2": {"e1/b", "e1/c", "e2/d"}}

    def grid():
        if lazy_calls is not None:
            lazy_calls.append(1)
        return {"e1/x", "e1/y", "e2/z"}

    return Planner(
        readers,
        status,
        lambda cid: 1.0,
        lambda cid: cid.split("/")[0],
        lazy={"grid": (grid, {"e1/a", "e2/d"})},
        target=100,
        split_above=1000,
        **kw,
    )


def test_a_cell_is_in_one_shard_whoever_asks_and_every_reader_reads_whole_shards():
    calls = []
    plan = _planner(lambda cid: MISSING, calls)
    by_t1 = {plan.route(c) for c in sorted(plan.readers["t1"])}
    by_t2 = {plan.route(c) for c in sorted(plan.readers["t2"])}
    assert calls == []  # planning the tables never computed the grid
    shared = plan.route("e1/b")
    assert shared is plan.route("e1/c") and shared.cells == ("e1/b", "e1/c")
    assert plan.route("e1/a").cells == ("e1/a",)  # t1 and the grid read it, t2 does not
    assert plan.route("e2/d").cells == ("e2/d",)
    for shards, reader in ((by_t1, "t1"), (by_t2, "t2")):
        assert all(set(s.cells) <= plan.readers[reader] for s in shards)
    grid = {plan.route(c) for c in ("e1/x", "e1/y", "e2/z")}
    assert calls == [1]
    assert {s.cells for s in grid} == {("e1/x", "e1/y"), ("e2/z",)}  # split by environment
    every = [c for s in plan.shards() for c in s.cells]
    assert sorted(every) == sorted(set(every))  # no cell twice
    assert plan.route("e9/nobody") is None  # read by no reader: its result file is the input


def test_current_results_have_no_shard_and_missing_and_stale_ones_travel_apart():
    status = {"e1/a": None, "e1/b": MISSING, "e1/c": STALE, "e2/d": None}
    plan = _planner(status.get)
    assert plan.route("e1/a") is None and plan.route("e2/d") is None
    assert plan.route("e1/b").cells == ("e1/b",) and plan.route("e1/c").cells == ("e1/c",)
    assert plan.route("e1/b").name.split(".")[1] == MISSING
    assert plan.route("e1/c").name.split(".")[1] == STALE


def test_the_cells_file_header_round_trips():
    shard = _planner(lambda cid: MISSING).route("e1/b")
    text = shard.cells_file(results="results", fidelity="paper", runs=100)
    assert text.splitlines()[1:] == ["e1/b", "e1/c"]
    assert read_header(text) == {
        "cells": "2",
        "seconds": "2.0",
        "results": "results",
        "fidelity": "paper",
        "runs": "100",
    }
    assert read_header("e1/b\n") == {}


# --- the workflow (dry runs in a scratch copy) -----------------------------------------------------


def _project(dst: Path, results) -> Path:
    require_file(SNAKEMAKE, "the snakemake executable")
    for name in ("Snakefile", "workflow", "profiles", "gdir", "paper_tables"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dst / name)
    for cid in results:
        src = ROOT / "results" / f"{cid}.json"
        require(src.exists(), f"the committed result {src}")
        (dst / "results" / cid).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst / "results" / f"{cid}.json")
    return dst


def _env(cwd: Path) -> dict[str, str]:
    return {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}


def _snakemake(cwd: Path, *args: str) -> str:
    out = subprocess.run([SNAKEMAKE, *args], cwd=cwd, env=_env(cwd), capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout + out.stderr


def planned(cwd: Path, text: str) -> tuple[dict[str, list[str]], list[str]]:
    """(shard name -> its cells, cells of rule `cell` jobs) of a dry run's output."""
    shards = {}
    for name in sorted(set(re.findall(r"wildcards: shard=(\S+)", text))):
        lines = (cwd / "logs" / "shards" / name / "cells").read_text().splitlines()
        shards[name] = [line for line in lines if not line.startswith("#")]
    return shards, re.findall(r"wildcards: cell=(\S+)", text)


def _to_compute(cwd: Path, cells) -> set[str]:
    """Cells whose result is missing or records another code hash than the copy's code."""
    from gdir.cell import code_hash

    out = set()
    for c in cells:
        path = cwd / "results" / f"{c.id}.json"
        if not path.exists() or json.loads(path.read_text())["provenance"].get("code_hash") != code_hash(c, cwd):
            out.add(c.id)
    return out


def _assert_partition(shards: dict[str, list[str]], expected: set[str]) -> None:
    every = [c for cells in shards.values() for c in cells]
    assert len(every) == len(set(every)), "a cell in two shards"
    assert set(every) == expected


@pytest.fixture(scope="module")
def grid_project(tmp_path_factory):
    """The paper's grid (not the PPO sets) with the walled 100x100 maze and Nim 11 missing."""
    keep = [c.id for c in ex.discrete_cells() + ex.continuous_cells() if c.env not in ("walled-maze-100", "nim-11")]
    return _project(tmp_path_factory.mktemp("grid"), keep)


@pytest.mark.integration
def test_all_sends_each_cell_it_needs_in_exactly_one_shard(grid_project):
    text = _snakemake(grid_project, "-n", "all")
    shards, cells = planned(grid_project, text)
    assert cells == []  # no job per cell
    # Tables 1, 2, 4, 5, 16, 19-24 share the walled maze's cells: still one shard per cell.
    _assert_partition(shards, _to_compute(grid_project, ex.discrete_cells() + ex.continuous_cells()))
    assert len(shards) <= 40


@pytest.mark.integration
@pytest.mark.parametrize("table", [16, 4, 27])
def test_one_table_waits_only_for_cells_it_reads(grid_project, table):
    for old in (grid_project / "paper_tables").glob(f"table_{table:02d}.*"):
        old.unlink()
    shards, cells = planned(grid_project, _snakemake(grid_project, "-n", f"paper_tables/table_{table:02d}.md"))
    assert cells == []
    _assert_partition(shards, _to_compute(grid_project, ex.table_cells(table)))


@pytest.mark.integration
def test_a_result_file_is_a_job_of_its_own(grid_project):
    cid = "walled-maze-100/go-explore/replay/trial-0"
    shards, cells = planned(grid_project, _snakemake(grid_project, "-n", f"results/{cid}.json"))
    assert shards == {} and cells == [cid]


@pytest.mark.integration
def test_result_files_of_other_code_are_each_a_job(grid_project):
    """Two result files named as targets, made by other code of two different hashes: both
    planned (each reads a code stamp written while planning; the second must not look missing)."""
    cids = ["hanoi-3/random/no-replay/trial-0", "hanoi-3/go-explore/replay/trial-0"]
    saved = {c: (grid_project / "results" / f"{c}.json").read_text() for c in cids}
    try:
        for c, text in saved.items():
            recorded = re.search(r'"code_hash": "([0-9a-f]{16})"', text).group(1)
            (grid_project / "results" / f"{c}.json").write_text(text.replace(recorded, "0" * 16))
        shards, cells = planned(grid_project, _snakemake(grid_project, "-n", *(f"results/{c}.json" for c in cids)))
    finally:
        for c, text in saved.items():
            (grid_project / "results" / f"{c}.json").write_text(text)
    assert shards == {} and sorted(cells) == sorted(cids)


@pytest.mark.integration
def test_a_shard_computes_its_cells_and_a_rerun_plans_nothing(tmp_path):
    nim = [c for c in ex.table_cells(27)]
    cwd = _project(tmp_path, [c.id for c in ex.table_cells(25)])
    for old in (cwd / "paper_tables").glob("table_2[57].*"):
        old.unlink()
    out = _snakemake(cwd, "-j2", "paper_tables/table_27.md")
    assert re.search(r"^shard\s+1$", out, re.M), out
    for c in nim:
        fresh = json.loads((cwd / "results" / f"{c.id}.json").read_text())
        cached = json.loads((ROOT / "results" / f"{c.id}.json").read_text())
        assert fresh["runs_detail"] == cached["runs_detail"] and fresh["summary"] == cached["summary"], c.id
    assert (cwd / "paper_tables" / "table_27.md").read_text() == (ROOT / "paper_tables" / "table_27.md").read_text()
    again = _snakemake(cwd, "-n", "paper_tables/table_27.md")
    assert "Nothing to be done" in again, again

    # The same cells missing again: the same shard (by name) runs again; its earlier marker,
    # older than the plan, does not count.
    name = next((cwd / "logs" / "shards").iterdir()).name
    for c in nim:
        (cwd / "results" / f"{c.id}.json").unlink()
    out = _snakemake(cwd, "-j2", "paper_tables/table_27.md")
    assert f"wildcards: shard={name}" in out, out
    assert all((cwd / "results" / f"{c.id}.json").exists() for c in nim)
