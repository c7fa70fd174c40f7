# How good must the guide be? (issue 24): the paper's three GDIR agents under displaced, noisy,
# perfect and inverted guides.  Outside `all`.
#
#   snakemake -j2 guides
#   snakemake -j2 guides --config 'guides_envs=[walled-maze-10]' 'guides=[offset-4, noise-30]'
#
# For each env id of config `guides_envs` (any discrete env id, a plugin's included), each GDIR
# agent (replay on) and each guide of config `guides` that applies to it (gdir.guides.applies;
# a user's guide through the entry-point group gdir.guides), the draws of the robustness grid:
# trials 0..robustness_seeds on the plain instance and trial 0 on instances 2..robustness_instances+1,
# each capped per env id by config `guides_limits` (as beyond_limits caps the beyond grid).  Every
# draw has its two references: the exact guide, which is the paper's GDIR cell, and no guide, the
# paper's twin (the same cell ids as the tables' and the robustness grid's, computed once).  The
# missing cells are computed in shards (rule shard, reader `guides` of the planner; common.smk
# guides_grid).  `gdir guides` renders paper_tables/guides.{md,tex} and paper_figures/guides.{png,pdf}
# (gdir/guide_study.py) and fails, naming the cells, when one is missing.  Options other than the
# shipped config's write paper_tables-guides-<digest>/ and paper_figures-guides-<digest>/.

localrules:
    guides,
    guides_outputs,


rule guides_outputs:
    output:
        md=f"{TABLES}{GUIDES_TAG}/guides.md",
        tex=f"{TABLES}{GUIDES_TAG}/guides.tex",
        png=report(f"{FIGURES}{GUIDES_TAG}/guides.png", caption="../report/guides.rst", category="guides"),
        pdf=f"{FIGURES}{GUIDES_TAG}/guides.pdf",
        code=code_record(f"{TABLES}{GUIDES_TAG}", "guides"),
    input:
        cells=guides_inputs,
        code=derived_code_inputs("guides", code_record(f"{TABLES}{GUIDES_TAG}", "guides"), *guides_files()),
    params:
        results=results_root,
        envs=" ".join(f"--env {e}" for e in GUIDES_ENVS),
        guides=" ".join(f"--guide {g}" for g in GUIDES),
        seeds=config["robustness_seeds"],
        instances=config["robustness_instances"],
        limits=" ".join(
            f"--limit {e}={v['seeds']}x{v['instances']}" for e, v in GUIDES_LIMITS.items() if v is not None
        ),
        code_hash=derived_code_hash("guides"),
    conda:
        "../envs/gdir.yaml"
    log:
        f"logs/guides{TAG}{GUIDES_TAG}.log",
    shell:
        "gdir guides --results {params.results} {params.envs} {params.guides} --seeds {params.seeds}"
        " --instances {params.instances} {params.limits}"
        " --out-md {output.md} --out-tex {output.tex} --png {output.png} --pdf {output.pdf} > {log} 2>&1"
        " || (cat {log}; exit 1) && printf '%s\\n' {params.code_hash} > {output.code}"


rule guides:
    # The target: the guide study's cells (through guides_outputs), its table and figure, and with
    # the shipped config its page of the report (rule page_html, workflow/rules/figures.smk).
    input:
        guides_files(),
        [] if GUIDES_TAG else [f"{FIGURES}/pages/guides.html"],
