"""One function per figure of issue 10; each returns a :class:`matplotlib.figure.Figure`.

Inputs are the results frame (:func:`gdir.frame.load_frame`), its per-run companion
(:func:`gdir.frame.load_runs`), the path documents of :mod:`gdir.figures.paths` and, where a
figure plots the paper's own numbers as a reference (marked as such), the published values
``{(table, row, column): text}`` of :func:`gdir.check.load_published`.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from gdir import envs, registry
from gdir import experiments as ex
from gdir.frame import agent_order

# --- names and colours ------------------------------------------------------------------------

BFS_COLOR = "#2ca02c"


def __getattr__(name: str):
    # Derived from the registry on each access (labels and colours are fields of the agent specs).
    if name == "AGENT_LABELS":
        return {a.name: a.short_label or a.label for a in registry.agents() if a.pattern is None}
    if name == "AGENT_COLORS":
        return {a.name: a.colour for a in registry.agents() if a.pattern is None}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def agent_label(agent: str) -> str:
    """The agent's legend label (:attr:`gdir.registry.AgentSpec.short_label` or its label)."""
    return registry.agent_label(agent, short=True)


def agent_colour(agent: str) -> str:
    """The agent's colour (:attr:`gdir.registry.AgentSpec.colour`); a GDIR agent shares its twin's."""
    return registry.agent(agent).colour


def env_label(env: str) -> str:
    """The paper's name of an env id: ``Walled Maze 100x100``, ``Cart Pole 50R``, ``Nim 11``."""
    return envs.env_label(env)


def agent_linestyle(agent: str) -> str:
    """Solid for GDIR agents and agents without a GDIR twin, dashed for the twins without GDIR."""
    return "--" if agent in {b for _, b in registry.gdir_twins()} else "-"


def _replay_agents() -> list[str]:
    """The agents with hippocampal replay (the Go-Explore variants of Table 5)."""
    return [a.name for a in registry.agents() if a.replay and a.pattern is None]


def _tables(numbers) -> str:
    """``Tables 8-10`` of consecutive table numbers (``Tables 8, 12`` otherwise)."""
    numbers = sorted(numbers)
    if numbers == list(range(numbers[0], numbers[-1] + 1)) and len(numbers) > 1:
        return f"Tables {numbers[0]}-{numbers[-1]}"
    return ("Tables " if len(numbers) > 1 else "Table ") + ", ".join(map(str, numbers))


def _plain_log(ax, axis: str = "y") -> None:
    """Log scale labelled 1, 2, 5, 10, 20, ... (no scientific notation, no minor labels)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    target = ax.yaxis if axis == "y" else ax.xaxis
    (ax.set_yscale if axis == "y" else ax.set_xscale)("log")
    target.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    target.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    target.set_minor_formatter(NullFormatter())


def _grid(n_panels: int, ncols: int, size=(3.6, 2.8)) -> tuple[Figure, list]:
    nrows = math.ceil(n_panels / ncols)
    fig = Figure(figsize=(size[0] * ncols, size[1] * nrows + 0.8), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel().tolist()
    for ax in axes[n_panels:]:
        ax.set_visible(False)
    return fig, axes[:n_panels]


def _legend_below(fig: Figure, handles, ncol: int = 6) -> None:
    fig.legend(handles=handles, loc="outside lower center", ncol=ncol, fontsize="small", frameon=False)


def _agent_handles(agents) -> list[Line2D]:
    return [
        Line2D([], [], color=agent_colour(a), ls=agent_linestyle(a), marker=".", label=agent_label(a)) for a in agents
    ]


# --- 1. mazes and paths -----------------------------------------------------------------------


def path_colour(agent: str) -> str:
    """An agent's colour in the maze paths, where twins are drawn side by side: its accent, if any."""
    spec = registry.agent(agent)
    return spec.accent or spec.colour


