"""Figures (gdir.figures): checked on the Figure objects against the data they were given."""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from gdir import experiments as ex  # noqa: E402
from gdir import frame as fr  # noqa: E402
from gdir.envs import build_env  # noqa: E402
from gdir.figures import paths, plots, render  # noqa: E402
from gdir.figures.grid import SIZE_AGENTS, SIZES, size_cells  # noqa: E402
from gdir.figures.report import TABLE_CATEGORIES, markdown_table_html  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
PATHS = ROOT / render.PATHS_DIR


def _detail(cell_id: str) -> list[dict]:
    return json.loads((RESULTS / f"{cell_id}.json").read_text())["runs_detail"]


@pytest.fixture(scope="module")
def frame(committed_frame):
    return committed_frame  # fr.load_frame(RESULTS), shared with the other tests of the run


@pytest.fixture(scope="module")
def published():
    from gdir.check import load_published

    return load_published(ROOT / "paper_tables" / "published")


def _by_gid(ax, gid: str):
    return [a for a in ax.get_children() if a.get_gid() == gid]


# --- trajectories -------------------------------------------------------------------------------


@pytest.mark.parametrize("agent", paths.PATH_AGENTS)
@pytest.mark.parametrize("env", ["walled-maze-10", "unwalled-maze-20"])
def test_recorded_runs_are_the_cached_cells_runs_detail(env, agent):
    cell = ex.Cell(env, agent, True)
    records, trajectories = paths.record_runs(cell)
    cached = _detail(cell.id)
    assert records == cached  # solved, steps, memory and draws of every run
    assert [len(t) for t in trajectories] == [r["steps"] for r in cached]


@pytest.mark.parametrize("env", paths.PAPER_MAZES)
def test_path_cache_agrees_with_the_cached_cells(env):
    doc = json.loads((PATHS / f"{env}.json").read_text())
    maze = build_env(env)
    for agent in paths.PATH_AGENTS:
        entry = doc["agents"][agent]
        cell = ex.Cell(env, agent, True)
        assert entry["code_hash"] == ex.code_hash(cell), "path cache is stale: snakemake figures recomputes it"
        detail = _detail(cell.id)
        assert entry["runs"] == [[r["solved"], r["steps"]] for r in detail]
        solved = [r["steps"] for r in detail if r["solved"]]
        assert entry["steps"] == min(solved) == len(entry["nodes"]) - 1
        assert detail[entry["best_run"] - 1]["steps"] == entry["steps"]
        _assert_valid_path(maze, entry["nodes"])
    bfs = doc["bfs"]
    _assert_valid_path(maze, bfs["nodes"])
    assert bfs["steps"] == len(bfs["nodes"]) - 1 <= min(doc["agents"][a]["steps"] for a in paths.PATH_AGENTS)
    assert bfs["steps"] >= 2 * (maze.n - 1)  # never shorter than the Manhattan distance


def _assert_valid_path(maze, nodes):
    assert nodes[0] == maze.start and nodes[-1] == maze.door
    for a, b in zip(nodes, nodes[1:], strict=False):
        (r1, c1), (r2, c2) = maze.position(a), maze.position(b)
        assert abs(r1 - r2) + abs(c1 - c2) == 1
        assert (r2, c2) not in maze.bricks


def test_shortest_path_of_a_hand_checked_maze():
    # Walled Maze 10x10 (tests/conftest.py picture): down the left chamber to the opening (5,2),
    # through (7,4) and (5,6), right to column 9 at row 0... the BFS length is 32.
    assert len(paths.shortest_path(build_env("walled-maze-10"))) - 1 == 32
    assert len(paths.shortest_path(build_env("unwalled-maze-10"))) - 1 == 18


def test_the_recorder_refuses_tabular_cells():
    with pytest.raises(ValueError, match="Go-Explore variants only"):
        paths.record_runs(ex.Cell("walled-maze-10", "q-test", False))


# --- 1. maze figure ---------------------------------------------------------------------------


