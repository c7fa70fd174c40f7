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
#: Per-environment caps on the beyond grid's seeds and instances (config `beyond_limits`),
#: checked now: a limited env id that is not in extra_envs stops the workflow in one line.
BEYOND_LIMITS = config.get("beyond_limits", {})
ex.beyond_sizes(EXTRA_ENVS, config["robustness_seeds"], config["robustness_instances"], BEYOND_LIMITS)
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
    """logs/code-changed/<hash>/stamp: written once per Snakemake process (new content), and
    newer than every stale result that reads it (even one with a time in the future).  A folder
    per hash: Snakemake lists a folder once while it plans, and a file written later into a
    listed folder reads as missing (two stale cells of different code, one plan)."""
    stamp = Path(CODE_STAMPS) / current / "stamp"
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
    files = RENDERER + cell_inputs([c for c in ex.table_cells(n) if wanted(c)])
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

    return cell_inputs([ex.parse_cell(cid) for cid in clean_cell_ids()], CLEAN_RESULTS)


def claims_paper_files(wildcards):
    """The paper's cells and every result present under results/ (robustness trials, instances)."""
    cells = [c for c in ex.discrete_cells() + ex.continuous_cells() + ex.ppo_cells() if wanted(c)]
    return sorted(set(cell_inputs(cells, "results")) | set(present_inputs("results")))


def clean_code_inputs(wildcards):
    """cell_code_inputs (common.smk) for a clean result: stale when made by other code."""
    return stale_code_inputs(Path(f"{CLEAN_RESULTS}/{wildcards.cell}.json"), wildcards)


# --- robustness study (workflow/rules/robustness.smk) ---


def results_root(wildcards):
    """The results folder of this run's fidelity and runs (RESULTS)."""
    return RESULTS


#: Verdicts the robustness grid was planned from: `gdir seed-dependence --planned` fails when a
#: cell planned seed-invariant turns out seed-dependent once its trial 0 is recomputed.
PLANNED_VERDICTS = f"logs/robustness/planned-seed-dependence{TAG}.csv"
_VERDICTS = {}


def seed_dependent_base_cells():
    """Base cells of the robustness grid whose trial 0 draws random numbers, from the trial-0
    results present at planning time (the seed-dependence verdicts; no checkpoint).

    A result of other code (stale: recomputed in this run) gives its verdict all the same;
    `gdir seed-dependence --planned` (rule seed_dependence) checks it against the recomputed
    result.  Without a readable result, or without recorded draws, a cell counts as
    seed-dependent: its seeds are computed, and are redundant if it turns out invariant.
    """
    if "dependent" not in _VERDICTS:
        dependent, lines = set(), ["cell,seed_invariant"]
        for cell in ex.robustness_base_cells():
            try:
                invariant = ex.seed_invariant(json.loads(Path(result_file(cell)).read_bytes()))
            except (OSError, ValueError, KeyError, TypeError):
                invariant = False
            if not invariant:
                dependent.add(cell.id)
            lines.append(f"{cell.id},{'true' if invariant else 'false'}")
        _write_if_changed(Path(PLANNED_VERDICTS), "\n".join(lines) + "\n")
        _VERDICTS["dependent"] = frozenset(dependent)
    return _VERDICTS["dependent"]


def robustness_grid():
    """The robustness grid's cells (extra seeds and instances; not the base cells)."""
    dependent = seed_dependent_base_cells()
    return ex.robustness_cells(lambda c: c.id in dependent, config["robustness_seeds"], config["robustness_instances"])


def seed_dependence_inputs(wildcards):
    seed_dependent_base_cells()  # writes PLANNED_VERDICTS
    return cell_inputs(ex.robustness_base_cells())


def robustness_inputs(wildcards):
    """Every cell the report reads: the base cells and the grid, missing ones through shards."""
    return cell_inputs(ex.robustness_base_cells() + robustness_grid())


# --- environments beyond the paper (workflow/rules/beyond.smk) ---

#: Verdicts the beyond grid was planned from (for reading; `gdir beyond` fails when a cell of
#: the grid is missing, a seed of a cell planned seed-invariant included).
BEYOND_VERDICTS = f"logs/beyond/planned-seed-dependence{TAG}.csv"


def beyond_base_cells():
    """Trial 0 of every agent row of the paper on each extra env id (config extra_envs)."""
    return ex.beyond_base_cells(EXTRA_ENVS)