def maze_paths(env, paths: dict) -> Figure:
    """A maze of Tables 6-7 drawn from the environment (bricks or walls, start, door), one panel
    per path: the BFS shortest path, then the best solving path (fewest steps over the 100 runs,
    first such run) of each agent in ``paths`` (:func:`gdir.figures.paths.best_paths`).

    Each path is one line of ``steps + 1`` vertices (``steps`` segments) through cell centres
    (x column, y row, row 0 at the top); the BFS path is repeated faintly under every agent's
    path.  Path lengths are in the legend and the panel titles.
    """
    n = env.n
    grid = np.zeros((n, n))
    for r, c in env.bricks:
        grid[r, c] = 1.0
    bfs = paths["bfs"]
    panels = [("bfs", f"BFS shortest path: {bfs['steps']} steps", bfs["nodes"], BFS_COLOR)]
    for agent, entry in paths["agents"].items():
        if entry["nodes"]:
            label = f"{agent_label(agent)}: {entry['steps']} steps (run {entry['best_run']})"
        else:
            label = f"{agent_label(agent)}: never solved in {len(entry['runs'])} runs"
        panels.append((agent, label, entry["nodes"], path_colour(agent)))
    fig = Figure(figsize=(3.6 * len(panels), 5.0), layout="constrained")
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    lw = 2.4 if n <= 20 else 0.9
    sr, sc = env.position(env.start)
    dr, dc = env.position(env.door)
    ms = 10 if n <= 20 else 7
    handles = []
    for ax, (key, label, nodes, color) in zip(axes, panels, strict=True):
        ax.imshow(grid, cmap="Greys", vmin=0, vmax=1.4, interpolation="nearest", origin="upper")
        if key != "bfs":
            xs, ys = _xy(bfs["nodes"], n)
            ax.plot(xs, ys, color=BFS_COLOR, lw=lw + 2, alpha=0.3, gid="bfs-reference")
        if nodes:
            xs, ys = _xy(nodes, n)
            (line,) = ax.plot(xs, ys, color=color, lw=lw, label=label, gid=f"path:{key}")
        else:
            (line,) = ax.plot([], [], color=color, lw=lw, label=label, gid=f"path:{key}")
        handles.append(line)
        ax.plot([sc], [sr], marker="o", ms=ms, color="black", mfc="gold", ls="none", gid="start")
        ax.plot([dc], [dr], marker="s", ms=ms, color="black", mfc="tab:red", ls="none", gid="door")
        ax.set_xlim(-0.5, n - 0.5)
        ax.set_ylim(n - 0.5, -0.5)
        ax.set_xlabel("column")
        ax.set_ylabel("row")
        ax.set_title(label.replace(": ", "\n", 1), fontsize="small")
    handles += [
        Line2D([], [], marker="o", ms=8, color="black", mfc="gold", ls="none", label="start (0, 0)"),
        Line2D([], [], marker="s", ms=8, color="black", mfc="tab:red", ls="none", label=f"door ({n - 1}, {n - 1})"),
    ]
    family = envs.env_family(env.env_id)
    tables = _tables(t for t, (e, replay) in ex.AGENT_TABLES.items() if replay and envs.env_family(e) == family)
    fig.suptitle(
        f"{env_label(env.env_id)}: shortest path and each agent's best solving path of 100 runs ({tables}, with replay)"
    )
    _legend_below(fig, handles, ncol=3)
    return fig


def _xy(nodes, n):
    nodes = np.asarray(nodes)
    return nodes % n, nodes // n


# --- 2, 3. run by run -------------------------------------------------------------------------


def _run_panels(runs: pd.DataFrame, envs, value: str, ylabel: str, title: str, log: bool) -> Figure:
    envs = [e for e in envs if (runs["env"] == e).any()]
    fig, axes = _grid(len(envs), 4 if len(envs) > 6 else max(len(envs), 1))
    seen = set()
    for ax, env in zip(axes, envs, strict=True):
        sub = runs[runs["env"] == env]
        present = set(sub["agent"])
        for agent in [a for a in agent_order(present) if a in present]:
            cell = sub[sub["agent"] == agent]
            y = cell[value].astype(float).to_numpy()
            if value == "steps":
                y = np.where(cell["solved"].to_numpy(), y, np.nan)
            ax.plot(
                cell["run"].to_numpy(),
                y,
                color=agent_colour(agent),
                ls=agent_linestyle(agent),
                marker="." if value == "steps" else None,
                ms=3,
                lw=1.6 if agent.endswith("gdir") else 1.0,
                drawstyle="default" if value == "steps" else "steps-post",
                label=agent_label(agent),
                gid=cell["cell_id"].iloc[0],
            )
            seen.add(agent)
        ax.set_title(env_label(env), fontsize="medium")
        ax.set_xlabel("run")
        ax.set_ylabel(ylabel)
        steps = sub.loc[sub["solved"], value] if value == "steps" else sub[value]
        if log and len(steps) and steps.max() >= 10 * max(steps.min(), 1):  # log only over a decade or more
            _plain_log(ax)
    fig.suptitle(title)
    _legend_below(fig, _agent_handles([a for a in agent_order(seen) if a in seen]))
    return fig


