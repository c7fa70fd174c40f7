# Helpers: the grid comes from gdir.experiments (one source of truth); rules stay thin.
import json
import os
import time
from pathlib import Path

from gdir import experiments as ex
from gdir.fidelity import Fidelity

FIDELITY = Fidelity.parse(config["fidelity"]).name
#: Env ids beyond the paper (config `extra_envs`): any registered family, a plugin's included
#: (entry-point group gdir.envs).  Looked up now, so that a typo stops the workflow with the
#: closest valid names.
EXTRA_ENVS = [ex.extra_env(e) for e in config.get("extra_envs", [])]
RUNS = config["runs"]
DEFAULT = FIDELITY == "paper" and RUNS == ex.RUNS
TAG = "" if DEFAULT else f"-{FIDELITY.replace(':', '_').replace(',', '+')}-r{RUNS}"
RESULTS = f"results{TAG}"
TABLES = f"paper_tables{TAG}"
CELL_PATTERN = r"[a-z0-9-]+/[a-z0-9-]+/(?:no-)?replay/trial-[0-9]+"
#: Cells of rule `cell` (every agent but PPO) and of rule `ppo_set` (workflow/rules/cells.smk).
NON_PPO_CELL_PATTERN = r"[a-z0-9-]+/(?!ppo-)[a-z0-9-]+/(?:no-)?replay/trial-[0-9]+"
PPO_CELL_PATTERN = r"[a-z0-9-]+/ppo-[a-z]+/no-replay/trial-[0-9]+"
TABLE_PATTERN = r"0[1-9]|[1-3][0-9]"


wildcard_constraints:
    cell=CELL_PATTERN,
    nn=TABLE_PATTERN,


def result_file(cell):
    return f"{RESULTS}/{cell.id}.json"


_HASHES = {}


def code_hash_of(cell):
    """gdir.cell.code_hash of a cell, computed once per set of modules."""
    modules = ex.cell_modules(cell)
    if modules not in _HASHES:
        _HASHES[modules] = ex.code_hash(cell)
    return _HASHES[modules]


def cell_code_hash(wildcards):
    """Content hash of the gdir modules the cell depends on (gdir.cell.cell_modules)."""
    return code_hash_of(ex.parse_cell(wildcards.cell))


_PROVENANCE = {}


def recorded_provenance(path):
    """The provenance block of an existing result file ({} if unreadable or absent), read once."""
    key = str(path)
    if key not in _PROVENANCE:
        try:
            prov = json.loads(Path(path).read_bytes())["provenance"]
            _PROVENANCE[key] = prov if isinstance(prov, dict) else {}
        except (OSError, ValueError, KeyError, TypeError):
            _PROVENANCE[key] = {}
    return _PROVENANCE[key]


def recorded_code_hash(path):
    """provenance.code_hash of an existing result file (None if unreadable or absent)."""
    return recorded_provenance(path).get("code_hash")


#: Stamps of code hashes whose cached results are stale (see cell_code_inputs; gitignored).
CODE_STAMPS = "logs/code-changed"
_STAMPED = {}


def code_stamp(current, stale_result):
    """logs/code-changed/<hash>: written once per Snakemake process (new content), and newer
    than every stale result that reads it (even one with a time in the future)."""
    stamp = Path(CODE_STAMPS) / current
    if current not in _STAMPED:
        stamp.parent.mkdir(parents=True, exist_ok=True)
        # Unique content: Snakemake also compares checksums of small inputs it has seen before.
        stamp.write_text(f"results recording another code hash than {current}; planned at {time.time_ns()}\n")
        _STAMPED[current] = str(stamp)
    newest = stale_result.stat().st_mtime
    if stamp.stat().st_mtime <= newest:
        os.utime(stamp, (newest + 1, newest + 1))
    return _STAMPED[current]


def cell_code_inputs(wildcards):
    """Invalidation by content: a cell is stale when its result was made by other code.

    A cell has no source files as inputs: their modification times say nothing (a checkout,
    a branch switch or `touch` changes them, and a fresh clone writes them in any order).
    Instead, when the result exists and its provenance.code_hash differs from the hash of the
    modules the cell depends on now (gdir.cell.cell_modules), the cell reads a stamp written
    while planning, newer than every result, so the cell reruns; otherwise it has no input and
    an existing result is up to date.  Nothing comes from .snakemake/, so a fresh clone and a
    long-used checkout plan the same (the default profile sets `rerun-triggers: mtime`).
    """
    return stale_code_inputs(Path(f"{RESULTS}/{wildcards.cell}.json"), wildcards)