def seed_dependent_beyond_cells():
    """The beyond grid's base cells whose trial 0 draws random numbers, from the results present
    at planning time, as seed_dependent_base_cells plans the robustness grid's: a missing,
    unreadable or stale result gives its verdict or counts as seed-dependent."""
    if "beyond" not in _VERDICTS:
        dependent, lines = set(), ["cell,seed_invariant"]
        for cell in beyond_base_cells():
            try:
                invariant = ex.seed_invariant(json.loads(Path(result_file(cell)).read_bytes()))
            except (OSError, ValueError, KeyError, TypeError):
                invariant = False
            if not invariant:
                dependent.add(cell.id)
            lines.append(f"{cell.id},{'true' if invariant else 'false'}")
        _write_if_changed(Path(BEYOND_VERDICTS), "\n".join(lines) + "\n")
        _VERDICTS["beyond"] = frozenset(dependent)
    return _VERDICTS["beyond"]


def beyond_grid():
    """The beyond grid's seeds and instances (not its base cells), capped per env by beyond_limits."""
    dependent = seed_dependent_beyond_cells()
    return ex.beyond_cells(
        EXTRA_ENVS,
        lambda c: c.id in dependent,
        config["robustness_seeds"],
        config["robustness_instances"],
        config.get("beyond_limits", {}),
    )


def beyond_inputs(wildcards):
    """Every cell `gdir beyond` reads, missing ones through shards (none without extra envs)."""
    return cell_inputs(beyond_base_cells() + beyond_grid()) if EXTRA_ENVS else []


def beyond_files():
    """The beyond rule's outputs: paper_tables*/beyond.{md,tex}, paper_figures*/beyond.{png,pdf}
    (FIGURES: figures_common.smk)."""
    return [f"{TABLES}/beyond.md", f"{TABLES}/beyond.tex", f"{FIGURES}/beyond.png", f"{FIGURES}/beyond.pdf"]


def beyond_report_files():
    """The files the report's rule `figures` adds with extra envs, the beyond outputs and the
    page of beyond.md, or none without them (the paper's report is unchanged).  (No rule name
    and colon on one line: snakemake --lint reads that as a rule beside these functions.)"""
    return [*beyond_files(), f"{FIGURES}/pages/beyond.html"] if EXTRA_ENVS else []


# --- shards: many cells in one job (gdir/shards.py; rule shard in workflow/rules/cells.smk) ---

#: logs/shards/<name>/: a shard's cells file (written while planning), its marker `done` (the
#: rule's output) and its log.  A directory per shard: Snakemake caches a directory's listing
#: when it first looks into it, and a file written later into a listed directory looks missing.
SHARDS = "logs/shards"
SHARD_PATTERN = r"[a-z0-9-]+\.(?:missing|stale)\.[0-9]+\.[0-9a-f]{10}"
#: Estimated CPU seconds per shard (the grids' cells take 0.01-6 s each).
SHARD_SECONDS = config["shard_seconds"]
_PLANNERS = {}
_SHARD_INFO = {}


def _write_if_changed(path, text):
    if path.exists() and path.read_text() == text:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _plain_env(cid):
    from gdir.envs import split_instance

    return split_instance(cid.split("/", 1)[0])[0]


_SIBLINGS = {}


def _siblings(root):
    """(plain env, agent, replay) -> result files present under ``root``: other trials and
    instances of a cell, which cost about as much."""
    if root not in _SIBLINGS:
        index = {}
        for path in sorted(Path(root).glob("**/trial-*.json")):
            env, agent, replay = path.relative_to(root).parts[:3]
            try:
                key = (_plain_env(env), agent, replay)
            except ValueError:
                continue
            index.setdefault(key, []).append(str(path))
        _SIBLINGS[root] = index
    return _SIBLINGS[root]


def _estimate(root):
    """CPU seconds of a cell, from provenance.cpu_seconds: its own result (stale), else another
    trial or instance of it (here, then under results/), else a guess."""

    def estimate(cid):
        env, agent, replay, _ = cid.split("/")
        key = (_plain_env(cid), agent, replay)
        paths = [f"{root}/{cid}.json", *_siblings(root).get(key, [])[:3]]
        paths += [f"results/{cid}.json", *_siblings("results").get(key, [])[:3]]
        for path in paths:
            seconds = recorded_provenance(path).get("cpu_seconds")
            if isinstance(seconds, (int, float)):
                return max(float(seconds), 0.01) * RUNS / ex.RUNS
        return 0.5 + sum(h in cid for h in HEAVY_CELLS) + ("-100/" in cid)

    return estimate