def steps_per_run(runs: pd.DataFrame, envs, title: str) -> Figure:
    """Steps to solve of every run (1..100), one line per agent (its cell), one panel per env.

    ``runs``: :func:`gdir.frame.load_runs` of the cells to draw.  Each line has one point per
    run of its cell; unsolved runs are gaps (NaN), so the line is the curve behind a table's
    Avg, Min and Max.
    """
    return _run_panels(runs, envs, "steps", "steps to solve", title, log=True)


def cumulative_solves(runs: pd.DataFrame, envs, title: str) -> Figure:
    """Solves so far against run number (a step line per agent, one panel per env): the first
    rise is the first solve run, the final height the solve count."""
    return _run_panels(runs, envs, "cumulative_solves", "solves so far", title, log=False)


# --- 4. the random-range ablation (Table 4) ------------------------------------------------------

ABLATION_ENV = ex.ABLATION_ENV
_ABLATION_PANELS = (
    ("solve_rate", "solve rate (%)", 100.0),
    ("first_solve_run_budget", "first solve run", 1.0),
    ("first_solve_memory", "first-solve memory size (entries)", 1.0),
    ("steps_min", "min steps to solve", 1.0),
)


def random_range_ablation(frame: pd.DataFrame, env: str = ABLATION_ENV) -> Figure:
    """Table 4: Explore-Count with random intrinsic rewards in [-R, 0] on Walled Maze 100x100.

    One panel per attribute (solve rate, first solve run, first-solve memory, min steps), the 10
    trials of each R as points (a trial that never solves plots its first solve run at the run
    budget, as an ``x``, and has no memory or min steps); Manhattan GDIR (Explore-Count GDIR) and
    zero intrinsic reward (Explore-Count) as horizontal reference lines.
    """
    f = frame[(frame["env"] == env) & frame["replay"]]
    rnd = f[f["random_range"].notna()]
    ranges = sorted(int(r) for r in rnd["random_range"].unique())
    zero = registry.agent(ex.random_range_agents()[0]).base  # the agent the random range varies
    manhattan = next(g for g, twin in registry.gdir_twins() if twin == zero)
    refs = {
        f"Manhattan GDIR ({agent_label(manhattan)})": (f[f["agent"] == manhattan], path_colour(manhattan), "-"),
        f"zero intrinsic ({agent_label(zero)})": (f[f["agent"] == zero], "#555555", "--"),
    }
    fig, axes = _grid(len(_ABLATION_PANELS), 4, size=(3.4, 3.2))
    rng = np.random.default_rng(0)
    for ax, (col, ylabel, scale) in zip(axes, _ABLATION_PANELS, strict=True):
        for i, r in enumerate(ranges):
            trials = rnd[rnd["random_range"] == r].sort_values("trial")
            y = trials[col].astype(float).to_numpy() * scale
            unsolved = trials["first_solve_run"].isna().to_numpy()
            x = i + rng.uniform(-0.18, 0.18, len(trials))
            keep = ~np.isnan(y)
            if col == "first_solve_run_budget":
                ax.scatter(x[~unsolved], y[~unsolved], s=16, color="tab:blue", alpha=0.75, gid=f"trials:{r}:solved")
                ax.scatter(x[unsolved], y[unsolved], s=22, marker="x", color="tab:red", gid=f"trials:{r}:unsolved")
            else:
                ax.scatter(x[keep], y[keep], s=16, color="tab:blue", alpha=0.75, gid=f"trials:{r}")
            if keep.any():
                ax.plot([i - 0.3, i + 0.3], [np.nanmean(y)] * 2, color="k", lw=1.5, gid=f"mean:{r}")
        for label, (ref, color, ls) in refs.items():
            if not ref.empty and not pd.isna(ref[col].iloc[0]):
                ax.axhline(float(ref[col].iloc[0]) * scale, color=color, ls=ls, lw=1.2, label=label, gid=f"ref:{label}")
        ax.set_xticks(range(len(ranges)), [f"[-{r},0]" for r in ranges])
        ax.set_xlabel("random intrinsic reward range")
        ax.set_ylabel(ylabel)
        if col == "first_solve_run_budget":
            _plain_log(ax)
    handles = [
        Line2D([], [], color="tab:blue", marker="o", ls="none", label="one trial (10 per range)"),
        Line2D([], [], color="tab:red", marker="x", ls="none", label="trial never solved (at the budget)"),
        Line2D([], [], color="k", label="mean of the trials"),
        *[Line2D([], [], color=c, ls=ls, label=lab) for lab, (_, c, ls) in refs.items()],
    ]
    fig.suptitle(f"Table 4: random intrinsic rewards on {env_label(env)} (Explore-Count, with replay)")
    _legend_below(fig, handles, ncol=5)
    return fig


