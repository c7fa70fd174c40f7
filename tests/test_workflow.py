"""The Snakemake DAG: the default profile is read; cells are stale by content (code hash), not
by modification time; PPO sets cannot be forced; one table plans only its cells.  Cells a table
needs are planned in shards (rule `shard`, tests/test_shards.py), a result file named as a
target as a job of rule `cell`: the planned cells are both.

Every planning test sets file times explicitly (os.utime) instead of inheriting them from the
checkout: sources newer than results is the worst case for a workflow that compares times.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import require, require_file

from gdir import experiments as ex
from gdir.envs import parse_env_id

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
PROJECT = ("Snakefile", "workflow", "profiles", "gdir", "results", "paper_tables")


@pytest.fixture(autouse=True)
def _snakemake():
    require_file(SNAKEMAKE, "the snakemake executable")


def _results_complete() -> bool:
    return all((ROOT / "results" / f"{c.id}.json").exists() for c in ex.all_cells())


def _set_times(root: Path, base: float, *dirs: str) -> None:
    for name in dirs:
        for p in (root / name).rglob("*"):
            os.utime(p, (base, base))


def _copy_project(dst: Path) -> Path:
    for name in PROJECT:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__", ".locks", ".*.tmp"))
        else:
            shutil.copy2(src, dst / name)
    # Results oldest, then every source file, then the rendered tables.
    t0 = time.time() - 3600
    _set_times(dst, t0, "results")
    _set_times(dst, t0 + 100, "gdir", "workflow", "profiles")
    _set_times(dst, t0 + 200, "paper_tables")
    return dst


def _env(cwd: Path) -> dict[str, str]:
    return {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}


def _dry_run(cwd: Path, *args: str) -> str:
    out = subprocess.run([SNAKEMAKE, "-n", *args], cwd=cwd, capture_output=True, text=True, env=_env(cwd), check=False)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout + out.stderr


def _counts(text: str) -> dict[str, int]:
    counts = {}
    for line in text.splitlines():
        m = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if m:
            counts[m.group(1)] = int(m.group(2))
    return counts


def _planned_cells(text: str, cwd: Path | None = None) -> set[str]:
    """Cells of the planned `cell` jobs and of the planned shards (their cells files in ``cwd``)."""
    cells = set(re.findall(r"wildcards: cell=(\S+)", text))
    for name in set(re.findall(r"wildcards: shard=(\S+)", text)):
        lines = (cwd / "logs" / "shards" / name / "cells").read_text().splitlines()
        cells |= {line for line in lines if not line.startswith("#")}
    return cells


def _cell_jobs(counts: dict[str, int]) -> int:
    return counts.get("cell", 0) + counts.get("shard", 0)


def _planned(cwd: Path, *args: str) -> dict[str, int]:
    return _counts(_dry_run(cwd, *args))


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    require(_results_complete(), f"a committed result of every cell (PPO sets too) under {ROOT / 'results'}")
    return _copy_project(tmp_path_factory.mktemp("project"))


# --- the default profile (issue 9 item 4) -----------------------------------------------------


def test_the_default_profile_sits_where_snakemake_reads_it():
    profile = ROOT / "profiles" / "default" / "config.yaml"
    assert profile.exists()
    text = profile.read_text()
    assert re.search(r"^cores: 2$", text, re.M)
    assert re.search(r"^rerun-incomplete: true$", text, re.M)
    assert not (ROOT / "workflow" / "profiles" / "default").exists()  # a dead copy would mislead


# --- invalidation by content (issue 12 item 5) --------------------------------------------------


@pytest.mark.integration
def test_sources_newer_than_results_plan_no_cell_job(project):
    # Every source file newer than every result (a fresh clone in the worst order), and
    # go_explore.py touched last: nothing to recompute.
    later = time.time()
    os.utime(project / "gdir" / "agents" / "go_explore.py", (later, later))
    out = _dry_run(project, "all")
    assert "Using workflow specific profile profiles/default" in out  # and it says so
    assert _cell_jobs(_counts(out)) == 0


@pytest.mark.integration
def test_editing_go_explore_plans_exactly_the_go_explore_cells(project):
    module = project / "gdir" / "agents" / "go_explore.py"
    original = module.read_bytes()
    module.write_bytes(original.replace(b"\n", b"\n#", 1))  # one character
    try:
        out = _dry_run(project, "all")
    finally:
        module.write_bytes(original)
    expected = {c.id for c in ex.discrete_cells() + ex.continuous_cells() if c.family == "go-explore"}
    assert len(expected) == 200  # 6 variants x 25 tables' environments, 50 random-range trials
    assert _planned_cells(out, project) == expected
    assert _counts(out).get("cell", 0) == 0 and 0 < _counts(out)["shard"] <= 50  # in shards, not 200 jobs (their number follows the recorded costs)
    # Restored content: up to date again, whatever the file's time.
    assert _cell_jobs(_planned(project, "all")) == 0


@pytest.mark.integration
def test_editing_an_environment_module_plans_exactly_its_cells(project):
    hanoi = project / "gdir" / "envs" / "hanoi.py"
    original = hanoi.read_text()
    hanoi.write_text(original + "\n# an edit\n")
    try:
        out = _dry_run(project, "all")
    finally:
        hanoi.write_text(original)
    hanoi_cells = {c.id for c in ex.all_cells() if parse_env_id(c.env)[0] == "hanoi"}
    assert len(hanoi_cells) == 22
    assert _planned_cells(out, project) == hanoi_cells


@pytest.mark.integration
def test_a_result_of_other_code_is_recomputed_and_an_edit_of_its_time_is_not(tmp_path):
    project = _copy_project(tmp_path)
    cell = "nim-11/go-explore/replay/trial-0"
    path = project / "results" / f"{cell}.json"
    later = time.time()
    os.utime(path, (later, later))  # a result newer than everything: still up to date
    assert _cell_jobs(_planned(project, f"results/{cell}.json")) == 0
    text = path.read_text()
    recorded = re.search(r'"code_hash": "([0-9a-f]{16})"', text).group(1)
    path.write_text(text.replace(recorded, "0" * 16))  # made by other code
    os.utime(path, (later + 10, later + 10))
    assert _planned_cells(_dry_run(project, f"results/{cell}.json")) == {cell}


# --- PPO sets cannot be forced (issue 9 item 5) -------------------------------------------------


@pytest.mark.integration
@pytest.mark.parametrize("force", [("--forcerun", "cell"), ("--forceall",)], ids=["forcerun-cell", "forceall"])
def test_forcing_cells_plans_no_ppo_set(project, force):
    out = _dry_run(project, "all", *force)
    planned = _planned_cells(out, project)
    assert len(planned) == len(ex.discrete_cells() + ex.continuous_cells()) == 295
    assert not [c for c in planned if "/ppo-" in c]
    assert "ppo_set" not in _counts(out)


@pytest.mark.integration
def test_ppo_sets_are_computed_only_when_asked(project):
    # The same force with compute_ppo=true (also written as "true") does plan the sets.
    counts = _planned(project, "paper_tables/table_39.md", "--forceall", "--config", "compute_ppo=true")
    assert counts.get("ppo_set") == 40
    assert _cell_jobs(counts) == 0


def test_readme_force_commands_put_targets_first():
    commands = re.findall(r"`(snakemake [^`]*)`", (ROOT / "README.md").read_text())
    forced = [c for c in commands if re.search(r"(^| )(-R|--forcerun)( |$)", c)]
    assert forced, "README shows no --forcerun command"
    rules = set(
        re.findall(
            r"^(?:    )?rule (\w+):", "".join(p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk")), re.M
        )
    )
    for command in forced:
        tokens = command.split()
        i = max(i for i, t in enumerate(tokens) if t in ("-R", "--forcerun"))
        after = tokens[i + 1 :]
        assert after and all(t in rules for t in after), f"{command!r}: only rule names may follow {tokens[i]}"


# --- one table ---------------------------------------------------------------------------------


@pytest.mark.integration
def test_one_table_plans_only_its_cells(tmp_path):
    project = _copy_project(tmp_path)
    shutil.rmtree(project / "results")
    for old in (project / "paper_tables").glob("table_27.*"):
        old.unlink()
    out = _dry_run(project, "paper_tables/table_27.md")
    assert _planned_cells(out, project) == {c.id for c in ex.table_cells(27)}  # the Nim 11 cells, nothing else
    assert _counts(out) == {"shard": 1, "table": 1, "total": 2}  # in one job
