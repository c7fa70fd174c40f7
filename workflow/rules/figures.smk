# Figures (issue 10): paper_figures/<name>.{png,pdf}, rendered from the cached results by
# gdir.figures, each marked for `snakemake --report paper_report.html figures`; the trajectories and the
# beyond-the-paper cells they need are cached targets of their own.  Helpers: figures_common.smk.
#
# Under another fidelity or run count (`--config fidelity=clean`) every figure reads results-<tag>/
# and paper_tables-<tag>/ and is written under paper_figures-<tag>/ (FIGURES): never paper_figures/.
# Code inputs: the content hash of every gdir module `python -m gdir.figures` can import
# (common.smk, derived_code_inputs), recorded in paper_figures*/code-hash/<name>.

rule figures:
    # Every figure and the report's table pages (from the committed results: under a minute),
    # and the claims audit, the annotated paper and the robustness report as pages of the report.
    input:
        figure_files(),
        table_html_files(),
        [f"{FIGURES}/pages/{page}.html" for page in ("claims", "robustness")],
        # the paper annotated with the claims' verdicts (workflow/rules/claims.smk)
        ["paper_tables/claims.html"] if DEFAULT else [],
        # with config extra_envs: the beyond table, figure and page (workflow/rules/beyond.smk)
        beyond_report_files(),


rule size_cells:
    # Walled and unwalled maze N = 10..100, four count-based agents: cells outside `all`'s tables.
    input:
        lambda wildcards: cell_inputs(size_cells()),


_code, _record = figure_code("paths_{maze}", f"{FIGURES}/data/paths/{{maze}}.json")


rule maze_paths:
    # The best solving trajectory of each agent, recomputed through gdir.evaluate (seconds).
    output:
        json=f"{FIGURES}/data/paths/{{maze}}.json",
        code=_record,
    input:
        code=_code,
    params:
        code_hash=derived_code_hash("figures"),
        fidelity=lambda wildcards: FIDELITY,  # functions: the linter reads "paper" as a path prefix
        runs=RUNS,
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/figures{TAG}/paths_{{maze}}.log",
    shell:
        "python -m gdir.figures paths {wildcards.maze} --fidelity {params.fidelity} --runs {params.runs}"
        " --out {output.json} > {log} 2>&1 && printf '%s\\n' {params.code_hash} > {output.code}"


_code, _record = figure_code("maze_{maze}", f"{FIGURES}/maze_{{maze}}.png", f"{FIGURES}/maze_{{maze}}.pdf")


rule figure_maze:
    output:
        png=report(f"{FIGURES}/maze_{{maze}}.png", caption="../report/maze.rst", category="discrete", subcategory="mazes"),
        pdf=f"{FIGURES}/maze_{{maze}}.pdf",
        code=_record,
    input:
        paths=f"{FIGURES}/data/paths/{{maze}}.json",
        code=_code,
    params:
        code_hash=derived_code_hash("figures"),
        paths=lambda wildcards, input: os.path.dirname(input.paths),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/figures{TAG}/maze_{{maze}}.log",
    shell:
        "python -m gdir.figures render maze_{wildcards.maze} --paths {params.paths} --png {output.png} --pdf {output.pdf}"
        " > {log} 2>&1 && printf '%s\\n' {params.code_hash} > {output.code}"


#: The figures drawn from results (and the published tables):
#: rule -> (figure name, caption, report category, subcategory, inputs besides the code).
RESULT_FIGURES = {
    "figure_steps": ("steps_{group}", "steps.rst", "{group}", "run by run", run_figure_inputs),
    "figure_solves": ("solves_{group}", "solves.rst", "{group}", "run by run", run_figure_inputs),
    "figure_ablation": (
        "ablation_random_range", "ablation.rst", "ablations", None, lambda wildcards: cell_inputs(ex.table_cells(4))
    ),
    "figure_replay": (
        "replay_paired", "replay.rst", "ablations", None, lambda wildcards: cell_inputs(ex.table_cells(5))
    ),
    "figure_ppo": (
        "ppo_sets",
        "ppo.rst",
        "continuous",
        "PPO",
        ["paper_tables/published/table_36.csv", "paper_tables/published/table_39.csv"]
        + [result_file(c) for c in ex.ppo_cells() if wanted(c)],
    ),
    # Reads every cached result: the robustness cells are whatever trials and instances exist.
    "figure_robustness": (
        "robustness",
        "robustness.rst",
        "robustness",
        None,
        lambda wildcards: ["paper_tables/published/table_36.csv", "paper_tables/published/table_39.csv"]
        + present_inputs(RESULTS),
    ),
    "figure_sizes": ("beyond_sizes", "sizes.rst", "robustness", None, lambda wildcards: cell_inputs(size_cells())),
}

for _rule, (_name, _caption, _category, _sub, _inputs) in RESULT_FIGURES.items():
    _code, _record = figure_code(_name, f"{FIGURES}/{_name}.png", f"{FIGURES}/{_name}.pdf")

    rule:
        name:
            _rule
        output:
            png=report(f"{FIGURES}/{_name}.png", caption=f"../report/{_caption}", category=_category, subcategory=_sub),
            pdf=f"{FIGURES}/{_name}.pdf",
            code=_record,
        input:
            results=_inputs,
            code=_code,
        params:
            code_hash=derived_code_hash("figures"),
            results=results_root,
            figure=_name,
        conda:
            "../envs/gdir.yaml"
        log:
            f"logs/figures{TAG}/{_name}.log",
        shell:
            "python -m gdir.figures render {params.figure} --results {params.results} --png {output.png} --pdf {output.pdf}"
            " > {log} 2>&1 && printf '%s\\n' {params.code_hash} > {output.code}"


_code, _record = figure_code("table_{nn}.html", f"{FIGURES}/tables/table_{{nn}}.html")


rule table_html:
    # The report shows HTML inline: each rendered table as a page of its own.
    output:
        html=report(f"{FIGURES}/tables/table_{{nn}}.html", caption="../report/table.rst", category=table_category, subcategory="tables"),
        code=_record,
    input:
        md=f"{TABLES}/table_{{nn}}.md",
        code=_code,
    params:
        code_hash=derived_code_hash("figures"),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/figures{TAG}/table_{{nn}}.log",
    shell:
        "python -m gdir.figures table-html {input.md} --out {output.html} > {log} 2>&1"
        " && printf '%s\\n' {params.code_hash} > {output.code}"


_code, _record = figure_code("page_{page}.html", f"{FIGURES}/pages/{{page}}.html")


rule page_html:
    # The claims audit, the robustness report and the beyond report as pages of the report.
    output:
        html=report(f"{FIGURES}/pages/{{page}}.html", caption="../report/page.rst", category="audit"),
        code=_record,
    input:
        md=page_md,
        code=_code,
    params:
        code_hash=derived_code_hash("figures"),
    wildcard_constraints:
        page="claims|robustness|beyond",
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/figures{TAG}/page_{{page}}.log",
    shell:
        "python -m gdir.figures table-html {input.md} --out {output.html} > {log} 2>&1"
        " && printf '%s\\n' {params.code_hash} > {output.code}"
