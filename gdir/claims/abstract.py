"""Claims of the abstract."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    DISCRETE,
    GDIR_AGENTS,
    GO_EXPLORE,
    PPO,
    TD_Q_TRAIN,
    beyond_gdir_faster,
    beyond_replay_rate,
    comparison,
    faster,
    finite_min,
    gdir_faster,
    lab,
    multiple_environments,
    replay_rate_items,
    significance,
    twin_pairs,
)
from gdir.claims.common import MAZES as _MAZES
from gdir.claims.engine import ALL, EFFECT, FIRST_FLOOR, Comparison, Part, claim, compare, fs
from gdir.claims.views import View

SECTION = "Abstract"


@claim(
    "C01",
    beyond=beyond_gdir_faster(EFFECT),
    section=SECTION,
    tables=(1, 3),
    quote=(
        'we demonstrate that by incorporating GDIR in the "Go" and "Explore" phases, we can improve Go-Explore\'s '
        "performance and enable it to learn faster across multiple environments, for both discrete (2D grid maze "
        "environments, Towers of Hanoi, Game of Nim) and continuous (Cart Pole and Mountain Car) state spaces."
    ),
    reading=(
        "(a) for each Go-Explore variant (Go-Explore, Go-Explore-Count, Explore-Count) in every environment of "
        "Tables 1 and 3 (with replay), the GDIR twin first solves in fewer runs than the variant without GDIR "
        "(unsolved = 100; a tie is not faster); (b) it does so in at least two discrete and two continuous "
        "environments."
    ),
    notes=(
        '"improve performance" is read through the first solve run, the paper\'s measure of learning speed; '
        "(a) is a generic statement, so every pair counts and the ties (both agents first solve in the same run) "
        "are exceptions."
    ),
    compare=comparison("GDIR vs no GDIR, every variant and environment", twin_pairs(DISCRETE + CONTINUOUS)),
)
def abstract_gdir_faster(v: View):
    return [gdir_faster(v), multiple_environments(v)]


def _benchmark_items(v: View, best: bool):
    items = []
    for e in DISCRETE + CONTINUOUS:
        baselines = TD_Q_TRAIN + (PPO if e in CONTINUOUS else ())
        for b in baselines:
            if best:
                mine = finite_min(v.first(e, a) for a in GDIR_AGENTS)
                items.append(
                    compare(f"{e}: best GDIR variant vs {lab(b)}", mine, v.first(e, b), fmt=fs, forced=FIRST_FLOOR)
                )
            else:
                items += [faster(v, e, a, b) for a in GDIR_AGENTS]
    return items


def _benchmark_lenient(v: View):
    items = _benchmark_items(v, best=True)
    return [Part("the best GDIR variant first solves in fewer runs than each baseline", ALL, tuple(items))]


@claim(
    "C02",
    section=SECTION,
    tables=(1, 3, *range(8, 40)),
    quote=(
        "As a benchmark, we also show that our proposed approaches learn significantly faster than traditional "
        "extrinsic-reward-based RL algorithms such as Proximal Policy Optimization, TD-learning, and Q-learning."
    ),
    reading=(
        "(a) each Go-Explore variant with GDIR (Go-Explore GDIR, Go-Explore-Count GDIR, Explore-Count GDIR) first "
        "solves in fewer runs than TD-Learning and Q-Learning (their Train rows: the learning runs) in every "
        "environment of Tables 8-38, and than both PPO agents (10-set means, unsolved = 100) in every continuous "
        "environment of Table 3; (b) significantly: a two-sided sign test over the comparisons that differ gives "
        "p < 0.05."
    ),
    notes=(
        "TD/Q's Test rows are greedy runs after a 100-run training phase, not a learning speed. With epsilon = 1 "
        "in training (Appendix A) their Train rows are random walks (C74)."
    ),
    lenient=(
        "the best of the three GDIR variants in each environment, against each baseline (the approaches as a group)",
        _benchmark_lenient,
    ),
    compare=lambda: (
        [
            Comparison(f"{lab(g)} vs {lab(p)}, continuous", tuple(((e, g, True), (e, p, False)) for e in CONTINUOUS))
            for g in GDIR_AGENTS
            for p in PPO
        ]
        + [
            Comparison(
                f"{lab(g)} vs TD-Learning (Train), every environment",
                tuple(((e, g, True), (e, "td-train", False)) for e in DISCRETE + CONTINUOUS),
            )
            for g in GDIR_AGENTS
        ]
    ),
)
def abstract_faster_than_baselines(v: View):
    items = _benchmark_items(v, best=False)
    return [
        Part("each GDIR variant first solves in fewer runs than each baseline", EFFECT, tuple(items)),
        significance(items),
    ]


@claim(
    "C47",
    beyond=beyond_replay_rate,
    section=SECTION,
    tables=(8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19),
    quote=(
        "Furthermore, to consolidate learnt trajectories better, our method also incorporates a novel approach of "
        "hippocampal replay to update the values of GDIR and reset state visit and selection counts of states "
        "along the successful trajectory."
    ),
    reading=(
        "hippocampal replay consolidates learnt trajectories better: in every maze (the only environments run "
        "with and without replay, Tables 8-19), each Go-Explore variant that solves with or without replay has a "
        "higher solve rate with replay than without."
    ),
    notes="The rest of the sentence describes the method (Algorithm 3).",
    compare=comparison(
        "replay vs no replay (solve count), mazes",
        tuple(((e, a, True), (e, a, False)) for e in _MAZES for a in GO_EXPLORE),
        "solve_count",
        False,
    ),
)
def abstract_replay_consolidates(v: View):
    return Part("higher solve rate with replay", EFFECT, tuple(replay_rate_items(v, _MAZES)))