# --- 5. replay on and off (Table 5) --------------------------------------------------------------

_REPLAY_PANELS = (
    ("solve_rate", "solve rate (%)", 100.0),
    ("steps_avg", "avg steps to solve", 1.0),
    ("steps_min", "min steps to solve", 1.0),
    ("steps_max", "max steps to solve", 1.0),
)


def replay_paired(frame: pd.DataFrame, env: str = ABLATION_ENV) -> Figure:
    """Table 5: each Go-Explore variant with and without hippocampal replay, paired.

    One panel per attribute; per agent one line from its replay cell to its no-replay cell
    (trial 0).  First solve run and memory are not drawn: replay starts after the first solve,
    so they are identical by construction (the caption says so).
    """
    f = frame[(frame["env"] == env) & (frame["trial"] == 0) & frame["agent"].isin(_replay_agents())]
    present = set(f["agent"].astype(str))
    agents = [a for a in agent_order(present) if a in present]
    fig, axes = _grid(len(_REPLAY_PANELS), 4, size=(3.2, 3.4))
    for ax, (col, ylabel, scale) in zip(axes, _REPLAY_PANELS, strict=True):
        for agent in agents:
            pair = f[f["agent"] == agent].set_index("replay")
            if not {True, False} <= set(pair.index):
                continue
            y = [float(pair.loc[True, col]) * scale, float(pair.loc[False, col]) * scale]
            ax.plot(
                [0, 1],
                y,
                color=agent_colour(agent),
                marker="o",
                ms=5,
                lw=1.4,
                ls=agent_linestyle(agent),
                label=agent_label(agent),
                gid=agent,
            )
        ax.set_xticks([0, 1], ["replay", "no replay"])
        ax.set_xlim(-0.3, 1.3)
        ax.set_xlabel("hippocampal replay")
        ax.set_ylabel(ylabel)
    fig.suptitle(f"Table 5: hippocampal replay on and off, {env_label(env)} (trial 0)")
    _legend_below(fig, _agent_handles(agents), ncol=3)
    return fig


# --- 6. PPO sets (Tables 36, 39) -----------------------------------------------------------------


def ppo_rows(frame: pd.DataFrame, published: dict) -> list[dict]:
    """Per row of Tables 36 and 39: label, env, agent, our 10 first solve runs (budget rule),
    the paper's 10, and the gate's two-sided Mann-Whitney U test (:func:`gdir.check.ppo_row_test`)."""
    from gdir.check import ppo_row_test

    rows = []
    for table, spec in ex.PPO_TABLES.items():
        for label, env, agent in spec:
            sets = frame[(frame["env"] == env) & (frame["agent"] == agent)].sort_values("trial")
            ours_text = ["-" if pd.isna(v) else str(int(v)) for v in sets["first_solve_run"]]
            paper_text = [published[(table, label, str(k + 1))] for k in range(ex.PPO_SETS)]
            test = ppo_row_test(paper_text, ours_text) if len(ours_text) == ex.PPO_SETS else None
            rows.append(
                dict(
                    table=table,
                    label=label,
                    env=env,
                    agent=agent,
                    ours=[_budget(v) for v in ours_text],
                    paper=[_budget(v) for v in paper_text],
                    test=test,
                )
            )
    return rows


def _budget(text: str) -> float:
    return float(ex.RUNS) if text == "-" else float(text)


