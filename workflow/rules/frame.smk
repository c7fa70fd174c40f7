# The results frame (gdir.frame): every cached result as one row of paper_tables/cells.csv
# (paper_tables-<tag>/cells.csv from results-<tag>/ under another fidelity or run count).


rule cells_csv:
    output:
        csv=f"{TABLES}/cells.csv",
        code=code_record(TABLES, "cells_csv"),
    input:
        results=lambda wildcards: present_inputs(RESULTS),
        code=derived_code_inputs("cells_csv", code_record(TABLES, "cells_csv"), f"{TABLES}/cells.csv"),
    params:
        results=results_root,
        code_hash=derived_code_hash("cells_csv"),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/cells_csv{TAG}.log",
    shell:
        "gdir frame --results {params.results} --out {output.csv} > {log} 2>&1 || (cat {log}; exit 1)"
        " && printf '%s\\n' {params.code_hash} > {output.code}"