def stale_code_inputs(path, wildcards):
    """The stamp a cached result at ``path`` reads when other code made it (cell_code_inputs)."""
    if not path.exists():
        return []
    current = cell_code_hash(wildcards)
    if recorded_code_hash(path) == current:
        return []
    return [code_stamp(current, path)]


def cell_runtime(wildcards):
    """Minutes a cell may take (for cluster profiles): PPO sets are long."""
    return 360 if ex.parse_cell(wildcards.cell).family == "ppo" else 30


#: Cells that take longest (seconds of CPU), scheduled first so that the cores finish together.
HEAVY_CELLS = ("q-test", "explore-count-random-50", "q-train", "td-test", "unwalled-maze-100/go-explore-count")


def cell_priority(wildcards):
    """Longest first: the CPU seconds the cached result recorded, else a guess from the grid."""
    seconds = recorded_provenance(f"{RESULTS}/{wildcards.cell}.json").get("cpu_seconds")
    if not isinstance(seconds, (int, float)):
        seconds = sum(h in wildcards.cell for h in HEAVY_CELLS) + ("-100/" in wildcards.cell)
    return min(int(seconds * 10), 100000)


def wanted(cell):
    """A PPO cell is computed only when asked for or already cached."""
    if cell.family != "ppo" or config["compute_ppo"]:
        return True
    return Path(result_file(cell)).exists()


#: The renderer: a change of its code or templates re-renders every table (seconds).
RENDERER = sorted(str(p) for p in [*Path("gdir/tables").glob("*.py"), *Path("gdir/tables/templates").glob("*.j2")])


def table_inputs(wildcards):
    n = int(wildcards.nn)
    files = RENDERER + [result_file(c) for c in ex.table_cells(n) if wanted(c)]
    if n in ex.SPEC_TABLES:  # the environments' own metadata: their modules (from the registry)
        files += spec_modules(n)
    return files


def spec_modules(n):
    """The modules of the environment families whose specifications Table n lists."""
    from gdir.envs import env_family

    families = [env_family(e) for e in ex.SPEC_TABLES[n]]
    return sorted({m for f in families for m in (*f.modules, f.grammar_module)})


def table_files():
    return [f"{TABLES}/table_{n:02d}.{fmt}" for n in config["tables"] for fmt in ("md", "tex")]


def all_targets():
    targets = table_files()
    if DEFAULT:
        targets += ["paper_tables/diff.md", "paper_tables/diff.json"]
    return targets


# --- claims audit (workflow/rules/claims.smk) ---

CLEAN_RESULTS = "results-clean-r100"


def claims_clean_files(wildcards):
    from gdir.claims import clean_cell_ids

    return [f"{CLEAN_RESULTS}/{cid}.json" for cid in clean_cell_ids()]


def claims_paper_files(wildcards):
    cells = [c for c in ex.discrete_cells() + ex.continuous_cells() + ex.ppo_cells() if wanted(c)]
    present = {str(p) for p in Path("results").glob("**/*.json")}
    return sorted({f"results/{c.id}.json" for c in cells} | present)


def clean_code_inputs(wildcards):
    """cell_code_inputs (common.smk) for a clean result: stale when made by other code."""
    return stale_code_inputs(Path(f"{CLEAN_RESULTS}/{wildcards.cell}.json"), wildcards)


# --- robustness study (workflow/rules/robustness.smk) ---


def results_root(wildcards):
    """The results folder of this run's fidelity and runs (RESULTS)."""
    return RESULTS


def robustness_cell_files(wildcards):
    """Result files of the robustness grid, planned from the seed-dependence verdicts."""
    import csv

    with open(checkpoints.seed_dependence.get().output[0], newline="") as fh:
        dependent = {r["cell"] for r in csv.DictReader(fh) if r["seed_invariant"] == "false"}
    cells = ex.robustness_cells(
        lambda c: c.id in dependent, config["robustness_seeds"], config["robustness_instances"]
    )
    return [result_file(c) for c in cells]
