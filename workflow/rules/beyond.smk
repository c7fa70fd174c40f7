# The paper's agents on environments it never tried (issue 15): outside `all`.
#
#   snakemake -j2 beyond
#   snakemake -j2 beyond --config 'extra_envs=[walled-maze-30, corridor-10]'
#
# For each env id of config `extra_envs` (any registered family, a plugin's included), trial 0 of
# every agent row of the paper's per-agent tables that applies (gdir.experiments.beyond_base_cells),
# the seeds 1..robustness_seeds of those whose trial 0 draws random numbers, and trial 0 on
# instances 2..robustness_instances+1 where the environment has them (gdir.experiments.beyond_cells),
# each capped per env id by config `beyond_limits` (the shipped config caps Acrobot's, for its cost;
# a cap on an env a run does not list has no effect; `beyond_limits={acrobot: null}` lifts it).
# The grid is planned in one pass from the trial-0 results present, as the robustness grid is
# (common.smk seed_dependent_beyond_cells), and the missing cells are computed in shards (rule
# shard, reader `beyond` of the planner).  `gdir beyond` renders paper_tables/beyond.{md,tex} and
# paper_figures/beyond.{png,pdf}; it fails, naming the cell, when one is missing (a cell planned
# seed-invariant whose recomputed trial 0 draws random numbers: run the command again).  Without
# extra envs the outputs say so and no result is read.

localrules:
    beyond,
    beyond_outputs,


rule beyond_outputs:
    output:
        md=f"{TABLES}/beyond.md",
        tex=f"{TABLES}/beyond.tex",
        png=report(f"{FIGURES}/beyond.png", caption="../report/beyond.rst", category="beyond the paper"),
        pdf=f"{FIGURES}/beyond.pdf",
        code=code_record(TABLES, "beyond"),
    input:
        cells=beyond_inputs,
        code=derived_code_inputs("beyond", code_record(TABLES, "beyond"), *beyond_files()),
    params:
        results=results_root,
        envs=" ".join(f"--env {e}" for e in EXTRA_ENVS),
        seeds=config["robustness_seeds"],
        instances=config["robustness_instances"],
        limits=" ".join(
            f"--limit {e}={v['seeds']}x{v['instances']}" for e, v in BEYOND_LIMITS.items() if v is not None
        ),
        code_hash=derived_code_hash("beyond"),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/beyond{TAG}.log",
    shell:
        "gdir beyond --results {params.results} {params.envs} --seeds {params.seeds} --instances {params.instances}"
        " {params.limits}"
        " --out-md {output.md} --out-tex {output.tex} --png {output.png} --pdf {output.pdf} > {log} 2>&1"
        " || (cat {log}; exit 1) && printf '%s\\n' {params.code_hash} > {output.code}"


rule beyond:
    # The target: the beyond grid's cells (through beyond_outputs) and its table and figure.
    input:
        beyond_files(),
