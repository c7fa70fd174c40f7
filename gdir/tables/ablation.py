"""The intrinsic-reward ablation on Walled Maze 100x100 (Table 4)."""

from __future__ import annotations

from gdir import experiments as ex
from gdir.tables.agents import AGENT_COLUMNS, agent_table
from gdir.tables.data import TableData
from gdir.tables.trials import trials_table

ABLATION_COLUMNS = ("Manhattan", "0", "[-1,0]", "[-5,0]", "[-10,0]", "[-20,0]", "[-50,0]")
ABLATION_ROWS = (("First Solve", 1), ("Solve Rate", 0), ("Memory Size", 2), ("Min Steps", 4))


def ablation_table(root) -> TableData:
    """Table 4: Explore-Count GDIR on Walled Maze 100x100 with different intrinsic rewards."""
    t16 = agent_table(16, root)
    sources = (
        [t16.cell("Explore-Count GDIR", c) for c in AGENT_COLUMNS],
        [t16.cell("Explore-Count", c) for c in AGENT_COLUMNS],
    )
    cols = list(sources)
    col_sources = [t16.source("Explore-Count GDIR", None), t16.source("Explore-Count", None)]
    for t in sorted(ex.RANDOM_TABLES):
        trials = trials_table(t, root)
        cols.append(dict(trials.rows)["Avg"])
        col_sources.append(trials.source("Avg", None))
    rows = [(label, [col[i] for col in cols]) for label, i in ABLATION_ROWS]
    cell_sources = {
        (label, name): src
        for label, _ in ABLATION_ROWS
        for name, src in zip(ABLATION_COLUMNS, col_sources, strict=True)
    }
    caption = (
        "Performance of Explore-Count GDIR on Walled Maze 100x100 with different intrinsic rewards. "
        "For random intrinsic rewards in a given range [., 0], results are averaged over 10 trials."
    )
    return TableData(
        4,
        caption,
        "Attribute",
        list(ABLATION_COLUMNS),
        rows,
        [("Intrinsic Reward", 7)],
        sources=cell_sources,
    )