@pytest.mark.parametrize("env", ["walled-maze-10", "unwalled-maze-100"])
def test_maze_figure_has_one_segment_per_step(env):
    doc = json.loads((PATHS / f"{env}.json").read_text())
    maze = build_env(env)
    fig = plots.maze_paths(maze, doc)
    axes = fig.axes
    assert len(axes) == 1 + len(doc["agents"])
    expected = {"bfs": doc["bfs"]["steps"]} | {a: e["steps"] for a, e in doc["agents"].items()}
    for ax, key in zip(axes, expected, strict=True):
        (line,) = _by_gid(ax, f"path:{key}")
        assert len(line.get_xydata()) - 1 == expected[key]  # segments = path length
        x0, y0 = line.get_xydata()[0]
        assert (int(y0), int(x0)) == maze.position(maze.start)
        assert ax.get_xlabel() == "column" and ax.get_ylabel() == "row"
        (image,) = ax.get_images()
        assert image.get_array().shape == (maze.n, maze.n)
        assert int(image.get_array().sum()) == len(maze.bricks)
        assert f"{expected[key]} steps" in ax.get_title()
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    for key, steps in expected.items():
        assert any(t.endswith(f"{steps} steps") or f"{steps} steps (run" in t for t in legend), (key, legend)
    assert "Tables" in fig.get_suptitle()


def test_maze_figure_of_an_agent_that_never_solves():
    maze = build_env("walled-maze-10")
    doc = {
        "bfs": {"steps": 2, "nodes": [0, 1, 2]},
        "agents": {"explore-count": {"steps": None, "nodes": [], "runs": [[False, 100]] * 3, "best_run": None}},
    }
    fig = plots.maze_paths(maze, doc)
    (line,) = _by_gid(fig.axes[1], "path:explore-count")
    assert len(line.get_xydata()) == 0
    assert "never solved in 3 runs" in fig.axes[1].get_title()


# --- 2, 3. run by run -----------------------------------------------------------------------


def test_steps_curve_has_a_point_per_run():
    cells = render.run_cells("discrete")
    runs = fr.load_runs(RESULTS, cells)
    envs = render.run_envs("discrete")
    fig = plots.steps_per_run(runs, envs, "t")
    assert len(fig.axes) >= len(envs)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == len(envs)
    for ax, env in zip(visible, envs, strict=True):
        assert ax.get_title() == plots.env_label(env)
        assert ax.get_xlabel() == "run" and ax.get_ylabel().startswith("steps to solve")
        lines = [ln for ln in ax.get_lines() if ln.get_gid()]
        env_cells = [c for c in cells if c.split("/")[0] == env]
        assert sorted(ln.get_gid() for ln in lines) == sorted(env_cells)
        for ln in lines:
            detail = _detail(ln.get_gid())
            y = np.asarray(ln.get_ydata(), float)
            assert len(y) == len(detail) == 100
            assert np.isnan(y).sum() == sum(not r["solved"] for r in detail)
            solved = [r["steps"] for r in detail if r["solved"]]
            if solved:
                assert np.nanmin(y) == min(solved) and np.nanmax(y) == max(solved)


def test_cumulative_solves_end_at_the_solve_count(frame):
    runs = fr.load_runs(RESULTS, render.run_cells("continuous"))
    fig = plots.cumulative_solves(runs, render.run_envs("continuous"), "t")
    counts = frame.set_index("cell_id")["solve_count"]
    n = 0
    for ax in fig.axes:
        for ln in ax.get_lines():
            if ln.get_gid():
                y = ln.get_ydata()
                assert len(y) == 100 and y[-1] == counts[ln.get_gid()]
                first = frame.set_index("cell_id").loc[ln.get_gid(), "first_solve_run"]
                if y[-1]:
                    assert int(np.argmax(np.asarray(y) > 0)) + 1 == first
                n += 1
    assert n == len(render.run_cells("continuous"))


# --- 4. random-range ablation -----------------------------------------------------------------


def test_ablation_has_ten_points_per_range_and_two_references(frame):
    fig = plots.random_range_ablation(frame)
    rate, first, memory, steps = fig.axes
    assert rate.get_ylabel() == "solve rate (%)" and first.get_ylabel() == "first solve run"
    assert memory.get_ylabel().startswith("first-solve memory") and steps.get_ylabel() == "min steps to solve"
    assert [t.get_text() for t in rate.get_xticklabels()] == ["[-1,0]", "[-5,0]", "[-10,0]", "[-20,0]", "[-50,0]"]
    f = frame[frame["env"] == "walled-maze-100"].set_index("agent")
    for r in ex.RANDOM_RANGES:
        (pts,) = _by_gid(rate, f"trials:{r}")
        assert len(pts.get_offsets()) == ex.RANDOM_TRIALS
        trials = frame[frame["agent"] == f"explore-count-random-{r}"].sort_values("trial")
        assert sorted(pts.get_offsets()[:, 1]) == sorted(trials["solve_rate"] * 100)
        solved, unsolved = _by_gid(first, f"trials:{r}:solved") + _by_gid(first, f"trials:{r}:unsolved")
        assert len(solved.get_offsets()) + len(unsolved.get_offsets()) == ex.RANDOM_TRIALS
        assert len(unsolved.get_offsets()) == trials["first_solve_run"].isna().sum()
    for ax in (rate, first, memory, steps):
        refs = {ln.get_gid(): ln.get_ydata()[0] for ln in ax.get_lines() if (ln.get_gid() or "").startswith("ref:")}
        assert len(refs) == 2
    gdir_ref = [ln for ln in steps.get_lines() if "Manhattan" in (ln.get_gid() or "")][0]
    assert gdir_ref.get_ydata()[0] == f.loc["explore-count-gdir"].query("replay")["steps_min"].iloc[0] == 1424