def ppo_sets(frame: pd.DataFrame, published: dict) -> Figure:
    """First solve run of the 10 PPO sets of every row of Tables 36 and 39: ours beside the
    paper's (the paper's numbers as a reference, marked), the gate's Mann-Whitney p in the title.
    Sets that never solve are plotted at the budget (100 runs), the paper's rule for averages."""
    rows = ppo_rows(frame, published)
    fig, axes = _grid(len(rows), 5, size=(2.9, 2.9))
    rng = np.random.default_rng(0)
    for ax, row in zip(axes, rows, strict=True):
        for x, key, color, marker, gid in ((0, "ours", "tab:blue", "o", "ours"), (1, "paper", "#777777", "D", "paper")):
            y = np.array(row[key])
            ax.scatter(x + rng.uniform(-0.15, 0.15, y.size), y, s=18, color=color, marker=marker, alpha=0.8, gid=gid)
            ax.plot([x - 0.25, x + 0.25], [y.mean()] * 2, color="k", lw=1.5)
        ax.axhline(ex.RUNS, color="tab:red", lw=0.8, ls=":")
        ax.set_xticks([0, 1], ["ours", "paper (ref.)"])
        ax.set_xlim(-0.5, 1.5)
        _plain_log(ax)
        ax.set_ylim(0.7, 150)
        ax.set_ylabel("first solve run")
        p = row["test"]["p"] if row["test"] else float("nan")
        ax.set_title(
            f"T{row['table']} {env_label(row['env'])}\n{agent_label(row['agent'])}: p = {p:.2f}", fontsize="small"
        )
    handles = [
        Line2D([], [], color="tab:blue", marker="o", ls="none", label="our set (10 per row)"),
        Line2D([], [], color="#777777", marker="D", ls="none", label="the paper's set (reference, Tables 36, 39)"),
        Line2D([], [], color="k", label="mean"),
        Line2D([], [], color="tab:red", ls=":", label="budget: never solved in 100 runs"),
    ]
    fig.suptitle("PPO: first solve run of 10 sets per row; p = two-sided Mann-Whitney U of the gate")
    _legend_below(fig, handles, ncol=4)
    return fig


# --- 7. robustness -----------------------------------------------------------------------------


def robustness_groups(frame: pd.DataFrame) -> pd.DataFrame:
    """Rows of the robustness study and their variation: ``seed`` (instance 1, any trial) or
    ``instance`` (trial 0, any instance), for every environment with varied cells (trial > 0 or
    instance > 1); random-range and PPO cells left out."""
    f = frame[frame["random_range"].isna() & ~frame["agent"].isin(ex.PPO_AGENTS)]
    # the replay of the paper's tables: Go-Explore variants with replay, tabular agents without
    f = f[f["replay"] == f["agent"].isin(_replay_agents())]
    # every agent of an environment that has varied cells (a seed-invariant cell shows its trial 0)
    varied = f[(f["trial"] > 0) | (f["instance"] > 1)][["env_base"]].drop_duplicates()
    f = f.merge(varied, on="env_base")
    seeds = f[f["instance"] == 1].assign(variation="seed")
    inst = f[f["trial"] == 0].assign(variation="instance")
    return pd.concat([seeds, inst], ignore_index=True)


def published_first_solve(published: dict, env: str, agent: str) -> float | None:
    """The paper's first solve run of (env, agent) in its replay table (None if not printed)."""
    label = registry.agent_label(agent)
    for t, (e, replay) in ex.AGENT_TABLES.items():
        if e == env and replay:
            v = published.get((t, label, "First Solve Run"))
            if v is None:
                return None
            return float(ex.RUNS) if v == "-" else float(v)
    return None


