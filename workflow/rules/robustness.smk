# The robustness study (issue 8): the paper's cells over other seeds and environment instances.
#
#   snakemake -j2 robustness                      # robustness.{md,tex,json} (computes missing cells)
#   snakemake -j2 robustness --config robustness_seeds=50 robustness_instances=50
#
# Which cells get extra seeds depends on data: a cell whose trial-0 runs consumed no random
# draw cannot depend on its seed (gdir.experiments.seed_invariant).  The grid is planned from the
# trial-0 results present when Snakemake plans (common.smk seed_dependent_base_cells, as code
# hashes are), so one plan holds every cell and the cells travel in shards; the seed_dependence
# rule writes the verdicts of the recomputed trial-0 results and fails when a cell planned
# seed-invariant turned seed-dependent (its seeds were not planned: run the command again).

localrules:
    seed_dependence,
    robustness,


rule seed_dependence:
    output:
        csv=f"{TABLES}/seed_dependence.csv",
        code=code_record(TABLES, "seed_dependence"),
    input:
        cells=seed_dependence_inputs,
        code=derived_code_inputs("seed_dependence", code_record(TABLES, "seed_dependence"), f"{TABLES}/seed_dependence.csv"),
    params:
        results=results_root,
        planned=PLANNED_VERDICTS,
        code_hash=derived_code_hash("seed_dependence"),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/seed_dependence{TAG}.log",
    shell:
        "gdir seed-dependence --results {params.results} --out {output.csv} --planned {params.planned} > {log} 2>&1"
        " || (cat {log}; exit 1) && printf '%s\\n' {params.code_hash} > {output.code}"


rule robustness:
    output:
        md=f"{TABLES}/robustness.md",
        tex=f"{TABLES}/robustness.tex",
        json=f"{TABLES}/robustness.json",
        code=code_record(TABLES, "robustness"),
    input:
        cells=robustness_inputs,
        verdicts=f"{TABLES}/seed_dependence.csv",
        code=derived_code_inputs(
            "robustness", code_record(TABLES, "robustness"), *(f"{TABLES}/robustness.{x}" for x in ("md", "tex", "json"))
        ),
    params:
        results=results_root,
        seeds=config["robustness_seeds"],
        instances=config["robustness_instances"],
        code_hash=derived_code_hash("robustness"),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/robustness{TAG}.log",
    shell:
        "gdir robustness --results {params.results} --seeds {params.seeds} --instances {params.instances}"
        " --out-md {output.md} --out-tex {output.tex} --out-json {output.json} > {log} 2>&1 || (cat {log}; exit 1)"
        " && printf '%s\\n' {params.code_hash} > {output.code}"
