# One job per cell: results/<env>/<agent>/<replay>/trial-<k>.json, written atomically by gdir.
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
