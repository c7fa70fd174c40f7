"""Claims of Section 5.1 (discrete state environments, Tables 1 and 2)."""

from __future__ import annotations

import math

from gdir.claims.common import (
    COMPLEX,
    DISCRETE,
    EC,
    ECG,
    GE,
    GEC,
    GECG,
    GEG,
    LEARNERS,
    NIM,
    TABLE_AGENTS,
    TWINS,
    UNWALLED,
    WALLED,
    comparison,
    faster,
    finite_min,
    lab,
    lower,
    solved_item,
    strict_best,
    tie_as_for,
    twin_pairs,
    unsolved_item,
)
from gdir.claims.engine import ALL, EFFECT, MOST, TREND, Part, _fmt, check, claim, compare, fs
from gdir.claims.views import View

SECTION = "5.1 Discrete state environments"
FIRST = "First Solve"
STEPS = "Minimum Steps"


@claim(
    "C04",
    section=SECTION,
    paragraph=FIRST,
    tables=(1,),
    quote="Overall, Explore-Count GDIR performs the best,",
    reading=(
        "over the 11 discrete environments, Explore-Count GDIR has the lowest first solve run of Table 1 (the "
        "learning runs: TD/Q by their Train rows): strictly lowest counts for, shared lowest a tie, beaten against; "
        "'overall' over unnamed environments: more environments for than against."
    ),
    compare=lambda: [
        c
        for a in (GECG, EC)
        for c in comparison(
            f"Explore-Count GDIR vs {lab(a)}, discrete", tuple(((e, ECG, True), (e, a, True)) for e in DISCRETE)
        )()
    ],
)
def ec_gdir_best_first_solve(v: View):
    return Part(
        "Explore-Count GDIR first solves before every other agent",
        TREND,
        tuple(strict_best(v, e, ECG, LEARNERS) for e in DISCRETE),
    )


@claim(
    "C03",
    section=SECTION,
    paragraph=FIRST,
    tables=(1,),
    quote="with a first solve run of 1 or 2 for most environments, except for Towers of Hanoi with 7 disks where it needs 10.",
    reading=(
        "(a) Explore-Count GDIR's first solve run is 1 or 2 in most (more than half) of the 10 discrete "
        "environments other than Hanoi 7; (b) it is 10 in Hanoi 7."
    ),
    notes="'most ... except' names one exception; the others are counted, not required.",
)
def ec_gdir_first_solve_1_or_2(v: View):
    others = [e for e in DISCRETE if e != "hanoi-7"]
    a = [
        check(f"{e}: Explore-Count GDIR", v.first(e, ECG) in (1, 2), f"first solve {fs(v.first(e, ECG))}")
        for e in others
    ]
    h = v.first("hanoi-7", ECG)
    return [
        Part("first solve run 1 or 2", MOST, tuple(a)),
        Part(
            "Hanoi 7 needs 10",
            ALL,
            (check("hanoi-7: Explore-Count GDIR", h == 10, f"first solve {fs(h)}, the sentence: 10"),),
        ),
    ]


@claim(
    "C05",
    section=SECTION,
    paragraph=FIRST,
    tables=(1,),
    quote="Go-Explore-Count GDIR also does very well, except that it does not solve Towers of Hanoi with 7 disks.",
    reading=("(a) Go-Explore-Count GDIR solves every discrete environment but Hanoi 7; (b) it does not solve Hanoi 7."),
    notes="'does very well' is read as 'solves', as the paragraph itself uses 'do not perform well ... failing to solve'.",
)
def gec_gdir_all_but_hanoi7(v: View):
    a = [solved_item(v, e, GECG) for e in DISCRETE if e != "hanoi-7"]
    return [Part("solves", ALL, tuple(a)), Part("does not solve Hanoi 7", ALL, (unsolved_item(v, "hanoi-7", GECG),))]


@claim(
    "C06",
    section=SECTION,
    paragraph=FIRST,
    tables=(1,),
    quote="Even without GDIR, Explore-Count and Go-Explore-Count still perform well, but may require slightly more runs for first solve.",
    reading=(
        "(a) still perform well: Explore-Count and Go-Explore-Count without GDIR solve every discrete environment "
        "their GDIR twin solves; (b) may require more runs: in at least one environment the variant without GDIR "
        "first solves later than its twin."
    ),
    notes="'slightly' is not quantified: the largest extra number of runs is given.",
    compare=comparison("GDIR vs no GDIR (count variants), discrete", twin_pairs(DISCRETE, TWINS[1:])),
)
def count_without_gdir_more_runs(v: View):
    well, more, gap = [], [], 0.0
    for g, n in TWINS[1:]:
        for e in DISCRETE:
            if v.solved(e, g):
                well.append(
                    check(
                        f"{e}: {lab(n)}, where its GDIR twin solves", v.solved(e, n), f"first solve {fs(v.first(e, n))}"
                    )
                )
            more.append(faster(v, e, g, n, label=f"{e}: {lab(n)} needs more runs than {lab(g)}"))
            if v.solved(e, n) and v.solved(e, g):
                gap = max(gap, v.first(e, n) - v.first(e, g))
    return [
        Part("solves where the GDIR twin solves", ALL, tuple(well)),
        Part("more runs without GDIR", "some", tuple(more), note=f"largest extra runs where both solve: {gap:g}"),
    ]


