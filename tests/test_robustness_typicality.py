"""Is the paper's draw typical among the seed and instance draws?  (issue 26)

The robustness report places the paper's first solve run among the draws (its mid-rank
percentile, and whether it lies in their central 95 %) and counts the atypical cells against the
count a random draw gives (each draw in turn against the others).  Tested on synthetic frames of
many cells: a paper value drawn like its seeds is flagged about as often as that null (5 % where
the draws resolve a central 95 %), and one planted at the distribution's extreme is flagged.
Each test also applies its criterion to the first version's rule (the paper's value outside the
IQM's 95 % interval) on the same frame and checks that the old rule fails it: the criterion can
tell the two apart.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from gdir import robustness as rb
from gdir.experiments import parse_cell


def test_percentile_counts_ties_half_and_the_tails_are_exact():
    draws = np.arange(1.0, 21.0)  # 1..20
    assert rb.midrank_percentile(0.5, draws) == 0.0
    assert rb.midrank_percentile(1.0, draws) == 0.025  # tied with the earliest draw: half a rank
    assert rb.midrank_percentile(10.5, draws) == 0.5
    assert rb.midrank_percentile(21.0, draws) == 1.0
    assert rb.midrank_percentile(7.0, np.full(20, 7.0)) == 0.5  # all tied: the middle
    # the central 95 % of 20 draws is their range, a tie with an extreme draw inside
    assert [rb.side(x, draws) for x in (0.5, 1.0, 10.0, 20.0, 20.5)] == ["earlier", None, None, None, "later"]
    # 40 draws: a tie with the earliest one (1/80) is still outside, a value above it is not
    forty = np.arange(1.0, 41.0)
    assert [rb.side(x, forty) for x in (1.0, 1.5, 40.0)] == ["earlier", None, "later"]


def test_the_null_comes_from_the_draws_themselves():
    t = rb.typicality(0.5, np.arange(1.0, 21.0))
    assert t["side"] == "earlier" and t["percentile"] == 0.0
    # 20 distinct draws: the earliest one is below the other 19, the latest above them
    assert (t["null_earlier"], t["null_later"]) == (0.05, 0.05)
    assert t["null_below_5"] == 0.05  # 1 of 20 lies below the 5th percentile of the other 19
    # all tied: no draw can be atypical, whatever the paper's value
    t = rb.typicality(3.0, np.full(20, 3.0))
    assert (t["percentile"], t["side"], t["null_earlier"], t["null_later"]) == (0.5, None, 0.0, 0.0)
    assert rb.typicality(None, np.arange(5.0)) is None


# --- synthetic frames of many cells ---------------------------------------------------------------


def synthetic_report(papers, draws) -> dict:
    """The robustness report of one seed-dependent walled-maze cell per paper value (walled mazes
    have one instance): trial 0 is the paper's value, trials 1..n the cell's row of ``draws``."""
    rows, grid, published = [], [], {}
    for k, (paper, seeds) in enumerate(zip(papers, draws, strict=True)):
        env = f"walled-maze-{10 + k}"
        grid.append((1000 + k, "Go-Explore", parse_cell(f"{env}/go-explore/replay/trial-0")))
        published[(1000 + k, "Go-Explore", "First Solve Run")] = repr(float(paper))
        for trial, f in enumerate([paper, *seeds]):
            rows.append(dict(env_base=env, agent="go-explore", replay=True, instance=1, trial=trial, runs=100,
                             random_draws=800, seed_invariant=False, solve_count=10, first_solve_run_budget=f,
                             solve_rate=0.1, steps_min=40.0))
    return rb.robustness_report(pd.DataFrame(rows), published, seeds=len(draws[0]), instances=0, rows=grid)


def old_rule(report) -> list[bool]:
    """The first version's flag: the paper's value outside the IQM's 95 % interval."""
    return [not e["seeds"]["first_solve"].contains(e["paper"]) for e in report["cells"]]


