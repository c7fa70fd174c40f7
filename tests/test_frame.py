"""The results frame (gdir.frame) on a tiny hand-written results folder."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from gdir import frame
from gdir.results import ResultError


def _doc(cell_id: str, runs_detail: list[dict], fidelity: str = "paper", **summary_extra) -> dict:
    env, agent, replay, trial = cell_id.split("/")
    solved = [r for r in runs_detail if r["solved"]]
    first = next((i for i, r in enumerate(runs_detail) if r["solved"]), None)
    steps = [r["steps"] for r in solved]
    return {
        "schema": 1,
        "cell": {
            "id": cell_id,
            "env": env,
            "agent": agent,
            "replay": replay == "replay",
            "trial": int(trial.removeprefix("trial-")),
            "runs": summary_extra.get("runs_budget", len(runs_detail)),  # as computed (PPO stops early)
        },
        "fidelity": fidelity,
        "summary": {
            "solve_count": len(solved),
            "runs": len(runs_detail),
            "first_solve_run": None if first is None else first + 1,
            "first_solve_memory": None if first is None else runs_detail[first]["memory"],
            "steps_avg": sum(steps) / len(steps) if steps else None,
            "steps_min": min(steps) if steps else None,
            "steps_max": max(steps) if steps else None,
            **summary_extra,
        },
        "runs_detail": runs_detail,
        "provenance": {"cpu_seconds": 1.25, "wall_seconds": 1.5, "code_hash": "abcdef0123456789"},
    }


def _write(root, doc):
    path = root / f"{doc['cell']['id']}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))


@pytest.fixture
def results(tmp_path):
    root = tmp_path / "results"
    # Solves in runs 2 and 3 (steps 30, 20), draws recorded, some non-zero: seed-dependent.
    _write(
        root,
        _doc(
            "walled-maze-10/explore-count-gdir/replay/trial-0",
            [
                {"solved": False, "steps": 100, "memory": 40, "draws": 3},
                {"solved": True, "steps": 30, "memory": 45, "draws": 0},
                {"solved": True, "steps": 20, "memory": 45, "draws": 1},
            ],
        ),
    )
    # Never solves, draws all zero: seed-invariant.
    _write(
        root,
        _doc(
            "hanoi-3/go-explore/no-replay/trial-2",
            [
                {"solved": False, "steps": 7, "memory": 5, "draws": 0},
                {"solved": False, "steps": 7, "memory": 6, "draws": 0},
            ],
        ),
    )
    # The random-range ablation: no draws field recorded (older result).
    _write(
        root,
        _doc(
            "walled-maze-100/explore-count-random-5/replay/trial-3",
            [{"solved": True, "steps": 1500, "memory": 5000}],
        ),
    )
    # PPO: stops at its first solve (run 4 of a 100-run budget), no memory, no draws.
    _write(
        root,
        _doc(
            "cartpole-50r/ppo-discrete/no-replay/trial-1",
            [{"solved": False, "steps": 9, "memory": None}] * 3 + [{"solved": True, "steps": 53, "memory": None}],
            runs_budget=100,
        ),
    )
    _write(root, _doc("mountaincar-repeat/random/no-replay/trial-0", [{"solved": False, "steps": 200, "memory": None}]))
    _write(root, _doc("unwalled-maze-20/go-explore-count/replay/trial-0", [{"solved": True, "steps": 38, "memory": 9}]))
    return root


def test_one_row_per_result_with_the_contract_columns(results):
    df = frame.load_frame(results)
    assert list(df.columns) == list(frame.COLUMNS)
    assert len(df) == 6
    assert df["cell_id"].tolist() == sorted(df["cell_id"])
    for col, dtype in frame.COLUMNS.items():
        assert str(df[col].dtype) == dtype, col


def test_values_of_a_solved_cell(results):
    df = frame.load_frame(results).set_index("cell_id")
    r = df.loc["walled-maze-10/explore-count-gdir/replay/trial-0"]
    assert r["root"] == str(results)
    assert r["fidelity"] == "paper"
    assert (r["env"], r["env_base"], r["env_family"], r["size"], r["instance"]) == (
        "walled-maze-10",
        "walled-maze-10",
        "walled-maze",
        10,
        1,
    )
    assert not r["repeated"]
    assert (r["agent"], r["agent_base"], r["gdir"]) == ("explore-count-gdir", "explore-count", True)
    assert r["random_range"] is pd.NA
    assert r["replay"] and r["trial"] == 0
    assert (r["runs"], r["solve_count"], r["first_solve_run"], r["first_solve_run_budget"]) == (3, 2, 2, 2)
    assert r["solve_rate"] == 2 / 3
    assert r["first_solve_memory"] == 45
    assert (r["steps_avg"], r["steps_min"], r["steps_max"]) == (25.0, 20.0, 30.0)
    assert r["random_draws"] == 4
    assert bool(r["seed_invariant"]) is False
    assert (r["cpu_seconds"], r["wall_seconds"], r["code_hash"]) == (1.25, 1.5, "abcdef0123456789")


def test_unsolved_cell_missing_values_and_seed_invariance(results):
    df = frame.load_frame(results).set_index("cell_id")
    r = df.loc["hanoi-3/go-explore/no-replay/trial-2"]
    assert r["first_solve_run"] is pd.NA and r["first_solve_memory"] is pd.NA
    assert r["first_solve_run_budget"] == 2  # the runs of the cell, the paper's rule for PPO averages
    assert math.isnan(r["steps_avg"]) and math.isnan(r["steps_min"])
    assert r["random_draws"] == 0
    assert bool(r["seed_invariant"]) is True
    assert (r["env_family"], r["size"], r["trial"], r["replay"]) == ("hanoi", 3, 2, False)
    flags = df["seed_invariant"]
    assert flags.isna().sum() == 4  # no draws recorded: random-range (old file), PPO, two others
    assert flags.dropna().to_dict() == {
        "hanoi-3/go-explore/no-replay/trial-2": True,
        "walled-maze-10/explore-count-gdir/replay/trial-0": False,
    }


def test_random_range_ppo_and_classic_fields(results):
    df = frame.load_frame(results).set_index("cell_id")
    r = df.loc["walled-maze-100/explore-count-random-5/replay/trial-3"]
    assert (r["agent_base"], r["gdir"], r["random_range"]) == ("explore-count", False, 5)
    assert r["random_draws"] is pd.NA and r["seed_invariant"] is pd.NA
    p = df.loc["cartpole-50r/ppo-discrete/no-replay/trial-1"]
    assert (p["env_family"], p["size"], p["repeated"], p["env_base"]) == ("cartpole", 50, True, "cartpole-50r")
    assert (p["runs"], p["first_solve_run"], p["first_solve_memory"]) == (4, 4, pd.NA)
    assert (p["agent_base"], p["gdir"]) == ("ppo-discrete", False)
    m = df.loc["mountaincar-repeat/random/no-replay/trial-0"]
    assert (m["env_family"], m["size"], m["repeated"]) == ("mountaincar", pd.NA, True)
    assert m["first_solve_run_budget"] == 1


def test_orders_follow_the_paper_not_the_alphabet(results):
    df = frame.load_frame(results)
    envs = list(df["env_base"].cat.categories)
    assert df["env_base"].cat.ordered and df["agent"].cat.ordered
    assert envs.index("unwalled-maze-20") < envs.index("unwalled-maze-100") < envs.index("walled-maze-10")
    assert (
        envs.index("walled-maze-100") < envs.index("hanoi-3") < envs.index("cartpole-50") < envs.index("cartpole-50r")
    )
    assert envs[-2:] == ["mountaincar", "mountaincar-repeat"]
    agents = list(df["agent"].cat.categories)
    assert agents[:5] == ["random", "td-train", "td-test", "q-train", "q-test"]
    assert (
        agents.index("go-explore-count-gdir") < agents.index("explore-count") < agents.index("explore-count-random-5")
    )
    assert agents.index("explore-count-random-50") < agents.index("ppo-discrete")
    ordered = df.sort_values(["env_base", "agent"])["cell_id"].tolist()
    assert ordered[0] == "unwalled-maze-20/go-explore-count/replay/trial-0"
    assert ordered[-1] == "mountaincar-repeat/random/no-replay/trial-0"


def test_env_order_merges_new_sizes_by_family_and_size():
    order = frame.env_order(["walled-maze-30", "unwalled-maze-90"])
    assert order.index("unwalled-maze-20") < order.index("unwalled-maze-90") < order.index("unwalled-maze-100")
    assert order.index("walled-maze-20") < order.index("walled-maze-30") < order.index("walled-maze-100")
    # the paper's environments keep the order of Tables 8-38
    from gdir import experiments as ex

    paper = list(dict.fromkeys(env for env, _ in ex.AGENT_TABLES.values()))
    assert [e for e in order if e in paper] == paper


def test_instances_come_from_split_instance(results, monkeypatch):
    _write(
        results,
        _doc("unwalled-maze-100-l7/explore-count/replay/trial-0", [{"solved": True, "steps": 300, "memory": 10}]),
    )

    def fake_split(env_id):
        if env_id.endswith("-l7"):
            return env_id.removesuffix("-l7"), 7
        return env_id, 1

    monkeypatch.setattr(frame, "split_instance", fake_split)
    df = frame.load_frame(results).set_index("cell_id")
    r = df.loc["unwalled-maze-100-l7/explore-count/replay/trial-0"]
    assert (r["env"], r["env_base"], r["size"], r["instance"]) == ("unwalled-maze-100-l7", "unwalled-maze-100", 100, 7)
    assert df.loc["unwalled-maze-20/go-explore-count/replay/trial-0", "instance"] == 1


def test_a_file_under_the_wrong_path_is_refused(results):
    doc = _doc("hanoi-7/go-explore/no-replay/trial-0", [{"solved": True, "steps": 127, "memory": 3}])
    path = results / "hanoi-7/go-explore/no-replay/trial-1.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultError, match="expected 'hanoi-7/go-explore/no-replay/trial-1'"):
        frame.load_frame(results)


def test_load_frames_concatenates_roots(results, tmp_path):
    clean = tmp_path / "results-clean-r100"
    _write(
        clean,
        _doc("hanoi-3/go-explore/no-replay/trial-2", [{"solved": True, "steps": 7, "memory": 8}], fidelity="clean"),
    )
    df = frame.load_frames([results, clean])
    assert len(df) == 7
    both = df[df["cell_id"] == "hanoi-3/go-explore/no-replay/trial-2"].set_index("root")
    assert both.loc[str(clean), "fidelity"] == "clean" and both.loc[str(results), "fidelity"] == "paper"
    assert both.loc[str(clean), "first_solve_run"] == 1
    assert df["env_base"].cat.ordered


def test_load_runs_one_row_per_run(results):
    runs = frame.load_runs(
        results, ["walled-maze-10/explore-count-gdir/replay/trial-0", "nim-11/random/no-replay/trial-0"]
    )
    assert runs["run"].tolist() == [1, 2, 3]
    assert runs["steps"].tolist() == [100, 30, 20]
    assert runs["cumulative_solves"].tolist() == [0, 1, 2]
    assert runs["memory"].tolist() == [40, 45, 45]
    ppo = frame.load_runs(results, ["cartpole-50r/ppo-discrete/no-replay/trial-1"])
    assert ppo["memory"].isna().all() and len(ppo) == 4


def test_cells_csv_is_sorted_repr_exact_and_reads_back(results, tmp_path):
    out = tmp_path / "cells.csv"
    frame.write_cells_csv(results, out)
    text = out.read_text()
    lines = text.splitlines()
    assert lines[0] == ",".join(frame.COLUMNS)
    assert [line.split(",")[0] for line in lines[1:]] == sorted(line.split(",")[0] for line in lines[1:])
    back = pd.read_csv(out).set_index("cell_id")
    assert back.loc["walled-maze-10/explore-count-gdir/replay/trial-0", "solve_rate"] == 2 / 3
    assert "0.6666666666666666" in text
    frame.write_cells_csv(results, tmp_path / "again.csv")
    assert (tmp_path / "again.csv").read_text() == text


def test_cli_frame_writes_the_csv(results, tmp_path, capsys):
    from gdir.cli import main

    out = tmp_path / "cells.csv"
    assert main(["frame", "--results", str(results), "--out", str(out)]) == 0
    assert "6 cells" in capsys.readouterr().out
    assert len(out.read_text().splitlines()) == 7


# --- pinned by the mutation run (tests/MUTATION.md, gdir/frame.py) ------------------------------


def test_module_names_come_from_the_registry():
    from gdir import experiments as ex
    from gdir import registry

    assert frame.ENV_FAMILIES == tuple(f.name for f in registry.env_families())
    assert frame.ENV_FAMILIES[:2] == ("unwalled-maze", "walled-maze")
    assert frame.PAPER_AGENTS == tuple(a for _, a in ex.AGENT_ROWS)
    assert frame.PAPER_AGENTS[:2] == ("random", "td-train")
    with pytest.raises(AttributeError, match=r"^module 'gdir\.frame' has no attribute 'NO_SUCH'$"):
        frame.NO_SUCH  # noqa: B018


def test_random_range_agents_sort_by_their_number_not_as_text():
    order = frame.agent_order(["explore-count-random-7", "explore-count-random-100"])
    ranges = [int(a.rsplit("-", 1)[1]) for a in order if a.startswith("explore-count-random-")]
    assert ranges == [1, 5, 7, 10, 20, 50, 100]


def test_load_runs_columns_values_and_the_default_root(results, monkeypatch):
    columns = ["cell_id", "env", "agent", "replay", "trial", "run", "solved", "steps", "memory", "cumulative_solves"]
    empty = frame.load_runs(results, [])
    assert list(empty.columns) == columns and len(empty) == 0
    cid = "hanoi-3/go-explore/no-replay/trial-2"
    runs = frame.load_runs(results, [cid])
    assert list(runs.columns) == columns
    assert runs.to_dict("records")[1] == {
        "cell_id": cid, "env": "hanoi-3", "agent": "go-explore", "replay": False, "trial": 2, "run": 2,
        "solved": False, "steps": 7, "memory": 6, "cumulative_solves": 0,
    }  # fmt: skip
    monkeypatch.chdir(results.parent)  # the default root is ./results
    assert frame.load_runs(cells=[cid]).equals(runs)
    default = frame.load_frame()
    assert set(default["root"]) == {"results"}
    assert default.drop(columns="root").equals(frame.load_frame(results).drop(columns="root"))


def test_agent_base_keeps_the_registry_order(results):
    cats = list(frame.load_frame(results)["agent_base"].cat.categories)
    assert cats[:5] == ["random", "td-train", "td-test", "q-train", "q-test"]
    assert "explore-count-random-5" not in cats and cats.index("explore-count") < cats.index("ppo-discrete")


def test_dtypes_hold_when_no_cell_solves(tmp_path):
    root = tmp_path / "results"
    _write(root, _doc("hanoi-3/go-explore/no-replay/trial-2", [{"solved": False, "steps": 7, "memory": 5, "draws": 0}]))
    _write(root, _doc("mountaincar-repeat/random/no-replay/trial-0", [{"solved": False, "steps": 200, "memory": None}]))
    df = frame.load_frame(root)
    for col, dtype in frame.COLUMNS.items():
        assert str(df[col].dtype) == dtype, col
    assert df["steps_avg"].isna().all()
