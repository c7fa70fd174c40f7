# The software of every rule: Python 3.11 and the pinned lock (snakemake --use-conda).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r ../../environment.lock
      - -e ../..
