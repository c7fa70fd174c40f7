# Helpers of the figure rules (figures.smk): names, inputs, report categories.
from gdir.figures.grid import size_cells
from gdir.figures.paths import PAPER_MAZES, PATH_AGENTS
from gdir.figures.render import RUN_TABLES, figure_names, run_cells
from gdir.figures.report import TABLE_CATEGORIES

FIGURES = "paper_figures"
#: The code every figure is drawn by: a change re-renders the figures (seconds).
FIGURE_CODE = ["gdir/figures/plots.py", "gdir/figures/render.py", "gdir/frame.py"]
RUN_GROUP = "|".join(RUN_TABLES)
MAZE = "|".join(PAPER_MAZES)


wildcard_constraints:
    group=RUN_GROUP,
    maze=MAZE,


def figure_files():
    return [f"{FIGURES}/{name}.{ext}" for name in figure_names() for ext in ("png", "pdf")]


def table_html_files():
    return [f"{FIGURES}/tables/table_{n:02d}.html" for n in sorted(TABLE_CATEGORIES)]


def path_cells(wildcards):
    return [ex.Cell(wildcards.maze, agent, True) for agent in PATH_AGENTS]


def path_modules(wildcards):
    """The gdir modules the recorded trajectories depend on: those of the agents' cells."""
    return sorted({m for c in path_cells(wildcards) for m in ex.cell_modules(c)}) + ["gdir/figures/paths.py"]


def path_code_hash(wildcards):
    return ",".join(ex.code_hash(c) for c in path_cells(wildcards))


def run_figure_inputs(wildcards):
    return FIGURE_CODE + cell_inputs([ex.parse_cell(c) for c in run_cells(wildcards.group)])


def table_category(wildcards):
    return TABLE_CATEGORIES[int(wildcards.nn)]