def _status(root):
    from gdir.shards import MISSING, STALE

    def status(cid):
        path = Path(f"{root}/{cid}.json")
        if not path.exists():
            return MISSING
        return None if recorded_code_hash(path) == code_hash_of(ex.parse_cell(cid)) else STALE

    return status


def planner(root):
    """The shard planner of a results folder (gdir.shards.Planner): readers are the 39 tables and
    the robustness grid (results of this run's fidelity), or the claims' clean cells."""
    from gdir.shards import Planner

    if root not in _PLANNERS:
        if root == RESULTS:
            fidelity, runs = FIDELITY, RUNS
            readers = {f"table-{n:02d}": {c.id for c in ex.table_cells(n) if c.family != "ppo"} for n in range(1, 40)}
            base = {c.id for c in ex.robustness_base_cells()}
            lazy = {"robustness": (lambda: {c.id for c in robustness_grid()}, base)}
            if EXTRA_ENVS:  # the beyond grid: its trial-0 cells are the part that may meet the tables'
                lazy["beyond"] = (lambda: {c.id for c in beyond_grid()}, {c.id for c in beyond_base_cells()})
        elif root == CLEAN_RESULTS:
            from gdir.claims import clean_cell_ids

            fidelity, runs, readers, lazy = "clean", ex.RUNS, {"claims": set(clean_cell_ids())}, {}
        else:
            _PLANNERS[root] = None
            return None
        _PLANNERS[root] = Planner(
            readers,
            _status(root),
            _estimate(root),
            _plain_env,
            lazy=lazy,
            target=SHARD_SECONDS,
            split_above=SHARD_SECONDS / 12,
            salt=f"{root}|{fidelity}|{runs}",
        )
        _PLANNERS[root].fields = {"results": root, "fidelity": fidelity, "runs": runs}
    return _PLANNERS[root]


def cell_input(cell, root=None):
    """What a target reads for a cell: its result file when it is current (or no shard takes
    it: PPO sets, cells no reader names), else the marker of the shard that computes it."""
    root = root or RESULTS
    plan = planner(root) if cell.family != "ppo" else None
    shard = plan.route(cell.id) if plan is not None else None
    if shard is None:
        return f"{root}/{cell.id}.json"
    if shard.name not in _SHARD_INFO:
        fields = {**plan.fields, "seconds": round(shard.seconds, 1)}
        cells = Path(f"{SHARDS}/{shard.name}/cells")
        # Content unique to this plan, and newer than the marker of an earlier run of the same
        # cells (deleted since): the shard reruns (Snakemake skips an input whose checksum it
        # has seen before, even when it is newer than the output).
        _write_if_changed(cells, shard.cells_file(**plan.fields, planned=time.time_ns()))
        done = Path(f"{SHARDS}/{shard.name}/done")
        if done.exists() and done.stat().st_mtime >= cells.stat().st_mtime:
            later = done.stat().st_mtime + 1
            os.utime(cells, (later, later))
        _SHARD_INFO[shard.name] = fields
    return f"{SHARDS}/{shard.name}/done"


def cell_inputs(cells, root=None):
    return sorted({cell_input(c, root) for c in cells})


def present_inputs(root):
    """Every result file present under ``root``, a stale one through its shard."""
    out = set()
    for path in Path(root).glob("**/*.json"):
        try:
            cell = ex.parse_cell(path.relative_to(root).with_suffix("").as_posix())
        except ValueError:
            out.add(str(path))
            continue
        out.add(cell_input(cell, root))
    return sorted(out)


def shard_info(wildcards):
    """results, fidelity, runs and seconds of a shard: from this run's plan, else (a cluster
    job's Snakemake, which plans nothing) from its cells file's header."""
    from gdir.shards import read_header

    if wildcards.shard not in _SHARD_INFO:
        _SHARD_INFO[wildcards.shard] = read_header(Path(f"{SHARDS}/{wildcards.shard}/cells").read_text())
    return _SHARD_INFO[wildcards.shard]


def shard_priority(wildcards):
    """Longest first, as for cells."""
    return min(int(float(shard_info(wildcards).get("seconds", 1)) * 10), 100000)


