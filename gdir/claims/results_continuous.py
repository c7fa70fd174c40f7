"""Claims of Section 5.2 (continuous state environments, Table 3)."""

from __future__ import annotations

from gdir.claims.common import (
    CARTPOLE_PLAIN,
    COUNT_AGENTS,
    EC,
    ECG,
    GE,
    GEC,
    GECG,
    GEG,
    GO_EXPLORE,
    PPO,
    PPO_ENVS,
    TABLE3_AGENTS,
    comparison,
    faster,
    lab,
    ppo_discretized,
    ppo_solves,
    solved_item,
    tie_as_for,
    unsolved_item,
    with_r_faster,
)
from gdir.claims.engine import ALL, EFFECT, FIRST_FLOOR, SOME, Comparison, Part, check, claim, compare, fs
from gdir.claims.views import View

SECTION = "5.2 Continuous state environments"
FIRST = "First Solve Run"
REPEATED = "Repeated States/Actions"


def _vs_ppo(env: str, agent: str):
    return [Comparison(f"{lab(agent)} vs {lab(p)}, {env}", (((env, agent, True), (env, p, False)),)) for p in PPO]


@claim(
    "C62",
    section=SECTION,
    paragraph="Overview",
    tables=(3,),
    quote=(
        "As Cart Pole has a high chance of encountering the same state (usually the equilibrium state where pole is "
        "balanced), which can negatively affect count-based algorithms by artificially inflating the visit counts,"
    ),
    reading=(
        "inflated visit counts can hurt the count-based agents: for at least one count-based agent "
        "(Go-Explore-Count, Explore-Count, with and without GDIR) and Cart Pole goal, encoding repeated states as "
        "new states (the R columns) lowers the first solve run."
    ),
    notes="'can' asserts a possibility; the counts over all 12 pairs are given.",
)
def repeated_states_motivation(v: View):
    items = [with_r_faster(v, e, a) for e in CARTPOLE_PLAIN for a in COUNT_AGENTS]
    return Part("R lowers the count-based agents' first solve run", SOME, tuple(items))


def _best_at(v: View, env: str, agent: str, run: float | None, lenient: bool = False):
    """``agent`` first solves ``env`` before every other agent of Table 3, in run ``run``: one
    statement, so the stated run is one more item of it."""
    items = [tie_as_for(i) if lenient else i for i in (faster(v, env, agent, o) for o in TABLE3_AGENTS if o != agent)]
    if run is not None:
        x = v.first(env, agent)
        items.append(check(f"{env}: {lab(agent)}", x == run, f"first solve {fs(x)}, the sentence: {run:g}"))
    what = f"{lab(agent)} first solves before every other agent of Table 3" + (f", in run {run:g}" if run else "")
    return Part(what, ALL, tuple(items))


@claim(
    "C12",
    section=SECTION,
    paragraph=FIRST,
    tables=(3,),
    quote="Overall, Go-Explore-Count GDIR performs the best for Cart Pole 50 with a first solve run of 3,",
    reading=(
        "on Cart Pole 50, Go-Explore-Count GDIR first solves in fewer runs than every other agent of Table 3 (PPO: "
        "its 10-set mean), strictly, and in run 3 (the stated run is one more item of the statement)."
    ),
    notes="A named environment: 'Overall' ranges over nothing, the statement is definite.",
    lenient=("a shared best counts as the best", lambda v: _best_at(v, "cartpole-50", GECG, 3, True)),
    compare=lambda: _vs_ppo("cartpole-50", GECG),
)
def cp50_gec_gdir_best(v: View):
    return _best_at(v, "cartpole-50", GECG, 3)


@claim(
    "C13",
    section=SECTION,
    paragraph=FIRST,
    tables=(3,),
    quote="while Go-Explore GDIR performs the best for Cart Pole 175 with a first solve run of 20.",
    reading="on Cart Pole 175, Go-Explore GDIR first solves in fewer runs than every other agent of Table 3, and in run 20.",
    compare=lambda: _vs_ppo("cartpole-175", GEG),
)
def cp175_ge_gdir_best(v: View):
    return _best_at(v, "cartpole-175", GEG, 20)


