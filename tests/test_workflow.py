"""The Snakemake DAG: a fresh checkout plans no cell job; editing a module plans exactly its cells."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import require, require_file

from gdir import experiments as ex

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


@pytest.fixture(autouse=True)
def _snakemake():
    require_file(SNAKEMAKE, "the snakemake executable")


def _results_complete() -> bool:
    return all((ROOT / "results" / f"{c.id}.json").exists() for c in ex.discrete_cells() + ex.continuous_cells())


def _copy_project(dst: Path) -> Path:
    for name in ("Snakefile", "workflow", "gdir", "results", "paper_tables"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__", ".locks"))
        else:
            shutil.copy2(src, dst / name)
    return dst


def _planned(cwd: Path, *targets: str) -> dict[str, int]:
    env = {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    out = subprocess.run([SNAKEMAKE, "-n", *targets], cwd=cwd, capture_output=True, text=True, env=env, check=False)
    assert out.returncode == 0, out.stdout + out.stderr
    counts = {}
    for line in (out.stdout + out.stderr).splitlines():
        m = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if m:
            counts[m.group(1)] = int(m.group(2))
    return counts


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    require(_results_complete(), f"a committed result of every non-PPO cell under {ROOT / 'results'}")
    return _copy_project(tmp_path_factory.mktemp("project"))


def test_fresh_checkout_plans_no_cell_job(project):
    assert _planned(project, "all").get("cell", 0) == 0


def test_editing_an_environment_module_plans_exactly_its_cells(project):
    hanoi = project / "gdir" / "envs" / "hanoi.py"
    original = hanoi.read_text()
    hanoi.write_text(original + "\n# an edit\n")
    try:
        planned = _planned(project, "all")
    finally:
        hanoi.write_text(original)
    hanoi_cells = [c for c in ex.all_cells() if c.env.startswith("hanoi-")]
    assert planned.get("cell") == len(hanoi_cells) == 22


def test_one_table_plans_only_its_cells(tmp_path):
    project = _copy_project(tmp_path)
    shutil.rmtree(project / "results")
    for old in (project / "paper_tables").glob("table_27.*"):
        old.unlink()
    planned = _planned(project, "paper_tables/table_27.md")
    assert planned.get("cell") == 11  # the Nim 11 cells of Table 27, nothing else
    assert planned.get("table") == 1
