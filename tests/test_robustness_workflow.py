"""The robustness target is planned in one pass from the trial-0 results present (no checkpoint):
extra seeds only for the cells that draw random numbers, instances only for the environments
that have them, every cell in exactly one shard; a verdict that changes when its trial 0 is
recomputed stops the run instead of leaving seeds out."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import require_file

from gdir import experiments as ex

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
#: Snakemake over a copy of the project: the integration run (`python -m pytest -q -m integration`).
pytestmark = pytest.mark.integration


def _copy(dst: Path) -> None:
    for name in ("Snakefile", "workflow", "profiles", "gdir"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.exists():
            shutil.copy2(src, dst / name)
    shutil.copytree(ROOT / "paper_tables" / "published", dst / "paper_tables" / "published")
    for cell in ex.robustness_base_cells():  # the paper's trial-0 cells only
        src = ROOT / "results" / f"{cell.id}.json"
        require_file(src, f"committed result {cell.id}")
        out = dst / "results" / f"{cell.id}.json"
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, out)


def _env(cwd: Path) -> dict[str, str]:
    return {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}


def _dry_run(cwd: Path, *args: str) -> str:
    proc = subprocess.run(
        [SNAKEMAKE, "-n", "-c1", *args],
        cwd=cwd,
        env=_env(cwd),
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def _counts(text: str) -> dict[str, int]:
    counts = {}
    for m in re.finditer(r"^(\w+)\s+(\d+)$", text, re.M):
        counts.setdefault(m.group(1), int(m.group(2)))
    return counts


def _shard_cells(cwd: Path, text: str) -> list[str]:
    cells = []
    for name in sorted(set(re.findall(r"wildcards: shard=(\S+)", text))):
        lines = (cwd / "logs" / "shards" / name / "cells").read_text().splitlines()
        cells += [line for line in lines if not line.startswith("#")]
    return cells


def _stale(cwd: Path, cells) -> set[str]:
    from gdir.cell import code_hash

    return {
        c.id
        for c in cells
        if json.loads((cwd / "results" / f"{c.id}.json").read_text())["provenance"].get("code_hash")
        != code_hash(c, cwd)
    }


def test_robustness_plans_seeds_of_seed_dependent_cells_and_instances_in_one_pass(tmp_path):
    require_file(SNAKEMAKE, "the snakemake executable")
    _copy(tmp_path)
    text = _dry_run(tmp_path, "robustness", "--config", "robustness_seeds=2", "robustness_instances=3")
    # The verdicts it planned from, one per base cell, from the trial-0 results.
    verdicts = (tmp_path / "logs" / "robustness" / "planned-seed-dependence.csv").read_text().splitlines()
    n_base = len(ex.robustness_base_cells())  # the rows of Tables 8-19, 25-35, 37, 38: 245
    assert verdicts[0] == "cell,seed_invariant" and len(verdicts) == 1 + n_base
    dependent = {line.split(",")[0] for line in verdicts[1:] if line.endswith(",false")}
    assert (len(dependent), n_base - len(dependent)) == (145, 100)  # every count-based agent breaks no tie at random
    for cell in ex.robustness_base_cells():
        doc = json.loads((tmp_path / "results" / f"{cell.id}.json").read_text())
        assert (cell.id in dependent) == any(r["draws"] for r in doc["runs_detail"]), cell.id

    counts = _counts(text)
    # the unwalled mazes 10, 20, 100 (17 rows each) and the eight classic envs (11 rows each)
    with_instances = sum(ex.has_instances(c.env) for c in ex.robustness_base_cells())
    assert with_instances == 3 * 17 + 8 * 11
    planned = _shard_cells(tmp_path, text)
    assert len(planned) == len(set(planned))  # no cell twice
    grid = ex.robustness_cells(lambda c: c.id in dependent, 2, 3)
    assert len(grid) == 2 * len(dependent) + 3 * with_instances
    # The grid, and the base cells whose results other code made (recomputed first).
    assert set(planned) == {c.id for c in grid} | _stale(tmp_path, ex.robustness_base_cells())
    assert "cell" not in counts and "ppo_set" not in counts  # no job per cell
    assert counts["shard"] <= 60
    assert counts["robustness"] == 1 and counts["seed_dependence"] == 1
    assert not (tmp_path / "paper_tables" / "seed_dependence.csv").exists()  # a rule's output, not a checkpoint's


def test_a_verdict_that_changes_when_trial_0_is_recomputed_stops_the_run(tmp_path):
    """A cell planned seed-invariant whose recomputed trial 0 draws random numbers had its seeds
    left out of the plan: `gdir seed-dependence --planned` fails and names it."""
    _copy(tmp_path)
    cid = next(c.id for c in ex.robustness_base_cells() if c.agent == "random")
    planned = tmp_path / "planned.csv"
    planned.write_text(f"cell,seed_invariant\n{cid},true\n")
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "gdir.cli",
            "seed-dependence",
            "--results",
            "results",
            "--out",
            "v.csv",
            "--planned",
            str(planned),
        ],
        cwd=tmp_path,
        env=_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2, out.stderr
    assert cid in out.stderr and "seeds were not planned; run the command again" in out.stderr
    # the verdicts are written all the same, one per base cell
    assert (tmp_path / "v.csv").read_text().count("\n") == 1 + len(ex.robustness_base_cells())
    planned.write_text(f"cell,seed_invariant\n{cid},false\n")
    ok = subprocess.run(
        [
            sys.executable,
            "-m",
            "gdir.cli",
            "seed-dependence",
            "--results",
            "results",
            "--out",
            "v.csv",
            "--planned",
            str(planned),
        ],
        cwd=tmp_path,
        env=_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert ok.returncode == 0, ok.stderr
