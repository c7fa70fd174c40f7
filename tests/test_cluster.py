"""The DAG through a real SLURM (issue 11): a slice of the grid computed by cluster jobs equals the
local results, a cancelled cluster job fails loudly and a rerun completes it, and the whole grid
is packed into a few cluster jobs.

Marked `cluster` (not in the default run): `python -m pytest -q -m cluster`.  Needs a running
SLURM (tests/cluster/start-slurm.sh, which .ci/run starts); when none answers, the test starts it
itself if it can (root, Debian's slurm-wlm and munge installed).  Without SLURM it is skipped,
except under CI=true, where it fails.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from conftest import require

from gdir import experiments as ex
from gdir.results import load_result

pytestmark = pytest.mark.cluster

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
SNAKEMAKE = shutil.which("snakemake") or str(BIN / "snakemake")
PROFILE = "workflow/profiles/slurm"
START, STOP = ROOT / "tests/cluster/start-slurm.sh", ROOT / "tests/cluster/stop-slurm.sh"

#: The slice: every cell of Nim 11 (Table 27) and Towers of Hanoi 3 (Table 25), and Table 27.
SLICE = [c.id for c in ex.discrete_cells() if c.env in ("nim-11", "hanoi-3")]
#: The cells of the scancel test: one group job of four Hanoi cells.
CANCEL = [c for c in SLICE if c.startswith("hanoi-3/")][:4]
TABLE = "paper_tables/table_27.md"
#: The test polls SLURM fast (the profile's 20 s suits a real site); MinJobAge (600 s in
#: start-slurm.sh) must stay >= 3 x this, or the plugin falls back to sacct.
FAST = ["--slurm-init-seconds-before-status-checks", "2"]
SUBMITTED = re.compile(r"submitted with SLURM jobid (\d+)")


def _unavailable(reason: str):
    require(False, reason)  # fails under CI=true, else skips


def _slurm_up() -> bool:
    out = subprocess.run(["scontrol", "ping"], capture_output=True, text=True, timeout=30, check=False)
    return out.returncode == 0 and "UP" in out.stdout


@pytest.fixture(scope="module")
def slurm():
    """A SLURM that answers: the running one, or one this fixture starts (and stops)."""
    missing = [b for b in ("sbatch", "squeue", "scontrol", "scancel", "slurmctld") if shutil.which(b) is None]
    if missing:
        _unavailable(f"SLURM is not installed ({', '.join(missing)} missing; apt-get install -y slurm-wlm munge)")
    if shutil.which("snakemake") is None and not Path(SNAKEMAKE).exists():
        _unavailable("snakemake is not installed")
    try:
        import snakemake_executor_plugin_slurm  # noqa: F401
    except ImportError:
        _unavailable("snakemake-executor-plugin-slurm is not installed (environment-cluster.lock)")
    started = False
    if not _slurm_up():
        if os.geteuid() != 0:
            _unavailable("no SLURM is running and starting one needs root (tests/cluster/start-slurm.sh)")
        subprocess.run([str(START)], check=True, timeout=120)
        started = True
    assert _slurm_up()
    yield
    if started:
        subprocess.run([str(STOP)], check=False, timeout=120)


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
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@localhost"]
    subprocess.run([*git, "add", "-A"], cwd=dst, check=True)
    subprocess.run([*git, "commit", "-q", "--allow-empty", "-m", "cluster test scratch"], cwd=dst, check=True)
    return dst


def _env(cwd: Path) -> dict:
    # Cluster jobs inherit this environment (sbatch --export=ALL): the venv's gdir and the
    # scratch copy's code on PYTHONPATH.
    env = dict(os.environ, PYTHONPATH=str(cwd), PYTHONWARNINGS="ignore")
    env["PATH"] = f"{BIN}:{env.get('PATH', '/usr/bin:/bin')}"
    return env


def _snakemake(cwd: Path, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run(
        [SNAKEMAKE, *args], cwd=cwd, env=_env(cwd), capture_output=True, text=True, timeout=timeout, check=False
    )


def _result(cwd: Path, cell: str) -> Path:
    return cwd / "results" / f"{cell}.json"


def _remove(cwd: Path, cells, table: str | None = None) -> None:
    for c in cells:
        _result(cwd, c).unlink(missing_ok=True)
    if table:
        for suffix in (".md", ".tex"):
            (cwd / table).with_suffix(suffix).unlink(missing_ok=True)


def _targets(cells, table: str | None = None) -> list[str]:
    return [f"results/{c}.json" for c in cells] + ([table] if table else [])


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


def test_slice_through_slurm_equals_local(scratch):
    # A local -j2 run of the slice, the reference.
    _remove(scratch, SLICE, TABLE)
    local = _snakemake(scratch, "-j2", *_targets(SLICE, TABLE))
    assert local.returncode == 0, local.stdout + local.stderr
    reference = {c: _content(_result(scratch, c)) for c in SLICE}
    table_local = (scratch / TABLE).read_text()
    for c in SLICE:
        assert reference[c] == _committed(scratch, c), c

    # The same cells through SLURM, packed as the profile says: the 22 cells in one group job
    # (two at a time), then the table in a second one.
    _remove(scratch, SLICE, TABLE)
    t0 = time.monotonic()
    run = _snakemake(scratch, "--profile", PROFILE, *FAST, *_targets(SLICE, TABLE))
    wall = time.monotonic() - t0
    log = run.stdout + run.stderr
    assert run.returncode == 0, log
    print(f"slice of {len(SLICE)} cells + 1 table through SLURM: {wall:.0f} s wall")

    jobids = SUBMITTED.findall(log)
    assert len(jobids) == 2, log  # not 23 jobs
    assert len(re.findall(r"Group job cells ", log)) == 1, log
    assert len(re.findall(r"Group job tables ", log)) == 1, log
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
    assert (scratch / TABLE).read_text() == table_local
    assert not _partial_files(scratch, SLICE)


def test_scancel_fails_the_job_and_a_rerun_completes_it(scratch):
    _remove(scratch, CANCEL)
    # Targets first: --group-components takes a list.
    cmd = [SNAKEMAKE, *_targets(CANCEL), "--profile", PROFILE, *FAST, "--retries", "0"]
    cmd += ["--group-components", f"cells={len(CANCEL)}"]
    log_path = scratch / "scancel-run.log"
    with open(log_path, "w") as log_file:
        proc = subprocess.Popen(cmd, cwd=scratch, env=_env(scratch), stdout=log_file, stderr=subprocess.STDOUT)
        try:
            # Wait until the one group job runs and has written some but not all of its cells.
            jobid, deadline = None, time.monotonic() + 300
            while time.monotonic() < deadline and proc.poll() is None:
                ids = SUBMITTED.findall(log_path.read_text())
                jobid = ids[0] if ids else None
                done = sum(_result(scratch, c).exists() for c in CANCEL)
                if jobid and 1 <= done <= len(CANCEL) - 2:
                    break
                time.sleep(0.2)
            assert jobid and proc.poll() is None, log_path.read_text()
            assert _job_record(jobid)["JobState"] == "RUNNING"
            subprocess.run(["scancel", jobid], check=True)
            rc = proc.wait(timeout=300)
        finally:
            if proc.poll() is None:
                proc.kill()
    log = log_path.read_text()
    assert rc != 0, log
    # Snakemake names the failed group and the cancelled job's SLURM log (.../<jobid>.log).
    assert re.search(rf"Error in group cells\s+log: \S+/{jobid}\.log", log), log
    assert "Exiting because a job execution failed" in log, log
    assert _job_record(jobid)["JobState"] == "CANCELLED"
    assert not _partial_files(scratch, CANCEL)
    # Snakemake removes the outputs of every job of a failed group, the finished ones too.
    left = [c for c in CANCEL if _result(scratch, c).exists()]
    missing = [c for c in CANCEL if c not in left]
    assert missing, "the cancelled job left nothing to recompute"
    for c in left:
        assert _content(_result(scratch, c)) == _committed(scratch, c), c

    rerun = _snakemake(scratch, "--profile", PROFILE, *FAST, *_targets(CANCEL))
    log = rerun.stdout + rerun.stderr
    assert rerun.returncode == 0, log
    assert re.search(rf"^cell\s+{len(missing)}$", log, re.M), log  # only the missing cells
    for c in CANCEL:
        assert _content(_result(scratch, c)) == _committed(scratch, c), c
    assert not _partial_files(scratch, CANCEL)


def _cluster_jobs(log: str) -> dict[str, int]:
    """What a dry run would submit: each group job, and each job outside a group (indented
    `rule` lines are the components of a group); `all` has no command and runs locally."""
    jobs = {}
    for name in re.findall(r"Group job (\w+) ", log):
        jobs[f"group {name}"] = jobs.get(f"group {name}", 0) + 1
    for name in re.findall(r"^rule (\w+):", log, re.M):
        if name != "all":
            jobs[name] = jobs.get(name, 0) + 1
    return jobs


def test_whole_grid_submits_grouped_jobs(scratch):
    """`snakemake -n --profile workflow/profiles/slurm all --forceall`: the cells go in groups of
    `group-components` (the profile), the tables in one job; PPO sets one job each."""
    profile = yaml.safe_load((scratch / PROFILE / "config.yaml").read_text())
    per_group = profile["group-components"]["cells"]
    n_cells = len(ex.discrete_cells() + ex.continuous_cells())  # every cell of rule `cell`

    dry = _snakemake(scratch, "-n", "--profile", PROFILE, "all", "--forceall", timeout=300)
    log = dry.stdout + dry.stderr
    assert dry.returncode == 0, log
    assert re.search(rf"^cell\s+{n_cells}$", log, re.M), log
    jobs = _cluster_jobs(log)
    assert jobs == {"group cells": math.ceil(n_cells / per_group), "group tables": 1, "check": 1}, jobs
    print(f"whole grid: {n_cells} cells, 39 tables and the gate in {sum(jobs.values())} cluster jobs: {jobs}")

    dry = _snakemake(scratch, "-n", "--profile", PROFILE, "all", "--forceall", "--config", "compute_ppo=true")
    log = dry.stdout + dry.stderr
    assert dry.returncode == 0, log
    jobs = _cluster_jobs(log)
    assert jobs == {
        "group cells": math.ceil(n_cells / per_group),
        "group tables": 1,
        "check": 1,
        "ppo_set": len(ex.ppo_cells()),
    }
    print(f"with compute_ppo=true: {sum(jobs.values())} cluster jobs: {jobs}")
