# One job per table: paper_tables/table_NN.md and .tex from the cached cells it reads.


rule table:
    output:
        md=f"{TABLES}/table_{{nn}}.md",
        tex=f"{TABLES}/table_{{nn}}.tex",
    input:
        table_inputs,
    params:
        results=RESULTS,
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/tables/table_{{nn}}{TAG}.log",
    shell:
        "gdir table {wildcards.nn} --results {params.results} --out-md {output.md} --out-tex {output.tex} > {log} 2>&1 || (cat {log}; exit 1)"
