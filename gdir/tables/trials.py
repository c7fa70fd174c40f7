"""Explore-Count GDIR with random intrinsic rewards across 10 trials, and their Avg row (Tables 20-24)."""

from __future__ import annotations

from decimal import Decimal

from gdir import experiments as ex
from gdir.tables.agents import AGENT_COLUMNS, AGENT_GROUPS, AGENT_SUBHEAD, agent_values, results_of
from gdir.tables.data import TableData
from gdir.tables.format import DASH, MISSING, round_half_up


def trial_average(rows: list[list[str]], budget: int = ex.RUNS) -> list[str]:
    """The ``Avg`` row of Tables 20-24 (reference semantics, "Averages over trials").

    Per-trial values are averaged as printed and rounded half up to one decimal; the solve
    rate over all trials; an unsolved trial counts as first solve run ``budget``; memory size
    and steps over the trials that solved.
    """
    solved = [r for r in rows if r[1] != DASH]

    def avg(values: list[Decimal]) -> str:
        if not values:
            return DASH
        return str(round_half_up(sum(values, Decimal(0)) / len(values)))

    rate = avg([Decimal(r[0].split("/")[0]) for r in rows])
    first = avg([Decimal(r[1]) if r[1] != DASH else Decimal(budget) for r in rows])
    return [
        f"{rate}/{budget}" if rate != DASH else DASH,
        first,
        avg([Decimal(r[2]) for r in solved]),
        avg([Decimal(r[3]) for r in solved]),
        avg([Decimal(r[4]) for r in solved]),
        avg([Decimal(r[5]) for r in solved]),
    ]


def trials_table(number: int, root) -> TableData:
    """Explore-Count with random intrinsic rewards across 10 trials (Tables 20-24)."""
    rows_cells = ex.table_rows(number)
    res = results_of([c for _, c in rows_cells], root)
    rows = [(label, agent_values(res.get(c.id))) for label, c in rows_cells]
    values = [v for _, v in rows]
    if any(MISSING in v for v in values):
        avg = [MISSING] * 6
    else:
        avg = trial_average(values)
    rows.append(("Avg", avg))
    r = ex.RANDOM_TABLES[number]
    caption = (
        f"Performance results for Explore-Count GDIR on Walled Maze 100x100 across 10 trials "
        f"(Random Intrinsic Reward between [-{r},0])"
    )
    sources = {(label, None): (c.id,) for label, c in rows_cells}
    sources[("Avg", None)] = tuple(c.id for _, c in rows_cells)
    return TableData(
        number,
        caption,
        "Trial",
        list(AGENT_COLUMNS),
        rows,
        list(AGENT_GROUPS),
        list(AGENT_SUBHEAD),
        kind="agents",
        sources=sources,
    )