@claim(
    "C07",
    section=SECTION,
    paragraph=FIRST,
    tables=(1,),
    quote=(
        "Random, TD-Learning, Q-Learning and Go-Explore do not perform well for complex environments like Walled "
        "Maze, Towers of Hanoi, Nim, often failing to solve the environments."
    ),
    reading=(
        "each of Random, TD-Learning (Train, Test), Q-Learning (Train, Test) and Go-Explore leaves most (more than "
        "half) of the 8 walled-maze, Hanoi and Nim environments unsolved."
    ),
)
def baselines_fail_complex(v: View):
    items = []
    for a in ("random", "td-train", "td-test", "q-train", "q-test", GE):
        n = sum(not v.solved(e, a) for e in COMPLEX)
        items.append(
            check(
                f"{lab(a)}",
                n > len(COMPLEX) / 2,
                f"{n} of {len(COMPLEX)} complex environments unsolved",
            )
        )
    return Part("often failing to solve", EFFECT, tuple(items))


@claim(
    "C08",
    section=SECTION,
    paragraph=STEPS,
    tables=(2,),
    quote="In terms of minimum steps, Explore-Count GDIR performs the best for Walled Maze and Nim.",
    reading=(
        "in each walled maze and each Nim, Explore-Count GDIR has the lowest minimum steps of Table 2, strictly "
        "(a shared lowest is a tie, not 'the best')."
    ),
    lenient=(
        "a shared lowest counts as the best",
        lambda v: Part(
            "no agent has lower minimum steps",
            ALL,
            tuple(tie_as_for(strict_best(v, e, ECG, TABLE_AGENTS, "steps_min")) for e in WALLED + NIM),
        ),
    ),
)
def ec_gdir_min_steps_walled_nim(v: View):
    return Part(
        "lowest minimum steps", ALL, tuple(strict_best(v, e, ECG, TABLE_AGENTS, "steps_min") for e in WALLED + NIM)
    )


def _td_best_row(v: View, e: str) -> float:
    return finite_min(v.stat(e, a, "steps_min") for a in ("td-train", "td-test"))


def _td_best(v: View, lenient: bool):
    items = []
    others = [a for a in TABLE_AGENTS if not a.startswith("td-")]
    for e in UNWALLED:
        best = finite_min(v.stat(e, a, "steps_min") for a in others)
        who = [lab(a) for a in others if v.stat(e, a, "steps_min") == best]
        item = compare(
            f"{e}: TD-Learning's better row vs the best other ({', '.join(who)})",
            _td_best_row(v, e),
            best,
            forced=v.forced_steps(e),
        )
        items.append(tie_as_for(item) if lenient else item)
    return Part("TD-Learning has the lowest minimum steps", ALL, tuple(items))


@claim(
    "C09",
    section=SECTION,
    paragraph=STEPS,
    tables=(2,),
    quote="For simple environments like Unwalled Maze, TD-Learning performs the best.",
    reading=(
        "in each unwalled maze, TD-Learning's better row (its Test row: the greedy policy) has the lowest minimum "
        "steps of Table 2, strictly (a tie with another agent is not 'the best')."
    ),
    notes="The paragraph is about minimum steps (efficiency), where the Test rows count.",
    lenient=("a shared lowest counts as the best", lambda v: _td_best(v, True)),
)
def td_min_steps_unwalled(v: View):
    return _td_best(v, False)


_SMALL = ("unwalled-maze-10", "walled-maze-10", "hanoi-3", "nim-11")


@claim(
    "C59",
    section=SECTION,
    paragraph=STEPS,
    tables=(2,),
    quote="This highlights that traditional RL algorithms perform efficiently if the state space is small,",
    reading=(
        "in the smallest environment of each discrete family (Unwalled and Walled Maze 10x10, Hanoi 3, Nim 11), "
        "TD-Learning and Q-Learning (their better row) reach the lowest minimum steps of Table 2 (a tie with the "
        "lowest is efficient)."
    ),
    notes="'small' is read as the smallest instance of each family (at most 100 states).",
)
def traditional_efficient_small(v: View):
    items = []
    for e in _SMALL:
        best = finite_min(v.stat(e, a, "steps_min") for a in TABLE_AGENTS)
        for name, rows in (("TD-Learning", ("td-train", "td-test")), ("Q-Learning", ("q-train", "q-test"))):
            mine = finite_min(v.stat(e, a, "steps_min") for a in rows)
            items.append(
                check(
                    f"{e}: {name} (better row) vs the lowest of Table 2",
                    not math.isnan(mine) and mine <= best,
                    f"{_fmt(mine)} vs {_fmt(best)}",
                )
            )
    return Part("traditional RL efficient in small environments", EFFECT, tuple(items))