# --- 5. replay paired ---------------------------------------------------------------------------


def test_replay_figure_pairs_each_go_explore_agent(frame):
    fig = plots.replay_paired(frame)
    f = frame[(frame["env"] == "walled-maze-100") & (frame["trial"] == 0)]
    for ax, (col, _, scale) in zip(fig.axes, plots._REPLAY_PANELS, strict=True):
        lines = [ln for ln in ax.get_lines() if ln.get_gid()]
        assert [ln.get_gid() for ln in lines] == list(ex.GO_EXPLORE_AGENTS)
        for ln in lines:
            pair = f[f["agent"] == ln.get_gid()].set_index("replay")[col]
            want = [pair[True] * scale, pair[False] * scale]
            assert len(ln.get_xydata()) == 2
            assert np.allclose(ln.get_ydata(), want, equal_nan=True)
        assert [t.get_text() for t in ax.get_xticklabels()] == ["replay", "no replay"]
    assert "Table 5" in fig.get_suptitle()


# --- 6. PPO -----------------------------------------------------------------------------------


def test_ppo_figure_sets_and_the_gates_p(frame, published):
    fig = plots.ppo_sets(frame, published)
    rows = plots.ppo_rows(frame, published)
    assert len(rows) == sum(len(v) for v in ex.PPO_TABLES.values()) == 10
    gate = json.loads((ROOT / "paper_tables" / "diff.json").read_text())["records"]
    p_gate = {(r["table"], r["row"]): r["test"]["p"] for r in gate if r.get("test") and r["table"] in ex.PPO_TABLES}
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == len(rows)
    for ax, row in zip(visible, rows, strict=True):
        (ours,) = _by_gid(ax, "ours")
        (paper,) = _by_gid(ax, "paper")
        assert len(ours.get_offsets()) == len(paper.get_offsets()) == ex.PPO_SETS
        assert sorted(paper.get_offsets()[:, 1]) == sorted(row["paper"])
        assert math.isclose(row["test"]["p"], p_gate[(row["table"], row["label"])])
        assert f"p = {p_gate[(row['table'], row['label'])]:.2f}" in ax.get_title()
        assert ax.get_ylabel() == "first solve run"
    assert any("paper" in t.get_text() and "reference" in t.get_text() for t in fig.legends[0].get_texts())


# --- 7. robustness (synthetic frame) ------------------------------------------------------------


def _doc(cell_id: str, first: int | None, runs: int = 100) -> dict:
    env, agent, replay, trial = cell_id.split("/")
    detail = [
        {"solved": first is not None and i + 1 >= first, "steps": 5, "memory": 3, "draws": 1} for i in range(runs)
    ]
    solved = sum(r["solved"] for r in detail)
    return {
        "schema": 1,
        "cell": {
            "id": cell_id,
            "env": env,
            "agent": agent,
            "replay": replay == "replay",
            "trial": int(trial[6:]),
            "runs": runs,
        },
        "fidelity": "paper",
        "summary": {
            "solve_count": solved,
            "runs": runs,
            "first_solve_run": first,
            "first_solve_memory": 3 if first else None,
            "steps_avg": 5.0 if first else None,
            "steps_min": 5 if first else None,
            "steps_max": 5 if first else None,
        },
        "runs_detail": detail,
        "provenance": {},
    }


def _synthetic_frame(docs):
    return fr._typed([fr.cell_row(d, "results") for d in docs])


