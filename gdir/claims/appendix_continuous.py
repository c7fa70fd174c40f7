"""Claims of the continuous appendices I and J (Tables 30-39)."""

from __future__ import annotations

from gdir.claims.common import (
    CARTPOLE,
    CARTPOLE_PLAIN,
    EC,
    ECG,
    GDIR_AGENTS,
    GEG,
    GO_EXPLORE,
    LEARNERS,
    PPO,
    TABLE_AGENTS,
    TWINS,
    comparison,
    faster,
    lab,
    ppo_discretized,
    ppo_solves,
    solved_item,
    unsolved_item,
    with_r_faster,
)
from gdir.claims.engine import (
    ALL,
    EFFECT,
    FIRST_FLOOR,
    SOLVE_CEILING,
    SOME,
    TREND,
    Comparison,
    Part,
    claim,
    compare,
    fs,
)
from gdir.claims.views import View

I_ = "Appendix I"
J_ = "Appendix J"
_STEPS = (("cartpole-50", "cartpole-100"), ("cartpole-100", "cartpole-175"))


def _solvers(v: View, env: str) -> int:
    return sum(v.solved(env, a) for a in TABLE_AGENTS)


@claim(
    "C37",
    section=I_,
    paragraph="Overall",
    tables=(30, 31, 32, 33, 34, 35),
    quote="From the results, we can see that as the Cart Pole goal timesteps to balance increases, the number of algorithms which can solve it decreases.",
    reading="the number of the 11 agents of Tables 30-35 that solve Cart Pole G decreases from G = 50 to 100 and from 100 to 175, with and without repeated states.",
)
def cartpole_fewer_solvers(v: View):
    items = []
    for r in ("", "r"):
        for a, b in _STEPS:
            items.append(compare(f"{a}{r} -> {b}{r}: agents that solve", _solvers(v, b + r), _solvers(v, a + r)))
    return Part("fewer solvers at the longer goal", EFFECT, tuple(items))


@claim(
    "C87",
    section=I_,
    paragraph="Overall",
    tables=(30, 31, 32, 33, 34, 35),
    quote="Overall, the first solve run is increased as the difficulty increases,",
    reading=(
        "over the agents of Tables 30-35 (TD/Q by their Train rows) and the steps 50 -> 100 -> 175, plain and R, "
        "the first solve run rises in more cases than it falls ('overall'; both unsolved: a tie)."
    ),
)
def cartpole_first_solve_rises(v: View):
    items = []
    for r in ("", "r"):
        for a, b in _STEPS:
            items += [_rise(v, x, a + r, b + r) for x in LEARNERS]
    return Part("first solve run rises with the goal", TREND, tuple(items))


def _rise(v: View, agent: str, a: str, b: str):
    return compare(f"{lab(agent)}: {a} -> {b}", v.first(a, agent), v.first(b, agent), fmt=fs, forced=FIRST_FLOOR)


@claim(
    "C38",
    section=I_,
    paragraph="Overall",
    tables=(30, 31, 32, 33, 34, 35),
    quote="GDIR variants tend to solve the environment faster in general, except for Explore-Count which tends to make it worse,",
    reading=(
        "over the six Cart Pole tables: (a) for Go-Explore and Go-Explore-Count, the GDIR twin first solves in fewer "
        "runs in more environments than in more runs; (b) for Explore-Count, GDIR first solves in more runs in more "
        "environments than in fewer ('tend to': ties set aside)."
    ),
    compare=comparison(
        "GDIR vs no GDIR, Cart Pole", tuple(((e, g, True), (e, n, True)) for e in CARTPOLE for g, n in TWINS)
    ),
)
def cartpole_gdir_except_ec(v: View):
    a = [faster(v, e, g, n) for e in CARTPOLE for g, n in TWINS if n != EC]
    b = [faster(v, e, EC, ECG, label=f"{e}: Explore-Count GDIR slower than Explore-Count") for e in CARTPOLE]
    return [
        Part("GDIR faster (Go-Explore, Go-Explore-Count)", TREND, tuple(a)),
        Part("GDIR slower (Explore-Count)", TREND, tuple(b)),
    ]


