# Helpers of the figure rules (figures.smk): names, inputs, report categories.
from gdir.figures.grid import size_cells
from gdir.figures.paths import PAPER_MAZES, PATH_AGENTS
from gdir.figures.render import RUN_TABLES, figure_names, run_cells
from gdir.figures.report import TABLE_CATEGORIES

#: paper_figures/ for the paper's fidelity and runs, else paper_figures-<tag>/ (beside results-<tag>/).
FIGURES = f"paper_figures{TAG}"
RUN_GROUP = "|".join(RUN_TABLES)
MAZE = "|".join(PAPER_MAZES)


wildcard_constraints:
    group=RUN_GROUP,
    maze=MAZE,


def figure_files():
    return [f"{FIGURES}/{name}.{ext}" for name in figure_names() for ext in ("png", "pdf")]


def table_html_files():
    return [f"{FIGURES}/tables/table_{n:02d}.html" for n in sorted(TABLE_CATEGORIES)]


def run_figure_inputs(wildcards):
    return cell_inputs([ex.parse_cell(c) for c in run_cells(wildcards.group)])


def figure_code(name, *outputs):
    """A figure rule's code input (common.smk, derived_code_inputs) and its code record."""
    record = code_record(FIGURES, name)
    return derived_code_inputs("figures", record, *outputs), record


def table_category(wildcards):
    return TABLE_CATEGORIES[int(wildcards.nn)]


def page_md(wildcards):
    """The claims audit (one for every fidelity: it reads the paper's and the clean results), or
    this run's robustness report or beyond report."""
    if wildcards.page == "claims":
        return "paper_tables/claims.md"
    return f"{TABLES}/{wildcards.page}.md"
