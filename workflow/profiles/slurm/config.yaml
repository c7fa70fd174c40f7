# Cluster run through the SLURM executor plugin (README, "Running on a cluster"):
#   snakemake --profile workflow/profiles/slurm all
# Profile keys mirror Snakemake's command-line flags.  Nothing in the rules is SLURM-specific:
# packing, resources and the scheduler's settings all live here.
executor: slurm
# Cluster jobs in the queue at once.
jobs: 100
# CPUs each cluster job may use: a group job runs its cells one after the other on one CPU
# (without this a group asks for one CPU per component and can never fit a small node).
cores: 1
latency-wait: 60
retries: 1
rerun-incomplete: true
keep-going: true
printshellcmds: false
default-resources:
  runtime: 10
  mem_mb: 1000
  cpus_per_task: 1
  # A real site: uncomment and set (or pass --default-resources slurm_account=... slurm_partition=...).
  # slurm_account: myproject
  # slurm_partition: short
set-resources:
  # Minutes per cell (a group's request is the sum over its cells): discrete cells take about
  # 0.5 s, classic-control cells 0.2-2.5 s.
  cell:
    runtime: 1
    mem_mb: 1000
# Job packing: one cluster job runs up to 100 cells one after the other (each pays a Snakemake
# start inside the job, 2-5 s, so a group runs several minutes), and the 39 tables go in one
# job.  PPO sets (rule ppo_set, with --config compute_ppo=true) are not grouped: one job each.
groups:
  cell: cells
  table: tables
group-components:
  cells: 100
  tables: 39
# Accounting (slurmdbd) is not required: job status comes from squeue, which needs the
# cluster's MinJobAge >= 3 x slurm-init-seconds-before-status-checks (tests/cluster/start-slurm.sh).
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