def new_rule(report) -> list[str | None]:
    return [e["seeds"]["paper"]["side"] for e in report["cells"]]


def _bounds(n: int, p: float) -> tuple[int, int]:
    """The central 99.9 % of Binomial(n, p)."""
    return int(stats.binom.ppf(0.0005, n, p)), int(stats.binom.ppf(0.9995, n, p))


CELLS = 300


@pytest.mark.parametrize(
    ("draws", "law"),
    [
        (39, "continuous"),  # 39 distinct draws resolve the central 95 %: 1/40 each side
        (20, "integer"),  # as the report: 20 draws of first solve runs 1..100, ties, the unsolved at 100
    ],
)
def test_a_paper_value_drawn_like_its_seeds_is_flagged_as_often_as_a_random_draw(draws, law):
    rng = np.random.default_rng(26)
    if law == "continuous":
        sample = rng.lognormal(2.0, 1.0, size=(CELLS, draws + 1))
    else:  # geometric first solve runs with a cell's own rate, unsolved = the budget
        rate = rng.uniform(0.02, 0.5, size=(CELLS, 1))
        sample = np.minimum(rng.geometric(rate, size=(CELLS, draws + 1)), 100).astype(float)
    report = synthetic_report(sample[:, 0], sample[:, 1:])
    t = report["typicality"]["seeds"]
    flagged = sum(s is not None for s in new_rule(report))
    assert t["cells"] == CELLS and t["atypical"] == flagged
    null = t["null_atypical"] / CELLS
    if law == "continuous":
        assert null == pytest.approx(2 / 39)  # each draw against the other 38: 1/39 each side
        lo, hi = _bounds(CELLS, 0.05)
        assert lo <= flagged <= hi  # about 5 % of the cells
    lo, hi = _bounds(CELLS, null)
    assert lo <= flagged <= hi  # as often as the leave-one-out null says
    assert t["p_atypical"] > 0.001 and t["p_earlier"] > 0.001 and t["p_later"] > 0.001
    assert "The paper's seeds are typical" in rb.render_md(report)
    # the old rule flags far more of these ordinary draws than a random draw's rate
    old = sum(old_rule(report))
    assert old > 2 * hi


def test_a_paper_value_planted_at_the_extreme_is_flagged():
    """Draws uniform on [1, 100]; in 40 of 300 cells the paper's value is the distribution's lower
    end (1: earlier than every draw), in 10 its upper end (100); the rest are drawn like the seeds."""
    rng = np.random.default_rng(8)
    sample = rng.uniform(1.0, 100.0, size=(CELLS, 21))
    papers = sample[:, 0].copy()
    papers[:40], papers[40:50] = 1.0, 100.0
    report = synthetic_report(papers, sample[:, 1:])
    sides = new_rule(report)
    assert sides[:40] == ["earlier"] * 40 and sides[40:50] == ["later"] * 10
    assert all(e["seeds"]["paper"]["percentile"] == 0.0 for e in report["cells"][:40])
    # the other cells: flagged at the null's rate (20 distinct draws: 1 in 20 each side, LOO)
    rest = sum(s is not None for s in sides[50:])
    lo, hi = _bounds(CELLS - 50, 0.1)
    assert lo <= rest <= hi
    t = report["typicality"]["seeds"]
    assert t["earlier"] == 40 + sides[50:].count("earlier") and t["null_earlier"] == pytest.approx(CELLS / 20)
    assert t["p_earlier"] < 1e-6 and t["later"] >= 10
    md = rb.render_md(report)
    assert f"The paper's seeds are easier than most in {t['earlier']} of {CELLS} cells" in md
    line = next(ln for ln in md.splitlines() if ln.startswith("| 1000 |"))
    assert line.split(" | ")[9] == "**0 earlier**"
    # the old rule flags the planted cells too, but as many of the ordinary ones: the flag does not
    # single out the planted cells (the new one does, up to the null's rate)
    old = old_rule(report)
    assert all(old[:50])
    assert sum(old[50:]) > 2 * hi
