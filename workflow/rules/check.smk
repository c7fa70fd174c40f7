# The regression gate: every published number against the regenerated one (README: "The diff").


rule check:
    output:
        md="paper_tables/diff.md",
        json="paper_tables/diff.json",
    input:
        tables=[f"paper_tables/table_{n:02d}.md" for n in range(1, 40)],
        published=sorted(Path("paper_tables/published").glob("table_*.csv")),
        ledger="paper_tables/deviations.csv",
        expected="paper_tables/expected.json",
        checker="gdir/check.py",
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/check.log",
    shell:
        "gdir check --results results --out-md {output.md} --out-json {output.json} > {log} 2>&1 || (cat {log}; exit 1)"


rule quirks:
    # Not part of `all` (about 25 minutes of CPU): which published cells each quirk changes.
    output:
        md="paper_tables/quirks.md",
        json="paper_tables/quirks.json",
    input:
        results=lambda wildcards: cell_inputs(ex.discrete_cells() + ex.continuous_cells()),
        fidelity="gdir/fidelity.py",
    threads: 2
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/quirks.log",
    shell:
        "gdir quirks --results results --out {output.md} --workers {threads} > {log} 2>&1"