@claim(
    "C14",
    section=SECTION,
    paragraph=FIRST,
    tables=(3,),
    quote="They both perform equally well for Cart Pole 100 with a first solve run of 6.",
    reading=(
        "on Cart Pole 100, Go-Explore GDIR and Go-Explore-Count GDIR both first solve in run 6, and each in fewer "
        "runs than every agent of Table 3 but the other."
    ),
    notes="'perform equally well' is read as 'equal, and the best', as the paragraph ranks the agents.",
)
def cp100_both_6(v: View):
    a, b = v.first("cartpole-100", GEG), v.first("cartpole-100", GECG)
    items = [
        check("cartpole-100: Go-Explore GDIR", a == 6, f"first solve {fs(a)}, the sentence: 6"),
        check("cartpole-100: Go-Explore-Count GDIR", b == 6, f"first solve {fs(b)}, the sentence: 6"),
    ]
    items += [faster(v, "cartpole-100", x, o) for x in (GEG, GECG) for o in TABLE3_AGENTS if o not in (GEG, GECG)]
    return Part("both in run 6, before every other agent", ALL, tuple(items))


@claim(
    "C15",
    section=SECTION,
    paragraph=FIRST,
    tables=(3, 37),
    quote="Explore-Count GDIR performs the best for Mountain Car with a first solve run of 7.",
    reading="on Mountain Car, Explore-Count GDIR first solves in fewer runs than every other agent of Table 3, and in run 7.",
    notes=(
        "The paper contradicts itself: Table 3 and this sentence print 7, the full Table 37 prints first solve run 3 "
        "(7 is its solve count, 7/100); the published view reads Table 37."
    ),
    compare=lambda: _vs_ppo("mountaincar", ECG),
)
def mc_ec_gdir_best(v: View):
    return _best_at(v, "mountaincar", ECG, 7)


_LEADERS = (
    ("cartpole-50", GECG),
    ("cartpole-175", GEG),
    ("cartpole-100", GEG),
    ("cartpole-100", GECG),
    ("mountaincar", ECG),
)


@claim(
    "C16",
    section=SECTION,
    paragraph=FIRST,
    tables=(3,),
    quote="These all learn faster and are more adaptable than PPO.",
    reading=(
        "each agent the paragraph names, in its environment (Go-Explore-Count GDIR on Cart Pole 50, Go-Explore GDIR "
        "on 175, both on 100, Explore-Count GDIR on Mountain Car), first solves in fewer runs than each PPO agent's "
        "10-set mean there."
    ),
    compare=lambda: [
        Comparison(f"Section 5.2 leaders vs {lab(p)}", tuple(((e, a, True), (e, p, False)) for e, a in _LEADERS))
        for p in PPO
    ],
)
def leaders_faster_than_ppo(v: View):
    return Part("faster than PPO", ALL, tuple(faster(v, e, a, p) for e, a in _LEADERS for p in PPO))


_LONG = ("cartpole-100", "cartpole-100r", "cartpole-175", "cartpole-175r")


@claim(
    "C63",
    section=SECTION,
    paragraph=FIRST,
    tables=(3,),
    quote=(
        'Contrasting with the results from the discrete environments, this highlights that the "Go" step is useful '
        "if solving the environment is linked to long trajectories."
    ),
    reading=(
        "where solving needs long trajectories (Cart Pole 100 and 175, plain and R), the better Go variant "
        "(Go-Explore or Go-Explore-Count) first solves in fewer runs than Explore-Count (no 'Go' step), with and "
        "without GDIR."
    ),
    notes=(
        "Solutions of the 100x100 mazes are far longer (over a thousand steps), and there Explore-Count is the faster; "
        "the reading keeps to the environments the paragraph discusses."
    ),
)
def go_step_long_trajectories(v: View):
    items = []
    for e in _LONG:
        for gos, ec in (((GE, GEC), EC), ((GEG, GECG), ECG)):
            best = min(v.first(e, a) for a in gos)
            who = " / ".join(lab(a) for a in gos)
            items.append(compare(f"{e}: best of {who} vs {lab(ec)}", best, v.first(e, ec), fmt=fs, forced=FIRST_FLOOR))
    return Part("the Go variants first solve earlier", EFFECT, tuple(items))


@claim(
    "C17",
    section=SECTION,
    paragraph=REPEATED,
    tables=(3, 36, 39),
    quote="For Cart Pole 175 and Mountain Car, the non-GDIR methods fail to solve it, while PPO still manages to,",
    reading=(
        "(a) Go-Explore, Go-Explore-Count and Explore-Count (without GDIR) leave Cart Pole 175 and Mountain Car "
        "unsolved; (b) each PPO agent solves both in at least one of its 10 sets."
    ),
    notes="'the non-GDIR methods' is read as Table 3's Go-Explore variants without GDIR (Random, TD and Q fail too).",
)
def non_gdir_fail_cp175_mc(v: View):
    envs = ("cartpole-175", "mountaincar")
    return [
        Part("the non-GDIR methods fail", ALL, tuple(unsolved_item(v, e, a) for e in envs for a in (GE, GEC, EC))),
        Part("PPO solves", ALL, tuple(solved_item(v, e, p) for e in envs for p in PPO)),
    ]