@claim(
    "C39",
    section=I_,
    paragraph="Repeated States",
    tables=(30, 31, 32, 33, 34, 35),
    quote="From the results, we can see that having repeated states lead to generally increased solve rate for the Go-Explore variants, and lower first solve run.",
    reading=(
        "over the 6 Go-Explore variants and G = 50, 100, 175, Cart Pole GR has (a) a higher solve rate and (b) a lower "
        "first solve run than Cart Pole G, in more pairs than not ('generally')."
    ),
    compare=comparison(
        "repeated states vs plain, Go-Explore variants",
        tuple(((e + "r", a, True), (e, a, True)) for e in CARTPOLE_PLAIN for a in GO_EXPLORE),
    ),
)
def cartpole_repeated_states_help(v: View):
    rate = [
        compare(
            f"{e}: {lab(a)} with R vs without: runs solved",
            v.solve_count(e + "r", a),
            v.solve_count(e, a),
            lower_is_better=False,
            forced=SOLVE_CEILING,
        )
        for e in CARTPOLE_PLAIN
        for a in GO_EXPLORE
    ]
    first = [with_r_faster(v, e, a) for e in CARTPOLE_PLAIN for a in GO_EXPLORE]
    return [
        Part("higher solve rate with R", TREND, tuple(rate)),
        Part("lower first solve run with R", TREND, tuple(first)),
    ]


@claim(
    "C88",
    section=I_,
    paragraph="Repeated States",
    tables=(30, 31, 32, 33, 34, 35),
    quote="having repeated states will lead to increasing the search space, which can lead to larger first solve memory size",
    reading="for at least one Go-Explore variant and goal, the first-solve memory is larger with repeated states than without (where both solve).",
    notes="'can lead' asserts a possibility; the counts over all pairs are given.",
)
def cartpole_repeated_memory(v: View):
    items = [
        compare(
            f"{e}: {lab(a)} with R vs without: first-solve memory",
            v.stat(e + "r", a, "first_solve_memory"),
            v.stat(e, a, "first_solve_memory"),
            lower_is_better=False,
        )
        for e in CARTPOLE_PLAIN
        for a in GO_EXPLORE
        if v.solved(e + "r", a) and v.solved(e, a)
    ]
    return Part("larger memory with R", SOME, tuple(items))


@claim(
    "C89",
    section=I_,
    paragraph="PPO",
    tables=(36,),
    quote="Overall, PPO performs well even in the sparse reward modification environment of Cart Pole.",
    reading="each PPO agent solves each Cart Pole goal (50, 100, 175) in at least one of its 10 sets.",
    notes="'performs well' is read as 'solves', as the paper uses it; the sets solved are given.",
)
def ppo_cartpole_well(v: View):
    return ppo_solves(v, CARTPOLE_PLAIN, quantifier=EFFECT)


@claim(
    "C40",
    section=I_,
    paragraph="PPO",
    tables=(36,),
    quote="Similar to the other algorithms, PPO also has a higher first solve run the higher the goal timesteps to balance for Cart Pole.",
    reading="for each PPO agent, the 10-set mean first solve run rises from Cart Pole 50 to 100 and from 100 to 175.",
)
def ppo_cartpole_harder(v: View):
    return Part("higher at the longer goal", ALL, tuple(_rise(v, p, a, b) for p in PPO for a, b in _STEPS))


