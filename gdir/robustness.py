"""Do the paper's numbers survive other seeds and other environment instances? (rliable)

The paper reports one seed and one instance per cell.  The robustness grid
(:func:`gdir.experiments.robustness_cells`) adds trials 1..S of every cell that draws random
numbers and instances 2..I+1 of the environments that have instances; this module summarises
them with the statistics of rliable (Agarwal et al., NeurIPS 2021):

- the interquartile mean (IQM, ``rliable.metrics.aggregate_iqm``) of the first solve run, an
  unsolved cell counted as the run budget (the paper's rule for PPO averages), with a
  stratified-bootstrap 95 % interval (percentile method);
- the mean solve rate and the IQM of the min steps (over cells that solved), with intervals;
- per environment, the probability of improvement (``rliable.metrics.probability_of_improvement``)
  of each GDIR agent over its twin without GDIR, and of replay over no replay, with intervals.

Score arrays are ``(runs, tasks)``: one column per environment, one row per seed (or instance).
A seed-invariant cell (no random draw in any run of trial 0) is reported once as such: its
value is the value of every seed, so its score array repeats it.

The bootstrap is rliable's (``rliable.library.StratifiedBootstrap`` and
``StratifiedIndependentBootstrap`` over arch's percentile interval), vectorised: rliable draws
each resample's indices with ``np.random.choice(runs, shape)`` from numpy's global generator and
arch calls the metric once per resample, which costs seconds per interval; here all resample
indices come from the same generator in the same order (seeded per estimate from the
estimate's name, so that reruns and any order of computation give the same numbers) and the
metric is evaluated on all resamples at once.  ``tests/test_robustness.py`` checks the
intervals against ``rliable.library.get_interval_estimates`` itself.
"""

from __future__ import annotations

import zlib
from contextlib import contextmanager
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

REPS = 2000
"""Bootstrap resamples per interval."""
CI_SIZE = 0.95


def _seed(name: str) -> int:
    return zlib.crc32(name.encode())


@contextmanager
def _global_seed(seed: int):
    """numpy's global generator seeded with ``seed`` (rliable draws from it), restored after."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def _percentile_interval(values: np.ndarray) -> tuple[float, float]:
    """arch's two-sided percentile interval of bootstrap values (``conf_int(method='percentile')``)."""
    alpha = (1.0 - CI_SIZE) / 2
    lo, hi = np.percentile(values, [100 * alpha, 100 * (1.0 - alpha)])
    return float(lo), float(hi)


def _resample_indices(runs: int, shape: tuple[int, ...], reps: int, arrays: int = 1) -> np.ndarray:
    """Indices of ``reps`` resamples, drawn as rliable draws them (``np.random.choice``, global)."""
    return np.random.choice(runs, (reps, arrays, *shape), replace=True)


def iqm_batch(samples: np.ndarray) -> np.ndarray:
    """IQM (``scipy.stats.trim_mean(x, 0.25, axis=None)``) of each resample ``samples[r]``."""
    flat = np.sort(samples.reshape(samples.shape[0], -1), axis=1)
    n = flat.shape[1]
    cut = int(0.25 * n)
    return flat[:, cut : n - cut].mean(axis=1)


def mean_batch(samples: np.ndarray) -> np.ndarray:
    return samples.reshape(samples.shape[0], -1).mean(axis=1)


