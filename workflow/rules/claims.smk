# The claims audit (issue 8 item 5; three layers, issue 25): paper_tables/claims.md (the verdict
# and one table of every claim), paper_tables/claims/ (the full evidence, one page per part of
# the paper) and paper_tables/claims.html (the paper annotated, a page of `snakemake --report`),
# outside `all`.
#
#   snakemake -j2 claims    # computes the results-clean-r100/ cells the claims read, then renders
#
# The clean cells are the Go-Explore-variant cells the claims read (gdir.claims.clean_cell_ids;
# tabular agents and PPO have no quirk).  The audit also reads every result under results/
# (trial 0, the robustness trials and instances that are present).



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
            md="paper_tables/claims.md",
            pages=directory("paper_tables/claims"),
            html=report("paper_tables/claims.html", caption="../report/claims.rst", category="audit"),
            code=code_record("paper_tables", "claims"),
        input:
            paper=claims_paper_files,
            clean=claims_clean_files,
            published=sorted(Path("paper_tables/published").glob("table_*.csv")),
            code=derived_code_inputs("claims", code_record("paper_tables", "claims"), "paper_tables/claims.md"),
        params:
            clean=CLEAN_RESULTS,
            code_hash=derived_code_hash("claims"),
        conda:
            "../envs/gdir.yaml"
        log:
            "logs/claims.log",
        shell:
            "python -m gdir.claims --results results --clean {params.clean} --out {output.md} > {log} 2>&1"
            " || (cat {log}; exit 1) && printf '%s\\n' {params.code_hash} > {output.code}"
