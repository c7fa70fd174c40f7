# What a user may change.  The defaults reproduce the paper.
# Tables to render (1-39).
tables: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39]
# Runs (episodes) per cell; the paper uses 100.  Other values write results-<tag>/ and paper_tables-<tag>/.
runs: 100
# paper (the authors' behaviour), clean (the algorithm as the text describes it) or paper-without:QUIRK[,QUIRK].
fidelity: paper
# The robustness study (`snakemake -j2 robustness`, outside `all`): trials 1..robustness_seeds
# (run i of trial k seeded with k*100+i) of every paper cell that draws random numbers, and
# instances 2..robustness_instances+1 of the unwalled mazes, Cart Pole and Mountain Car.
robustness_seeds: 20
robustness_instances: 20
# Cells a target needs are computed in shards: one job (`gdir run-many`) for cells of about this
# many CPU seconds together (README, "Regenerating"); a single result file is a job of its own.
shard_seconds: 120
# Compute PPO sets that are not in results/ yet (hours of CPU).  When false, Tables 3, 36 and 39
# show the sets that have landed and '?' for the others.
compute_ppo: false
# Environments beyond the paper (`snakemake -j2 beyond`): env ids of any registered family,
# including a plugin's (entry-point group `gdir.envs`; `gdir envs` lists them), e.g.
# [walled-maze-30, hanoi-4].  They get every agent row of the paper that applies, with the
# robustness grid's seeds and instances; no paper cell, table or check changes.
extra_envs: [minigrid-doorkey-8x8, minigrid-fourrooms, minigrid-multiroom-n4-s5, frozenlake-8x8, acrobot]
# Per extra env id, caps on those seeds and instances: the env's grid uses
# min(robustness_seeds, seeds) and min(robustness_instances, instances); a cap on an env not in
# extra_envs has no effect (an unknown id is an error); `--config 'beyond_limits={acrobot: null}'` lifts one.
# Acrobot: its cells are costly (measured ~16 s per cell in `gdir run-many`, 4.8-42 s by agent;
# its full 20-seed, 20-instance grid would be ~2.3 CPU-hours), the discrete envs' ~0.1 s.
beyond_limits: {acrobot: {seeds: 3, instances: 3}}
