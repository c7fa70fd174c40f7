"""The DAG through a real SLURM (issues 11, 18): the cells travel in shards, one cluster job of many
cells each (rule `shard`, `gdir run-many`), so a job pays one start, not one per cell.

- A slice (the 22 cells of Hanoi 3 and Nim 11, Tables 25 and 27) through the profile equals a
  local `-j2` run, in 2 shard jobs and 1 table job; the shard jobs spend at most 1.5x the cells'
  own CPU time plus one start each (a start: a shard with nothing to compute, measured here).
- `scancel` of a running shard: its finished cells stay, the rerun computes only the rest, the
  results equal a local run.
- `snakemake --profile workflow/profiles/slurm robustness` on a grid with missing cells submits
  each missing cell exactly once, in one command; the whole grid and the robustness grid plan
  a few dozen cluster jobs.

Marked `cluster` (not in the default run): `python -m pytest -q -m cluster`.  Needs a running
SLURM (tests/cluster/start-slurm.sh, which .ci/run starts; its clients find it through
SLURM_CONF and PATH, from `. $dir/env`); when none answers, the test starts one itself in a
temporary directory if it can (root, Debian's slurm-wlm and munge installed).  Without SLURM it
is skipped, except under CI=true, where it fails.  The cluster's own records are the accounting:
`scontrol show job` while a job is recent, slurmctld's log (allocation and completion, to the
millisecond) for what a job cost.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
from datetime import datetime
from pathlib import Path

import pytest
from conftest import require

from gdir import experiments as ex
from gdir.results import load_result

pytestmark = pytest.mark.cluster

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
SNAKEMAKE = shutil.which("snakemake") or str(BIN / "snakemake")
PROFILE = "workflow/profiles/slurm"
START, STOP = ROOT / "tests/cluster/start-slurm.sh", ROOT / "tests/cluster/stop-slurm.sh"

#: The slice: every cell of Towers of Hanoi 3 (Table 25) and Nim 11 (Table 27).
TABLES = ["paper_tables/table_25.md", "paper_tables/table_27.md"]
SLICE = [c.id for t in (25, 27) for c in ex.table_cells(t)]
#: The scancel test: the cells of Table 26 (Towers of Hanoi 7, 0.1-0.5 s each) in one shard.
CANCEL_TABLE = "paper_tables/table_26.md"
CANCEL = [c.id for c in ex.table_cells(26)]
#: The test polls SLURM fast (the profile's 20 s suits a real site); MinJobAge (600 s in
#: start-slurm.sh) must stay >= 3 x this, or the plugin falls back to sacct.
FAST = ["--slurm-init-seconds-before-status-checks", "2"]
SUBMITTED = re.compile(r"submitted with SLURM jobid (\d+)")


def _slurm_up() -> bool:
    try:
        out = subprocess.run(["scontrol", "ping"], capture_output=True, text=True, timeout=30, check=False)
    except OSError:
        return False
    return out.returncode == 0 and "UP" in out.stdout


def _source(env_file: Path) -> None:
    """What `. $dir/env` sets: SLURM_CONF and the srun wrapper first on PATH."""
    for line in env_file.read_text().splitlines():
        name, _, value = line.removeprefix("export ").partition("=")
        os.environ[name] = value.replace('"$PATH"', os.environ.get("PATH", "")).strip('"')


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    """A SLURM that answers: the running one, or one this fixture starts (and stops)."""
    missing = [b for b in ("sbatch", "squeue", "scontrol", "scancel", "slurmctld") if shutil.which(b) is None]
    require(not missing, f"SLURM ({', '.join(missing)} missing; apt-get install -y slurm-wlm munge)")
    require(shutil.which("snakemake") is not None or Path(SNAKEMAKE).exists(), "the snakemake executable")
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        require(False, "snakemake-executor-plugin-slurm (environment-cluster.lock)")
    saved = dict(os.environ)
    state = None
    if not _slurm_up():
        require(os.geteuid() == 0, "a running SLURM, or root to start one (tests/cluster/start-slurm.sh)")
        state = tmp_path_factory.mktemp("slurm")
        subprocess.run([str(START), str(state)], check=True, timeout=120, stdout=subprocess.DEVNULL)
        _source(state / "env")
    assert _slurm_up()
    yield
    if state is not None:
        subprocess.run([str(STOP), str(state)], check=False, timeout=120)
    os.environ.clear()
    os.environ.update(saved)


def _stale_hashes_made_current(dst: Path) -> int:
    """Record the scratch's own code hash in results of other code (content unchanged): the
    tests plan only the cells they delete.  A no-op once the committed results are current."""
    from gdir.cell import cell_modules, code_hash

    hashes, n = {}, 0
    for path in (dst / "results").glob("**/*.json"):
        cell = ex.parse_cell(path.relative_to(dst / "results").with_suffix("").as_posix())
        if cell.family == "ppo":
            continue
        key = cell_modules(cell)
        hashes.setdefault(key, code_hash(cell, dst))
        text = path.read_text()
        m = re.search(r'"code_hash": "([0-9a-f]{16})"', text)
        if m and m.group(1) != hashes[key]:
            path.write_text(text.replace(m.group(0), f'"code_hash": "{hashes[key]}"'))
            n += 1
    return n


@pytest.fixture(scope="module")
def scratch(tmp_path_factory, slurm):
    """A git clone of this checkout (plus its uncommitted changes, committed in the clone, so the
    clone's HEAD names exactly the code under test)."""
    dst = tmp_path_factory.mktemp("cluster") / "repo"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(dst)], check=True)
    changed = subprocess.run(
        ["git", "ls-files", "--modified", "--others", "--exclude-standard", "-z"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split("\0")
    for rel in filter(None, changed):
        src = ROOT / rel
        if src.is_file() and not rel.startswith("results/"):
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / rel)
    rehashed = _stale_hashes_made_current(dst)
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@localhost"]
    subprocess.run([*git, "add", "-A"], cwd=dst, check=True)
    subprocess.run([*git, "commit", "-q", "--allow-empty", "-m", "cluster test scratch"], cwd=dst, check=True)
    later = time.time() + 5  # rendered outputs newer than the results, as in a checkout
    for sub in ("paper_tables", "paper_figures"):
        for p in (dst / sub).rglob("*"):
            if p.is_file():
                os.utime(p, (later, later))
    if rehashed:
        print(f"{rehashed} results of other code: their code hash made current in the scratch clone")
    return dst


def _env(cwd: Path) -> dict:
    # Cluster jobs inherit this environment (sbatch --export=ALL): the venv's gdir and the
    # scratch copy's code on PYTHONPATH.
    env = dict(os.environ, PYTHONPATH=str(cwd), PYTHONWARNINGS="ignore")
    env["PATH"] = f"{BIN}:{env.get('PATH', '/usr/bin:/bin')}"
    return env


def _snakemake(cwd: Path, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    return subprocess.run(
        [SNAKEMAKE, *args], cwd=cwd, env=_env(cwd), capture_output=True, text=True, timeout=timeout, check=False
    )


def _result(cwd: Path, cell: str, root: str = "results") -> Path:
    return cwd / root / f"{cell}.json"


def _remove(cwd: Path, cells, tables=()) -> None:
    for c in cells:
        _result(cwd, c).unlink(missing_ok=True)
    for table in tables:
        for suffix in (".md", ".tex"):
            (cwd / table).with_suffix(suffix).unlink(missing_ok=True)


def _content(path: Path) -> dict:
    """A result without its provenance (machine, times, commit)."""
    data = load_result(path)
    data.pop("provenance")
    return data


def _committed(cwd: Path, cell: str) -> dict:
    text = subprocess.run(
        ["git", "show", f"HEAD:results/{cell}.json"], cwd=cwd, capture_output=True, text=True, check=True
    ).stdout
    data = json.loads(text)
    data.pop("provenance")
    return data


def _job_record(jobid: str) -> dict:
    """`scontrol show job` as a dict (the record stays MinJobAge seconds after the job ends)."""
    out = subprocess.run(["scontrol", "show", "job", "-o", jobid], capture_output=True, text=True, check=True).stdout
    return dict(kv.split("=", 1) for kv in out.split() if "=" in kv)


def _ctld_log() -> Path:
    out = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, check=True).stdout
    return Path(re.search(r"^SlurmctldLogFile\s*=\s*(\S+)", out, re.M).group(1))


def _allocated_cpu_seconds(jobids: list[str]) -> dict[str, float]:
    """Per job: (completion - start) x CPUs, from slurmctld's log (milliseconds; the main
    scheduler logs "Allocate", the backfill scheduler "Started") and the job's record."""
    text = _ctld_log().read_text(errors="replace")
    out = {}
    for jobid in jobids:
        start = re.search(
            rf"^\[([^\]]+)\] (?:sched: Allocate JobId={jobid} |sched/backfill: _start_job: Started JobId={jobid} )",
            text,
            re.M,
        )
        end = re.search(rf"^\[([^\]]+)\] _job_complete: JobId={jobid} done", text, re.M)
        assert start and end, f"job {jobid} not in {_ctld_log()}"
        seconds = (datetime.fromisoformat(end.group(1)) - datetime.fromisoformat(start.group(1))).total_seconds()
        out[jobid] = seconds * int(_job_record(jobid)["NumCPUs"])
    return out


def _shard_of_job(cwd: Path, log: str) -> dict[str, str]:
    """SLURM job id -> the shard it ran (the plugin names the job's log after the shard)."""
    return dict(re.findall(r"submitted with SLURM jobid (\d+) \(log: \S+/rule_shard/([^/]+)/\d+\.log\)", log))


def _cells_of(cwd: Path, shard: str) -> list[str]:
    lines = (cwd / "logs" / "shards" / shard / "cells").read_text().splitlines()
    return [line for line in lines if not line.startswith("#")]


def _partial_files(cwd: Path, cells) -> list[str]:
    """Temporary files a killed atomic write left beside the results, and results that do not load."""
    bad = []
    for d in {_result(cwd, c).parent for c in cells}:
        bad += [str(p) for p in d.glob(".*.tmp")]
    for c in cells:
        p = _result(cwd, c)
        if p.exists():
            try:
                load_result(p, c)
            except Exception as e:  # noqa: BLE001 - any failure to load is a partial file
                bad.append(f"{p}: {e}")
    return bad


def _own_seconds(cwd: Path, cells) -> tuple[float, float]:
    """(CPU, wall) seconds the cells themselves took (their results' provenance)."""
    prov = [json.loads(_result(cwd, c).read_text())["provenance"] for c in cells]
    return sum(p["cpu_seconds"] for p in prov), sum(p["wall_seconds"] for p in prov)


def test_slice_through_slurm_equals_local_in_one_job_per_shard(scratch):
    # A local -j2 run of the slice, the reference: two shards, no job per cell.
    _remove(scratch, SLICE, TABLES)
    local = _snakemake(scratch, "-j2", *TABLES)
    assert local.returncode == 0, local.stdout + local.stderr
    out = local.stdout + local.stderr
    assert re.search(r"^shard\s+2$", out, re.M) and "rule cell:" not in out, out
    reference = {c: _content(_result(scratch, c)) for c in SLICE}
    tables_local = {t: (scratch / t).read_text() for t in TABLES}
    for c in SLICE:
        assert reference[c] == _committed(scratch, c), c

    # The same through SLURM: 2 shard jobs (Hanoi 3, Nim 11), then the 2 tables in one group job.
    _remove(scratch, SLICE, TABLES)
    t0 = time.monotonic()
    run = _snakemake(scratch, "--profile", PROFILE, *FAST, *TABLES)
    wall = time.monotonic() - t0
    log = run.stdout + run.stderr
    assert run.returncode == 0, log
    jobids = SUBMITTED.findall(log)
    shards = _shard_of_job(scratch, log)
    assert len(jobids) == 3 and len(shards) == 2, log  # not 24 jobs
    assert len(re.findall(r"Group job tables ", log)) == 1, log
    assert sorted(c for s in shards.values() for c in _cells_of(scratch, s)) == sorted(SLICE)
    run_id = re.search(r"SLURM run ID: (\S+)", log).group(1)
    for jobid in jobids:
        record = _job_record(jobid)  # the scheduler's own record of the job
        assert record["JobState"] == "COMPLETED", record
        assert record["JobName"] == run_id, record
        assert record["WorkDir"] == str(scratch), record
        assert record["ExitCode"] == "0:0", record

    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=scratch, capture_output=True, text=True).stdout.strip()
    for c in SLICE:
        path = _result(scratch, c)
        assert _content(path) == reference[c], c
        # The cluster job imported the scratch copy's gdir (PYTHONPATH exported to the job).
        assert json.loads(path.read_text())["provenance"]["git_commit"] == head, c
    for t in TABLES:
        assert (scratch / t).read_text() == tables_local[t]
    assert not _partial_files(scratch, SLICE)

    # What the shard jobs cost: at most 1.5x the cells' own CPU time plus one start each, a start
    # being what a shard with nothing to compute costs: the same two shards again, their cells
    # present (run side by side, as the first time).
    spent = sum(_allocated_cpu_seconds(list(shards)).values())
    own_cpu, own_wall = _own_seconds(scratch, SLICE)
    # An allocation is charged in wall time: on a loaded machine a cell's wall time exceeds its
    # CPU time, so the bound takes the larger (on a quiet one they are equal).
    own = max(own_cpu, own_wall)
    markers = [f"logs/shards/{s}/done" for s in shards.values()]
    again = _snakemake(scratch, "--profile", PROFILE, *FAST, *markers, "--forcerun", "shard")
    assert again.returncode == 0, again.stdout + again.stderr
    starts = _allocated_cpu_seconds(SUBMITTED.findall(again.stdout + again.stderr))
    assert len(starts) == len(shards)
    bound = 1.5 * own + sum(starts.values())
    print(
        f"slice of {len(SLICE)} cells + 2 tables through SLURM: {wall:.0f} s wall, {len(jobids)} jobs; the 2 shard jobs"
        f" {spent:.1f} CPU-s allocated, cells' own {own_cpu:.2f} CPU-s ({own_wall:.2f} s wall), a start {sum(starts.values()) / len(starts):.1f} CPU-s"
        f" (bound {bound:.1f}); {os.getloadavg()[0]:.1f} load"
    )
    # The machine is shared: a start varies by a few seconds from one job to the next.
    assert spent <= bound + 3.0 * len(shards), (spent, own, starts)


