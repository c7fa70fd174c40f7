"""Cells the figures need beyond the paper's grid (issue 10, figure 8).

Walled and Unwalled Maze N = 10, 20, ..., 100 for the four count-based agents with hippocampal
replay: ordinary cells of the cell grammar (``walled-maze-30/explore-count-gdir/replay/trial-0``),
cached under ``results/`` like every other cell.  The N = 10, 20 and 100 cells are the paper's
(Tables 8-10, 14-16).  Which families, sizes and agents: :mod:`gdir.experiments`.
"""

from __future__ import annotations

from gdir.cell import Cell
from gdir.experiments import SIZE_AGENTS, SIZE_FAMILIES, SIZES, size_env

__all__ = ["SIZES", "SIZE_AGENTS", "SIZE_FAMILIES", "size_cells"]


def size_cells() -> list[Cell]:
    """Every cell of the beyond-the-paper sizes figure, maze family, then size, then agent."""
    return [Cell(size_env(family, n), agent, True) for family in SIZE_FAMILIES for n in SIZES for agent in SIZE_AGENTS]
