# The results frame (gdir.frame): every cached result as one row of paper_tables/cells.csv.


rule cells_csv:
    output:
        "paper_tables/cells.csv",
    input:
        results=lambda wildcards: present_inputs("results"),
        code=["gdir/frame.py", "gdir/results.py"],
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/cells_csv.log",
    shell:
        "gdir frame --results results --out {output} > {log} 2>&1"
