"""Benchmark (by hand, against a SLURM; tests/cluster/start-slurm.sh makes a local one): what cluster
jobs spend per cell, beside what the cells themselves take and the local `snakemake -j2` time.

    dir=$(tests/cluster/start-slurm.sh) && . "$dir/env"
    python benchmarks/cluster.py                     # 227 robustness cells
    python benchmarks/cluster.py --slice paper22     # the 22 cells of Hanoi 3, Nim 11
    python benchmarks/cluster.py ... --per-cell      # the same cells as result files (one job per cell)
    python benchmarks/cluster.py ... --repo PATH     # another checkout (e.g. an older commit, for before/after)

Everything runs in a scratch clone (`git clone` of --repo, default this checkout), so nothing
committed changes.  The slice's results are deleted there and computed twice: by `snakemake -j2`
locally, then through `workflow/profiles/slurm`.  The targets are the slice's shards (the markers
`logs/shards/<name>/done` a dry run of `robustness` or of the two tables plans), so only the
slice is computed; `--per-cell` names the result files instead (rule `cell`: one process per cell
locally, group jobs of the profile on SLURM).

Cluster cost is what the scheduler allocated: each job's time from start to completion
(slurmctld's log, milliseconds) times its CPUs, summed over the jobs the run submitted.  "One start" is what a unit
costs with nothing to compute: one shard of present cells submitted again (`--forcerun shard`).
The cells' own seconds are the sum of their results' `provenance.cpu_seconds` and `wall_seconds`.

`--rehash`: record the current code hash in the scratch clone's results first (content
unchanged), for a checkout whose committed results predate a code-hash change and are waiting
to be recomputed; otherwise every stale cell a target reads would be computed too.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUBMITTED = re.compile(r"submitted with SLURM jobid (\d+)")


def load() -> str:
    return "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def run(cmd: list[str], cwd: Path, env: dict, check: bool = True) -> tuple[subprocess.CompletedProcess, float, float]:
    """(process, wall seconds, CPU seconds of it and its children)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if check and proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd[:4])} ... failed:\n{proc.stdout[-3000:]}{proc.stderr[-3000:]}")
    return proc, wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def allocated(ids: list[str]) -> dict[str, float]:
    """Per job: (completion - start) x CPUs, from slurmctld's log (milliseconds; the main
    scheduler logs "Allocate", the backfill scheduler "Started") and `scontrol show job`."""
    config = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, check=True).stdout
    log = Path(re.search(r"^SlurmctldLogFile\s*=\s*(\S+)", config, re.M).group(1))
    text = log.read_text(errors="replace")
    out = {}
    for jobid in ids:
        start = re.search(
            rf"^\[([^\]]+)\] (?:sched: Allocate JobId={jobid} |sched/backfill: _start_job: Started JobId={jobid} )",
            text,
            re.M,
        )
        end = re.search(rf"^\[([^\]]+)\] _job_complete: JobId={jobid} done", text, re.M)
        if not (start and end):
            raise SystemExit(f"job {jobid} not in {log}")
        record = subprocess.run(
            ["scontrol", "show", "job", "-o", jobid], capture_output=True, text=True, check=True
        ).stdout
        cpus = int(re.search(r"NumCPUs=(\d+)", record).group(1))
        seconds = (datetime.fromisoformat(end.group(1)) - datetime.fromisoformat(start.group(1))).total_seconds()
        out[jobid] = seconds * cpus
    return out


