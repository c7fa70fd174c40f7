"""`gdir run-many` (gdir/batch.py): many cells in one process, each result written atomically as it
finishes, current results skipped, bad ids refused up front, a kill loses only the running cell,
changed sources restart the process with fresh imports."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO, checkout_env, require, run_gdir

from gdir.cli import main

COMPARED = ("schema", "cell", "fidelity", "summary", "runs_detail")
#: Fast cells (tens of milliseconds each).
FAST = ["nim-11/random/no-replay/trial-0", "hanoi-3/go-explore/replay/trial-0", "nim-11/explore-count/replay/trial-0"]
#: Slower cells (0.2-0.7 s each), for the kill tests.
SLOW = [
    "walled-maze-10/td-test/no-replay/trial-0",
    "hanoi-7/explore-count/replay/trial-0",
    "nim-21/td-test/no-replay/trial-0",
    "walled-maze-10/td-train/no-replay/trial-0",
    "hanoi-7/go-explore/replay/trial-0",
    "nim-21/td-train/no-replay/trial-0",
    "walled-maze-10/q-test/no-replay/trial-0",
    "hanoi-7/go-explore-count/replay/trial-0",
]


def _committed(cell: str) -> dict:
    path = REPO / "results" / f"{cell}.json"
    require(path.exists(), f"the committed result {path}")
    return json.loads(path.read_text())


def _same_as_committed(root: Path, cell: str) -> bool:
    fresh = json.loads((root / f"{cell}.json").read_text())
    cached = _committed(cell)
    return {k: fresh[k] for k in COMPARED} == {k: cached[k] for k in COMPARED}


def _statuses(stdout: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for line in stdout.splitlines():
        rec = json.loads(line)
        out.setdefault(rec["cell"], []).append(rec["status"])
    return out


def _temporaries(root: Path) -> list[Path]:
    return list(root.rglob(".*.tmp"))


def test_computes_each_cell_once_and_skips_current_results(tmp_path):
    root = tmp_path / "results"
    out = run_gdir("run-many", *FAST, "--results", str(root), "--done", str(tmp_path / "done"), cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert _statuses(out.stdout) == {c: ["computed"] for c in FAST}
    assert all(_same_as_committed(root, c) for c in FAST)
    assert (tmp_path / "done").read_text() == "".join(f"{c}\n" for c in FAST)
    assert "3 computed, 0 present, 0 failed" in out.stderr

    # Present with the current code hash: skipped.  Stale (another code hash) or broken: computed.
    stale = root / f"{FAST[1]}.json"
    doc = json.loads(stale.read_text())
    doc["provenance"]["code_hash"] = "0" * 16
    stale.write_text(json.dumps(doc))
    (root / f"{FAST[2]}.json").write_text('{"schema": 1, "cell": ')
    again = run_gdir("run-many", *FAST, "--results", str(root), cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert _statuses(again.stdout) == {FAST[0]: ["present"], FAST[1]: ["computed"], FAST[2]: ["computed"]}
    reasons = {json.loads(line)["cell"]: json.loads(line).get("reason") for line in again.stdout.splitlines()}
    assert reasons[FAST[1]].startswith("code hash 0000000000000000")
    assert reasons[FAST[2]].startswith("unreadable")
    assert all(_same_as_committed(root, c) for c in FAST)


def test_ids_from_files_in_order_without_duplicates(tmp_path):
    ids = tmp_path / "cells.txt"
    ids.write_text(f"# a shard\n{FAST[2]}\n\n{FAST[0]}  # first\n{FAST[2]}\n")
    out = run_gdir("run-many", FAST[1], "--from", str(ids), "--results", str(tmp_path / "r"), cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert [json.loads(line)["cell"] for line in out.stdout.splitlines()] == [FAST[1], FAST[2], FAST[0]]


def test_bad_ids_are_each_named_and_nothing_is_computed(tmp_path):
    root = tmp_path / "results"
    bad = ["nim-11/random/no-replay", "nim-11/rand/no-replay/trial-0", "nim-11/random/replay/trial-0"]
    out = run_gdir("run-many", FAST[0], *bad, "--results", str(root), cwd=tmp_path)
    assert out.returncode == 2
    lines = out.stderr.splitlines()
    assert len(lines) == len(bad) + 1, out.stderr
    for cid, line in zip(bad, lines):
        assert line.startswith(f"gdir: error: cell {cid!r}: "), line
    assert "unknown agent 'rand'" in lines[1] and "4 parts, got 3" in lines[0] and "no hippocampal replay" in lines[2]
    assert lines[-1] == "gdir: error: run-many: 3 bad cell id(s); nothing computed"
    assert out.stdout == "" and not root.exists()
    missing = run_gdir("run-many", "--from", str(tmp_path / "nope.txt"), cwd=tmp_path)
    assert missing.returncode == 2 and "nope.txt" in missing.stderr and "cannot read" in missing.stderr


def test_a_failing_cell_does_not_stop_the_others(tmp_path, monkeypatch):
    import gdir.compute

    real = gdir.compute.timed_compute_cell

    def broken(cell, fidelity):
        if cell.id == FAST[1]:
            raise RuntimeError("planted failure")
        return real(cell, fidelity)

    monkeypatch.setattr(gdir.compute, "timed_compute_cell", broken)
    root, done = tmp_path / "results", tmp_path / "done"
    assert main(["run-many", *FAST, "--results", str(root), "--done", str(done)]) == 1
    assert (root / f"{FAST[0]}.json").exists() and (root / f"{FAST[2]}.json").exists()
    assert not (root / f"{FAST[1]}.json").exists() and not done.exists()


def _start(tmp_path: Path, cells: list[str]) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "gdir.cli", "run-many", *cells, "--results", str(tmp_path / "results")],
        cwd=tmp_path,
        env=checkout_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for(tmp_path: Path, cells: list[str], n: int, proc: subprocess.Popen) -> list[str]:
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        done = [c for c in cells if (tmp_path / "results" / f"{c}.json").exists()]
        if len(done) >= n:
            return done
        time.sleep(0.005)
    raise AssertionError(f"run-many ended or stalled before {n} cells: {proc.communicate()}")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
def test_a_kill_loses_only_the_running_cell_and_a_rerun_computes_the_rest(tmp_path, sig):
    proc = _start(tmp_path, SLOW)
    _wait_for(tmp_path, SLOW, 2, proc)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == -sig if sig == signal.SIGKILL else proc.returncode == 128 + sig, err
    root = tmp_path / "results"
    done = [c for c in SLOW if (root / f"{c}.json").exists()]
    assert 2 <= len(done) < len(SLOW)
    assert done == SLOW[: len(done)]  # in order: nothing skipped
    assert all(_same_as_committed(root, c) for c in done)  # what is there is complete
    if sig == signal.SIGTERM:
        assert _temporaries(root) == []  # unwound: a write in progress removed its temporary

    rerun = run_gdir("run-many", *SLOW, "--results", str(root), cwd=tmp_path)
    assert rerun.returncode == 0, rerun.stderr
    statuses = _statuses(rerun.stdout)
    assert [c for c in SLOW if statuses[c] == ["present"]] == done
    assert [c for c in SLOW if statuses[c] == ["computed"]] == SLOW[len(done) :]
    assert all(_same_as_committed(root, c) for c in SLOW)
    assert _temporaries(root) == []


# A run-many killed (SIGKILL, from inside) when it starts its third cell: deterministic.
_KILLED = """
import os, signal, sys
import gdir.compute as compute

