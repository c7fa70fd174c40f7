"""PPO: the first solve run of 10 sets per row and their average (Tables 36 and 39)."""

from __future__ import annotations

from decimal import Decimal

from gdir import experiments as ex
from gdir.tables.agents import results_of
from gdir.tables.data import TableData
from gdir.tables.format import DASH, MISSING, fmt_int, round_half_up


def ppo_set_value(result: dict | None) -> str:
    if result is None:
        return MISSING
    return fmt_int(result["summary"]["first_solve_run"])


def ppo_average(values: list[str], budget: int = ex.RUNS) -> str:
    """Mean first solve run over the sets, an unsolved set counted as ``budget`` (Tables 36, 39)."""
    if not values or MISSING in values:
        return MISSING
    nums = [Decimal(v) if v != DASH else Decimal(budget) for v in values]
    return str(round_half_up(sum(nums, Decimal(0)) / len(nums)))


def ppo_table(number: int, root) -> TableData:
    """First solve run of 10 PPO sets per row (Tables 36 and 39)."""
    rows_cells = ex.table_rows(number)
    res = results_of([c for _, c in rows_cells], root)
    rows = []
    sources = {}
    for label, _, _ in ex.PPO_TABLES[number]:
        sets = [c for lab, c in rows_cells if lab == label]
        vals = [ppo_set_value(res.get(c.id)) for c in sets]
        rows.append((label, vals + [ppo_average(vals)]))
        sources[(label, None)] = tuple(c.id for c in sets)
        sources |= {(label, str(k + 1)): (c.id,) for k, c in enumerate(sets)}
    env = "Cart Pole" if number == 36 else "Mountain Car"
    caption = (
        f"First Solve results across 10 sets of 100 runs for PPO on {env}. If unsolved after 100 runs, "
        "we count it as the first solve occurring at the 100th run for the average score."
    )
    columns = [str(k + 1) for k in range(ex.PPO_SETS)] + ["Average"]
    return TableData(
        number,
        caption,
        "Environment" if number == 36 else "State",
        columns,
        rows,
        [("Set", ex.PPO_SETS), ("", 1)],
        None,
        kind="grid",
        sources=sources,
    )
