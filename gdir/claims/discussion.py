"""Claims of Section 6 (discussion)."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    DISCRETE,
    EC,
    ECG,
    GEC,
    GECG,
    GO_EXPLORE,
    HANOI,
    MAZES,
    NIM,
    PAPER_ENVS,
    PPO,
    TD_Q_TRAIN,
    TWINS,
    UNWALLED,
    beyond_count_vs_td_q,
    beyond_gdir_faster,
    beyond_replay_rate,
    beyond_solve_chance,
    comparison,
    faster,
    finite_min,
    lab,
    replay_rate_items,
    significance,
    twin_items,
    twin_pairs,
)
from gdir.claims.engine import (
    ALL,
    EFFECT,
    FIRST_FLOOR,
    MOST,
    SOLVE_CEILING,
    SOME,
    TREND,
    Comparison,
    Part,
    check,
    claim,
    compare,
)
from gdir.claims.views import View

SECTION = "6 Discussion"
GDIR_PARA = "Advantage of GDIR"
COUNT_PARA = "Advantage of Count-based Go-Explore and Hippocampal Replay"


@claim(
    "C30",
    beyond=beyond_gdir_faster("trend"),
    section=SECTION,
    paragraph=GDIR_PARA,
    tables=(1, 3),
    quote="Overall, we can see that GDIR enables the Go-Explore variants to learn signficantly faster.",
    reading=(
        "(a) over the Go-Explore variants and the environments of Tables 1 and 3, the GDIR twin first solves in "
        "fewer runs in more pairs than in fewer ('overall'); (b) significantly: a two-sided sign test over the pairs "
        "that differ gives p < 0.05."
    ),
    notes="'significantly' has no test in the paper; for one seed the sign test is ours, the probability of improvement across seeds another.",
    compare=comparison("GDIR vs no GDIR, every variant and environment", twin_pairs(DISCRETE + CONTINUOUS)),
)
def gdir_significantly_faster(v: View):
    items = twin_items(v, DISCRETE + CONTINUOUS)
    return [Part("the GDIR twin first solves in fewer runs", TREND, tuple(items)), significance(items)]


@claim(
    "C70",
    beyond=beyond_gdir_faster(EFFECT, "continuous"),
    section=SECTION,
    paragraph=GDIR_PARA,
    tables=(3,),
    quote="The main advantage is fast adaptation (low first solve run) to a new environment, even in continuous state space environments.",
    reading="in the continuous environments too (Table 3), each GDIR twin first solves in fewer runs than the same Go-Explore variant without GDIR.",
    notes="A generic statement of an effect: every pair counts; the ties (both in the same run) are exceptions.",
    compare=comparison("GDIR vs no GDIR, continuous", twin_pairs(CONTINUOUS)),
)
def gdir_fast_adaptation_continuous(v: View):
    return Part("the GDIR twin first solves in fewer runs", EFFECT, tuple(twin_items(v, CONTINUOUS)))


@claim(
    "C71",
    beyond=beyond_solve_chance,
    section=SECTION,
    paragraph=GDIR_PARA,
    tables=(1, 3),
    quote="GDIR works much like a compass to guide initial actions that can increase the chance of solving an environment.",
    reading="for at least one Go-Explore variant and environment of Tables 1 and 3, the GDIR twin solves more of the 100 runs than the variant without GDIR.",
    notes="'can increase' asserts a possibility; the counts over all 57 pairs are given.",
    compare=comparison(
        "GDIR vs no GDIR (solve count), every variant and environment",
        twin_pairs(DISCRETE + CONTINUOUS),
        "solve_count",
        False,
    ),
)
def gdir_increases_solve_chance(v: View):
    items = [
        compare(
            f"{e}: {lab(g)} vs {lab(n)}: runs solved",
            v.solve_count(e, g),
            v.solve_count(e, n),
            lower_is_better=False,
            forced=SOLVE_CEILING,
        )
        for e in DISCRETE + CONTINUOUS
        for g, n in TWINS
    ]
    return Part("GDIR solves more runs", SOME, tuple(items))


def _count_vs_td_q(v: View):
    items = []
    for a in (GEC, EC):
        for e in PAPER_ENVS:
            best = finite_min(v.first(e, t) for t in TD_Q_TRAIN)
            items.append(
                compare(
                    f"{e}: {lab(a)} vs TD/Q (Train)",
                    v.first(e, a),
                    best,
                    fmt=lambda x: "-" if x >= 100 else f"{x:g}",
                    forced=FIRST_FLOOR,
                )
            )
    return items


@claim(
    "C31",
    beyond=beyond_count_vs_td_q,
    section=SECTION,
    paragraph=COUNT_PARA,
    tables=(*range(8, 36), 37, 38),
    quote=(
        "For most of the environments, Go-Explore-Count and Explore-Count learns significantly faster than "
        "traditional RL algorithms such as TD-Learning and Q-Learning, even without GDIR."
    ),
    reading=(
        "(a) Go-Explore-Count and Explore-Count, without GDIR, each first solve in fewer runs than both TD-Learning "
        "and Q-Learning (their Train rows: the learning runs) in most (more than half) of the 19 environments of "
        "Tables 8-38 (both unsolved: a tie, not faster); (b) significantly: a sign test over the pairs that differ."
    ),
    notes="The Test rows are greedy runs after 100 training runs: not a learning speed (the earlier reading compared with them and failed).",
    compare=lambda: [
        Comparison(f"{lab(a)} vs {lab(t)}, every environment", tuple(((e, a, True), (e, t, False)) for e in PAPER_ENVS))
        for a in (GEC, EC)
        for t in TD_Q_TRAIN
    ],
)
def count_faster_than_td_q(v: View):
    items = _count_vs_td_q(v)
    return [Part("faster than TD/Q", MOST, tuple(items)), significance(items)]


def _count_gdir_vs_ppo(v: View, best: bool):
    items = []
    for e in CONTINUOUS:
        for p in PPO:
            if best:
                mine = min(v.first(e, a) for a in (GECG, ECG))
                items.append(
                    compare(
                        f"{e}: better of the count GDIR variants vs {lab(p)}",
                        mine,
                        v.first(e, p),
                        fmt=lambda x: "-" if x >= 100 else f"{x:g}",
                        forced=FIRST_FLOOR,
                    )
                )
            else:
                items += [faster(v, e, a, p) for a in (GECG, ECG)]
    return items


@claim(
    "C32",
    section=SECTION,
    paragraph=COUNT_PARA,
    tables=(3,),
    quote="With GDIR, it learns significantly faster than PPO in all continuous environments considered.",
    reading=(
        "(a) in each of the 8 continuous environments of Table 3, Go-Explore-Count GDIR and Explore-Count GDIR ('it': "
        "the previous sentence's count-based agents) each first solve in fewer runs than each PPO agent's 10-set mean; "
        "(b) significantly: a sign test over the comparisons that differ."
    ),
    lenient=(
        "'it' as the better of the two count-based agents in each environment",
        lambda v: Part("faster than PPO", ALL, tuple(_count_gdir_vs_ppo(v, True))),
    ),
    compare=lambda: [
        Comparison(f"{lab(g)} vs {lab(p)}, continuous", tuple(((e, g, True), (e, p, False)) for e in CONTINUOUS))
        for g in (GECG, ECG)
        for p in PPO
    ],
)
def count_gdir_faster_than_ppo_everywhere(v: View):
    items = _count_gdir_vs_ppo(v, False)
    return [Part("faster than PPO", ALL, tuple(items)), significance(items)]


@claim(
    "C72",
    beyond=beyond_replay_rate,
    section=SECTION,
    paragraph=COUNT_PARA,
    tables=(8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19),
    quote="Hippocampal replay is also beneficial as it enables consolidation of good trajectories for higher chance of repetition in the future.",
    reading="in the mazes (Tables 8-19), each Go-Explore variant that solves with or without replay solves more runs with replay than without.",
)
def replay_beneficial(v: View):
    return Part("higher solve rate with replay", EFFECT, tuple(replay_rate_items(v, MAZES)))


def _optimum(env: str) -> float:
    """The shortest solution: 2(N-1) moves in an N x N unwalled maze (Appendix E.2 names 18, 38,
    198), 2^N - 1 moves for N disks, and for Nim with N matchsticks against perfect play
    (Appendix D, K = 3) the forced line of 1 + floor(N / 4) moves."""
    n = int(env.rsplit("-", 1)[1])
    if env.startswith("unwalled-maze"):
        return 2 * (n - 1)
    if env.startswith("hanoi"):
        return 2**n - 1
    return 1 + n // 4


CLOSE = 1.25


@claim(
    "C73",
    section=SECTION,
    paragraph="Satisficing Solution",
    tables=(8, 9, 10, 25, 26, 27, 28, 29),
    quote=(
        "Although the Go-Explore variants do not seek to explore further upon solving the environment, by nature of "
        "the fact that we update our memory with the shortest possible sequence of actions to reach that state, the "
        "agent's performance can be quite close to optimal."
    ),
    reading=(
        f"in at least one environment whose optimum is known (unwalled mazes, Hanoi, Nim), the best Go-Explore "
        f"variant (with replay) reaches minimum steps within {CLOSE:g} times the optimum ('quite close')."
    ),
    notes=(
        f"'can be' asserts a possibility; 'quite close' is read as at most {CLOSE:g} times the optimum (our "
        "threshold). The walled mazes' and the classic-control optima are not known from the paper."
    ),
)
def near_optimal(v: View):
    items = []
    for e in UNWALLED + HANOI + NIM:
        best = finite_min(v.stat(e, a, "steps_min") for a in GO_EXPLORE)
        opt = _optimum(e)
        items.append(
            check(
                f"{e}: best Go-Explore variant (optimum {opt:g})",
                best <= CLOSE * opt,
                f"min steps {best:g} = {best / opt:.2f} x",
            )
        )
    return Part("close to optimal", SOME, tuple(items))
