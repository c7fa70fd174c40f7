"""Hippocampal replay on and off, Walled Maze 100x100 (Table 5)."""

from __future__ import annotations

from gdir.tables.agents import AGENT_BETTER, AGENT_COLUMNS, AGENT_GROUPS, AGENT_SUBHEAD, agent_table
from gdir.tables.data import TableData
from gdir.tables.format import bold_best

REPLAY_AGENTS = ("Go-Explore-Count", "Go-Explore-Count GDIR", "Explore-Count", "Explore-Count GDIR")


def replay_table(root) -> TableData:
    """Table 5: Walled Maze 100x100 with and without hippocampal replay ('*' = without)."""
    with_r, without = agent_table(16, root), agent_table(19, root)
    rows = []
    bold = set()
    sources = {}
    for agent in REPLAY_AGENTS:
        pair = [
            (agent, [with_r.cell(agent, c) for c in AGENT_COLUMNS]),
            (agent + "*", [without.cell(agent, c) for c in AGENT_COLUMNS]),
        ]
        base = len(rows)
        rows.extend(pair)
        sources[(agent, None)] = with_r.source(agent, None)
        sources[(agent + "*", None)] = without.source(agent, None)
        bold |= {(base + ri, ci) for ri, ci in bold_best(pair, AGENT_BETTER)}
    caption = (
        "Performance results for Walled Maze 100x100 with and without Hippocampal Replay. "
        "'*' represents without hippocampal replay. Bolded text represents better performance."
    )
    return TableData(
        5,
        caption,
        "Agent",
        list(AGENT_COLUMNS),
        rows,
        list(AGENT_GROUPS),
        list(AGENT_SUBHEAD),
        bold,
        kind="agents",
        sources=sources,
    )
