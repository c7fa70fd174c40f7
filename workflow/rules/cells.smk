# Cells: results/<env>/<agent>/<replay>/trial-<k>.json, written atomically by gdir.
#
# Targets that read many cells (tables, robustness, claims, quirks, figures) compute the missing
# ones in shards (rule `shard`: one `gdir run-many` for many cells; which cells share a shard:
# gdir/shards.py, workflow/rules/common.smk cell_input).  A result file named as a target is a
# job of its own (rule `cell`).
#
# PPO sets (hours of CPU each) have a rule of their own, `ppo_set`, which exists only with
# `--config compute_ppo=true`.  Otherwise no rule can make a PPO result: the committed sets are
# plain input files of the tables, and `--forcerun cell`, `--forceall` or a kill can neither
# recompute nor delete them.


rule cell:
    output:
        f"{RESULTS}/{{cell}}.json",
    input:
        cell_code_inputs,
    params:
        code_hash=cell_code_hash,
        fidelity=FIDELITY,
        runs=RUNS,
    wildcard_constraints:
        cell=NON_PPO_CELL_PATTERN,
    priority: cell_priority
    threads: 1
    resources:
        runtime=cell_runtime,
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/cells/{{cell}}{TAG}.log",
    shell:
        "gdir run {wildcards.cell} --out {output} --fidelity {params.fidelity} --runs {params.runs} > {log} 2>&1"


rule shard:
    # Cells a target needs, computed by one process; each result is written as soon as its cell
    # finishes.  The output is a marker, not the results: a failed or cancelled shard keeps the
    # cells it finished (Snakemake removes a failed job's outputs), and the next run plans a new
    # shard of those still missing.  The cells file is written while planning.
    output:
        f"{SHARDS}/{{shard}}/done",
    input:
        f"{SHARDS}/{{shard}}/cells",
    params:
        results=lambda wildcards: shard_info(wildcards)["results"],
        fidelity=lambda wildcards: shard_info(wildcards)["fidelity"],
        runs=lambda wildcards: shard_info(wildcards)["runs"],
    wildcard_constraints:
        shard=SHARD_PATTERN,
    priority: shard_priority
    threads: 1
    resources:
        runtime=shard_runtime,
    conda:
        "../envs/gdir.yaml"
    log:
        f"{SHARDS}/{{shard}}/log",
    shell:
        "gdir run-many --from {input} --results {params.results} --fidelity {params.fidelity} --runs {params.runs}"
        " --done {output} > {log} 2>&1"


if config["compute_ppo"]:

    rule ppo_set:
        output:
            f"{RESULTS}/{{cell}}.json",
        input:
            cell_code_inputs,
        params:
            code_hash=cell_code_hash,
            fidelity=FIDELITY,
            runs=RUNS,
        wildcard_constraints:
            cell=PPO_CELL_PATTERN,
        threads: 1
        resources:
            runtime=cell_runtime,
        conda:
            "../envs/gdir.yaml"
        log:
            f"logs/cells/{{cell}}{TAG}.log",
        shell:
            "gdir run {wildcards.cell} --out {output} --fidelity {params.fidelity} --runs {params.runs} > {log} 2>&1"
