"""Claims of Section 3 (the agents): what each agent is for, what a component is shown to do."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    ECG,
    GE,
    GEC,
    GECG,
    GEG,
    LEARNERS,
    PAPER_ENVS,
    PPO,
    RANGES,
    beyond_random_worst,
    comparison,
    faster,
    lab,
    random_agent,
    random_key,
)
from gdir.claims.engine import ALL, EFFECT, Part, check, claim, fs
from gdir.claims.views import View

SECTION = "3 Methods"


@claim(
    "C48",
    beyond=beyond_random_worst,
    section=SECTION,
    tables=(*range(8, 36), 37, 38),
    quote="It is the simplest and serves as the worst-case baseline for all other agents.",
    reading=(
        "the Random agent is a lower bound: in every environment of Tables 8-38 no other agent (the Go-Explore "
        "variants with replay; TD-Learning and Q-Learning by their Train rows, the learning runs) first solves "
        "later than Random (unsolved = 100)."
    ),
    notes="A tie with Random does not contradict a worst case; an agent slower than Random does.",
)
def random_worst_case(v: View):
    items = []
    for e in PAPER_ENVS:
        r = v.first(e, "random")
        for a in LEARNERS[1:]:
            x = v.first(e, a)
            items.append(check(f"{e}: {lab(a)} vs Random", x <= r, f"{fs(x)} vs {fs(r)}"))
    return Part("no agent slower than Random", ALL, tuple(items))


@claim(
    "C49",
    section=SECTION,
    tables=(3, *range(30, 40)),
    quote=(
        "This agent uses the PPO algorithm (Schulman et al., 2017) implemented on Stable Baselines 3 (Raffin et al., "
        "2019), and is used to benchmark our proposed agents' performance in continuous state space domains due to "
        "its superior performance in them."
    ),
    reading=(
        "superior performance in the continuous domains: in every continuous environment of Table 3 each PPO "
        "agent (10-set mean) first solves in fewer runs than the traditional baselines run there, Random, "
        "TD-Learning and Q-Learning (Train rows, Tables 30-35, 37, 38)."
    ),
    notes="Superior to what is not said; against the Go-Explore variants the paper claims the opposite (C16, C32).",
)
def ppo_superior_continuous(v: View):
    items = [faster(v, e, p, b) for e in CONTINUOUS for p in PPO for b in ("random", "td-train", "q-train")]
    return Part("PPO faster than Random, TD and Q", EFFECT, tuple(items))


@claim(
    "C50",
    section=SECTION,
    tables=(1, 3),
    quote="This helps the algorithm explore more promising paths and helps it to solve tougher environments.",
    reading=(
        "the UCT-like explore policy helps Go-Explore-Count solve tougher environments: in every environment of "
        "Tables 1 and 3 that Go-Explore (random explore policy) leaves unsolved, Go-Explore-Count with the same "
        "GDIR setting solves it."
    ),
    notes="'explore more promising paths' describes the mechanism; the tables show only what it solves.",
    compare=comparison(
        "Go-Explore-Count vs Go-Explore, every environment",
        tuple(((e, c, True), (e, g, True)) for e in PAPER_ENVS for c, g in ((GEC, GE), (GECG, GEG))),
    ),
)
def count_policy_solves_tougher(v: View):
    items = []
    for c, g in ((GEC, GE), (GECG, GEG)):
        for e in PAPER_ENVS:
            if not v.solved(e, g):
                items.append(
                    check(
                        f"{e}: {lab(c)}, where {lab(g)} is unsolved", v.solved(e, c), f"first solve {fs(v.first(e, c))}"
                    )
                )
    return Part("Go-Explore-Count solves where Go-Explore does not", EFFECT, tuple(items))


@claim(
    "C51",
    section=SECTION,
    paragraph="GDIR",
    tables=(4, 20, 21, 22, 23, 24),
    quote=(
        "While it is preferable that the magnitude of the GDIR correlates with how far the agent is away from the "
        "goal state for faster solving, it is not required."
    ),
    reading=(
        "on Walled Maze 100x100 (Table 4): (a) preferable for faster solving: Explore-Count with the Manhattan GDIR "
        "(which correlates with the distance) first solves in fewer runs than with each uniformly random intrinsic "
        "reward (which does not; 10-trial means); (b) not required: with each random range at least one trial "
        "still solves."
    ),
)
def gdir_correlation_preferable(v: View):
    man = v.first("walled-maze-100", ECG)
    a = [
        check(
            f"Manhattan vs [-{r},0]: first solve run",
            man < v.first(*random_key(r)),
            f"{fs(man)} vs {v.first(*random_key(r)):.3g}",
        )
        for r in RANGES
    ]
    b = []
    for r in RANGES:
        s, n = v.sets_solved("walled-maze-100", random_agent(r))
        b.append(check(f"[-{r},0]", s > 0, f"{s}/{n} trials solve"))
    return [
        Part("the correlated GDIR solves faster", EFFECT, tuple(a)),
        Part("solving does not need it", ALL, tuple(b)),
    ]
