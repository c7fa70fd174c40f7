# What a user may change.  The defaults reproduce the paper.
# Tables to render (1-39).
tables: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39]
# Runs (episodes) per cell; the paper uses 100.  Other values write results-<tag>/ and paper_tables-<tag>/.
runs: 100
# paper (the authors' behaviour), clean (the algorithm as the text describes it) or paper-without:QUIRK[,QUIRK].
fidelity: paper
# Extra trials (seeds k*100+i, k = 1..N) of every discrete Go-Explore-variant cell, for the robustness study.
robustness_trials: 0
# Compute PPO sets that are not in results/ yet (hours of CPU).  When false, Tables 3, 36 and 39
# show the sets that have landed and '?' for the others.
compute_ppo: false
