# Figures (issue 10): paper_figures/<name>.{png,pdf}, rendered from the cached results by
# gdir.figures, each marked for `snakemake --report paper_report.html figures`; the trajectories and the
# beyond-the-paper cells they need are cached targets of their own.  Helpers: figures_common.smk.

rule figures:
    # Every figure and the report's table pages (from the committed results: under a minute),
    # and the claims audit and the robustness report as pages of the report.
    input:
        figure_files(),
        table_html_files(),
        [f"{FIGURES}/pages/{page}.html" for page in ("claims", "robustness")],


rule size_cells:
    # Walled and unwalled maze N = 10..100, four count-based agents: cells outside `all`'s tables.
    input:
        lambda wildcards: cell_inputs(size_cells()),


rule maze_paths:
    # The best solving trajectory of each agent, recomputed through gdir.evaluate (seconds).
    output:
        f"{FIGURES}/data/paths/{{maze}}.json",
    input:
        path_modules,
    params:
        code_hash=path_code_hash,
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/paths_{maze}.log",
    shell:
        "python -m gdir.figures paths {wildcards.maze} --out {output} > {log} 2>&1"


rule figure_maze:
    output:
        png=report(f"{FIGURES}/maze_{{maze}}.png", caption="../report/maze.rst", category="discrete", subcategory="mazes"),
        pdf=f"{FIGURES}/maze_{{maze}}.pdf",
    input:
        FIGURE_CODE,
        "gdir/envs/maze.py",
        paths=f"{FIGURES}/data/paths/{{maze}}.json",
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/maze_{maze}.log",
    shell:
        "python -m gdir.figures render maze_{wildcards.maze} --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_steps:
    output:
        png=report(f"{FIGURES}/steps_{{group}}.png", caption="../report/steps.rst", category="{group}", subcategory="run by run"),
        pdf=f"{FIGURES}/steps_{{group}}.pdf",
    input:
        run_figure_inputs,
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/steps_{group}.log",
    shell:
        "python -m gdir.figures render steps_{wildcards.group} --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_solves:
    output:
        png=report(f"{FIGURES}/solves_{{group}}.png", caption="../report/solves.rst", category="{group}", subcategory="run by run"),
        pdf=f"{FIGURES}/solves_{{group}}.pdf",
    input:
        run_figure_inputs,
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/solves_{group}.log",
    shell:
        "python -m gdir.figures render solves_{wildcards.group} --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_ablation:
    output:
        png=report(f"{FIGURES}/ablation_random_range.png", caption="../report/ablation.rst", category="ablations"),
        pdf=f"{FIGURES}/ablation_random_range.pdf",
    input:
        FIGURE_CODE,
        lambda wildcards: cell_inputs(ex.table_cells(4)),
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/ablation_random_range.log",
    shell:
        "python -m gdir.figures render ablation_random_range --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_replay:
    output:
        png=report(f"{FIGURES}/replay_paired.png", caption="../report/replay.rst", category="ablations"),
        pdf=f"{FIGURES}/replay_paired.pdf",
    input:
        FIGURE_CODE,
        lambda wildcards: cell_inputs(ex.table_cells(5)),
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/replay_paired.log",
    shell:
        "python -m gdir.figures render replay_paired --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_ppo:
    output:
        png=report(f"{FIGURES}/ppo_sets.png", caption="../report/ppo.rst", category="continuous", subcategory="PPO"),
        pdf=f"{FIGURES}/ppo_sets.pdf",
    input:
        FIGURE_CODE,
        "gdir/check.py",
        "paper_tables/published/table_36.csv",
        "paper_tables/published/table_39.csv",
        [result_file(c) for c in ex.ppo_cells() if wanted(c)],
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/ppo_sets.log",
    shell:
        "python -m gdir.figures render ppo_sets --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_robustness:
    # Reads every cached result: the robustness cells are whatever trials and instances exist.
    output:
        png=report(f"{FIGURES}/robustness.png", caption="../report/robustness.rst", category="robustness"),
        pdf=f"{FIGURES}/robustness.pdf",
    input:
        FIGURE_CODE,
        lambda wildcards: present_inputs(RESULTS),
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/robustness.log",
    shell:
        "python -m gdir.figures render robustness --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule figure_sizes:
    output:
        png=report(f"{FIGURES}/beyond_sizes.png", caption="../report/sizes.rst", category="robustness"),
        pdf=f"{FIGURES}/beyond_sizes.pdf",
    input:
        FIGURE_CODE,
        "gdir/figures/paths.py",
        lambda wildcards: cell_inputs(size_cells()),
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/beyond_sizes.log",
    shell:
        "python -m gdir.figures render beyond_sizes --png {output.png} --pdf {output.pdf} > {log} 2>&1"


rule table_html:
    # The report shows HTML inline: each rendered table as a page of its own.
    output:
        report(f"{FIGURES}/tables/table_{{nn}}.html", caption="../report/table.rst", category=table_category, subcategory="tables"),
    input:
        md=f"{TABLES}/table_{{nn}}.md",
        code="gdir/figures/report.py",
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/table_{nn}.log",
    shell:
        "python -m gdir.figures table-html {input.md} --out {output} > {log} 2>&1"


rule page_html:
    # The claims audit and the robustness report (paper_tables/{claims,robustness}.md) as pages of the report.
    output:
        report(f"{FIGURES}/pages/{{page}}.html", caption="../report/page.rst", category="audit"),
    input:
        md="paper_tables/{page}.md",
        code="gdir/figures/report.py",
    wildcard_constraints:
        page="claims|robustness",
    conda:
        "../envs/gdir.yaml"
    log:
        "logs/figures/page_{page}.log",
    shell:
        "python -m gdir.figures table-html {input.md} --out {output} > {log} 2>&1"
