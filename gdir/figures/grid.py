"""Cells the figures need beyond the paper's grid (issue 10, figure 8).

Walled and Unwalled Maze N = 10, 20, ..., 100 for the four count-based agents with hippocampal
replay: ordinary cells of the cell grammar (``walled-maze-30/explore-count-gdir/replay/trial-0``),
cached under ``results/`` like every other cell.  The N = 10, 20 and 100 cells are the paper's
(Tables 8-10, 14-16).
"""

from __future__ import annotations

from gdir.cell import Cell

SIZES = tuple(range(10, 101, 10))
SIZE_AGENTS = ("go-explore-count", "go-explore-count-gdir", "explore-count", "explore-count-gdir")
SIZE_KINDS = ("unwalled", "walled")


def size_cells() -> list[Cell]:
    """Every cell of the beyond-the-paper sizes figure, maze kind, then size, then agent."""
    return [Cell(f"{kind}-maze-{n}", agent, True) for kind in SIZE_KINDS for n in SIZES for agent in SIZE_AGENTS]
