"""rliable statistics of the robustness study: hand-computed values, rliable itself, a toy report."""

from __future__ import annotations

import inspect
import zlib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gdir import robustness as rb


def test_iqm_hand_computed():
    # 8 values: the 25% trimmed mean drops the 2 lowest and the 2 highest: (3+4+5+6)/4
    assert rb.iqm_batch(np.array([[8, 1, 7, 2, 6, 3, 5, 4]], dtype=float))[0] == 4.5
    # 20 values 1..20: drop 5 each side, mean of 6..15
    assert rb.interval(np.arange(1, 21), "iqm", "x").value == 10.5
    assert rb.interval(np.full(20, 7.0), "iqm", "c") == rb.Estimate(7.0, 7.0, 7.0, 20)


def test_probability_of_improvement_hand_computed():
    x, y = np.array([3.0, 4.0]), np.array([1.0, 2.0])
    assert rb.probability_of_improvement(x, y, "a").value == 1.0
    assert rb.probability_of_improvement(y, x, "b").value == 0.0
    assert rb.probability_of_improvement(x, x, "c").value == 0.5
    # pairs (1,2) (1,2) (3,2) (3,2): two wins of four
    assert rb.probability_of_improvement(np.array([1.0, 3.0]), np.array([2.0, 2.0]), "d").value == 0.5
    # a tie counts half: x=[2,3] vs y=[2,1]: 2>2 no (tie .5), 2>1, 3>2, 3>1 -> 3.5/4
    assert rb.probability_of_improvement(np.array([2.0, 3.0]), np.array([2.0, 1.0]), "e").value == 0.875


def test_intervals_equal_rliable():
    """Our vectorised bootstrap gives rliable's get_interval_estimates, resample for resample.

    At 500 resamples: rliable calls the metric once per resample (2000 are 4 s of the fast
    suite), and ``reps`` only sets how many indices are drawn (one ``np.random.choice`` for
    ours and rliable's alike); the report's REPS is pinned below."""
    from rliable import library as rly
    from rliable import metrics

    assert rb.REPS == 2000
    for f in (rb.interval, rb.probability_of_improvement):
        assert inspect.signature(f).parameters["reps"].default == rb.REPS
    reps = 500
    rs = np.random.RandomState(3)
    x = rs.randint(1, 101, size=(12, 1)).astype(float)
    y = rs.randint(1, 101, size=(12, 1)).astype(float)
    ours = rb.interval(x, "iqm", "toy", reps=reps)
    np.random.seed(zlib.crc32(b"toy"))
    point, ci = rly.get_interval_estimates({"toy": x}, lambda s: np.array([metrics.aggregate_iqm(s)]), reps=reps)
    assert ours.value == pytest.approx(point["toy"][0], abs=1e-12)
    assert (ours.lo, ours.hi) == pytest.approx(tuple(ci["toy"].ravel()), abs=1e-12)
    poi = rb.probability_of_improvement(x, y, "pair", reps=reps)
    np.random.seed(zlib.crc32(b"pair"))
    point, ci = rly.get_interval_estimates({"pair": (x, y)}, metrics.probability_of_improvement, reps=reps)
    assert poi.value == pytest.approx(point["pair"], abs=1e-12)
    assert (poi.lo, poi.hi) == pytest.approx(tuple(ci["pair"].ravel()), abs=1e-12)


def test_intervals_are_fixed_by_name_not_by_call_order():
    x = np.random.RandomState(0).randint(1, 101, size=20).astype(float)
    first = rb.interval(x, "iqm", "cell/seeds/first")
    np.random.seed(123)  # global state is restored and never read
    rb.interval(x[::-1], "iqm", "other")
    assert rb.interval(x, "iqm", "cell/seeds/first") == first
    assert np.random.randint(1 << 30) == np.random.RandomState(123).randint(1 << 30)
    assert first.lo <= first.value <= first.hi and first.lo < first.hi


def frame(rows) -> pd.DataFrame:
    base = dict(
        env_base="walled-maze-10", agent="go-explore", replay=True, instance=1, trial=0, runs=100,
        random_draws=800, seed_invariant=False, solve_count=10, first_solve_run_budget=5,
        solve_rate=0.1, steps_min=40.0,
    )
    return pd.DataFrame([{**base, **r} for r in rows])


def test_report_seed_dependent_cell_and_paper_inside():
    fsr = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
    rows = [{"trial": 0, "first_solve_run_budget": 12}] + [
        {"trial": k + 1, "first_solve_run_budget": v} for k, v in enumerate(fsr)
    ]
    published = {(14, "Go-Explore", "First Solve Run"): "12"}
    report = rb.robustness_report(frame(rows), published, seeds=10, instances=5)
    (entry,) = report["cells"]
    assert (entry["table"], entry["paper"], entry["ours"]) == (14, 12.0, 12)
    s = entry["seeds"]
    assert s["n"] == 10 and s["first_solve"].value == 7.5  # IQM of 3..12: mean of 6..9 ... (5 middle)
    assert entry["instances"] == "one"  # a walled maze has one instance
    md = rb.render_md(report)
    assert "| 14 | walled-maze-10 | Go-Explore | 12 | 12 | 10 | 7.5 [" in md
    assert "one instance" in md


