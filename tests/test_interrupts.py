"""Interrupted Snakemake runs: after SIGKILL, `snakemake --unlock` and a rerun give the results of an
uninterrupted run (provenance aside) and leave no partial or temporary file; SIGINT stops cleanly
and the rerun completes.  Each test runs a slice of the grid in a scratch copy of the workflow.

The fast suite runs a slice of a dozen fast cells (one job each: result files as targets) and two
tables whose cells travel in shards (a killed shard keeps the cells it finished, the rerun plans
exactly the others); `-m slow` adds a few dozen cells and a kill at several points of the run.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import require, require_file

from gdir import experiments as ex

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
COMPARED = ("schema", "cell", "fidelity", "summary", "runs_detail")

#: Fast cells (well under a second each): Nim 11 and Hanoi 3.
SMALL = [c.id for c in ex.discrete_cells() if c.env in ("nim-11", "hanoi-3")][:12]
#: A few dozen: also the 10x10 mazes.
LARGE = [c.id for c in ex.discrete_cells() if c.env in ("nim-11", "hanoi-3", "unwalled-maze-10", "walled-maze-10")]


@pytest.fixture(autouse=True)
def _snakemake():
    require_file(SNAKEMAKE, "the snakemake executable")


def _scratch(tmp_path: Path, cells: list[str]) -> Path:
    require(all((ROOT / "results" / f"{c}.json").exists() for c in cells), "committed results of the slice")
    for name in ("workflow", "profiles", "gdir"):
        shutil.copytree(ROOT / name, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy2(ROOT / "Snakefile", tmp_path / "Snakefile")
    return tmp_path


def _env(cwd: Path) -> dict[str, str]:
    return {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}


def _targets(cells: list[str]) -> list[str]:
    return [f"results/{c}.json" for c in cells]


def _start(cwd: Path, cells: list[str], *extra: str) -> subprocess.Popen:
    # Its own session, as a terminal's foreground job: a signal to the group reaches Snakemake and its jobs.
    log = open(cwd / "snakemake-run.log", "ab")  # noqa: SIM115 (closed by the caller through the process)
    return subprocess.Popen(
        [SNAKEMAKE, *_targets(cells), "--cores", "2", *extra],
        cwd=cwd,
        env=_env(cwd),
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )


def _done(cwd: Path, cells: list[str]) -> list[str]:
    return [c for c in cells if (cwd / "results" / f"{c}.json").exists()]


def _interrupt_after(proc: subprocess.Popen, cwd: Path, cells: list[str], n: int, sig: int) -> None:
    deadline = time.monotonic() + 300
    while len(_done(cwd, cells)) < n and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be interrupted: " + _log(cwd)
    os.killpg(proc.pid, sig)
    proc.wait(timeout=120)


def _log(cwd: Path) -> str:
    path = cwd / "snakemake-run.log"
    return path.read_text(errors="replace")[-3000:] if path.exists() else ""


def _snakemake(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([SNAKEMAKE, *args], cwd=cwd, env=_env(cwd), capture_output=True, text=True, timeout=600)


def _rerun(cwd: Path, cells: list[str], *extra: str) -> None:
    out = _snakemake(cwd, *_targets(cells), "--cores", "2", *extra)
    assert out.returncode == 0, out.stdout + out.stderr


def _assert_complete_and_identical(cwd: Path, cells: list[str]) -> None:
    for c in cells:
        fresh = json.loads((cwd / "results" / f"{c}.json").read_text())
        cached = json.loads((ROOT / "results" / f"{c}.json").read_text())
        assert {k: fresh[k] for k in COMPARED} == {k: cached[k] for k in COMPARED}, c
    leftovers = [p for p in (cwd / "results").rglob("*") if p.is_file() and p.suffix != ".json"]
    assert leftovers == [], leftovers
    assert not (cwd / ".snakemake" / "incomplete").exists() or not any((cwd / ".snakemake" / "incomplete").iterdir())


def _kill_unlock_rerun(cwd: Path, cells: list[str], after: int, *extra: str) -> None:
    proc = _start(cwd, cells, *extra)
    _interrupt_after(proc, cwd, cells, after, signal.SIGKILL)
    assert len(_done(cwd, cells)) < len(cells), "the kill came after the last cell"
    locked = _snakemake(cwd, *_targets(cells), "--cores", "2", *extra)
    assert locked.returncode != 0 and "cannot be locked" in locked.stdout + locked.stderr  # what the user meets
    unlock = _snakemake(cwd, "--unlock")
    assert unlock.returncode == 0, unlock.stdout + unlock.stderr
    _rerun(cwd, cells, *extra)
    _assert_complete_and_identical(cwd, cells)


@pytest.mark.integration
def test_sigkill_then_unlock_and_rerun_gives_the_uninterrupted_results(tmp_path):
    cwd = _scratch(tmp_path, SMALL)
    # A temporary file of an earlier killed write, for a cell not yet computed: the rerun removes it.
    stale = cwd / "results" / f"{SMALL[-1]}.json"
    stale.parent.mkdir(parents=True)
    (stale.parent / f".{stale.name}.abc123.tmp").write_text('{"schema": 1, "cell": ')
    _kill_unlock_rerun(cwd, SMALL, 2)


@pytest.mark.integration
def test_sigint_stops_cleanly_and_the_rerun_completes(tmp_path):
    cwd = _scratch(tmp_path, SMALL)
    proc = _start(cwd, SMALL)
    _interrupt_after(proc, cwd, SMALL, 2, signal.SIGINT)
    assert proc.returncode != 0
    done = _done(cwd, SMALL)
    assert len(done) < len(SMALL)
    for c in done:  # what is there is complete
        json.loads((cwd / "results" / f"{c}.json").read_text())
    assert not list((cwd / "results").rglob(".*.tmp"))
    _rerun(cwd, SMALL)  # no unlock needed: Snakemake released its lock
    _assert_complete_and_identical(cwd, SMALL)


#: Two tables whose cells (Towers of Hanoi 7, Nim 21: 0.1-0.5 s each) travel in shards.
TABLES = ["paper_tables/table_26.md", "paper_tables/table_28.md"]
SHARDED = [c.id for t in (26, 28) for c in ex.table_cells(t)]


def _planned_shard_cells(cwd: Path, text: str) -> list[str]:
    cells = []
    for name in set(re.findall(r"wildcards: shard=(\S+)", text)):
        lines = (cwd / "logs" / "shards" / name / "cells").read_text().splitlines()
        cells += [line for line in lines if not line.startswith("#")]
    return cells


@pytest.mark.integration
def test_sigkill_of_shards_keeps_their_finished_cells_and_the_rerun_computes_only_the_rest(tmp_path):
    cwd = _scratch(tmp_path, SHARDED)
    log = open(cwd / "snakemake-run.log", "ab")  # noqa: SIM115
    proc = subprocess.Popen(
        [SNAKEMAKE, *TABLES, "--cores", "2"],
        cwd=cwd,
        env=_env(cwd),
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    _interrupt_after(proc, cwd, SHARDED, 3, signal.SIGKILL)
    log.close()
    done = _done(cwd, SHARDED)
    assert 3 <= len(done) < len(SHARDED), "the kill came after the last cell"
    unlock = _snakemake(cwd, "--unlock")
    assert unlock.returncode == 0, unlock.stdout + unlock.stderr
    plan = _snakemake(cwd, "-n", *TABLES, "--cores", "2")
    assert plan.returncode == 0, plan.stdout + plan.stderr
    replanned = _planned_shard_cells(cwd, plan.stdout + plan.stderr)
    assert sorted(replanned) == sorted(set(SHARDED) - set(done))  # the finished cells stay, each other once
    assert "wildcards: cell=" not in plan.stdout + plan.stderr
    out = _snakemake(cwd, *TABLES, "--cores", "2")
    assert out.returncode == 0, out.stdout + out.stderr
    for c in SHARDED:
        fresh = json.loads((cwd / "results" / f"{c}.json").read_text())
        cached = json.loads((ROOT / "results" / f"{c}.json").read_text())
        assert {k: fresh[k] for k in COMPARED} == {k: cached[k] for k in COMPARED}, c
    assert [p for p in (cwd / "results").rglob("*") if p.is_file() and p.suffix != ".json"] == []
    for table in TABLES:
        assert (cwd / table).read_text() == (ROOT / table).read_text()
    again = _snakemake(cwd, "-n", *TABLES)
    assert "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.slow
@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9])
def test_sigkill_at_several_points_of_a_larger_slice(tmp_path, fraction):
    cwd = _scratch(tmp_path, LARGE)
    _kill_unlock_rerun(cwd, LARGE, max(1, int(fraction * len(LARGE))))
