"""The robustness target plans from the seed-dependence checkpoint: extra seeds only for the
cells that draw random numbers, instances only for the environments that have them."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import require_file

from gdir import experiments as ex

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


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


def _plan(cwd: Path, *args: str) -> dict[str, int]:
    env = {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}
    proc = subprocess.run(
        [SNAKEMAKE, "-n", "-c1", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600, check=False
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    counts = {}
    for m in re.finditer(r"^(\w+)\s+(\d+)$", proc.stdout, re.M):
        counts.setdefault(m.group(1), int(m.group(2)))
    return counts


def test_robustness_plans_seeds_of_seed_dependent_cells_and_instances(tmp_path):
    require_file(SNAKEMAKE, "the snakemake executable")
    _copy(tmp_path)
    # Checkpoint first (it reads the trial-0 results), then the grid it implies.
    subprocess.run(
        [SNAKEMAKE, "-c1", "paper_tables/seed_dependence.csv"],
        cwd=tmp_path,
        env={"PYTHONPATH": str(tmp_path), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin",
             "HOME": str(tmp_path)},
        capture_output=True,
        check=True,
        timeout=600,
    )
    verdicts = (tmp_path / "paper_tables" / "seed_dependence.csv").read_text().splitlines()
    assert verdicts[0] == "cell,runs,draws,seed_invariant" and len(verdicts) == 1 + 245
    dependent = sum(line.endswith(",false") for line in verdicts[1:])
    invariant = sum(line.endswith(",true") for line in verdicts[1:])
    assert (dependent, invariant) == (145, 100)  # every count-based agent breaks no tie at random
    counts = _plan(tmp_path, "robustness", "--config", "robustness_seeds=2", "robustness_instances=3")
    with_instances = 3 * 17 + 8 * 11  # unwalled mazes 10, 20, 100 and the eight classic envs
    assert counts["cell"] == 2 * dependent + 3 * with_instances
    assert counts["robustness"] == 1 and "ppo_set" not in counts
