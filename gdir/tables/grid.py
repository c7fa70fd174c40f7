"""The summary grids: one value of every agent per environment (Tables 1, 2 and 3)."""

from __future__ import annotations

from gdir import experiments as ex
from gdir.tables.agents import agent_table
from gdir.tables.data import TableData
from gdir.tables.format import DASH, MISSING, bold_best
from gdir.tables.ppo import ppo_table

#: Tables 1-3: columns (label, appendix table).
GRID_COLUMNS = {
    1: [
        ("Unwalled 10", 8),
        ("Unwalled 20", 9),
        ("Unwalled 100", 10),
        ("Walled 10", 14),
        ("Walled 20", 15),
        ("Walled 100", 16),
        ("Hanoi 3", 25),
        ("Hanoi 7", 26),
        ("Nim 11", 27),
        ("Nim 21", 28),
        ("Nim 1001", 29),
    ],
    3: [
        ("Cart Pole 50", 30),
        ("Cart Pole 50R", 31),
        ("Cart Pole 100", 32),
        ("Cart Pole 100R", 33),
        ("Cart Pole 175", 34),
        ("Cart Pole 175R", 35),
        ("Mountain Car Normal", 37),
        ("Mountain Car Repeat", 38),
    ],
}
GRID_COLUMNS[2] = GRID_COLUMNS[1]
GRID_GROUPS = {
    1: [("Unwalled", 3), ("Walled", 3), ("Hanoi", 2), ("Nim", 3)],
    3: [("Cart Pole", 6), ("Mountain Car", 2)],
}
GRID_GROUPS[2] = GRID_GROUPS[1]
#: Table 3's PPO rows: (label, agent) -> the Table 36/39 row of each column (the registry's labels).
PPO_GRID_ROWS = ex.TABLE3_PPO_ROWS


def summary_grid(number: int, root) -> TableData:
    """First solve run (Tables 1, 3) or min steps (Table 2) of every agent per environment."""
    column = "First Solve Run" if number in (1, 3) else "Min"
    appendix = {t: agent_table(t, root) for _, t in GRID_COLUMNS[number]}
    rows = []
    sources = {}
    if number == 3:
        for label, agent in PPO_GRID_ROWS:
            vals = []
            for name, t in GRID_COLUMNS[3]:
                env = ex.ppo_env(ex.AGENT_TABLES[t][0])
                ppo_no = ex.ppo_table_of(env)
                ppo = ppo_table(ppo_no, root)
                row = next(lab for lab, e, a in ex.PPO_TABLES[ppo_no] if e == env and a == agent)
                vals.append(ppo.cell(row, "Average"))
                sources[(label, name)] = ppo.source(row, "Average")
            rows.append((label, vals))
    for label, _ in ex.AGENT_ROWS:
        vals = []
        for name, t in GRID_COLUMNS[number]:
            v = appendix[t].cell(label, column)
            if number == 2 and v not in (DASH, MISSING) and v.endswith(".0"):
                v = v[:-2]  # Table 2 prints whole steps
            vals.append(v)
            sources[(label, name)] = appendix[t].source(label, column)
        rows.append((label, vals))
    titles = {
        1: "First Solve Run for Discrete State Environments (lower is better, '-' means unsolved)",
        2: "Min Steps to solve for Discrete State Environments (lower is better, '-' means unsolved)",
        3: "First Solve Run for Continuous State Environments (lower is better, '-' means unsolved). "
        "PPO results are averaged over 10 trials (refer to Tables 36 and 39 for details).",
    }
    columns = [c for c, _ in GRID_COLUMNS[number]]
    return TableData(
        number,
        titles[number],
        "Agent",
        columns,
        rows,
        GRID_GROUPS[number],
        [c.split(" ", 1)[1] if number != 3 else c.rsplit(" ", 1)[1] for c in columns],
        bold_best(rows, (False,) * len(columns)),
        sources=sources,
    )