@claim(
    "C90",
    section=I_,
    paragraph="PPO",
    tables=(36,),
    quote="Moreover, having a discretized state representation helps PPO get a lower first solve run,",
    reading="on each Cart Pole goal (Table 36), PPO on the discretized state first solves in fewer runs (10-set mean) than on the continuous state.",
    compare=comparison(
        "PPO discretized vs continuous, Cart Pole",
        tuple(((e, "ppo-discrete", False), (e, "ppo-continuous", False)) for e in CARTPOLE_PLAIN),
    ),
)
def ppo_cartpole_discretized(v: View):
    return ppo_discretized(v, CARTPOLE_PLAIN)


@claim(
    "C41",
    section=J_,
    paragraph="Overall",
    tables=(37, 39),
    quote="From the results, we can see that Explore-Count GDIR is the only algorithm which solves Mountain Car, indicating that it is indeed a difficult problem.",
    reading="Explore-Count GDIR solves Mountain Car and no other algorithm does: neither the other 10 agents of Table 37 nor PPO (Table 39).",
    notes="Section 5.2 itself says PPO solves Mountain Car (C17).",
    lenient=(
        "'algorithm' as the agents of Table 37 only",
        lambda v: Part(
            "only Explore-Count GDIR solves",
            ALL,
            tuple(
                solved_item(v, "mountaincar", a) if a == ECG else unsolved_item(v, "mountaincar", a)
                for a in TABLE_AGENTS
            ),
        ),
    ),
)
def mc_only_ec_gdir(v: View):
    items = [solved_item(v, "mountaincar", a) if a == ECG else unsolved_item(v, "mountaincar", a) for a in TABLE_AGENTS]
    items += [unsolved_item(v, "mountaincar", p) for p in PPO]
    return Part("only Explore-Count GDIR solves", ALL, tuple(items))


@claim(
    "C42",
    section=J_,
    paragraph="Overall",
    tables=(38,),
    quote="we can see that all Go-Explore variants with GDIR can solve the environment,",
    reading="Go-Explore GDIR, Go-Explore-Count GDIR and Explore-Count GDIR all solve Mountain Car Repeat.",
)
def mcr_all_gdir_solve(v: View):
    return Part("all solve", ALL, tuple(solved_item(v, "mountaincar-repeat", a) for a in GDIR_AGENTS))


@claim(
    "C91",
    section=J_,
    paragraph="Overall",
    tables=(38, 39),
    quote="with Go-Explore GDIR performing the best.",
    reading="on Mountain Car Repeat, Go-Explore GDIR first solves in fewer runs than every other agent run on it: Table 38's (TD/Q by their Train rows) and PPO's (Table 39).",
)
def mcr_ge_gdir_best(v: View):
    return Part(
        "Go-Explore GDIR first", ALL, tuple(faster(v, "mountaincar-repeat", GEG, a) for a in LEARNERS + PPO if a != GEG)
    )


@claim(
    "C92",
    section=J_,
    paragraph="PPO",
    tables=(39,),
    quote="Overall, PPO performs well in the sparse reward modification environment of Mountain Car.",
    reading="each PPO agent solves Mountain Car and Mountain Car Repeat in at least one of its 10 sets.",
    notes="'performs well' is read as 'solves'; the sets solved are given.",
)
def ppo_mountaincar_well(v: View):
    return ppo_solves(v, ("mountaincar", "mountaincar-repeat"), quantifier=EFFECT)


@claim(
    "C93",
    section=J_,
    paragraph="PPO",
    tables=(39,),
    quote="Having a discretized state representation helps PPO get a lower first solve run,",
    reading="on Mountain Car and Mountain Car Repeat (Table 39), PPO on the discretized state first solves in fewer runs (10-set mean) than on the continuous state.",
    compare=lambda: [
        Comparison(
            "PPO discretized vs continuous, Mountain Car",
            tuple(
                ((e, "ppo-discrete", False), (e, "ppo-continuous", False))
                for e in ("mountaincar", "mountaincar-repeat")
            ),
        )
    ],
)
def ppo_mountaincar_discretized(v: View):
    return ppo_discretized(v, ("mountaincar", "mountaincar-repeat"))
