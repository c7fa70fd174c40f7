# The GDIR reproduction: every cell of Tables 8-39 cached as results/<cell>.json, every table
# rendered under paper_tables/, every number checked against the paper.
#
#   snakemake -j2 all                          # render all 39 tables and the diff (from cache)
#   snakemake paper_tables/table_16.md         # one table, computing only the cells it needs
#   snakemake -j2 all --forceall               # recompute everything
#   snakemake -j2 all --config compute_ppo=true  # also compute PPO sets not yet in results/
#   snakemake -j2 figures                      # every figure under paper_figures/ (from cache)
#   snakemake --report paper_report.html figures  # the browsable report: every figure and table
#   snakemake -j2 beyond --config 'extra_envs=[walled-maze-30]'  # the paper's agents on other environments

from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "workflow/config.yaml"


# `--config compute_ppo=true` arrives as the string "true" (Snakemake reads only True/False as booleans).
for _key in ("compute_ppo",):
    if isinstance(config.get(_key), str) and config[_key].lower() in ("true", "false"):
        config[_key] = config[_key].lower() == "true"
# `--config 'beyond_limits={acrobot: {seeds: 2, instances: 2}}'` arrives with strings inside a
# mapping ("2"; "null" for a lifted limit): read them as YAML would.
for _env, _limit in (config.get("beyond_limits") or {}).items():
    if isinstance(_limit, str) and _limit.lower() in ("null", "none", "~", ""):
        config["beyond_limits"][_env] = None
    elif isinstance(_limit, dict):
        config["beyond_limits"][_env] = {k: int(v) if isinstance(v, str) and v.isdigit() else v for k, v in _limit.items()}

validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/cells.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/check.smk"
include: "workflow/rules/frame.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/figures_common.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/beyond.smk"


report: "workflow/report/workflow.rst"


rule all:
    default_target: True
    input:
        all_targets(),
