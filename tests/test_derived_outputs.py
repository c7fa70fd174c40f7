"""The frame, the robustness and beyond reports and the seed-dependence verdicts: a missing or empty results
folder is a one-line error naming it and nothing is written; every frame row is keyed by trial
and instance (two results with one key are an error, never averaged or picked); every output is
written through the one atomic writer, gdir.results.write_text_atomic (fsync, then rename)."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import pandas as pd
import pytest
from conftest import run_gdir
from test_frame import _doc, _write

import gdir.results
import gdir.robustness
import gdir.tables
from gdir import frame
from gdir.results import ResultError

OUTPUTS = {
    "robustness": ["--out-md", "r.md", "--out-tex", "r.tex", "--out-json", "r.json"],
    "frame": ["--out", "cells.csv"],
    "seed-dependence": ["--out", "sd.csv"],
    "beyond": ["--env", "walled-maze-30", "--out-md", "b.md", "--out-tex", "b.tex", "--png", "b.png"],
}


@pytest.mark.parametrize("command", OUTPUTS)
@pytest.mark.parametrize("state", ["missing", "empty"])
def test_a_missing_or_empty_results_folder_is_one_line_and_writes_nothing(tmp_path, command, state):
    if state == "empty":
        (tmp_path / "res" / "walled-maze-10").mkdir(parents=True)
    out = run_gdir(command, "--results", "res", *OUTPUTS[command], cwd=tmp_path)
    assert out.returncode == 1, out.stdout + out.stderr
    what = "is missing" if state == "missing" else "holds no result (*.json)"
    assert out.stderr.splitlines() == [f"gdir: error: results folder res {what}"]
    assert sorted(p.name for p in tmp_path.iterdir()) == (["res"] if state == "empty" else [])


def test_load_runs_of_a_missing_folder_is_an_error(tmp_path):
    with pytest.raises(frame.MissingResults, match="^results folder .*/nothing is missing$"):
        frame.load_runs(tmp_path / "nothing", ["nim-11/random/no-replay/trial-0"])


def test_two_results_with_one_key_are_an_error_naming_both(tmp_path, monkeypatch):
    root = tmp_path / "results"
    runs = [{"solved": True, "steps": 5, "memory": 3}]
    _write(root, _doc("unwalled-maze-100/explore-count/replay/trial-0", runs))
    _write(root, _doc("unwalled-maze-100-l7/explore-count/replay/trial-0", runs))
    # An instance grammar under which -l7 names instance 1 again (as a plugin's might).
    monkeypatch.setattr(frame, "split_instance", lambda env: (env.removesuffix("-l7"), 1))
    with pytest.raises(ResultError) as info:
        frame.load_frame(root)
    assert str(info.value) == (
        f"{root}/unwalled-maze-100/explore-count/replay/trial-0.json: the same row as "
        f"{root}/unwalled-maze-100-l7/explore-count/replay/trial-0.json (env_base=unwalled-maze-100, "
        "instance=1, agent=explore-count, replay=True, trial=0); a frame holds one row per cell"
    )


def test_the_key_tells_trials_instances_and_roots_apart(tmp_path):
    root, other = tmp_path / "results", tmp_path / "results-clean-r100"
    runs = [{"solved": True, "steps": 5, "memory": 3}]
    for cid in (
        "unwalled-maze-100/explore-count/replay/trial-0",
        "unwalled-maze-100/explore-count/replay/trial-1",
        "unwalled-maze-100-l2/explore-count/replay/trial-0",
        "unwalled-maze-100/explore-count/no-replay/trial-0",
    ):
        _write(root, _doc(cid, runs))
    _write(other, _doc("unwalled-maze-100/explore-count/replay/trial-0", runs, fidelity="clean"))
    df = frame.load_frames([root, other])
    assert len(df) == 5 and not df.duplicated(list(frame.KEY)).any()


@pytest.fixture
def writes(monkeypatch):
    """Paths written through gdir.results.write_text_atomic (which still writes them)."""
    seen = []
    real = gdir.results.write_text_atomic

    def record(path, text):
        seen.append(Path(path).name)
        real(path, text)

    monkeypatch.setattr(gdir.results, "write_text_atomic", record)
    return seen


def test_the_outputs_go_through_the_one_writer(tmp_path, writes, monkeypatch):
    rb = gdir.robustness
    root = tmp_path / "results"
    _write(root, _doc("walled-maze-10/go-explore/replay/trial-0", [{"solved": True, "steps": 5, "memory": 3}]))
    frame.write_cells_csv(root, tmp_path / "cells.csv")
    assert writes == ["cells.csv"]

    synthetic = pd.DataFrame(
        [
            dict(
                env_base="walled-maze-10",
                agent="go-explore",
                replay=True,
                instance=1,
                trial=k,
                runs=100,
                random_draws=800,
                seed_invariant=False,
                solve_count=10,
                first_solve_run_budget=5 + k,
                solve_rate=0.1,
                steps_min=40.0,
            )
            for k in range(3)
        ]
    )
    monkeypatch.setattr(frame, "load_frame", lambda root: synthetic)
    published = Path(__file__).resolve().parents[1] / "paper_tables" / "published"
    args = argparse.Namespace(
        results=str(root),
        published=str(published),
        seeds=2,
        instances=2,
        out_md=str(tmp_path / "r.md"),
        out_tex=str(tmp_path / "r.tex"),
        out_json=str(tmp_path / "r.json"),
    )
    assert rb.main(args) == 0
    assert writes[1:] == ["r.md", "r.tex", "r.json"]
    assert json.loads((tmp_path / "r.json").read_text())["seeds"] == 2


def test_the_one_writer_flushes_to_disk_before_the_rename(tmp_path, monkeypatch):
    events = []
    real_fsync, real_replace = os.fsync, os.replace
    monkeypatch.setattr(os, "fsync", lambda fd: (events.append("fsync"), real_fsync(fd))[1])
    monkeypatch.setattr(os, "replace", lambda a, b: (events.append("replace"), real_replace(a, b))[1])
    assert gdir.tables.write_text_atomic is gdir.results.write_text_atomic
    gdir.tables.write_text_atomic(tmp_path / "t.md", "x\n")
    gdir.results.write_json_atomic(tmp_path / "r.json", {"a": 1})
    assert events == ["fsync", "replace", "fsync", "replace"]
    assert (tmp_path / "r.json").read_text() == '{\n "a": 1\n}\n'
