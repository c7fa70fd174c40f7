"""Statistics across seeds and instances: rliable's probability of improvement of X over Y."""

from __future__ import annotations

import math

import numpy as np

from gdir.claims.engine import BUDGET, Comparison, _true
from gdir.claims.views import instance_numbers, own_repetitions, records

REPS = 2000
SEED = 0


def poi(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) + P(X = Y)/2 per task, averaged over tasks (= rliable's
    ``metrics.probability_of_improvement``, vectorised); x, y are (runs x tasks)."""
    gt = (x[:, None, :] > y[None, :, :]).mean(axis=(0, 1))
    eq = (x[:, None, :] == y[None, :, :]).mean(axis=(0, 1))
    return float(np.mean(gt + 0.5 * eq))


def probability_of_improvement_ci(x: np.ndarray, y: np.ndarray, reps: int = REPS, seed: int = SEED):
    """Point estimate and stratified-bootstrap 95 % interval (percentile) of the probability that
    X improves on Y; higher scores are better.

    X and Y are resampled independently within each task, as rliable's
    ``StratifiedIndependentBootstrap`` does (from numpy's global generator, which rliable seeds
    nowhere: here it is seeded with ``seed``), so they may have different numbers of runs.  The
    computation is :func:`gdir.robustness.probability_of_improvement`, which equals rliable's
    ``get_interval_estimates`` resample for resample, vectorised.
    """
    from gdir.robustness import probability_of_improvement

    e = probability_of_improvement(x, y, name="claims", reps=reps, seed=seed)
    return e.value, e.lo, e.hi


def _metric(rec, metric: str) -> float:
    x = rec.get(metric)
    if x is None or (isinstance(x, float) and math.isnan(x)):
        if metric == "first_solve_run_budget":
            return float(rec.get("runs") or BUDGET)
        return math.inf if metric.startswith("steps") else 0.0
    return float(x)


def score_tables(frame, metric: str) -> dict:
    """``{axis: (table, invariant)}`` for ``metric``: per cell key, its value per run.

    ``seeds``: run k = trial k at instance 1 (PPO: set k; random range: its paper trial k), and
    ``invariant`` the value of a seed-invariant cell (the same in every run).  ``instances``:
    run j = instance draw j at trial 0 (:func:`gdir.claims.views.instance_view`); a PPO cell,
    which has no instance cells, is held at its paper instance: its runs are its 10 sets.
    """
    recs = records(frame)
    draws = {e: {n: j + 1 for j, n in enumerate(v)} for e, v in instance_numbers(recs).items()}
    with_instances = {(r["env_base"], r["agent"]) for r in recs if r["instance"] >= 2}
    seeds: dict[tuple, dict[int, float]] = {}
    invariant: dict[tuple, float] = {}
    inst: dict[tuple, dict[int, float]] = {}
    for rec in recs:
        key = (rec["env_base"], rec["agent"], bool(rec["replay"]))
        val = _metric(rec, metric)
        if rec["instance"] == 1:
            seeds.setdefault(key, {})[rec["trial"]] = val
            if rec["trial"] == 0 and _true(rec.get("seed_invariant")) and not own_repetitions(rec["agent"]):
                invariant[key] = val
            if own_repetitions(rec["agent"]) and rec["env_base"] in draws and (key[0], key[1]) not in with_instances:
                inst.setdefault(key, {})[rec["trial"]] = val  # held at the paper instance
        elif rec["trial"] == 0 and not own_repetitions(rec["agent"]):
            inst.setdefault(key, {})[draws[rec["env_base"]][rec["instance"]]] = val
    return {"seeds": (seeds, invariant), "instances": (inst, {})}


def scores(tables: dict, comp: Comparison, axis: str):
    """Score matrices (runs x tasks) of X and Y over seeds (run k = trial k, PPO set k; a
    seed-invariant cell has the same value in every run) or instances (run s = instance s of
    the unwalled mazes and classic control).  Each side keeps the runs in which all its task
    cells exist.  Returns (x, y, (runs of x, runs of y), tasks) or None: the runs as lists of
    run numbers (trial k, instance draw j)."""
    table, invariant = tables[axis]
    sign = -1.0 if comp.lower_is_better else 1.0
    tasks = [t for t in comp.tasks if all(k in table for k in t)]
    if not tasks:
        return None
    every = sorted(set().union(*(table[k].keys() for t in tasks for k in t)))

    def side(i):
        keys = [t[i] for t in tasks]

        def value(k, r):
            return table[k].get(r, invariant.get(k))

        runs = [r for r in every if all(value(k, r) is not None for k in keys)]
        return np.array([[sign * value(k, r) for k in keys] for r in runs]).reshape(len(runs), len(keys)), runs

    (x, rx), (y, ry) = side(0), side(1)
    if len(rx) == 0 or len(ry) == 0 or (len(rx) < 2 and len(ry) < 2):
        return None
    return x, y, (rx, ry), len(tasks)
