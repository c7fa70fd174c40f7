"""Benchmark: CPU and wall seconds of fixed cells (each a whole `gdir run` process) and of the grid.

    python benchmarks/cells.py              # fixed cells, 3 repeats each, then the discrete grid on 2 cores
                                            # twice, side by side: a process pool and the Snakemake DAG
    python benchmarks/cells.py --no-fixed --grid-cells 40   # a quick look at both on 40 cells
    python benchmarks/cells.py --no-grid

The DAG runs `snakemake --cores N <every grid result>` in a scratch copy (Snakefile, workflow/,
profiles/, gdir/; no results), so nothing committed changes, and then compares every result it
wrote with the committed one (runs and summary).

The reference figure is a bare Python loop, ``for i in range(10**7): s += i``, timed in its own
process on the same machine.  Background load distorts CPU times on a shared VM: run it on a
quiet machine (the script prints the load average it saw).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

FIXED = (
    "walled-maze-100/explore-count-gdir/replay/trial-0",
    "unwalled-maze-100/td-train/no-replay/trial-0",
    "hanoi-7/explore-count-gdir/replay/trial-0",
    "nim-1001/go-explore-count/replay/trial-0",
)
LOOP = "s = 0\nfor i in range(10**7):\n    s += i\n"


def child_times(cmd: list[str]) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def median_times(cmd: list[str], repeats: int) -> tuple[float, float]:
    runs = [child_times(cmd) for _ in range(repeats)]
    return statistics.median(c for c, _ in runs), statistics.median(w for _, w in runs)


def _cell_cpu(cell_id: str) -> tuple[str, float]:
    from gdir.compute import compute_cell
    from gdir.experiments import parse_cell

    t = time.process_time()
    compute_cell(parse_cell(cell_id))
    return cell_id, time.process_time() - t


ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("q-test", "explore-count-random-50", "q-train", "td-test", "unwalled-maze-100/go-explore-count")


def grid_ids(limit: int | None) -> list[str]:
    """The discrete grid (or its first ``limit`` cells), longest first so that workers finish together."""
    from gdir.experiments import discrete_cells

    ids = [c.id for c in discrete_cells()][:limit]
    ids.sort(key=lambda i: -sum(h in i for h in HEAVY))
    return ids


def load() -> str:
    return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def grid(workers: int, ids: list[str]) -> float:
    t0 = time.perf_counter()
    with ProcessPoolExecutor(workers) as pool:
        per_cell = list(pool.map(_cell_cpu, ids, chunksize=1))
    wall = time.perf_counter() - t0
    cpu = sum(c for _, c in per_cell)
    print(f"pool: {len(ids)} cells, {wall:.1f} s wall on {workers} workers, {cpu:.1f} s CPU in cells  ({load()})")
    for cid, c in sorted(per_cell, key=lambda x: -x[1])[:5]:
        print(f"  {c:6.2f} s  {cid}")
    return wall


def dag(workers: int, ids: list[str], extra: tuple[str, ...] = ()) -> float:
    snakemake = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
    with tempfile.TemporaryDirectory(prefix="gdir-dag-") as tmp:
        for name in ("Snakefile", "workflow", "profiles", "gdir"):
            if (ROOT / name).is_dir():
                shutil.copytree(ROOT / name, Path(tmp) / name, ignore=shutil.ignore_patterns("__pycache__"))
            elif (ROOT / name).exists():
                shutil.copy2(ROOT / name, Path(tmp) / name)
        env = {**os.environ, "PYTHONPATH": tmp}
        targets = [f"results/{i}.json" for i in ids]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        out = subprocess.run(
            [snakemake, *targets, "--cores", str(workers), "--quiet", "all", *extra],
            cwd=tmp,
            env=env,
            capture_output=True,
            text=True,
            check=False,
        )
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if out.returncode != 0:
            raise SystemExit(f"snakemake failed:\n{out.stdout}{out.stderr}")
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        same = 0
        for i in ids:
            fresh = json.loads((Path(tmp) / "results" / f"{i}.json").read_text())
            committed = ROOT / "results" / f"{i}.json"
            if committed.exists():
                cached = json.loads(committed.read_text())
                same += all(fresh[k] == cached[k] for k in ("schema", "cell", "fidelity", "summary", "runs_detail"))
    print(
        f"DAG:  {len(ids)} cells, {wall:.1f} s wall on {workers} cores, {cpu:.1f} s CPU in all processes, "
        f"{same} identical to the committed result  ({load()})"
    )
    return wall


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-fixed", action="store_true", help="skip the fixed cells")
    parser.add_argument("--no-grid", action="store_true", help="skip the grid (pool and DAG)")
    parser.add_argument("--no-dag", action="store_true", help="the grid through the pool only")
    parser.add_argument("--grid-cells", type=int, default=None, help="only the first N cells of the grid")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print(f"before: {load()}")
    cpu, wall = median_times([sys.executable, "-c", LOOP], args.repeats)
    print(f"bare loop for i in range(10**7): s += i  -> {cpu:.2f} s CPU, {wall:.2f} s wall")
    if not args.no_fixed:
        for cid in FIXED:
            cpu_c, wall_c = median_times([sys.executable, "-m", "gdir.cli", "run", cid, "--out", "-"], args.repeats)
            print(f"{cid:55s} {cpu_c:6.2f} s CPU {wall_c:6.2f} s wall  ({cpu_c / cpu:.2f} x loop)")
    if not args.no_grid:
        ids = grid_ids(args.grid_cells)
        pool_wall = grid(args.workers, ids)
        if not args.no_dag:
            dag_wall = dag(args.workers, ids, ())
            print(f"DAG / pool wall time: {dag_wall / pool_wall:.2f}")
    print(f"after: {load()}")


if __name__ == "__main__":
    main()
