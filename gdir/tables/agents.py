"""Per-agent tables: one row per agent, six columns (Tables 8-19, 25-35, 37, 38)."""

from __future__ import annotations

from gdir import experiments as ex
from gdir.envs import env_title
from gdir.results import load_results
from gdir.tables.data import TableData
from gdir.tables.format import MISSING, bold_best, fmt_int, fmt_steps

AGENT_COLUMNS = ("Solve Rate", "First Solve Run", "Memory Size", "Avg", "Min", "Max")
AGENT_GROUPS = (("Overall", 1), ("First Solve", 2), ("Steps to Solve", 3))
AGENT_SUBHEAD = ("Solve Rate", "Run", "Memory size", "Avg", "Min", "Max")
#: The bolding direction of each column: solve rate higher is better, the rest lower.
AGENT_BETTER = (True, False, False, False, False, False)


def __getattr__(name: str):
    if name == "ENV_TITLES":  # the captions' environment names, from the registry
        return {env: env_title(env) for env, _ in ex.AGENT_TABLES.values()}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def agent_values(result: dict | None) -> list[str]:
    """The six printed values of one per-agent row (Tables 5, 8-35, 37, 38)."""
    if result is None:
        return [MISSING] * 6
    s = result["summary"]
    mem = s["first_solve_memory"]
    return [
        f"{s['solve_count']}/{s['runs']}",
        fmt_int(s["first_solve_run"]),
        fmt_int(mem),
        fmt_steps(s["steps_avg"]),
        fmt_steps(s["steps_min"]),
        fmt_steps(s["steps_max"]),
    ]


def results_of(cells, root) -> dict[str, dict]:
    """The validated results of ``cells`` found under ``root`` (by cell id)."""
    return load_results(root, [c.id for c in cells])


def agent_table(number: int, root) -> TableData:
    """Per-agent results of one environment (Tables 8-19, 25-35, 37, 38)."""
    env, replay = ex.AGENT_TABLES[number]
    return env_table(env, replay, root, number)


def env_table(env: str, replay: bool, root, number: int = 0) -> TableData:
    """Per-agent results of any environment, a plugin's included: the rows of a paper table
    (:func:`gdir.experiments.agent_rows`), Tables 8-38's columns and bolding."""
    rows_cells = ex.agent_rows(env, replay)
    res = results_of([c for _, c in rows_cells], root)
    rows = [(label, agent_values(res.get(c.id))) for label, c in rows_cells]
    caption = f"Performance results for {env_title(env)}" + ("" if replay else " (Without Hippocampal Replay)")
    return TableData(
        number,
        caption,
        "Agent",
        list(AGENT_COLUMNS),
        rows,
        list(AGENT_GROUPS),
        list(AGENT_SUBHEAD),
        bold_best(rows, AGENT_BETTER),
        kind="agents",
        sources={(label, None): (c.id,) for label, c in rows_cells},
    )
