# The claims audit (issue 8 item 5): paper_tables/claims.md, outside `all`.
#
#   snakemake -j2 claims    # computes the results-clean-r100/ cells the claims read, then renders
#
# The clean cells are the Go-Explore-variant cells the claims read (gdir.claims.clean_cell_ids;
# tabular agents and PPO have no quirk).  The audit also reads every result under results/
# (trial 0, the robustness trials and instances that are present).

CLEAN_RESULTS = "results-clean-r100"


def claims_clean_files(wildcards):
    from gdir.claims import clean_cell_ids

    return [f"{CLEAN_RESULTS}/{cid}.json" for cid in clean_cell_ids()]


def clean_code_inputs(wildcards):
    """cell_code_inputs (common.smk) for a clean result: stale when made by other code."""
    path = Path(f"{CLEAN_RESULTS}/{wildcards.cell}.json")
    if not path.exists():
        return []
    current = cell_code_hash(wildcards)
    if recorded_code_hash(path) == current:
        return []
    return [code_stamp(current, path)]


def claims_paper_files(wildcards):
    cells = [c for c in ex.discrete_cells() + ex.continuous_cells() + ex.ppo_cells() if wanted(c)]
    present = {str(p) for p in Path("results").glob("**/*.json")}
    return sorted({f"results/{c.id}.json" for c in cells} | present)


def clean_code_inputs(wildcards):
    """Invalidation by content for the clean cells (common.smk: cell_code_inputs)."""
    return stale_code_inputs(Path(f"{CLEAN_RESULTS}/{wildcards.cell}.json"), wildcards)


if RESULTS != CLEAN_RESULTS:

    rule clean_cell:
        # A cell under clean fidelity when the main run is another fidelity (the default).
        output:
            f"{CLEAN_RESULTS}/{{cell}}.json",
        input:
            clean_code_inputs,
        params:
            code_hash=cell_code_hash,
            runs=ex.RUNS,
        wildcard_constraints:
            cell=NON_PPO_CELL_PATTERN,
        threads: 1
        resources:
            runtime=cell_runtime,
        conda:
            "../envs/gdir.yaml"
        log:
            "logs/cells/{cell}-clean-r100.log",
        shell:
            "nice -n 5 gdir run {wildcards.cell} --out {output} --fidelity clean --runs {params.runs} > {log} 2>&1"


if DEFAULT:

    rule claims:
        output:
            "paper_tables/claims.md",
        input:
            paper=claims_paper_files,
            clean=claims_clean_files,
            published=sorted(Path("paper_tables/published").glob("table_*.csv")),
            code="gdir/claims.py",
        params:
            clean=CLEAN_RESULTS,
        conda:
            "../envs/gdir.yaml"
        log:
            "logs/claims.log",
        shell:
            "python -m gdir.claims --results results --clean {params.clean} --out {output} > {log} 2>&1 || (cat {log}; exit 1)"
