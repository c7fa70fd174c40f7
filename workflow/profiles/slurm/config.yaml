# Cluster run through the SLURM executor plugin (pip install snakemake-executor-plugin-slurm).
executor: slurm
jobs: 100
default-resources:
  mem_mb: 2000
  runtime: 30
set-threads:
  cell: 1
