"""Claims of the introduction (its contributions and the satisficing argument)."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    DISCRETE,
    GO_EXPLORE,
    MAZES,
    PAPER_ENVS,
    beyond_gdir_faster,
    beyond_repeats,
    beyond_replay_rate,
    comparison,
    gdir_faster,
    multiple_environments,
    repeats_solution,
    replay_rate_items,
    significance,
    twin_items,
    twin_pairs,
)
from gdir.claims.engine import EFFECT, Part, claim
from gdir.claims.views import View

SECTION = "1 Introduction"


@claim(
    "C44",
    beyond=beyond_gdir_faster(EFFECT),
    section=SECTION,
    paragraph="Our Contributions",
    tables=(1, 3),
    quote=(
        "We incorporate GDIR into variants of Go-Explore and demonstrate that it enables Go-Explore to learn "
        "significantly faster across multiple environments, for both discrete and continuous state spaces."
    ),
    reading=(
        "(a) each GDIR twin first solves in fewer runs than the same Go-Explore variant without GDIR in every "
        "environment of Tables 1 and 3; (b) in at least two discrete and two continuous environments; "
        "(c) significantly: a two-sided sign test over the pairs that differ gives p < 0.05."
    ),
    notes="The abstract's sentence (C01) without 'improve performance', with 'significantly'.",
    compare=comparison("GDIR vs no GDIR, every variant and environment", twin_pairs(DISCRETE + CONTINUOUS)),
)
def contribution_gdir_faster(v: View):
    return [gdir_faster(v), multiple_environments(v), significance(twin_items(v, DISCRETE + CONTINUOUS))]


@claim(
    "C45",
    beyond=beyond_replay_rate,
    section=SECTION,
    paragraph="Our Contributions",
    tables=(8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19),
    quote=(
        "We demonstrate that hippocampal replay helps an agent remember successful trajectories which solve its "
        "current environment and enables it to perform consistently."
    ),
    reading=(
        "in the mazes (run with and without replay, Tables 8-19): (a) helps remember: each Go-Explore variant that "
        "solves with or without replay has a higher solve rate with replay; (b) perform consistently: with replay "
        "each variant that solves solves every run from its first solve on (solve count = 101 - first solve run)."
    ),
    compare=comparison(
        "replay vs no replay (solve count), mazes",
        tuple(((e, a, True), (e, a, False)) for e in MAZES for a in GO_EXPLORE),
        "solve_count",
        False,
    ),
)
def contribution_replay(v: View):
    consistent = [repeats_solution(v, e, a) for e in MAZES for a in GO_EXPLORE if v.solved(e, a, True)]
    return [
        Part("higher solve rate with replay", EFFECT, tuple(replay_rate_items(v, MAZES))),
        Part("with replay, every run after the first solve solves", EFFECT, tuple(consistent)),
    ]


@claim(
    "C46",
    beyond=beyond_repeats,
    section=SECTION,
    tables=(*range(8, 36), 37, 38),
    quote=(
        "Hence, we opt for the satisficing route via our novel approach of hippocampal replay, which consolidates "
        "successful trajectories and repeats them consistently."
    ),
    reading=(
        "with replay, every Go-Explore variant that solves an environment of Tables 8-35, 37 and 38 repeats its "
        "solution in every run after the first solve (solve count = 101 - first solve run)."
    ),
    notes="Cart Pole, Mountain Car, Hanoi and Nim are run with replay only: this is the statement they can check.",
)
def satisficing_replay_repeats(v: View):
    items = [repeats_solution(v, e, a) for e in PAPER_ENVS for a in GO_EXPLORE if v.solved(e, a, True)]
    return Part("with replay, every run after the first solve solves", EFFECT, tuple(items))
