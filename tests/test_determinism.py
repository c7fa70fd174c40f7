"""Determinism of every agent (as stable-baselines3's ``test_deterministic.py``) and safe results.

A cell computed twice in one process (with another cell of the same environment in between,
sharing the per-process environment cache) and once in a fresh process through the CLI gives
the same document apart from ``provenance``.  Different trials give different runs.
"""

from __future__ import annotations

import json
import os

import pytest
from conftest import run_gdir
from synthetic import result_doc

from gdir.evaluate import run_cell
from gdir.experiments import parse_cell
from gdir.results import SCHEMA, ResultError, load_result, load_results, result_path, write_json_atomic

ONE_CELL_PER_AGENT = [
    "unwalled-maze-10/random/no-replay/trial-0",
    "hanoi-3/td-train/no-replay/trial-0",
    "nim-11/td-test/no-replay/trial-0",
    "walled-maze-10/q-train/no-replay/trial-0",
    "hanoi-3/q-test/no-replay/trial-0",
    "walled-maze-10/go-explore/replay/trial-0",
    "hanoi-3/go-explore-gdir/replay/trial-0",
    "nim-11/go-explore-count/no-replay/trial-0",
    "walled-maze-10/go-explore-count-gdir/no-replay/trial-0",
    "hanoi-3/explore-count/replay/trial-0",
    "walled-maze-10/explore-count-gdir/replay/trial-0",
    "walled-maze-10/explore-count-random-5/replay/trial-3",
]
#: A cell of the same environment, run in between, to catch state leaking through the cache.
OTHER = {
    "walled-maze-10": "walled-maze-10/explore-count/no-replay/trial-0",
    "hanoi-3": "hanoi-3/go-explore-count/replay/trial-0",
    "nim-11": "nim-11/q-train/no-replay/trial-0",
    "unwalled-maze-10": "unwalled-maze-10/td-test/no-replay/trial-0",
}


def as_json(doc: dict) -> dict:
    """The document as it is written and read back, without provenance."""
    doc = json.loads(json.dumps(doc))
    doc.pop("provenance", None)
    return doc


@pytest.mark.parametrize("cid", ONE_CELL_PER_AGENT, ids=lambda c: "/".join(c.split("/")[:2]))
def test_cell_is_deterministic(cid, tmp_path):
    cell = parse_cell(cid)
    first = as_json(run_cell(cell))
    run_cell(parse_cell(OTHER[cell.env]))
    second = as_json(run_cell(cell))
    assert first == second

    out = tmp_path / "x.json"
    proc = run_gdir("run", cid, "--out", str(out), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    written = json.loads(out.read_text())
    assert "provenance" in written
    assert as_json(written) == first
    assert first["cell"]["id"] == cid and len(first["runs_detail"]) == 100


@pytest.mark.parametrize("env", ["unwalled-maze-4", "unwalled-maze-10", "hanoi-3"])
def test_trials_differ_for_the_random_agent(env):
    t0 = run_cell(parse_cell(f"{env}/random/no-replay/trial-0"))["runs_detail"]
    t1 = run_cell(parse_cell(f"{env}/random/no-replay/trial-1"))["runs_detail"]
    # run i of trial k is seeded with 100*k + i; the random agent solves some runs here, so
    # the step counts (solved runs: fewer than the step limit) tell the seeds apart
    assert any(r["solved"] for r in t0) and any(r["solved"] for r in t1)
    assert [r["steps"] for r in t0] != [r["steps"] for r in t1]


def test_random_range_trials_differ():
    """Tables 20-24: trials are different coordinates of the same stream, hence different runs."""
    a = run_cell(parse_cell("walled-maze-10/explore-count-random-5/replay/trial-0"))["runs_detail"]
    b = run_cell(parse_cell("walled-maze-10/explore-count-random-5/replay/trial-1"))["runs_detail"]
    assert a != b


# --- results files ---------------------------------------------------------------------------------


def minimal_doc(cid: str = "nim-11/random/no-replay/trial-0") -> dict:
    """The smallest valid result: one unsolved run."""
    runs = [{"solved": False, "steps": 10, "memory": None}]
    return result_doc(parse_cell(cid), runs)


def test_write_json_atomic_leaves_no_temp_file(tmp_path):
    path = tmp_path / "deep" / "dir" / "trial-0.json"
    write_json_atomic(path, minimal_doc())
    assert sorted(os.listdir(path.parent)) == ["trial-0.json"]
    assert json.loads(path.read_text()) == minimal_doc()
    # overwrite
    doc = minimal_doc()
    doc["fidelity"] = "clean"
    write_json_atomic(path, doc)
    assert sorted(os.listdir(path.parent)) == ["trial-0.json"]
    assert json.loads(path.read_text())["fidelity"] == "clean"


def test_write_json_atomic_failure_keeps_the_old_file(tmp_path):
    path = tmp_path / "trial-0.json"
    write_json_atomic(path, minimal_doc())
    before = path.read_text()
    with pytest.raises(TypeError):
        write_json_atomic(path, {"schema": SCHEMA, "bad": object()})
    assert path.read_text() == before
    assert os.listdir(tmp_path) == ["trial-0.json"]


def test_load_result_roundtrip(tmp_path):
    cid = "nim-11/random/no-replay/trial-0"
    path = result_path(tmp_path, cid)
    assert path == tmp_path / "nim-11" / "random" / "no-replay" / "trial-0.json"
    write_json_atomic(path, minimal_doc(cid))
    assert load_result(path, cid) == minimal_doc(cid)
    assert load_results(tmp_path, [cid, "nim-11/q-train/no-replay/trial-0"]) == {cid: minimal_doc(cid)}


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ('{"schema": 1, "cell": {"id": "nim-11/rand', "not a readable result JSON"),
        ("", "not a readable result JSON"),
        (json.dumps({**minimal_doc(), "schema": 2}), "schema 2, expected 1"),
        (json.dumps({k: v for k, v in minimal_doc().items() if k != "schema"}), "schema None"),
        (json.dumps([1, 2, 3]), "field 'schema': the document is a JSON list"),
        (json.dumps({k: v for k, v in minimal_doc().items() if k != "runs_detail"}), "field 'runs_detail': missing"),
        (json.dumps(minimal_doc("nim-11/q-train/no-replay/trial-0")), "holds cell 'nim-11/q-train/no-replay/trial-0'"),
    ],
    ids=["truncated", "empty", "wrong-schema", "no-schema", "not-an-object", "missing-field", "other-cell"],
)
def test_load_result_errors_name_the_file(tmp_path, content, message):
    cid = "nim-11/random/no-replay/trial-0"
    path = result_path(tmp_path, cid)
    path.parent.mkdir(parents=True)
    path.write_text(content)
    with pytest.raises(ResultError) as info:
        load_result(path, cid)
    assert str(path) in str(info.value)
    assert message in str(info.value)
    with pytest.raises(ResultError):
        load_results(tmp_path, [cid])


def test_load_result_missing_file(tmp_path):
    path = tmp_path / "nope.json"
    with pytest.raises(ResultError) as info:
        load_result(path)
    assert str(path) in str(info.value)


def test_load_result_binary_garbage(tmp_path):
    path = tmp_path / "trial-0.json"
    path.write_bytes(b"\xff\xfe\x00 not json")
    with pytest.raises(ResultError):
        load_result(path)


def test_load_result_cell_not_an_object(tmp_path):
    path = tmp_path / "trial-0.json"
    path.write_text(json.dumps({**minimal_doc(), "cell": None}))
    with pytest.raises(ResultError):
        load_result(path, "nim-11/random/no-replay/trial-0")
