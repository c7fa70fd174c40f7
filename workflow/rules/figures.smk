# Figures (issue 10): paper_figures/<name>.{png,pdf} from the cached results, and the cells and
# trajectories they need beyond the paper's grid.
from gdir.figures.grid import size_cells


rule size_cells:
    # Walled and unwalled maze N = 10..100, four count-based agents: cells outside `all`'s tables.
    input:
        [result_file(c) for c in size_cells()],