def shard_runtime(wildcards):
    """Minutes a shard may take on a cluster: three times its estimate, at least 5."""
    import math

    return max(5, math.ceil(3 * float(shard_info(wildcards).get("seconds", 60)) / 60))


# === Derived outputs' code inputs (provenance, issue 16 item 4) =================================
# (This block is the provenance branch's; the rules above are the cells', the shards' and the planning's.)
#
# A derived output (claims.md, robustness.*, seed_dependence.csv, cells.csv, every figure and
# report page) is stale exactly when the content of a gdir module its command can import has
# changed.  The modules come from the import graph (gdir.sources.import_closure: every `gdir.`
# import anywhere in a module's source, functions' lazy imports included, found with ast), with
# their packages' data files (gdir.sources.package_data: templates, the claims' sentences), and
# their content hash is the cells' (path + NUL + bytes, sha256, 16 hex).  Each rule writes the
# hash it was planned with into a code record beside its outputs (<dir>/code-hash/<name>,
# committed with them); while planning, a rule whose record holds another hash (or none, while
# its outputs exist) reads a stamp newer than its outputs, so it reruns.  Source files are no
# inputs: touching or checking out a module changes no hash and plans nothing.

from gdir.sources import hash_files, import_closure, package_data

#: The modules each kind of derived command imports: entry modules followed through the import
#: graph; `module:f,g` follows only the module level and functions f, g (a `gdir SUBCOMMAND`
#: runs gdir.cli's main and the subcommand's function, not the other subcommands' imports).
DERIVED_CODE = {
    "claims": ("gdir.claims.__main__",),
    "robustness": ("gdir.cli:main,cmd_robustness",),
    "seed_dependence": ("gdir.cli:main,cmd_seed_dependence",),
    "cells_csv": ("gdir.cli:main,cmd_frame",),
    "figures": ("gdir.figures.__main__",),
    "beyond": ("gdir.cli:main,cmd_beyond",),
}
DERIVED_STAMPS = "logs/derived-code-changed"
_DERIVED = {}
_DERIVED_STAMPED = {}


def derived_modules(kind):
    """Repository-relative paths of the gdir modules (and data files) a derived command of
    ``kind`` can import (read)."""
    if kind not in _DERIVED:
        closure = import_closure(DERIVED_CODE[kind])
        _DERIVED[kind] = tuple(sorted({*closure, *package_data(closure)}))
    return _DERIVED[kind]


def derived_code_hash(kind):
    """Content hash of derived_modules(kind) as they are now (a rule's params.code_hash)."""
    key = ("hash", kind)
    if key not in _DERIVED:
        _DERIVED[key] = hash_files(derived_modules(kind))
    return _DERIVED[key]


def code_record(directory, name):
    """The code record of a derived output: the hash of the code that wrote it (one line)."""
    return f"{directory}/code-hash/{name}"


# Each derived rule's shell command ends in `&& printf '%s\n' {params.code_hash} > {output.code}`:
# the record holds the hash the rule was planned with, taken before the command ran, so a module
# edited meanwhile leaves a record that differs from the code now and the output is re-made:
# never a new hash on an output of old code.


def derived_code_inputs(kind, record, *outputs):
    """Input function: [] when ``record`` holds derived_code_hash(kind) (or nothing exists yet),
    else a stamp newer than ``record`` and ``outputs`` (patterns, wildcards filled in)."""

    def inputs(wildcards):
        values = dict(wildcards.items())
        paths = [Path(p.format(**values)) for p in (record, *outputs)]
        current = derived_code_hash(kind)
        try:
            recorded = paths[0].read_text().strip()
        except OSError:
            recorded = None
        existing = [p for p in paths if p.exists()]
        if recorded == current or not existing:
            return []
        # One stamp per job, in a folder of its own: Snakemake lists a folder once while it
        # plans (its inventory), and a file written into an already listed folder reads as missing.
        stamp = Path(DERIVED_STAMPS) / paths[0] / current
        if stamp not in _DERIVED_STAMPED:
            stamp.parent.mkdir(parents=True, exist_ok=True)
            stamp.write_text(f"{paths[0]} holds another hash than {current}; planned at {time.time_ns()}\n")
            _DERIVED_STAMPED[stamp] = True
        newest = max(p.stat().st_mtime for p in existing)
        if stamp.stat().st_mtime <= newest:
            os.utime(stamp, (newest + 1, newest + 1))
        return [str(stamp)]

    return inputs