def test_robustness_figure_on_a_synthetic_frame(published):
    docs = [_doc("unwalled-maze-100/explore-count/replay/trial-0", 1)]
    docs += [_doc(f"unwalled-maze-100/explore-count/replay/trial-{k}", k) for k in range(1, 6)]  # 5 seeds
    docs += [
        _doc(f"unwalled-maze-100-l{s}/explore-count/replay/trial-0", None) for s in (2, 3, 4)
    ]  # 3 instances, unsolved
    docs += [_doc("cartpole-50/q-test/no-replay/trial-0", 40), _doc("cartpole-50/q-test/no-replay/trial-1", 60)]
    docs += [_doc("cartpole-50/explore-count/replay/trial-0", 3)]  # seed-invariant: its trial 0 only
    docs += [_doc("hanoi-3/go-explore/replay/trial-0", 2)]  # nothing varied: no panel
    docs += [_doc("walled-maze-100/explore-count-random-5/replay/trial-3", 2)]  # the ablation: not robustness
    frame = _synthetic_frame(docs)
    fig = plots.robustness(frame, published)
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in panels] == ["Unwalled Maze 100x100", "Cart Pole 50"]
    maze, cart = panels
    (seeds,) = _by_gid(maze, "seed:explore-count")
    (inst,) = _by_gid(maze, "instance:explore-count")
    assert sorted(seeds.get_offsets()[:, 1]) == [1, 1, 2, 3, 4, 5]  # trial 0 and trials 1-5
    assert sorted(inst.get_offsets()[:, 1]) == [1, 100, 100, 100]  # the paper's instance and 3 unsolved
    (star,) = _by_gid(maze, "paper:explore-count")
    assert star.get_offsets()[0, 1] == float(published[(10, "Explore-Count", "First Solve Run")])
    (cseeds,) = _by_gid(cart, "seed:q-test")
    assert sorted(cseeds.get_offsets()[:, 1]) == [40, 60]
    assert [t.get_text() for t in cart.get_xticklabels()] == ["Q-Learning (Test)", "Explore-Count"]
    (single,) = _by_gid(cart, "seed:explore-count")
    assert single.get_offsets()[:, 1].tolist() == [3]
    assert maze.get_ylabel() == "first solve run"


def test_robustness_figure_without_robustness_cells(published):
    fig = plots.robustness(_synthetic_frame([_doc("hanoi-3/go-explore/replay/trial-0", 2)]), published)
    assert "no robustness cells" in fig.axes[0].texts[0].get_text()


# --- 8. beyond the paper's sizes ---------------------------------------------------------------


def test_beyond_sizes_one_point_per_size(frame):
    missing = [c.id for c in size_cells() if not (RESULTS / f"{c.id}.json").exists()]
    assert not missing, f"run `snakemake size_cells`: {missing[:3]}"
    shortest = {f"walled-maze-{n}": 10 * n for n in SIZES}
    fig = plots.beyond_sizes(frame, shortest)
    assert len(fig.axes) == 6
    f = frame.set_index("cell_id")
    for ax, kind in zip(fig.axes, ["unwalled"] * 3 + ["walled"] * 3, strict=True):
        assert ax.get_title() == f"{kind.capitalize()} Maze" and ax.get_xlabel().startswith("maze size N")
        for agent in SIZE_AGENTS:
            (ln,) = _by_gid(ax, f"{kind}-maze:{agent}")
            assert list(ln.get_xdata()) == list(SIZES)
        if ax.get_ylabel() == "min steps to solve":
            (ln,) = _by_gid(ax, f"{kind}-maze:explore-count-gdir")
            want = [f.loc[f"{kind}-maze-{n}/explore-count-gdir/replay/trial-0", "steps_min"] for n in SIZES]
            assert list(ln.get_ydata()) == want
            assert len(_by_gid(ax, "bfs")) == (kind == "walled")


# --- tables for the report, names -------------------------------------------------------------


def test_table_html_keeps_cells_bold_and_alignment():
    md = "**Table 9:** A title\n\n| Agent | Runs |\n|---|---:|\n| Go-Explore <x> | **12** |\n"
    page = markdown_table_html(md, "Table 09")
    assert "<p><b>Table 9:</b> A title</p>" in page
    assert "<th>Agent</th><th>Runs</th>" in page
    assert "<td>Go-Explore &lt;x&gt;</td><td class=r><b>12</b></td>" in page
    assert page.count("<tr>") == 2


def test_every_table_has_a_report_category():
    assert sorted(TABLE_CATEGORIES) == list(range(1, 40))
    assert set(TABLE_CATEGORIES.values()) == {"discrete", "continuous", "ablations"}


def test_env_and_agent_labels_use_the_papers_words():
    assert plots.env_label("walled-maze-100") == "Walled Maze 100x100"
    assert plots.env_label("cartpole-50r") == "Cart Pole 50R"
    assert plots.env_label("unwalled-maze-20-l3") == "Unwalled Maze 20x20 (instance 3)"
    assert plots.env_label("mountaincar-repeat") == "Mountain Car (repeated actions)"
    assert plots.agent_label("explore-count-random-20") == "Explore-Count random [-20,0]"
    assert plots.agent_label("go-explore-count-gdir") == "Go-Explore-Count GDIR"