def _poi_batch(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """P(X > Y) + P(X = Y)/2 per task, averaged over tasks, for each resample.

    ``x``: (reps, runs_x, tasks), ``y``: (reps, runs_y, tasks).  A task whose two samples are
    identical arrays counts 0.5 (rliable's rule), otherwise the Mann-Whitney U over m*n.
    """
    gt = (x[:, :, None, :] > y[:, None, :, :]).sum(axis=(1, 2))
    eq = (x[:, :, None, :] == y[:, None, :, :]).sum(axis=(1, 2))
    p = (gt + 0.5 * eq) / (x.shape[1] * y.shape[1])
    if x.shape[1] == y.shape[1]:
        p = np.where(np.all(x == y, axis=1), 0.5, p)
    return p.mean(axis=1)


@dataclass(frozen=True)
class Estimate:
    """A point estimate with its stratified-bootstrap interval."""

    value: float
    lo: float
    hi: float
    n: int
    """Runs (seeds or instances) per task behind the estimate."""

    def contains(self, x: float) -> bool:
        return self.lo <= x <= self.hi


def interval(scores: np.ndarray, metric: str, name: str, reps: int = REPS) -> Estimate:
    """``metric`` (``iqm`` or ``mean``) of ``scores`` (runs x tasks) with its 95 % interval.

    Equal to ``rly.get_interval_estimates({name: scores}, func, reps=reps)`` after
    ``np.random.seed(crc32(name))``, with func rliable's ``aggregate_iqm`` or the mean.
    """
    scores = np.asarray(scores, dtype=np.float64)
    if scores.ndim == 1:
        scores = scores[:, None]
    batch = iqm_batch if metric == "iqm" else mean_batch
    point = float(batch(scores[None])[0])
    with _global_seed(_seed(name)):
        idx = _resample_indices(scores.shape[0], scores.shape, reps)[:, 0]
    tasks = np.arange(scores.shape[1])[None, None, :]
    lo, hi = _percentile_interval(batch(scores[idx, tasks]))
    return Estimate(point, lo, hi, scores.shape[0])


def probability_of_improvement(
    x: np.ndarray, y: np.ndarray, name: str, reps: int = REPS, seed: int | None = None
) -> Estimate:
    """P(X > Y) (higher scores better) over runs, averaged over tasks, with its 95 % interval.

    ``x``, ``y``: (runs, tasks).  Equal to rliable's ``probability_of_improvement`` through
    ``get_interval_estimates({name: (x, y)}, ...)`` after ``np.random.seed(seed)``, the seed
    being ``crc32(name)`` unless given.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.ndim == 1:
        x, y = x[:, None], y[:, None]
    point = float(_poi_batch(x[None], y[None])[0])
    with _global_seed(_seed(name) if seed is None else seed):
        if x.shape == y.shape:
            both = _resample_indices(x.shape[0], x.shape, reps, arrays=2)
            ix, iy = both[:, 0], both[:, 1]
        else:  # rliable draws x's then y's indices per resample
            ix = np.empty((reps, *x.shape), dtype=np.int64)
            iy = np.empty((reps, *y.shape), dtype=np.int64)
            for r in range(reps):
                ix[r] = np.random.choice(x.shape[0], x.shape, replace=True)
                iy[r] = np.random.choice(y.shape[0], y.shape, replace=True)
    tx = np.arange(x.shape[1])[None, None, :]
    lo, hi = _percentile_interval(_poi_batch(x[ix, tx], y[iy, tx]))
    return Estimate(point, lo, hi, min(x.shape[0], y.shape[0]))


# --- typicality of one draw among others ----------------------------------------------------
#
# The IQM's interval answers "where does this cell's typical first solve lie?"; it narrows as
# draws are added, so a single draw (the paper's or any of ours) falls outside it often.  "Is the
# paper's draw typical?" compares the paper's one value with the other draws themselves: its
# mid-rank percentile among them, and whether that lies in their central 95 %.

TYPICAL_TAIL = Fraction(1, 40)
"""Share of the draws on each side outside their central 95 % (a prediction range)."""
ALPHA = 0.05
"""Level at which the report calls a tail of the percentiles non-uniform (binomial test)."""


def _percentile(x: float, draws) -> Fraction:
    """Share of ``draws`` below ``x``, ties counted half, as an exact fraction."""
    d = np.asarray(draws, dtype=np.float64)
    return Fraction(2 * int((d < x).sum()) + int((d == x).sum()), 2 * len(d))


def midrank_percentile(x: float, draws) -> float:
    """Share of ``draws`` below ``x``, ties counted half (0: below every draw, 1: above all)."""
    return float(_percentile(x, draws))


def _side(q: Fraction) -> str | None:
    return "earlier" if q < TYPICAL_TAIL else "later" if q > 1 - TYPICAL_TAIL else None


def side(x: float, draws) -> str | None:
    """``earlier`` (first solve before the central 95 % of ``draws``: an easier draw), ``later``
    or None (typical).  Exact in rationals: with 20 draws, a value tied with the earliest draw
    (percentile 2.5) is typical, one below every draw (0) is not."""
    return _side(_percentile(x, draws))


def _leave_one_out(draws) -> list[Fraction]:
    """The percentile of each of ``draws`` among the others."""
    d = np.asarray(draws, dtype=np.float64)
    return [_percentile(d[j], np.delete(d, j)) for j in range(len(d))] if len(d) >= 2 else []


def typicality(paper: float | None, draws) -> dict | None:
    """The paper's value among ``draws``: its percentile and side (None: typical), and from the
    same draws, each in turn against the others (leave-one-out), the chance that a random draw
    is ``earlier``, ``later`` or below the 5th percentile: the null, with the draws' own ties and
    number (20 distinct values: 1/20 each side).  None without a paper value or draws."""
    if paper is None or draws is None or len(draws) == 0:
        return None
    q = _percentile(paper, draws)
    loo = _leave_one_out(draws)
    rate = (lambda f: sum(map(f, loo)) / len(loo)) if loo else (lambda f: 0.0)
    return {
        "percentile": float(q),
        "side": _side(q),
        "null_earlier": rate(lambda x: _side(x) == "earlier"),
        "null_later": rate(lambda x: _side(x) == "later"),
        "null_below_5": rate(lambda x: x < Fraction(1, 20)),
    }


def binomial_p(k: int, n: int, p: float) -> float | None:
    """Two-sided binomial test (``scipy.stats.binomtest``) of ``k`` of ``n`` against rate ``p``."""
    from scipy import stats

    if n == 0:
        return None
    if p <= 0.0 or p >= 1.0:  # a tail no draw can reach: any flag is impossible under the null
        return 1.0 if k == round(p * n) else 0.0
    return float(stats.binomtest(k, n, p).pvalue)


def typicality_summary(cells, axis: str) -> dict:
    """Over the cells with a paper value and draws on ``axis`` (``seeds``: the seed-dependent
    cells only), the paper's atypical cells per side against the leave-one-out null, with a
    binomial test per side and of both sides together; and the measures that read the IQM's
    interval (the paper's value and each draw outside it), for comparison."""
    sel = [e for e in cells if isinstance(e[axis], dict) and e[axis].get("paper") is not None
           and not (axis == "seeds" and e["seed_invariant"])]
    n = len(sel)
    out = {"cells": n, "draws": sorted({e[axis]["n"] for e in sel})}
    t = [e[axis]["paper"] for e in sel]
    for s in ("earlier", "later"):
        out[s] = sum(x["side"] == s for x in t)
        out[f"{s}_by_env"] = {}
        for e in sel:
            if e[axis]["paper"]["side"] == s:
                out[f"{s}_by_env"][e["env"]] = out[f"{s}_by_env"].get(e["env"], 0) + 1
        out[f"null_{s}"] = sum(x[f"null_{s}"] for x in t)
        out[f"p_{s}"] = binomial_p(out[s], n, out[f"null_{s}"] / n) if n else None
    out["atypical"] = out["earlier"] + out["later"]
    out["null_atypical"] = out["null_earlier"] + out["null_later"]
    out["p_atypical"] = binomial_p(out["atypical"], n, out["null_atypical"] / n) if n else None
    out["mean_percentile"] = float(np.mean([x["percentile"] for x in t])) if n else None
    out["below_5"] = sum(x["percentile"] < 0.05 for x in t)
    out["null_below_5"] = sum(x["null_below_5"] for x in t)
    out["paper_outside_iqm"] = sum(not e[axis]["first_solve"].contains(e["paper"]) for e in sel)
    out["draws_outside_iqm"] = sum(e[axis]["draws_outside_iqm"] for e in sel)
    out["draws_total"] = sum(e[axis]["n"] for e in sel)
    return out


# --- the robustness report ------------------------------------------------------------------

def __getattr__(name: str):
    if name == "GDIR_TWINS":  # (with GDIR, without), from the registry
        from gdir.registry import gdir_twins

        return gdir_twins()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _paper_first_solve(published: dict, table: int, label: str) -> float | None:
    """The paper's first solve run of a row, unsolved as the run budget (None if not printed)."""
    value = published.get((table, label, "First Solve Run"))
    if value is None:
        return None
    return 100.0 if value.strip() == "-" else float(value)


def base_rows():
    """``(table, row label, cell)`` of every base cell of the robustness grid, in paper order."""
    from gdir import experiments as ex

    rows = []
    for table in sorted(ex.AGENT_TABLES):
        for label, cell in ex.table_rows(table):
            rows.append((table, label, cell))
    return rows


def _scores(frame, column: str) -> np.ndarray:
    return frame[column].astype("float64").to_numpy()


def variation(frame, cell, seeds: int, instances: int):
    """The seed and instance sub-frames of a base cell, and whether trial 0 is seed-invariant.

    Seeds are trials 1..seeds on the paper's instance; instances are 2..instances+1 at trial 0.
    A seed-invariant cell has no seed rows: its trial-0 row stands for every seed.
    """
    from gdir import experiments as ex

    same = (frame["agent"] == cell.agent) & (frame["replay"] == cell.replay) & (frame["env_base"] == cell.env)
    rows = frame[same]
    trial0 = rows[(rows["instance"] == 1) & (rows["trial"] == 0)]
    if trial0.empty:
        return None, None, None, None
    t0 = trial0.iloc[0]
    invariant = bool(t0["seed_invariant"]) if not _isna(t0["seed_invariant"]) else False
    by_seed = rows[(rows["instance"] == 1) & (rows["trial"] >= 1) & (rows["trial"] <= seeds)]
    if invariant:
        by_seed = trial0.loc[trial0.index.repeat(seeds)]
    by_instance = None
    if ex.has_instances(cell.env):
        numbers = list(ex.instance_numbers(cell.env, instances))
        by_instance = rows[(rows["trial"] == 0) & rows["instance"].isin(numbers)]
    return t0, invariant, by_seed, by_instance


def _isna(x) -> bool:
    import pandas as pd

    return x is None or x is pd.NA or (isinstance(x, float) and np.isnan(x))


def cell_stats(sub, name: str, paper: float | None = None) -> dict | None:
    """IQM of first solve run, mean solve rate, IQM of min steps (solved only) over ``sub``'s rows;
    the paper's first solve run among them (:func:`typicality`) and how many of the rows' own
    first solve runs lie outside the IQM's interval."""
    if sub is None or len(sub) == 0:
        return None
    first = _scores(sub, "first_solve_run_budget")
    iqm = interval(first, "iqm", f"{name}/first")
    out = {
        "n": len(sub),
        "first_solve": iqm,
        "paper": typicality(paper, first),
        "draws_outside_iqm": int(sum(not iqm.contains(x) for x in first)),
        "solve_rate": interval(_scores(sub, "solve_rate"), "mean", f"{name}/rate"),
        "min_steps": None,
        "solved_cells": int((sub["solve_count"] > 0).sum()),
    }
    steps = _scores(sub[sub["solve_count"] > 0], "steps_min")
    if len(steps) >= 2:
        out["min_steps"] = interval(steps, "iqm", f"{name}/steps")
    return out


def robustness_report(frame, published: dict, seeds: int, instances: int, rows=None) -> dict:
    """Every base cell's paper value, trial-0 value and its seed and instance statistics,
    plus the probabilities of improvement; a plain dict ready for rendering or JSON.

    ``rows``: ``(table, row label, cell)`` of the base cells (default :func:`base_rows`, the
    paper's; an environment beyond the paper has table None and no paper value)."""
    rows = base_rows() if rows is None else list(rows)
    cells = []
    for table, label, cell in rows:
        t0, invariant, by_seed, by_instance = variation(frame, cell, seeds, instances)
        if t0 is None:
            continue
        name = cell.id
        paper = None if table is None else _paper_first_solve(published, table, label)
        entry = {
            "table": table,
            "row": label,
            "env": cell.env,
            "agent": cell.agent,
            "replay": cell.replay,
            "paper": paper,
            "ours": int(t0["first_solve_run_budget"]),
            "ours_solved": int(t0["solve_count"]) > 0,
            "draws": None if _isna(t0["random_draws"]) else int(t0["random_draws"]),
            "seed_invariant": invariant,
            "seeds": cell_stats(by_seed, f"{name}/seeds", paper),
            "instances": cell_stats(by_instance, f"{name}/instances", paper) if by_instance is not None else "one",
        }
        cells.append(entry)
    from gdir import experiments as ex

    envs = sorted({e["env"] for e in cells}, key=[c.env for _, _, c in rows].index)
    skipped = {env: ex.skipped_instances(env, instances) for env in envs if ex.skipped_instances(env, instances)}
    return {"seeds": seeds, "instances": instances, "reps": REPS, "cells": cells, "skipped_instances": skipped,
            "typicality": {axis: typicality_summary(cells, axis) for axis in ("seeds", "instances")},
            "improvements": improvements(frame, seeds, instances, rows)}


def _score_column(sub, n: int):
    """-first_solve_run_budget of ``sub`` (higher is better) as an (n, 1) array, or None."""
    if sub is None or len(sub) < n or n == 0:
        return None
    return -_scores(sub, "first_solve_run_budget")[:n][:, None]


def improvements(frame, seeds: int, instances: int, rows=None) -> list[dict]:
    """P(first solve sooner) of GDIR over its twin and of replay over no replay, per environment.

    Over seeds and over instances; the comparison uses the runs both sides have.  ``rows`` as
    in :func:`robustness_report`.
    """
    from gdir import registry

    by_key = {}
    for table, _, cell in base_rows() if rows is None else rows:
        by_key[(cell.env, cell.agent, cell.replay)] = (table, cell)
    pairs = []
    for env, agent, replay in by_key:
        for better, worse in registry.gdir_twins():
            if agent == better and (env, worse, replay) in by_key:
                pairs.append(("GDIR", env, replay, better, worse, (env, better, replay), (env, worse, replay)))
        if replay and registry.agent(agent).replay and (env, agent, False) in by_key:
            pairs.append(("replay", env, True, agent, agent, (env, agent, True), (env, agent, False)))
    out = []
    for kind, env, replay, a, b, key_a, key_b in pairs:
        ca, cb = by_key[key_a][1], by_key[key_b][1]
        va = variation(frame, ca, seeds, instances)
        vb = variation(frame, cb, seeds, instances)
        rec = {"kind": kind, "env": env, "replay": replay, "x": a, "y": b}
        if va[1] and vb[1]:
            # Both trial-0 results drew no random number: their seeds are one comparison repeated,
            # not a sample (an interval over copies would claim a certainty no run measured).
            rec["seeds_invariant"] = [int(va[0]["first_solve_run_budget"]), int(vb[0]["first_solve_run_budget"])]
        for axis, pos in (("seeds", 2), ("instances", 3)):
            if axis == "seeds" and "seeds_invariant" in rec:
                rec[axis] = None
                continue
            sa, sb = va[pos], vb[pos]
            n = min(len(sa), len(sb)) if sa is not None and sb is not None else 0
            xa, xb = _score_column(sa, n), _score_column(sb, n)
            name = f"{kind}/{env}/{a}/{b}/{replay}/{axis}"
            rec[axis] = None if xa is None or xb is None else probability_of_improvement(xa, xb, name)
        out.append(rec)
    return out


# --- rendering ------------------------------------------------------------------------------


def _fmt(x: float) -> str:
    return f"{x:.1f}" if x != int(x) else f"{int(x)}"


def _est(e: Estimate | None, pct: bool = False) -> str:
    if e is None:
        return "n/a"
    if pct:
        return f"{100 * e.value:.0f}% [{100 * e.lo:.0f}, {100 * e.hi:.0f}]"
    return f"{_fmt(e.value)} [{_fmt(e.lo)}, {_fmt(e.hi)}]"


def _pct(q: float) -> str:
    """A percentile (0-1) in percent, to 0.1 (20 draws: steps of 2.5)."""
    return _fmt(round(100 * q, 1))


def _typical(stats) -> str:
    """The paper-percentile column: ``47.5``, or ``**0 earlier**`` outside the central 95 %."""
    t = stats.get("paper") if isinstance(stats, dict) else None
    if t is None:
        return ""
    return _pct(t["percentile"]) if t["side"] is None else f"**{_pct(t['percentile'])} {t['side']}**"


def _seed_cell(entry) -> list[str]:
    s = entry["seeds"]
    if entry["seed_invariant"]:
        e = s["first_solve"] if s else None
        return ["seed-invariant", _est(e), _est(s["solve_rate"], True) if s else "", _est(s["min_steps"]) if s else "",
                _typical(s)]
    if s is None:
        return ["0", "?", "", "", ""]
    return [str(s["n"]), _est(s["first_solve"]), _est(s["solve_rate"], True), _est(s["min_steps"]),
            _typical(s)]


def _instance_cell(entry) -> list[str]:
    s = entry["instances"]
    if s == "one":
        return ["one instance", "", "", "", ""]
    if s is None:
        return ["0", "?", "", "", ""]
    return [str(s["n"]), _est(s["first_solve"]), _est(s["solve_rate"], True), _est(s["min_steps"]),
            _typical(s)]


HEADER = [
    "Table", "Environment", "Agent", "Paper", "Ours (trial 0)",
    "Seeds", "IQM first solve [95% CI]", "Solve rate", "IQM min steps", "Paper percentile",
    "Instances", "IQM first solve [95% CI]", "Solve rate", "IQM min steps", "Paper percentile",
]


def _rows(report) -> list[list[str]]:
    from gdir import registry

    rows = []
    for e in report["cells"]:
        # a no-replay row is marked only where the agent has replay (the Go-Explore variants)
        agent = e["row"] + ("" if e["replay"] or not registry.agent(e["agent"]).replay else " (no replay)")
        paper = "" if e["paper"] is None else _fmt(e["paper"])
        table = "" if e["table"] is None else str(e["table"])
        rows.append([table, e["env"], agent, paper, _fmt(e["ours"])] + _seed_cell(e) + _instance_cell(e))
    return rows


def _p(p: float | None) -> str:
    return "n/a" if p is None else f"{p:.2g}"


def _verdict(t: dict, what: str) -> str:
    """In words, from the binomial tests of the two tails: ``The paper's seeds are typical.`` or
    ``The paper's instances are easier than most in 17 of 139 cells ...``."""
    found = []
    for s, word in (("earlier", "easier"), ("later", "harder")):
        k, null, p = t[s], t[f"null_{s}"], t[f"p_{s}"]
        if p is not None and p < ALPHA:
            where = ", ".join(f"{env} {n}" for env, n in t[f"{s}_by_env"].items())
            found.append(f"{word} than most in {k} of {t['cells']} cells ({where})" if k > null else
                         f"{s} than the central 95% in fewer cells than a random draw ({k})")
    if not found:
        return (f"The paper's {what} are typical: atypical about as often as a random draw (no tail's binomial "
                f"test below {ALPHA:g}).")
    return f"The paper's {what} are " + " and ".join(found) + f", beyond chance (binomial test p < {ALPHA:g})."


def _typicality_line(t: dict, axis: str, runs: str) -> str:
    what = "seed-dependent cells" if axis == "seeds" else "cells"
    return (
        f"- Over {runs}, {t['cells']} {what} (draws per cell: {', '.join(map(str, t['draws'])) or 'none'}): the "
        f"paper's first solve run lies outside the central 95% of the draws in {t['atypical']} cells ({t['earlier']} "
        f"earlier, {t['later']} later), where a random draw would lie outside in {t['null_atypical']:.1f} ({t['null_earlier']:.1f} "
        f"earlier, {t['null_later']:.1f} later; each draw in turn against the others). Binomial test of the tails: "
        f"p = {_p(t['p_atypical'])} (earlier p = {_p(t['p_earlier'])}, later p = {_p(t['p_later'])}). "
        + _verdict(t, "seeds" if axis == "seeds" else "instances")
    )


def _summary_lines(report) -> list[str]:
    cells = report["cells"]
    n_inv = sum(e["seed_invariant"] for e in cells)
    t = report["typicality"]
    lines = [
        f"- {len(cells)} paper cells (Tables 8-19, 25-35, 37, 38); {n_inv} are seed-invariant (no random draw in "
        f"any of their runs: every seed gives the trial-0 result, so they are reported once).",
        _typicality_line(t["seeds"], "seeds", f"seeds (trials 1-{report['seeds']})"),
        _typicality_line(t["instances"], "instances", f"instances ({report['instances']} per environment)")
        + f" {_one_instance(cells)} (fixed structure and start).",
    ]
    skipped = report.get("skipped_instances") or {}
    if skipped:
        listed = "; ".join(f"{env}: {', '.join(f'-l{s}' for s in nums)}" for env, nums in skipped.items())
        lines.append(
            f"- Instances are numbered from 2; a drawn maze layout whose door cannot be reached from the start (the "
            f"start or the door walled in by bricks) tests no exploration and is skipped, the next number taken: {listed}."
        )
    return lines


def _share(k: int, n: int) -> str:
    return f"{k:,} ({100 * k / n:.0f}%)"


MEASURES_HEADER = ["Question", "Seeds", "Instances"]


def _measures_rows(report) -> list[list[str]]:
    """The paper's draw among the draws, beside what the IQM's interval says of it (issue 26):
    one row per question, a column per axis."""
    ts = [report["typicality"][axis] for axis in ("seeds", "instances")]

    def row(question, f):
        return [question] + [f(t) if t["cells"] else "" for t in ts]

    def against(k, null, n, p=None):
        test = "" if p is None else f", binomial p = {_p(p)}"
        return f"{_share(k, n)}; a random draw: {null:.1f}{test}"

    return [
        row("Cells", lambda t: f"{t['cells']}"),
        row("The paper's value outside the IQM's 95% interval",
            lambda t: _share(t["paper_outside_iqm"], t["cells"])),
        row("Each draw outside that same interval",
            lambda t: f"{t['draws_outside_iqm']:,} of {t['draws_total']:,} ({100 * t['draws_outside_iqm'] / t['draws_total']:.0f}%)"),
        row("The paper's percentile among the draws, mean over cells (50 expected)",
            lambda t: f"{100 * t['mean_percentile']:.1f}"),
        row("The paper's value within the central 95% of the draws",
            lambda t: _share(t["cells"] - t["atypical"], t["cells"])),
        row("... earlier than the central 95% (percentile below 2.5)",
            lambda t: against(t["earlier"], t["null_earlier"], t["cells"], t["p_earlier"])),
        row("... later than the central 95% (percentile above 97.5)",
            lambda t: against(t["later"], t["null_later"], t["cells"], t["p_later"])),
        row("... outside it, either side",
            lambda t: against(t["atypical"], t["null_atypical"], t["cells"], t["p_atypical"])),
        row("The paper's value below the 5th percentile of the draws",
            lambda t: against(t["below_5"], t["null_below_5"], t["cells"])),
    ]


def _one_instance(cells) -> str:
    """``Walled Maze, Towers of Hanoi and Nim have one instance``: the families of the report's
    environments without an instance suffix, in the paper's order."""
    from gdir import envs, registry

    present = {envs.env_family(e["env"]).name for e in cells}
    labels = [f.label for f in registry.env_families() if f.name in present and f.instance is None]
    if not labels:
        return "Every environment has instances."
    names = labels[0] if len(labels) == 1 else ", ".join(labels[:-1]) + " and " + labels[-1]
    return f"{names} {'has' if len(labels) == 1 else 'have'} one instance"


def _improvement_rows(report) -> list[list[str]]:
    rows = []
    for r in report["improvements"]:
        if r["kind"] == "GDIR":
            what, agent = "GDIR over none", f"{r['y']}" + ("" if r["replay"] else " (no replay)")
        else:
            what, agent = "replay over none", r["x"]
        rows.append([what, r["env"], agent, poi_seeds(r), _poi(r["instances"])])
    return rows


def poi_seeds(r: dict) -> str:
    """An improvement's seeds column: the probability with its interval, or for two seed-invariant
    cells their one comparison (first solve runs, unsolved = the run budget)."""
    if "seeds_invariant" in r:
        x, y = r["seeds_invariant"]
        return f"seed-invariant: {x} vs {y}"
    return _poi(r["seeds"])


def _poi(e: Estimate | None) -> str:
    if e is None:
        return ""
    verdict = " (better)" if e.lo > 0.5 else " (worse)" if e.hi < 0.5 else ""
    return f"{e.value:.2f} [{e.lo:.2f}, {e.hi:.2f}]{verdict} n={e.n}"


POI_HEADER = ["Comparison", "Environment", "Agent", "P(first solve sooner), seeds", "instances"]


def render_md(report) -> str:
    from gdir.tables import md_escape

    def table(header, rows):
        lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(md_escape(c) if "**" not in c else c for c in row) + " |" for row in rows]
        return lines

    out = [
        "# Robustness: the paper's cells over other seeds and other environment instances",
        "",
        "Generated by `gdir robustness` (`snakemake -j2 robustness`) from the cached results; statistics as in "
        "rliable (Agarwal et al., 2021): interquartile mean (IQM) with a stratified-bootstrap 95% interval "
        f"({report['reps']} resamples, percentile method, fixed seeds). First solve run: an unsolved cell counts "
        "as the run budget (100), the paper's rule for PPO averages. Solve rate: mean over seeds or instances. "
        "Min steps: IQM over the cells that solved.",
        "",
        "Two questions, two numbers. *How well does the cell perform?* The IQM and its interval: where the "
        "first solve run of a typical seed (or instance) lies, and how sure the draws make us of it. The interval "
        "narrows as draws are added, so one draw, the paper's or any of ours, often falls outside it: it is no test "
        "of a single draw. *Is the paper's draw typical?* 'Paper percentile': where the paper's first solve run "
        "falls among the draws, the share of draws that first solve earlier, ties counted half (0: earlier than "
        "every draw, 100: later than all, the unsolved rule as above). It is typical within the central 95% of the "
        "draws (2.5 to 97.5); outside, it is marked **earlier** (an easier draw than the central 95%) or "
        "**later**. With 20 draws or fewer that is the draws' range (a tie with the earliest or latest draw is "
        "inside), which a random draw leaves as often as the number of draws and their ties allow: the headline counts the atypical cells against the count a "
        "random draw gives, each draw in turn against the others (leave-one-out), and tests each tail with a "
        "binomial test (scipy.stats.binomtest, two-sided, the mean leave-one-out rate as the null; the cells' "
        "own rates differ, which only makes the test conservative). Not Kolmogorov-Smirnov: the percentiles of "
        "tied draws are discrete and pile up at 50, which it would read as non-uniform for any draw.",
        "",
        *_summary_lines(report),
        "",
        "## The paper's draw among the draws",
        "",
        "The paper's first solve run against the IQM's interval, as the first version of this report tested it, "
        "beside the same test of each of our draws, and the paper's percentile among the draws.",
        "",
        *table(MEASURES_HEADER, _measures_rows(report)),
        "",
        "## Per cell",
        "",
        *table(HEADER, _rows(report)),
        "",
        "## Probability of improvement",
        "",
        "P(X's first solve run is earlier than Y's) over seeds and over instances (rliable's probability of "
        "improvement on -first solve run; 0.5 = no difference). '(better)' / '(worse)': the 95% interval "
        "excludes 0.5.",
        "",
        *table(POI_HEADER, _improvement_rows(report)),
        "",
    ]
    return "\n".join(out)


def tex_longtable(spec: str, caption: str, header: str, body) -> list[str]:
    """A tiny booktabs longtable (the robustness and beyond reports): column ``spec``, ``caption``
    (LaTeX), the ``header`` line and the ``body`` lines, each already a LaTeX row."""
    return [
        r"{\tiny\setlength{\tabcolsep}{1pt}\setlength{\LTcapwidth}{\textwidth}",
        rf"\begin{{longtable}}{{{spec}}}",
        rf"\caption{{{caption}}}\\",
        r"\toprule",
        header,
        r"\midrule",
        r"\endhead",
        *body,
        r"\bottomrule",
        r"\end{longtable}",
        "}",
        "",
    ]


def _tex_typicality(t: dict, what: str = "cells") -> str:
    """The headline of one axis for a caption (LaTeX)."""
    if not t["cells"]:
        return ""
    return (
        f"Outside the central 95\\% in {t['atypical']} of {t['cells']} {what} ({t['earlier']} earlier, {t['later']} "
        f"later); a random draw: {t['null_atypical']:.1f} ({t['null_earlier']:.1f}, {t['null_later']:.1f}; "
        f"leave-one-out); binomial test p = {_p(t['p_atypical'])} (earlier {_p(t['p_earlier'])}, later "
        f"{_p(t['p_later'])})."
    )


def render_tex(report) -> str:
    """The report as three longtables (booktabs, longtable): over seeds, over instances, and the
    probabilities of improvement; the min-steps columns stay in the Markdown."""
    import re

    from gdir.tables import tex_escape

    def row(cells):
        return " & ".join(tex_escape(c.replace("**", "")) for c in cells) + r" \\"

    def longtable(spec, caption, header, rows):
        return tex_longtable(spec, caption, row(header), [row(r) for r in rows])

    short = {"seed-invariant": "inv.", "one instance": "one"}
    seeds, instances = [], []
    for e, r in zip(report["cells"], _rows(report), strict=True):
        head = [r[1], r[2].replace(" (no replay)", ", no rep."), r[3], r[4]]
        seeds.append(head + [short.get(r[5], r[5]), r[6], r[7], r[9]])
        if e["instances"] != "one":
            instances.append(head + [r[10], r[11], r[12], r[14]])
    header = ["Environment", "Agent", "Paper", "Ours", "n", "IQM [95% CI]", "Solve rate", "Paper pct."]
    out = ["% Robustness of the paper's cells (gdir robustness); needs booktabs and longtable.", ""]
    out += longtable(
        "llrrrrrl",
        f"First solve run over seeds (trials 1-{report['seeds']}): IQM with a stratified-bootstrap 95\\% "
        "interval, mean solve rate; unsolved = 100; inv. = seed-invariant. Paper pct.: the paper's percentile "
        "among the draws (ties half); earlier/later: outside their central 95\\%. "
        + _tex_typicality(report["typicality"]["seeds"], "seed-dependent cells"),
        header,
        seeds,
    )
    out += longtable(
        "llrrrrrl",
        f"First solve run over {report['instances']} environment instances (trial 0). "
        + _tex_typicality(report["typicality"]["instances"]),
        header,
        instances,
    )
    out += longtable(
        "lllll",
        r"Probability of solving first sooner (rliable), 95\% interval.",
        ["", "Environment", "Agent", "Seeds", "Instances"],
        [[{"GDIR over none": "GDIR", "replay over none": "replay"}[r[0]], r[1], r[2], *(re.sub(r" n=\d+$", "", x) for x in r[3:])]
         for r in _improvement_rows(report)],
    )
    return "\n".join(out)


def main(args) -> int:
    """``gdir robustness``: write robustness.md, .tex and .json from the results frame."""
    import json
    from dataclasses import asdict

    from gdir.check import load_published
    from gdir.frame import load_frame
    from gdir.results import write_text_atomic

    frame = load_frame(args.results)  # a missing or empty folder: main()'s one line, nothing written
    report = robustness_report(frame, load_published(args.published), args.seeds, args.instances)
    write_text_atomic(args.out_md, render_md(report))
    write_text_atomic(args.out_tex, render_tex(report))
    if args.out_json:
        def enc(o):
            if isinstance(o, Estimate):
                return asdict(o)
            raise TypeError(type(o))

        write_text_atomic(args.out_json, json.dumps(report, default=enc, indent=1, sort_keys=True) + "\n")
    return 0