real, seen = compute.timed_compute_cell, []

def killed(cell, fidelity):
    seen.append(cell.id)
    if len(seen) == 3:
        os.kill(os.getpid(), signal.SIGKILL)
    return real(cell, fidelity)

compute.timed_compute_cell = killed
from gdir.cli import main
sys.exit(main())
"""


def test_every_cell_finished_before_a_kill_is_written(tmp_path):
    root = tmp_path / "results"
    out = subprocess.run(
        [sys.executable, "-c", _KILLED, "run-many", *FAST, *SLOW[:2], "--results", str(root)],
        cwd=tmp_path,
        env=checkout_env(),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == -signal.SIGKILL, out.stderr
    assert [c for c in FAST + SLOW[:2] if (root / f"{c}.json").exists()] == FAST[:2]
    assert all(_same_as_committed(root, c) for c in FAST[:2])


# A run-many whose gdir.compute.timed_compute_cell raises SourcesChanged for one cell the first
# time it is computed, as it does when a module's file changed after it was imported.
_PLANTED = """
import os, sys
import gdir.compute as compute

real = compute.timed_compute_cell

def planted(cell, fidelity):
    if cell.id == os.environ["PLANTED_CELL"] and (os.environ.get("PLANTED_ALWAYS") or not os.environ.get(compute.RESTARTS_ENV)):
        raise compute.SourcesChanged("gdir/envs/hanoi.py changed since it was imported")
    return real(cell, fidelity)

compute.timed_compute_cell = planted
from gdir.cli import main
sys.exit(main())
"""


def _planted(tmp_path: Path, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", _PLANTED, "run-many", *FAST, "--results", str(tmp_path / "results")],
        cwd=tmp_path,
        env=checkout_env({**os.environ, "PLANTED_CELL": FAST[1], **env}),
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_changed_sources_restart_the_process_which_skips_the_finished_cells(tmp_path):
    out = _planted(tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stderr.count("restarting with the current sources") == 1, out.stderr
    assert "gdir/envs/hanoi.py changed" in out.stderr
    # Before the restart: FAST[0] computed; after it (a fresh process): FAST[0] present, the rest computed.
    assert _statuses(out.stdout) == {FAST[0]: ["computed", "present"], FAST[1]: ["computed"], FAST[2]: ["computed"]}
    assert all(_same_as_committed(tmp_path / "results", c) for c in FAST)


def test_sources_that_keep_changing_stop_the_process(tmp_path):
    from gdir.compute import MAX_RESTARTS

    out = _planted(tmp_path, PLANTED_ALWAYS="1")
    assert out.returncode == 1, out.stderr
    assert out.stderr.count("restarting with the current sources") == MAX_RESTARTS, out.stderr
    assert f"gave up after {MAX_RESTARTS} restarts" in out.stderr.splitlines()[-1]
    # Stopped at the changed cell: FAST[0] computed once, then found present by each fresh process.
    assert _statuses(out.stdout) == {FAST[0]: ["computed"] + ["present"] * MAX_RESTARTS}


def test_changed_sources_in_a_function_call_reach_the_caller(tmp_path, monkeypatch):
    import gdir.compute

    def changed(cell, fidelity):
        raise gdir.compute.SourcesChanged("gdir/envs/nim.py changed since it was imported")

    monkeypatch.setattr(gdir.compute, "timed_compute_cell", changed)
    assert main(["run-many", FAST[0], "--results", str(tmp_path)]) == 1  # no exec of the caller
    assert not list(tmp_path.rglob("*.json"))
