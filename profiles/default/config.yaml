# The workflow profile Snakemake reads by itself (profiles/default/ beside the Snakefile):
# `snakemake all` runs on two cores and resumes jobs a kill left incomplete.  Snakemake says so
# on its first line ("Using workflow specific profile profiles/default ...").
# `--workflow-profile none` ignores it; a `--profile` (e.g. workflow/profiles/slurm) is merged
# under it, key by key.
cores: 2
keep-going: false
printshellcmds: false
rerun-incomplete: true
# A cell is stale when its result records another code hash than the modules it depends on
# (workflow/rules/common.smk: cell_code_inputs), not when a file is newer; Snakemake's
# metadata triggers (params, input, code, software-env) depend on what .snakemake/ happens
# to hold, so a fresh clone and a long-used checkout would plan differently.
rerun-triggers: mtime
# Independent jobs, longest first (rule cell's priority): the greedy scheduler is enough and
# costs less per job than the ILP one.
scheduler: greedy