@claim(
    "C18",
    section=SECTION,
    paragraph=REPEATED,
    tables=(3, 36),
    quote="That said, for Cart Pole 175R, Go-Explore and Go-Explore-Count and their GDIR variants have a lower first solve run than PPO,",
    reading=(
        "on Cart Pole 175R each of Go-Explore, Go-Explore GDIR, Go-Explore-Count and Go-Explore-Count GDIR first "
        "solves in fewer runs than each PPO agent's 10-set mean."
    ),
    notes=(
        "PPO has no repeated-states run: Table 3's 175R cells repeat its Cart Pole 175 sets (contradictions.md), "
        "so the comparison is with PPO on the plain environment."
    ),
    compare=lambda: [
        Comparison(
            f"Go variants vs {lab(p)}, Cart Pole 175R",
            tuple((("cartpole-175r", a, True), ("cartpole-175", p, False)) for a in (GE, GEG, GEC, GECG)),
        )
        for p in PPO
    ],
)
def cp175r_go_beat_ppo(v: View):
    return Part(
        "lower than PPO", ALL, tuple(faster(v, "cartpole-175r", a, p) for a in (GE, GEG, GEC, GECG) for p in PPO)
    )


@claim(
    "C64",
    section=SECTION,
    paragraph=REPEATED,
    tables=(30, 31, 32, 33, 34, 35),
    quote="which highlights distinct repeated states could be helpful for tasks with repeated states.",
    reading=(
        "encoding repeated states as new states helps on Cart Pole for at least one Go-Explore variant and goal: "
        "with R it first solves in fewer runs than without."
    ),
    notes=(
        "'could be helpful' asserts a possibility. The evidence the sentence offers (175R against PPO) does not "
        "compare R with no R; that comparison is made here, over all 18 pairs."
    ),
)
def repeated_states_could_help(v: View):
    items = [with_r_faster(v, e, a) for e in CARTPOLE_PLAIN for a in GO_EXPLORE]
    return Part("R lowers the first solve run", SOME, tuple(items))


@claim(
    "C19",
    section=SECTION,
    paragraph=REPEATED,
    tables=(3, 39),
    quote="For Mountain Car Repeat, Go-Explore GDIR has a lower first solve run than PPO.",
    reading="on Mountain Car Repeat, Go-Explore GDIR first solves in fewer runs than each PPO agent's 10-set mean.",
    compare=lambda: _vs_ppo("mountaincar-repeat", GEG),
)
def mcr_ge_gdir_beats_ppo(v: View):
    return Part("lower than PPO", ALL, tuple(faster(v, "mountaincar-repeat", GEG, p) for p in PPO))


@claim(
    "C65",
    section=SECTION,
    paragraph="Improving PPO performance",
    tables=(36, 39),
    quote="PPO solves the environments even with a continuous state space,",
    reading=(
        "PPO on the continuous state solves each environment it is run on (Cart Pole 50, 100, 175, Mountain Car, "
        "Mountain Car Repeat) in at least one of its 10 sets (its mean is a number, not '-')."
    ),
    notes="The sets solved are given: 'solves' for a 10-set agent is the paper's own convention (an average, not '-').",
)
def ppo_continuous_solves(v: View):
    return ppo_solves(v, PPO_ENVS, ("ppo-continuous",))


@claim(
    "C20",
    section=SECTION,
    paragraph="Improving PPO performance",
    tables=(3, 36, 39),
    quote="With discretized binning of the continuous states, PPO performs even better, highlighting the usefulness of abstracting state space.",
    reading=(
        "in every PPO environment (Cart Pole 50, 100, 175, Mountain Car, Mountain Car Repeat), PPO on the "
        "discretized state first solves in fewer runs (10-set mean) than PPO on the continuous state."
    ),
    compare=comparison(
        "PPO discretized vs continuous (sets)",
        tuple(((e, "ppo-discrete", False), (e, "ppo-continuous", False)) for e in PPO_ENVS),
    ),
)
def ppo_discretized_better(v: View):
    return ppo_discretized(v, PPO_ENVS)