@claim(
    "C60",
    section=SECTION,
    paragraph=STEPS,
    tables=(1, 2),
    quote="but Explore-Count performs quite well too even in complex environments.",
    reading=(
        "in each of the 8 complex environments (walled mazes, Hanoi, Nim), Explore-Count (without GDIR) solves, and "
        "no agent without GDIR has lower minimum steps (a tie is fine: 'quite well' is not a superlative)."
    ),
)
def ec_quite_well_complex(v: View):
    no_gdir = [a for a in TABLE_AGENTS if not a.endswith("-gdir") and a != EC]
    items = []
    for e in COMPLEX:
        best = finite_min(v.stat(e, a, "steps_min") for a in no_gdir)
        mine = v.stat(e, EC, "steps_min")
        ok = not math.isnan(mine) and (math.isnan(best) or mine <= best)
        items.append(check(f"{e}: Explore-Count vs the lowest without GDIR", ok, f"{_fmt(mine)} vs {_fmt(best)}"))
    return Part("Explore-Count solves efficiently", EFFECT, tuple(items))


_GO_PAIRS = ((GE, EC), (GEG, ECG), (GEC, EC), (GECG, ECG))


def _go_higher(v: View):
    items = []
    for e in DISCRETE:
        for go, ec in _GO_PAIRS:
            if v.solved(e, go) and v.solved(e, ec):
                items.append(lower(v, e, ec, go, "steps_min", label=f"{e}: {lab(go)} higher than {lab(ec)}"))
    return items


@claim(
    "C10",
    section=SECTION,
    paragraph=STEPS,
    tables=(2,),
    quote="Go variants (Go-Explore, Go-Explore-Count) do not perform very efficiently, often having higher minimum steps.",
    reading=(
        "over the discrete environments and GDIR settings where a Go variant and Explore-Count (the variant without "
        "the 'Go' step, same GDIR setting) both solve, the Go variant has higher minimum steps in most (more than "
        "half) of the pairs; an equal pair is not 'higher'."
    ),
    notes="'higher' than what is not said; the comparison is with Explore-Count. Every solver of Hanoi 3 and Nim reaches the same minimum.",
    lenient=(
        "'often' as a tendency: more pairs higher than lower, ties set aside",
        lambda v: Part("higher minimum steps", TREND, tuple(_go_higher(v))),
    ),
    compare=comparison(
        "Explore-Count vs Go variants (min steps), discrete",
        tuple(((e, ec, True), (e, go, True)) for e in DISCRETE for go, ec in _GO_PAIRS),
        "steps_min",
    ),
)
def go_variants_higher_min_steps(v: View):
    return Part("higher minimum steps", MOST, tuple(_go_higher(v)))


@claim(
    "C61",
    section=SECTION,
    paragraph='Problems with jumping to the "Go" state',
    tables=(1,),
    quote="Go-Explore does not perform well and often does not solve the environments.",
    reading="Go-Explore, with and without GDIR, leaves most (more than half) of its 22 (environment, GDIR setting) cells of Table 1 unsolved.",
)
def go_explore_often_unsolved(v: View):
    return Part("unsolved", MOST, tuple(unsolved_item(v, e, a) for a in (GE, GEG) for e in DISCRETE))


def _gec_vs_ge(v: View):
    return [faster(v, e, c, g) for c, g in ((GEC, GE), (GECG, GEG)) for e in DISCRETE]


def _gec_lenient(v: View):
    items = []
    for c, g in ((GEC, GE), (GECG, GEG)):
        sc, sg = sum(v.solved(e, c) for e in DISCRETE), sum(v.solved(e, g) for e in DISCRETE)
        slower = [e for e in DISCRETE if v.first(e, c) > v.first(e, g)]
        items.append(
            check(
                f"{lab(c)} vs {lab(g)}",
                sc > sg and not slower,
                f"solves {sc} vs {sg}; slower in {', '.join(slower) or 'none'}",
            )
        )
    return Part("solves more, nowhere slower", ALL, tuple(items))


@claim(
    "C11",
    section=SECTION,
    paragraph='Problems with jumping to the "Go" state',
    tables=(1,),
    quote=(
        "That said, with a more efficient exploration policy using count-based methods, Go-Explore-Count mitigates "
        'the issues of jumping to the "Go" state and does quite well for the environments.'
    ),
    reading=(
        "with and without GDIR, Go-Explore-Count first solves each discrete environment in fewer runs than "
        "Go-Explore (the same agent with a random explore policy); both unsolved is a tie."
    ),
    lenient=("Go-Explore-Count solves more environments and is nowhere slower", _gec_lenient),
    compare=comparison(
        "Go-Explore-Count vs Go-Explore, discrete",
        tuple(((e, c, True), (e, g, True)) for e in DISCRETE for c, g in ((GEC, GE), (GECG, GEG))),
    ),
)
def gec_mitigates_go(v: View):
    return Part("Go-Explore-Count first solves earlier", EFFECT, tuple(_gec_vs_ge(v)))