def test_scancel_keeps_the_finished_cells_and_the_rerun_computes_only_the_rest(scratch, tmp_path):
    _remove(scratch, CANCEL, [CANCEL_TABLE])
    # One shard of the 11 cells (shard_seconds high: no split), one job, no retry.
    args = ["--profile", PROFILE, *FAST, "--retries", "0", "--config", "shard_seconds=1000"]
    log_path = scratch / "scancel-run.log"
    with open(log_path, "w") as log_file:
        proc = subprocess.Popen(
            [SNAKEMAKE, CANCEL_TABLE, *args], cwd=scratch, env=_env(scratch), stdout=log_file, stderr=subprocess.STDOUT
        )
        try:
            # Wait until the shard's job runs and has written some but not all of its cells.
            jobid, deadline = None, time.monotonic() + 300
            while time.monotonic() < deadline and proc.poll() is None:
                ids = SUBMITTED.findall(log_path.read_text())
                jobid = ids[0] if ids else None
                done = sum(_result(scratch, c).exists() for c in CANCEL)
                if jobid and 1 <= done <= len(CANCEL) - 3:
                    break
                time.sleep(0.01)
            assert jobid and proc.poll() is None, log_path.read_text()
            assert _job_record(jobid)["JobState"] == "RUNNING"
            subprocess.run(["scancel", jobid], check=True)
            rc = proc.wait(timeout=300)
        finally:
            if proc.poll() is None:
                proc.kill()
    log = log_path.read_text()
    assert rc != 0, log
    assert re.search(rf"Error in rule shard:.*?SLURM status is: 'CANCELLED'.*?log: [^\n]*/{jobid}\.log", log, re.S), log
    assert "Exiting because a job execution failed" in log, log
    assert _job_record(jobid)["JobState"] == "CANCELLED"
    assert not _partial_files(scratch, CANCEL)
    kept = [c for c in CANCEL if _result(scratch, c).exists()]
    missing = [c for c in CANCEL if c not in kept]
    assert kept and missing, (kept, missing)  # the finished cells stay; the rest is left to do
    for c in kept:
        assert _content(_result(scratch, c)) == _committed(scratch, c), c

    plan = _snakemake(scratch, "-n", CANCEL_TABLE, *args)
    assert plan.returncode == 0, plan.stdout + plan.stderr
    shards = set(re.findall(r"wildcards: shard=(\S+)", plan.stdout + plan.stderr))
    assert sorted(c for s in shards for c in _cells_of(scratch, s)) == sorted(missing)  # only the rest
    rerun = _snakemake(scratch, CANCEL_TABLE, *args)
    log = rerun.stdout + rerun.stderr
    assert rerun.returncode == 0, log
    assert len(SUBMITTED.findall(log)) == 2, log  # the rest in one shard job, then the table
    # Equal to a local run of the same cells (gdir run-many into a folder of its own).
    local = subprocess.run(
        [sys.executable, "-m", "gdir.cli", "run-many", *CANCEL, "--results", str(tmp_path / "local")],
        cwd=scratch,
        env=_env(scratch),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert local.returncode == 0, local.stderr
    for c in CANCEL:
        assert _content(_result(scratch, c)) == _content(tmp_path / "local" / f"{c}.json"), c
    assert not _partial_files(scratch, CANCEL)


def _robustness_slice() -> list[str]:
    """Every 150th cell of the robustness grid (about 40, over its environments), the base cells
    read from the committed verdicts file."""
    import csv

    with open(ROOT / "paper_tables" / "seed_dependence.csv", newline="") as fh:
        dependent = {r["cell"] for r in csv.DictReader(fh) if r["seed_invariant"] == "false"}
    return [c.id for c in ex.robustness_cells(lambda c: c.id in dependent)[::150]]


def test_robustness_in_one_command_submits_each_missing_cell_once(scratch):
    cells = _robustness_slice()
    require(all(_result(scratch, c).exists() for c in cells), "the committed robustness grid")
    committed_md = (scratch / "paper_tables" / "robustness.md").read_text()
    _remove(scratch, cells)
    run = _snakemake(scratch, "--profile", PROFILE, *FAST, "robustness")
    log = run.stdout + run.stderr
    assert run.returncode == 0, log
    jobids = SUBMITTED.findall(log)
    shards = _shard_of_job(scratch, log)
    assert sorted(shards) == sorted(jobids), log  # only shards go to the cluster (the report renders locally)
    submitted = [c for s in shards.values() for c in _cells_of(scratch, s)]
    assert sorted(submitted) == sorted(cells)  # each missing cell exactly once
    assert len(jobids) <= len({c.split("/")[0].rsplit("-", 1)[0] for c in cells}) + 8
    for jobid in jobids:
        assert _job_record(jobid)["JobState"] == "COMPLETED"
    for c in cells:
        assert _content(_result(scratch, c)) == _committed(scratch, c), c
    assert (scratch / "paper_tables" / "robustness.md").read_text() == committed_md
    again = _snakemake(scratch, "-n", "--profile", PROFILE, "robustness")
    assert "Nothing to be done" in again.stdout + again.stderr, again.stdout


#: Rules that run where Snakemake runs (`all` has no command; the others are localrules).
LOCAL = {"all", "seed_dependence", "robustness"}


def _cluster_jobs(log: str) -> dict[str, int]:
    """What a dry run would submit: each group job, and each job outside a group (indented
    `rule` lines are the components of a group), but the local rules."""
    jobs = {}
    for name in re.findall(r"Group job (\w+) ", log):
        jobs[f"group {name}"] = jobs.get(f"group {name}", 0) + 1
    for name in re.findall(r"^rule (\w+):", log, re.M):
        if name not in LOCAL:
            jobs[name] = jobs.get(name, 0) + 1
    return jobs


def test_the_whole_grid_and_the_robustness_grid_plan_a_few_dozen_cluster_jobs(scratch, tmp_path):
    """Every result deleted (a fresh machine): `all` and `robustness` through the profile plan
    shards of many cells, each cell in one of them; `--forceall` (every cell again) packs the
    per-cell jobs in groups of `group-components`."""
    import yaml

    fresh = tmp_path / "fresh"
    shutil.copytree(scratch, fresh, ignore=shutil.ignore_patterns(".snakemake", "logs", "results"))
    dry = _snakemake(fresh, "-n", "--profile", PROFILE, "all", timeout=300)
    log = dry.stdout + dry.stderr
    assert dry.returncode == 0, log
    jobs = _cluster_jobs(log)
    shards = re.findall(r"wildcards: shard=(\S+)", log)
    every = [c for s in set(shards) for c in _cells_of(fresh, s)]
    grid = {c.id for c in ex.discrete_cells() + ex.continuous_cells()}
    assert sorted(every) == sorted(grid)  # each cell once
    assert jobs == {"shard": len(shards), "group tables": 1, "check": 1}, jobs
    assert len(shards) <= 45
    print(f"whole grid from nothing: {len(grid)} cells in {len(shards)} shard jobs, + tables and the gate: {jobs}")

    dry = _snakemake(fresh, "-n", "--profile", PROFILE, "robustness", timeout=600)
    log = dry.stdout + dry.stderr
    assert dry.returncode == 0, log
    shards = set(re.findall(r"wildcards: shard=(\S+)", log))
    every = [c for s in shards for c in _cells_of(fresh, s)]
    assert len(every) == len(set(every)), "a cell in two shards"
    assert len(every) >= 5680  # without results, every base cell counts as seed-dependent
    assert _cluster_jobs(log) == {"shard": len(shards)}, _cluster_jobs(log)  # the verdicts and report render locally
    assert len(shards) <= 120
    print(f"robustness grid from nothing: {len(every)} cells in {len(shards)} shard jobs")

    profile = yaml.safe_load((scratch / PROFILE / "config.yaml").read_text())
    per_group = profile["group-components"]["cells"]
    dry = _snakemake(scratch, "-n", "--profile", PROFILE, "all", "--forceall", timeout=300)
    log = dry.stdout + dry.stderr
    assert dry.returncode == 0, log
    jobs = _cluster_jobs(log)
    assert jobs == {"group cells": -(-len(grid) // per_group), "group tables": 1, "check": 1}, jobs
