"""gdir.runner: the local cell server gives exactly what `gdir run` gives; it stops a cell whose
client went away and stops itself when the process that started it is gone."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import checkout_env, run_gdir, run_python

COMPARED = ("schema", "cell", "fidelity", "summary", "runs_detail")
CHEAP = "nim-11/go-explore-gdir/replay/trial-0"
SLOW = "unwalled-maze-100/q-test/no-replay/trial-0"  # seconds of CPU


def _wait(predicate, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return predicate()


@pytest.fixture
def server(tmp_path):
    """A server whose parent is a `sleep` we own: killing the sleep must stop the server."""
    parent = subprocess.Popen(["sleep", "300"])
    sock = tmp_path / "cells.sock"
    proc = subprocess.Popen(
        [sys.executable, "-m", "gdir.runner", "serve", str(sock), str(parent.pid)],
        cwd=tmp_path,
        env=checkout_env(),
        start_new_session=True,
    )
    assert _wait(sock.exists, 60), "the server did not come up"
    yield sock, parent, proc
    for p in (proc, parent):
        if p.poll() is None:
            p.kill()
            p.wait()


def _client(sock: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return run_python("-m", "gdir.runner", "run", *args, cwd=cwd, env={**os.environ, "GDIR_CELL_SERVER": str(sock)})


def test_through_the_server_the_same_result_output_and_exit_codes(server, tmp_path):
    sock, _, _ = server
    via = _client(sock, tmp_path, CHEAP, "--out", str(tmp_path / "via.json"))
    direct = run_gdir("run", CHEAP, "--out", str(tmp_path / "direct.json"), cwd=tmp_path)
    assert via.returncode == direct.returncode == 0, via.stderr
    assert via.stdout == direct.stdout and via.stdout.startswith('{"cell": "nim-11/')
    a, b = (json.loads((tmp_path / f"{n}.json").read_text()) for n in ("via", "direct"))
    assert {k: a[k] for k in COMPARED} == {k: b[k] for k in COMPARED}
    assert a["provenance"]["code_hash"] == b["provenance"]["code_hash"]
    bad = _client(sock, tmp_path, "nim-11/no-such-agent/no-replay/trial-0")
    assert bad.returncode == 2
    assert "unknown agent 'no-such-agent'" in bad.stdout + bad.stderr
    relative = _client(sock, tmp_path, CHEAP, "--out", "rel/x.json")  # the client's directory, not the server's
    assert relative.returncode == 0 and (tmp_path / "rel" / "x.json").exists()


def test_without_a_server_the_client_runs_the_cell_itself(tmp_path):
    out = run_python(
        "-m", "gdir.runner", "run", CHEAP, "--out", str(tmp_path / "x.json"), cwd=tmp_path,
        env={**os.environ, "GDIR_CELL_SERVER": str(tmp_path / "absent.sock")},
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert json.loads((tmp_path / "x.json").read_text())["cell"]["id"] == CHEAP


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    return [int(p) for p in path.read_text().split()] if path.exists() else []


@pytest.mark.skipif(not Path(f"/proc/{os.getpid()}/task/{os.getpid()}/children").exists(), reason="no /proc children")
def test_a_killed_client_stops_its_cell(server, tmp_path):
    sock, _, proc = server
    out = tmp_path / "slow.json"
    client = subprocess.Popen(
        [sys.executable, "-m", "gdir.runner", "run", SLOW, "--out", str(out)],
        cwd=tmp_path,
        env={**checkout_env(), "GDIR_CELL_SERVER": str(sock)},
    )
    assert _wait(lambda: _children(proc.pid), 60), "the server forked no child for the cell"
    client.send_signal(signal.SIGINT)  # what Snakemake does to a job it stops
    client.wait(timeout=30)
    assert _wait(lambda: not _children(proc.pid), 30), "the cell kept running without its client"
    assert not out.exists()
    assert not list(tmp_path.glob(".slow.json.*.tmp"))


def test_the_server_stops_when_its_parent_is_gone(server):
    sock, parent, proc = server
    parent.kill()
    parent.wait()
    assert proc.wait(timeout=30) == 0
    assert not sock.exists()
