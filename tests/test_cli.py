"""The command line, run as a user would run it (a subprocess of this checkout, in a scratch directory).

``gdir run CELL`` prints one JSON line and writes the result document; bad input exits 2 with
one stderr line that names the offending part and the valid choices, writes nothing, and never
shows a traceback.  ``gdir cells`` lists the paper's discrete grid.
"""

from __future__ import annotations

import json
import re
import subprocess

import pytest
from conftest import run_gdir

from gdir.experiments import RANDOM_RANGES, RANDOM_TRIALS, parse_cell
from gdir.fidelity import QUIRKS

CELL = "nim-11/explore-count-gdir/replay/trial-0"
LINE_KEYS = [
    "cell",
    "solve_count",
    "runs",
    "first_solve_run",
    "first_solve_memory",
    "steps_avg",
    "steps_min",
    "steps_max",
]


def gdir(*args: str, cwd) -> subprocess.CompletedProcess:
    return run_gdir(*args, cwd=cwd)


def test_run_prints_one_line_and_writes_the_document(tmp_path):
    out = tmp_path / "tmp" / "x.json"
    proc = gdir("run", CELL, "--out", str(out), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    lines = proc.stdout.splitlines()
    assert len(lines) == 1
    line = json.loads(lines[0])
    assert list(line) == LINE_KEYS
    assert line["cell"] == CELL

    doc = json.loads(out.read_text())
    assert set(doc) == {"schema", "cell", "fidelity", "summary", "runs_detail", "provenance"}
    assert doc["schema"] == 1
    assert doc["fidelity"] == "paper"
    assert doc["cell"] == {
        "id": CELL,
        "env": "nim-11",
        "agent": "explore-count-gdir",
        "replay": True,
        "trial": 0,
        "runs": 100,
    }
    assert {k: doc["summary"][k] for k in LINE_KEYS[1:]} == {k: line[k] for k in LINE_KEYS[1:]}
    assert len(doc["runs_detail"]) == 100
    for rec in doc["runs_detail"]:
        assert set(rec) == {"solved", "steps", "memory", "draws"}
        assert isinstance(rec["solved"], bool) and isinstance(rec["steps"], int)
        assert rec["draws"] == 0  # Explore-Count GDIR on Nim breaks no tie at random: seed-invariant
    assert isinstance(doc["provenance"], dict) and "wall_seconds" in doc["provenance"]
    # Table 27 (Nim 11), Explore-Count GDIR: 100/100, first solve run 1, memory 7, 3 steps
    assert line["solve_count"] == 100 and line["first_solve_run"] == 1 and line["first_solve_memory"] == 7
    assert (line["steps_avg"], line["steps_min"], line["steps_max"]) == (3.0, 3, 3)
    assert [p.name for p in out.parent.iterdir()] == ["x.json"]  # no temporary file left


def test_run_default_output_path(tmp_path):
    proc = gdir("run", "hanoi-3/explore-count-gdir/no-replay/trial-0", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    path = tmp_path / "results" / "hanoi-3" / "explore-count-gdir" / "no-replay" / "trial-0.json"
    assert json.loads(path.read_text())["cell"]["id"] == "hanoi-3/explore-count-gdir/no-replay/trial-0"


def test_run_out_dash_writes_nothing(tmp_path):
    proc = gdir("run", CELL, "--out", "-", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["cell"] == CELL
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("fidelity", ["clean", "paper-without:go_excludes_solved,preplay_one_behind"])
def test_run_records_the_fidelity(tmp_path, fidelity):
    out = tmp_path / "x.json"
    proc = gdir("run", CELL, "--out", str(out), "--fidelity", fidelity, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(out.read_text())["fidelity"] == fidelity


def test_runs_option(tmp_path):
    out = tmp_path / "x.json"
    proc = gdir("run", CELL, "--out", str(out), "--runs", "7", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(out.read_text())
    assert doc["cell"]["runs"] == 7 and len(doc["runs_detail"]) == 7 and doc["summary"]["runs"] == 7


AGENT_CHOICES = "explore-count-gdir"  # one of the valid agents the message must list
BAD_INPUT = [
    # (id, cell argument, extra args, text naming the offending part, text listing valid choices)
    ("unknown-env", "foo-maze-10/explore-count/replay/trial-0", (), "'foo-maze-10'", "walled-maze-N"),
    ("unknown-agent", "nim-11/explore-kount/replay/trial-0", (), "'explore-kount'", AGENT_CHOICES),
    ("replay-for-random", "nim-11/random/replay/trial-0", (), "'random'", "no-replay"),
    ("replay-for-td-train", "nim-11/td-train/replay/trial-0", (), "'td-train'", "no-replay"),
    ("replay-for-q-test", "nim-11/q-test/replay/trial-0", (), "'q-test'", "no-replay"),
    ("unknown-replay", "nim-11/explore-count/sometimes/trial-0", (), "'sometimes'", "no-replay"),
    ("maze-N-3", "walled-maze-3/explore-count/replay/trial-0", (), "'walled-maze-3'", ">= 4"),
    ("layout-empty", "unwalled-maze-10-l/explore-count/replay/trial-0", (), "'unwalled-maze-10-l'", ">= 2"),
    ("start-negative", "cartpole-50-s-1/explore-count/replay/trial-0", (), "'cartpole-50-s-1'", ">= 2"),
    ("suffix-on-walled", "walled-maze-10-l3/explore-count/replay/trial-0", (), "'walled-maze-10-l3'", "unwalled-maze-N-lS"),
    ("suffix-on-hanoi", "hanoi-3-s2/explore-count/replay/trial-0", (), "'hanoi-3-s2'", "cartpole-G[r]-sS"),
    (
        "three-parts",
        "nim-11/explore-count/replay",
        (),
        "nim-11/explore-count/replay",
        "{env}/{agent}/{replay}/trial-{k}",
    ),
    ("five-parts", "nim-11/explore-count/replay/trial-0/x", (), "(4 parts, got 5)", "{env}/{agent}/{replay}/trial-{k}"),
    ("trial-x", "nim-11/explore-count/replay/trial-x", (), "'trial-x'", "trial-K"),
    ("trial-01", "nim-11/explore-count/replay/trial-01", (), "'trial-01'", "trial-K"),
    (
        "random-R-0",
        "walled-maze-10/explore-count-random-0/replay/trial-0",
        (),
        "'explore-count-random-0'",
        "explore-count-random-R",
    ),
    ("random-trial-10", "walled-maze-10/explore-count-random-5/replay/trial-10", (), "'trial-10'", "trial-0..trial-9"),
    ("ppo-on-nim", "nim-11/ppo-discrete/no-replay/trial-0", (), "'ppo-discrete'", "cartpole-G"),
    ("unknown-fidelity", CELL, ("--fidelity", "dirty"), "'dirty'", "paper, clean, paper-without:"),
    ("unknown-quirk", CELL, ("--fidelity", "paper-without:no_such_quirk"), "no_such_quirk", "go_excludes_solved"),
    ("no-quirk", CELL, ("--fidelity", "paper-without:"), "quirk", "replay_shared_lists"),
    ("runs-0", CELL, ("--runs", "0"), "--runs", ">= 1"),
    ("runs-not-int", CELL, ("--runs", "many"), "'many'", "int"),
]


@pytest.mark.parametrize(
    ("cell", "extra", "offending", "valid"), [b[1:] for b in BAD_INPUT], ids=[b[0] for b in BAD_INPUT]
)
def test_bad_input_exits_2_with_one_line(tmp_path, cell, extra, offending, valid):
    out = tmp_path / "tmp" / "x.json"
    proc = gdir("run", cell, "--out", str(out), *extra, cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("gdir: error: ")
    assert offending in lines[0]
    assert valid in lines[0]
    assert list(tmp_path.iterdir()) == [], "bad input must write nothing"


def test_unknown_command_exits_2(tmp_path):
    proc = gdir("frobnicate", cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.splitlines()) == 1


def test_cells_lists_the_discrete_grid(tmp_path):
    proc = gdir("cells", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    ids = proc.stdout.splitlines()
    assert len(ids) == 207
    assert len(set(ids)) == 207
    for cid in ids:
        assert parse_cell(cid).id == cid
    random_ids = {cid for cid in ids if re.fullmatch(r"walled-maze-100/explore-count-random-\d+/replay/trial-\d", cid)}
    assert random_ids == {
        f"walled-maze-100/explore-count-random-{r}/replay/trial-{k}"
        for r in RANDOM_RANGES
        for k in range(RANDOM_TRIALS)
    }
    assert len(random_ids) == 50
    assert "walled-maze-100/explore-count-gdir/replay/trial-0" in ids
    assert "nim-1001/q-test/no-replay/trial-0" in ids
    assert list(tmp_path.iterdir()) == []


def test_cells_groups(tmp_path):
    counts = {}
    for group in ("continuous", "ppo", "all"):
        proc = gdir("cells", group, cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
        counts[group] = proc.stdout.splitlines()
    assert len(counts["all"]) == 207 + len(counts["continuous"]) + len(counts["ppo"])
    assert len(set(counts["all"])) == len(counts["all"])


def test_quirk_names_are_the_fidelity_fields():
    from dataclasses import fields

    from gdir.fidelity import Fidelity

    assert [f.name for f in fields(Fidelity)] == list(QUIRKS)


def test_unwritable_out_is_a_one_line_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = gdir("run", CELL, "--out", str(blocker / "x.json"), cwd=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.splitlines()) == 1


@pytest.mark.parametrize("env", ["nim-011", "walled-maze-010", "hanoi-03"])
def test_env_id_with_leading_zero_is_rejected(tmp_path, env):
    proc = gdir("run", f"{env}/random/no-replay/trial-0", "--out", "-", cwd=tmp_path)
    assert proc.returncode == 2
