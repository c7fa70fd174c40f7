# Cluster run through the SLURM executor plugin (README, "Running on a cluster"):
#   snakemake --profile workflow/profiles/slurm all
# Profile keys mirror Snakemake's command-line flags; a flag on the command line wins.  Nothing
# in the rules is SLURM-specific: packing, resources and the scheduler's settings live here.
# Snakemake also reads the workflow profile profiles/default/, whose keys win over these
# (cores, keep-going, rerun-incomplete, rerun-triggers).
executor: slurm
# Cluster jobs queued or running at once.
jobs: 100
# CPUs of each group job, which runs this many of its cells at a time (profiles/default sets the
# same value; without any, a group asks for one CPU per cell and cannot fit a node).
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
  # Minutes per cell; a group job asks for the sum over the cells it runs one after the other.
  # Discrete cells take 0.1-6 s, classic control 0.2-3 s, plus 2-7 s of Snakemake start each.
  cell:
    runtime: 1
    mem_mb: 1000
  # PPO sets (rule ppo_set, only with --config compute_ppo=true): 3-350 s each, one job each.
  ppo_set:
    runtime: 60
    mem_mb: 2000
# Job packing: one cluster job runs up to 100 cells (about ten minutes), the 39 tables go in one
# job, the gate is one job.  PPO sets are not grouped.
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
