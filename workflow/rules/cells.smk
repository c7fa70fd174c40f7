# One job per cell: results/<env>/<agent>/<replay>/trial-<k>.json, written atomically by gdir.


rule cell:
    output:
        f"{RESULTS}/{{cell}}.json",
    input:
        cell_modules_of,
    params:
        code_hash=cell_code_hash,
        fidelity=FIDELITY,
        runs=RUNS,
    threads: 1
    resources:
        runtime=cell_runtime,
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/cells/{{cell}}{TAG}.log",
    shell:
        "gdir run {wildcards.cell} --out {output} --fidelity {params.fidelity} --runs {params.runs} > {log} 2>&1"

