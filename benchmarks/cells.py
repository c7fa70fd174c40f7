"""Benchmark: CPU and wall seconds of fixed cells (each a whole `gdir run` process) and of the grid.

    python benchmarks/cells.py              # fixed cells, 3 repeats each, plus the discrete grid on 2 cores
    python benchmarks/cells.py --no-grid

The reference figure is a bare Python loop, ``for i in range(10**7): s += i``, timed in its own
process on the same machine.  Background load distorts CPU times on a shared VM: run it on a
quiet machine (the script prints the load average it saw).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor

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


def grid(workers: int) -> None:
    from gdir.experiments import discrete_cells

    # Longest first, so that two workers finish together.
    ids = [c.id for c in discrete_cells()]
    heavy = ("q-test", "explore-count-random-50", "q-train", "td-test", "unwalled-maze-100/go-explore-count")
    ids.sort(key=lambda i: -sum(h in i for h in heavy))
    t0 = time.perf_counter()
    with ProcessPoolExecutor(workers) as pool:
        per_cell = list(pool.map(_cell_cpu, ids, chunksize=1))
    wall = time.perf_counter() - t0
    cpu = sum(c for _, c in per_cell)
    print(f"discrete grid: {len(ids)} cells, {wall:.1f} s wall on {workers} workers, {cpu:.1f} s CPU in cells")
    for cid, c in sorted(per_cell, key=lambda x: -x[1])[:8]:
        print(f"  {c:6.2f} s  {cid}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-grid", action="store_true")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    cpu, wall = median_times([sys.executable, "-c", LOOP], args.repeats)
    print(f"bare loop for i in range(10**7): s += i  -> {cpu:.2f} s CPU, {wall:.2f} s wall")
    for cid in FIXED:
        cpu_c, wall_c = median_times([sys.executable, "-m", "gdir.cli", "run", cid, "--out", "-"], args.repeats)
        print(f"{cid:55s} {cpu_c:6.2f} s CPU {wall_c:6.2f} s wall  ({cpu_c / cpu:.2f} x loop)")
    if not args.no_grid:
        grid(args.workers)
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