def robustness(frame: pd.DataFrame, published: dict) -> Figure:
    """First solve run across agent seeds (trials) and across environment instances, per agent
    and environment, with the paper's single value marked (a star).  Unsolved cells count as the
    run budget (100), the paper's rule for PPO averages.  One panel per environment that has
    varied cells in ``frame``."""
    g = robustness_groups(frame)
    envs = [e for e in g["env_base"].cat.categories if (g["env_base"] == e).any()] if len(g) else []
    fig, axes = _grid(max(len(envs), 1), 3 if len(envs) > 2 else max(len(envs), 1), size=(4.6, 3.0))
    if not envs:
        axes[0].text(
            0.5, 0.5, "no robustness cells in results/ yet", ha="center", va="center", transform=axes[0].transAxes
        )
        axes[0].set_axis_off()
    rng = np.random.default_rng(0)
    for ax, env in zip(axes, envs, strict=False):
        sub = g[g["env_base"] == env]
        present = set(sub["agent"].astype(str))
        agents = [a for a in agent_order(present) if a in present]
        for i, agent in enumerate(agents):
            for dx, var, color in ((-0.2, "seed", "tab:blue"), (0.2, "instance", "tab:orange")):
                y = sub[(sub["agent"] == agent) & (sub["variation"] == var)]["first_solve_run_budget"].to_numpy(float)
                if y.size:
                    ax.scatter(
                        i + dx + rng.uniform(-0.08, 0.08, y.size), y, s=10, color=color, alpha=0.7, gid=f"{var}:{agent}"
                    )
            pub = published_first_solve(published, env, agent)
            if pub is not None:
                ax.scatter([i], [pub], marker="*", s=90, color="k", zorder=3, gid=f"paper:{agent}")
        ax.set_xticks(range(len(agents)), [agent_label(a) for a in agents], rotation=40, ha="right", fontsize="x-small")
        _plain_log(ax)
        ax.set_ylim(0.8, 130)
        ax.set_ylabel("first solve run")
        ax.set_title(env_label(env), fontsize="medium")
    handles = [
        Line2D([], [], color="tab:blue", marker="o", ls="none", label="agent seeds (trials, paper's instance)"),
        Line2D([], [], color="tab:orange", marker="o", ls="none", label="environment instances (trial 0)"),
        Line2D([], [], color="k", marker="*", ms=10, ls="none", label="the paper's value (reference)"),
    ]
    fig.suptitle("Robustness: first solve run across seeds and instances (unsolved = 100)")
    _legend_below(fig, handles, ncol=3)
    return fig


# --- 8. beyond the paper's sizes ------------------------------------------------------------------

_SIZE_PANELS = (
    ("first_solve_run_budget", "first solve run"),
    ("steps_min", "min steps to solve"),
    ("first_solve_memory", "first-solve memory size (entries)"),
)


def beyond_sizes(frame: pd.DataFrame, shortest: dict[str, int] | None = None) -> Figure:
    """Walled and Unwalled Maze N = 10..100: first solve run, min steps and first-solve memory of
    the four count-based agents (with replay, trial 0), one line per agent, N on the x axis.

    ``shortest``: BFS shortest-path length per env id (:func:`gdir.figures.paths.shortest_path`),
    drawn as the reference of the min-steps panels."""
    from gdir.figures.grid import SIZE_AGENTS, SIZE_FAMILIES, SIZES

    f = frame[
        frame["env_family"].isin(SIZE_FAMILIES)
        & frame["agent"].isin(SIZE_AGENTS)
        & frame["replay"]
        & (frame["trial"] == 0)
        & (frame["instance"] == 1)
        & frame["size"].isin(SIZES)
    ]
    fig = Figure(figsize=(12, 7), layout="constrained")
    axes = fig.subplots(len(SIZE_FAMILIES), len(_SIZE_PANELS), squeeze=False)
    for row, family in enumerate(SIZE_FAMILIES):
        for colno, (col, ylabel) in enumerate(_SIZE_PANELS):
            ax = axes[row][colno]
            for agent in SIZE_AGENTS:
                d = f[(f["env_family"] == family) & (f["agent"] == agent)].sort_values("size")
                if d.empty:
                    continue
                ax.plot(
                    d["size"].to_numpy(int),
                    d[col].to_numpy(float),
                    color=agent_colour(agent),
                    marker="o",
                    ms=4,
                    ls=agent_linestyle(agent),
                    label=agent_label(agent),
                    gid=f"{family}:{agent}",
                )
            sizes = [n for n in SIZES if ex.size_env(family, n) in (shortest or {})]
            if col == "steps_min" and sizes:
                ax.plot(
                    sizes,
                    [shortest[ex.size_env(family, n)] for n in sizes],
                    color="k",
                    lw=1.0,
                    ls=":",
                    label="BFS shortest path",
                    gid="bfs",
                )
            ax.set_xlabel("maze size N (N x N)")
            ax.set_ylabel(ylabel)
            ax.set_title(registry.env_family(family).label, fontsize="medium")
            _plain_log(ax)
            if col == "first_solve_run_budget":
                ax.set_ylim(0.8, 130)
    handles = _agent_handles(SIZE_AGENTS) + [Line2D([], [], color="k", ls=":", label="BFS shortest path")]
    fig.suptitle("Beyond the paper's sizes: mazes N = 10, 20, ..., 100 (with replay, trial 0)")
    _legend_below(fig, handles, ncol=5)
    return fig
