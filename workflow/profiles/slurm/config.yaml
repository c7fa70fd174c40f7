# Cluster run through the SLURM executor plugin (README, "Running on a cluster"):
#   snakemake --profile workflow/profiles/slurm all
# Profile keys mirror Snakemake's command-line flags; a flag on the command line wins.  Nothing
# in the rules is SLURM-specific: packing, resources and the scheduler's settings live here.
# Snakemake also reads the workflow profile profiles/default/, whose keys win over these
# (cores, keep-going, rerun-incomplete, rerun-triggers).
executor: slurm
# Cluster jobs queued or running at once.
jobs: 100
# CPUs of each group job, which runs this many of its jobs at a time (profiles/default sets the
# same value; without any, a group asks for one CPU per job and cannot fit a node).
cores: 2
latency-wait: 60
# A failed cluster job is resubmitted once (a node failure, a preemption) before Snakemake gives up.
retries: 1
rerun-incomplete: true
default-resources:
  runtime: 10
  mem_mb: 1000
  cpus_per_task: 1
  # A real site: set the account and partition here, or on the command line:
  #   --default-resources slurm_account=myproject slurm_partition=short
  # slurm_account: myproject
  # slurm_partition: short
set-resources:
  # The cells a target needs go in shards (rule shard: one job, one `gdir run-many`, many cells;
  # README "Regenerating"), one CPU each; a shard asks for three times its estimated CPU time
  # (at least 5 minutes: workflow/rules/common.smk shard_runtime).  Its size is the workflow's
  # `shard_seconds` (workflow/config.yaml, 120: about 30 shards for the paper's grid, 100 for the
  # robustness grid); a job pays the Snakemake starts of the plugin once (seconds), so larger
  # shards (`--config shard_seconds=600`) mean fewer jobs, smaller ones more parallel jobs.
  shard:
    mem_mb: 1000
  # A result file named as a target (rule cell): minutes per cell; a group job asks for the sum
  # over the cells it runs one after the other; each pays the plugin's Snakemake starts.
  cell:
    runtime: 1
    mem_mb: 1000
  # PPO sets (rule ppo_set, only with --config compute_ppo=true): 3-350 s each, one job each.
  ppo_set:
    runtime: 60
    mem_mb: 2000
# Job packing: result files named as targets go up to 100 per group job, the 39 tables in one
# job, the gate is one job.  Shards and PPO sets are not grouped (each is a job of its own);
# the robustness verdicts and report render where Snakemake runs (localrules, seconds).
groups:
  cell: cells
  table: tables
group-components:
  cells: 100
  tables: 39
# Job status from squeue: needs no accounting database (slurmdbd), only the cluster's
# MinJobAge >= 3 x slurm-init-seconds-before-status-checks (300 s by default, 600 s in
# tests/cluster/start-slurm.sh); otherwise the plugin falls back to sacct, which fails
# without accounting, and Snakemake waits forever.  A site with accounting may use sacct.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