def test_report_seed_invariant_cell_is_reported_once():
    rows = [{"agent": "explore-count", "random_draws": 0, "seed_invariant": True, "first_solve_run_budget": 1}]
    report = rb.robustness_report(frame(rows), {}, seeds=20, instances=20)
    (entry,) = report["cells"]
    assert entry["seed_invariant"] and entry["seeds"]["n"] == 20
    assert entry["seeds"]["first_solve"] == rb.Estimate(1.0, 1.0, 1.0, 20)
    assert "| seed-invariant | 1 [1, 1] |" in rb.render_md(report)


def test_unsolved_counts_as_the_budget_and_gdir_comparison():
    rows = []
    for k in range(1, 9):
        rows.append({"agent": "go-explore", "trial": k, "first_solve_run_budget": 100, "solve_count": 0,
                     "solve_rate": 0.0, "steps_min": np.nan})
        rows.append({"agent": "go-explore-gdir", "trial": k, "first_solve_run_budget": k, "solve_count": 5})
    rows += [{"agent": "go-explore", "trial": 0, "first_solve_run_budget": 100, "solve_count": 0},
             {"agent": "go-explore-gdir", "trial": 0}]
    report = rb.robustness_report(frame(rows), {}, seeds=8, instances=0)
    by_agent = {e["agent"]: e for e in report["cells"]}
    assert by_agent["go-explore"]["seeds"]["first_solve"].value == 100
    assert by_agent["go-explore"]["seeds"]["min_steps"] is None  # never solved
    (gdir,) = [r for r in report["improvements"] if r["kind"] == "GDIR" and r["seeds"] is not None]
    assert (gdir["x"], gdir["y"]) == ("go-explore-gdir", "go-explore")
    assert gdir["seeds"].value == 1.0 and gdir["seeds"].lo == 1.0  # every GDIR seed solves sooner


@pytest.mark.parametrize(
    ("paper", "column"),
    [("5", "40"), ("4", "10"), ("3", "**0 earlier**"), ("8", "**100 later**"), ("-", "**100 later**")],
)
def test_paper_percentile_among_the_seeds(paper, column):
    """The paper's mid-rank percentile among the seeds 4, 5, 5, 6, 7 (ties half), marked outside
    their central 95 % (with 5 draws: outside their range); unsolved ("-") is the budget, 100."""
    rows = [{"trial": k, "first_solve_run_budget": v} for k, v in enumerate([5, 4, 5, 5, 6, 7])]
    report = rb.robustness_report(frame(rows), {(14, "Go-Explore", "First Solve Run"): paper}, seeds=5, instances=0)
    line = next(ln for ln in rb.render_md(report).splitlines() if ln.startswith("| 14 |"))
    assert line.split(" | ")[9] == column


# --- the report to the character (a toy grid; pinned by the mutation run, tests/MUTATION.md) --------

GOLDEN = Path(__file__).resolve().parent / "golden"


def _toy_report() -> dict:
    """Seeds and instances of a GDIR pair and a replay pair on the unwalled maze, a walled-maze
    cell (one instance) with a paper value, and a seed-invariant cell."""
    from gdir.experiments import parse_cell

    rows, grid = [], []

    def cell(env, agent, replay, table, label, fsr, seeds=(), instances=(), invariant=False):
        grid.append((table, label, parse_cell(f"{env}/{agent}/{'replay' if replay else 'no-replay'}/trial-0")))
        common = dict(env_base=env, agent=agent, replay=replay, seed_invariant=invariant,
                      random_draws=0 if invariant else 50)
        solved = lambda f: dict(solve_count=0 if f >= 100 else 7, solve_rate=0.0 if f >= 100 else 0.07,  # noqa: E731
                                steps_min=np.nan if f >= 100 else 20.0 + f)
        rows.append({**common, "instance": 1, "trial": 0, "first_solve_run_budget": fsr, **solved(fsr)})
        rows.extend({**common, "instance": 1, "trial": k + 1, "first_solve_run_budget": f, **solved(f)}
                    for k, f in enumerate(seeds))
        rows.extend({**common, "instance": k + 2, "trial": 0, "first_solve_run_budget": f, **solved(f)}
                    for k, f in enumerate(instances))

    cell("unwalled-maze-10", "go-explore-gdir", True, 8, "Go-Explore GDIR", 2, (1, 2, 3, 2), (2, 4, 3))
    cell("unwalled-maze-10", "go-explore", True, 8, "Go-Explore", 6, (5, 9, 100, 7), (8, 6, 100))
    cell("unwalled-maze-10", "go-explore", False, 8, "Go-Explore", 11, (12, 10, 30, 100), (9, 14, 12))
    cell("walled-maze-10", "go-explore", True, 14, "Go-Explore", 12, (3, 4, 5, 6))
    cell("walled-maze-10", "explore-count", True, 14, "Explore-Count", 1, invariant=True)
    published = {(8, "Go-Explore", "First Solve Run"): "5", (14, "Go-Explore", "First Solve Run"): "-"}
    return rb.robustness_report(frame(rows), published, seeds=4, instances=3, rows=grid)


@pytest.mark.parametrize("fmt", ["md", "tex"])
def test_toy_report_to_the_character(fmt):
    got = (rb.render_md if fmt == "md" else rb.render_tex)(_toy_report())
    assert got == (GOLDEN / f"robustness-toy.{fmt}").read_text()