def slice_cells(kind: str, scratch: Path) -> list[str]:
    sys.path.insert(0, str(scratch))
    from gdir import experiments as ex

    if kind == "paper22":
        return [c.id for c in ex.discrete_cells() if c.env in ("nim-11", "hanoi-3")]
    # Every 25th cell of the robustness grid (planned from the trial-0 results): all its envs.
    dependent = set()
    for cell in ex.robustness_base_cells():
        doc = json.loads((scratch / "results" / f"{cell.id}.json").read_text())
        if not ex.seed_invariant(doc):
            dependent.add(cell.id)
    grid = ex.robustness_cells(lambda c: c.id in dependent)
    return [c.id for c in grid[::25]]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--slice", choices=("robustness", "paper22"), default="robustness")
    parser.add_argument("--per-cell", action="store_true", help="result files as targets (rule cell), not shards")
    parser.add_argument("--repo", type=Path, default=ROOT, help="the checkout to clone (default this one)")
    parser.add_argument(
        "--rehash", action="store_true", help="record the current code hash in the clone's results first"
    )
    parser.add_argument("--keep", action="store_true", help="keep the scratch clone")
    parser.add_argument("--status-seconds", default="2", help="the plugin's first status check (profile: 20)")
    args = parser.parse_args()
    snakemake = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
    tmp = Path(tempfile.mkdtemp(prefix="gdir-cluster-bench-"))
    scratch = tmp / "repo"
    subprocess.run(["git", "clone", "-q", str(args.repo), str(scratch)], check=True)
    env = dict(os.environ, PYTHONPATH=str(scratch), PYTHONWARNINGS="ignore")
    env["PATH"] = f"{Path(sys.executable).parent}:{env.get('PATH', '/usr/bin:/bin')}"
    if args.rehash:
        rehash(scratch)
    cells = slice_cells(args.slice, scratch)
    print(
        f"{args.repo} ({subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=scratch, capture_output=True, text=True).stdout.strip()}): "
        f"{len(cells)} cells ({args.slice}), {'one job per cell' if args.per_cell else 'shards'}; {load()}"
    )

    def remove() -> None:
        for c in cells:
            (scratch / "results" / f"{c}.json").unlink(missing_ok=True)
        shutil.rmtree(scratch / "logs" / "shards", ignore_errors=True)

    def targets() -> list[str]:
        if args.per_cell:
            return [f"results/{c}.json" for c in cells]
        planned = (
            ["robustness"] if args.slice == "robustness" else ["paper_tables/table_25.md", "paper_tables/table_27.md"]
        )
        proc, _, _ = run([snakemake, "-n", *planned], scratch, env)
        names = sorted(set(re.findall(r"wildcards: shard=(\S+)", proc.stdout)))
        shard_cells = [
            line
            for n in names
            for line in (scratch / "logs/shards" / n / "cells").read_text().splitlines()
            if not line.startswith("#")
        ]
        assert sorted(shard_cells) == sorted(cells), "the shards hold other cells than the slice"
        return [f"logs/shards/{n}/done" for n in names]

    def own() -> tuple[float, float]:
        prov = [json.loads((scratch / "results" / f"{c}.json").read_text())["provenance"] for c in cells]
        return sum(p["cpu_seconds"] for p in prov), sum(p["wall_seconds"] for p in prov)

    remove()
    local_targets = targets()
    _, wall, cpu = run([snakemake, "-j2", *local_targets], scratch, env)
    cells_cpu, cells_wall = own()
    print(
        f"local snakemake -j2: {wall:.1f} s wall, {cpu:.1f} s CPU in all processes ({len(local_targets)} jobs); "
        f"cells' own {cells_cpu:.1f} s CPU, {cells_wall:.1f} s wall; {load()}"
    )

    remove()
    cluster_targets = targets()
    profile = ["--profile", "workflow/profiles/slurm", "--slurm-init-seconds-before-status-checks", args.status_seconds]
    proc, wall, _ = run([snakemake, *profile, *cluster_targets], scratch, env)
    ids = SUBMITTED.findall(proc.stdout + proc.stderr)
    time.sleep(2)
    spent = sum(allocated(ids).values())
    cells_cpu, cells_wall = own()
    print(
        f"SLURM: {wall:.1f} s wall, {len(ids)} jobs, {spent:.0f} CPU-seconds allocated "
        f"({spent / len(cells):.2f} per cell), cells' own {cells_cpu:.1f} s CPU ({cells_cpu / len(cells):.3f} per cell), "
        f"{cells_wall:.1f} s wall; {load()}"
    )

    if not args.per_cell:  # one start: a unit with nothing to compute, as many side by side
        again = cluster_targets[:2]
        proc, _, _ = run([snakemake, *profile, *again, "--forcerun", "shard"], scratch, env)
        ids = SUBMITTED.findall(proc.stdout + proc.stderr)
        time.sleep(2)
        start = sum(allocated(ids).values()) / len(ids)
        bound = 1.5 * cells_cpu + start * len(cluster_targets)
        print(
            f"one start (a shard of present cells): {start:.1f} CPU-seconds; 1.5 x cells' own CPU + one start per "
            f"unit = {bound:.1f} CPU-seconds; the jobs spent {spent:.1f} ({'within' if spent <= bound else 'OVER'})"
        )
    if args.keep:
        print(f"scratch clone: {scratch}")
    else:
        shutil.rmtree(tmp, ignore_errors=True)


def rehash(scratch: Path) -> None:
    sys.path.insert(0, str(scratch))
    from gdir.cell import cell_modules, code_hash
    from gdir.experiments import parse_cell

    hashes, n = {}, 0
    for path in (scratch / "results").glob("**/*.json"):
        cell = parse_cell(path.relative_to(scratch / "results").with_suffix("").as_posix())
        if cell.family == "ppo":
            continue
        key = cell_modules(cell)
        hashes.setdefault(key, code_hash(cell, scratch))
        doc = json.loads(path.read_text())
        if doc["provenance"].get("code_hash") != hashes[key]:
            doc["provenance"]["code_hash"] = hashes[key]
            path.write_text(json.dumps(doc, indent=1) + "\n")
            n += 1
    subprocess.run(
        ["git", "-c", "user.name=bench", "-c", "user.email=bench@localhost", "commit", "-qam", "rehash"],
        cwd=scratch,
        check=False,
    )
    for sub in ("paper_tables", "paper_figures"):  # rendered after the results again
        for p in (scratch / sub).rglob("*"):
            if p.is_file():
                p.touch()
    print(f"--rehash: {n} results of the scratch clone record the current code hash")


if __name__ == "__main__":
    main()
