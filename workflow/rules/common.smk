# Helpers: the grid comes from gdir.experiments (one source of truth); rules stay thin.
from pathlib import Path

from gdir import experiments as ex
from gdir.fidelity import Fidelity

FIDELITY = Fidelity.parse(config["fidelity"]).name
RUNS = config["runs"]
DEFAULT = FIDELITY == "paper" and RUNS == ex.RUNS
TAG = "" if DEFAULT else f"-{FIDELITY.replace(':', '_').replace(',', '+')}-r{RUNS}"
RESULTS = f"results{TAG}"
TABLES = f"paper_tables{TAG}"
CELL_PATTERN = r"[a-z0-9-]+/[a-z0-9-]+/(?:no-)?replay/trial-[0-9]+"
TABLE_PATTERN = r"0[1-9]|[1-3][0-9]"


wildcard_constraints:
    cell=CELL_PATTERN,
    nn=TABLE_PATTERN,


def result_file(cell):
    return f"{RESULTS}/{cell.id}.json"


def cell_code_hash(wildcards):
    """Content hash of the gdir modules the cell depends on (gdir.cell.cell_modules)."""
    return ex.code_hash(ex.parse_cell(wildcards.cell))


def cell_modules_of(wildcards):
    """The gdir source files the cell depends on (gdir.cell.cell_modules).

    Editing (or touching) one of them reruns exactly the cells that depend on it; on a fresh
    clone the results are checked out after gdir/ and plan nothing.
    """
    return list(ex.cell_modules(ex.parse_cell(wildcards.cell)))


def cell_runtime(wildcards):
    """Minutes a cell may take (for cluster profiles): PPO sets are long."""
    return 360 if ex.parse_cell(wildcards.cell).family == "ppo" else 30


def wanted(cell):
    """A PPO cell is computed only when asked for or already cached."""
    if cell.family != "ppo" or config["compute_ppo"]:
        return True
    return Path(result_file(cell)).exists()


#: The renderer: a change of its code or templates re-renders every table (seconds).
RENDERER = ["gdir/tables/__init__.py", *sorted(str(p) for p in Path("gdir/tables/templates").glob("*.j2"))]


def table_inputs(wildcards):
    n = int(wildcards.nn)
    files = RENDERER + [result_file(c) for c in ex.table_cells(n) if wanted(c)]
    if n in (6, 7):
        files += ["gdir/envs/maze.py", "gdir/envs/hanoi.py", "gdir/envs/nim.py", "gdir/envs/classic.py"]
    return files


def table_files():
    return [f"{TABLES}/table_{n:02d}.{fmt}" for n in config["tables"] for fmt in ("md", "tex")]


def robustness_files():
    cells = []
    for k in range(1, config["robustness_trials"] + 1):
        for c in ex.discrete_cells():
            if c.family == "go-explore" and c.random_range is None:
                cells.append(ex.Cell(c.env, c.agent, c.replay, k))
    return [result_file(c) for c in cells]


def all_targets():
    targets = table_files() + robustness_files()
    if DEFAULT:
        targets += ["paper_tables/diff.md", "paper_tables/diff.json"]
    return targets
