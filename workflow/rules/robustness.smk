# The robustness study (issue 8): the paper's cells over other seeds and environment instances.
#
#   snakemake -j2 robustness                      # robustness.{md,tex,json} (computes missing cells)
#   snakemake -j2 robustness --config robustness_seeds=50 robustness_instances=50
#
# Which cells get extra seeds depends on data: a cell whose trial-0 runs consumed no random
# draw cannot depend on its seed (gdir.experiments.seed_invariant).  The checkpoint writes that
# verdict for every base cell from its trial-0 result; the grid is planned from it.


checkpoint seed_dependence:
    output:
        f"{TABLES}/seed_dependence.csv",
    input:
        [result_file(c) for c in ex.robustness_base_cells()],
    params:
        results=results_root,
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/seed_dependence{TAG}.log",
    shell:
        "gdir seed-dependence --results {params.results} --out {output} > {log} 2>&1 || (cat {log}; exit 1)"


rule robustness:
    output:
        md=f"{TABLES}/robustness.md",
        tex=f"{TABLES}/robustness.tex",
        json=f"{TABLES}/robustness.json",
    input:
        cells=robustness_cell_files,
        verdicts=f"{TABLES}/seed_dependence.csv",
        code="gdir/robustness.py",
    params:
        results=RESULTS,
        seeds=config["robustness_seeds"],
        instances=config["robustness_instances"],
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/robustness{TAG}.log",
    shell:
        "gdir robustness --results {params.results} --seeds {params.seeds} --instances {params.instances}"
        " --out-md {output.md} --out-tex {output.tex} --out-json {output.json} > {log} 2>&1 || (cat {log}; exit 1)"
