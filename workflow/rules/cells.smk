# One job per cell: results/<env>/<agent>/<replay>/trial-<k>.json, written atomically by gdir.


rule cell:
    output:
        f"{RESULTS}/{{cell}}.json",
    input:
        cell_staleness,
    params:
        code_hash=cell_code_hash,
        fidelity=FIDELITY,
        runs=RUNS,
    threads: 1
    resources:
        runtime=cell_runtime,
    log:
        f"logs/cells/{{cell}}{TAG}.log",
    shell:
        "gdir run {wildcards.cell} --out {output} --fidelity {params.fidelity} --runs {params.runs} > {log} 2>&1"


rule stale_flag:
    output:
        temp(".stale/{results}/{cell}.flag"),
    log:
        "logs/stale/{results}/{cell}.log",
    shell:
        "touch {output} 2> {log}"
