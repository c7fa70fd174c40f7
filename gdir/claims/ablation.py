"""Claims of Section 5.3 (the ablation study, Tables 4 and 5)."""

from __future__ import annotations

from gdir.claims.common import (
    COUNT_AGENTS,
    EC,
    ECG,
    RANGES,
    comparison,
    faster,
    lab,
    lower,
    no_replay_first_items,
    no_replay_rate_max,
    no_replay_shorter,
    random_agent,
    random_key,
    random_range_sequence,
    repeats_solution,
    replay_rate_items,
)
from gdir.claims.engine import ALL, EFFECT, FIRST_FLOOR, SOME, TREND, Comparison, Part, check, claim, compare, fs
from gdir.claims.views import View

SECTION = "5.3 Ablation study"
CALIBRATED = "What if intrinsic rewards are wrongly calibrated?"
REPLAY = "What if we remove hippocampal replay?"
W100 = "walled-maze-100"


def _adjacent(metric: str, lower_is_better: bool):
    return lambda: [
        Comparison(
            f"smaller range vs the next larger range ({metric}, 10 trials)",
            tuple((random_key(a), random_key(b)) for a, b in zip(RANGES, RANGES[1:])),
            metric,
            lower_is_better,
        )
    ]


@claim(
    "C21",
    section=SECTION,
    paragraph=CALIBRATED,
    tables=(4,),
    quote="it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the overall solve rate decreases,",
    reading="the solve rate (10-trial mean) decreases at every step of the range [-1,0], [-5,0], [-10,0], [-20,0], [-50,0].",
    compare=_adjacent("solve_count", False),
)
def random_range_solve_rate(v: View):
    return random_range_sequence(v, "solve rate")


@claim(
    "C22",
    section=SECTION,
    paragraph=CALIBRATED,
    tables=(4,),
    quote="first solve run increases,",
    reading="the first solve run (10-trial mean, unsolved = 100) increases at every step of the range.",
    compare=_adjacent("first_solve_run_budget", True),
)
def random_range_first_solve(v: View):
    return random_range_sequence(v, "first solve run")


@claim(
    "C23",
    section=SECTION,
    paragraph=CALIBRATED,
    tables=(4,),
    quote="and first solve memory size increases, indicating more exploration of the environment.",
    reading="the first-solve memory size (mean over the solved trials, as Table 4 prints it) increases at every step of the range.",
    notes="At [-50,0] Table 4's memory is the mean of the 2 solved trials, the other columns' of 10 (contradictions.md).",
)
def random_range_memory(v: View):
    return random_range_sequence(v, "first-solve memory")


@claim(
    "C24",
    section=SECTION,
    paragraph=CALIBRATED,
    tables=(4,),
    quote="This increased exploration may lead to a lower minimum step, but at the cost of slower adaptation or even failing to solve the environment.",
    reading=(
        "against Explore-Count with the Manhattan GDIR on Walled Maze 100x100: (a) may lead to a lower minimum step: "
        "some random range has a lower mean minimum steps; (b) at the cost of slower adaptation: every range has a "
        "higher mean first solve run; (c) or even failing: some trial is unsolved."
    ),
)
def random_range_lower_min_steps(v: View):
    man_min, man_fs = v.stat(W100, ECG, "steps_min"), v.first(W100, ECG)
    a = [
        compare(
            f"[-{r},0] vs Manhattan: min steps",
            v.stat(W100, random_agent(r), "steps_min"),
            man_min,
            forced=v.forced_steps(W100),
        )
        for r in RANGES
    ]
    b = [
        compare(f"[-{r},0] vs Manhattan: first solve run", man_fs, v.first(*random_key(r)), fmt=fs, forced=FIRST_FLOOR)
        for r in RANGES
    ]
    c = []
    for r in RANGES:
        s, n = v.sets_solved(W100, random_agent(r))
        c.append(check(f"[-{r},0]", s < n, f"{n - s} of {n} trials unsolved"))
    return [
        Part("lower minimum step", SOME, tuple(a)),
        Part("slower adaptation", ALL, tuple(b)),
        Part("or even failing to solve", SOME, tuple(c)),
    ]


def _calibrated_lenient(v: View):
    items = [
        lower(v, W100, ECG, EC, "first_solve_memory", label="Manhattan vs none: states explored before the first solve")
    ]
    items += [faster(v, W100, ECG, random_agent(r), label=f"Manhattan vs [-{r},0]: first solve run") for r in RANGES]
    return Part(
        "the calibrated GDIR solves with less exploration, and sooner than a miscalibrated one", ALL, tuple(items)
    )


@claim(
    "C25",
    section=SECTION,
    paragraph=CALIBRATED,
    tables=(4,),
    quote="Overall, we can see that GDIR can help solve the environment faster if calibrated correctly,",
    reading=(
        "on Walled Maze 100x100 (Table 4), Explore-Count with the correctly calibrated (Manhattan) GDIR first solves "
        "in fewer runs than with no intrinsic reward (the '0' column: Explore-Count)."
    ),
    notes="Both print first solve run 1: the table cannot show GDIR solving in fewer runs than no GDIR here.",
    lenient=(
        "'faster' within the first run: fewer states explored before the first solve than without GDIR (first-solve "
        "memory 5069 vs 7552 in Table 4), and fewer runs than with each random range",
        _calibrated_lenient,
    ),
    compare=comparison(
        "Manhattan GDIR vs each random range and no GDIR, Walled Maze 100",
        tuple(((W100, ECG, True), k) for k in [random_key(r) for r in RANGES] + [(W100, EC, True)]),
    ),
)
def gdir_calibrated_faster(v: View):
    return Part(
        "calibrated GDIR faster than none", SOME, (faster(v, W100, ECG, EC, label="Manhattan vs none (the 0 column)"),)
    )


@claim(
    "C66",
    section=SECTION,
    paragraph=CALIBRATED,
    tables=(4,),
    quote="and is important for fast adaptability to a new environment.",
    reading=(
        "on Walled Maze 100x100 (Table 4), without a correctly calibrated GDIR (no intrinsic reward, or any random "
        "range) Explore-Count first solves later than with the Manhattan GDIR."
    ),
)
def gdir_important_for_adaptability(v: View):
    items = [faster(v, W100, ECG, EC, label="Manhattan vs none (the 0 column)")]
    items += [faster(v, W100, ECG, random_agent(r), label=f"Manhattan vs [-{r},0]") for r in RANGES]
    return Part("slower without the calibrated GDIR", EFFECT, tuple(items))


@claim(
    "C26",
    section=SECTION,
    paragraph=REPLAY,
    tables=(5,),
    quote="From Table 5, hippocampal replay does not affect first solve run and memory size, since hippocampal replay only happens after a successful first solve.",
    reading="for each of the four agents of Table 5 (Walled Maze 100x100), the first solve run and the first-solve memory size are the same with and without replay.",
)
def replay_no_effect_first_solve(v: View):
    return Part("same first solve run and memory", ALL, tuple(no_replay_first_items(v, (W100,), COUNT_AGENTS)))


@claim(
    "C27",
    section=SECTION,
    paragraph=REPLAY,
    tables=(5,),
    quote="After the first solve, having no hippocampal replay causes the agent to explore, which leads to lower solve rate and higher maximum step.",
    reading="for each of the four agents of Table 5, without replay (a) a lower solve rate and (b) a higher maximum of the solving steps.",
    compare=comparison(
        "replay vs no replay (solve count), Walled Maze 100",
        tuple(((W100, a, True), (W100, a, False)) for a in COUNT_AGENTS),
        "solve_count",
        False,
    ),
)
def no_replay_lower_rate_higher_max(v: View):
    return no_replay_rate_max(v, (W100,), EFFECT)


@claim(
    "C67",
    section=SECTION,
    paragraph=REPLAY,
    tables=(5,),
    quote="While increased exploration may allow the agent to attain a lower minimum step,",
    reading="for at least one agent of Table 5, the run without replay reaches lower minimum steps than with replay.",
)
def no_replay_may_lower_min(v: View):
    return no_replay_shorter(v, (W100,), SOME)


@claim(
    "C68",
    section=SECTION,
    paragraph=REPLAY,
    tables=(5,),
    quote="hippocampal replay can consolidate a good trajectory and repeat it consistently.",
    reading="for at least one agent of Table 5, with replay every run from the first solve on solves (solve count = 101 - first solve run).",
)
def replay_repeats_table5(v: View):
    return Part("repeats its solution", SOME, tuple(repeats_solution(v, W100, a) for a in COUNT_AGENTS))


@claim(
    "C69",
    section=SECTION,
    paragraph=REPLAY,
    tables=(5,),
    quote="Overall, hippocampal replay is very important for consistent performance and helps an agent remember successful trajectories which solve its current environment.",
    reading=(
        "over the four agents of Table 5: (a) consistent performance: with replay the solving steps spread less "
        "(max - min) than without; (b) remember: with replay a higher solve rate; 'overall': more agents for than "
        "against."
    ),
)
def replay_important(v: View):
    spread = []
    for a in COUNT_AGENTS:
        s1 = v.stat(W100, a, "steps_max", True) - v.stat(W100, a, "steps_min", True)
        s0 = v.stat(W100, a, "steps_max", False) - v.stat(W100, a, "steps_min", False)
        spread.append(compare(f"{lab(a)}: spread of the solving steps with vs without replay", s1, s0))
    return [
        Part("steadier steps with replay", TREND, tuple(spread)),
        Part("higher solve rate with replay", TREND, tuple(replay_rate_items(v, (W100,)))),
    ]
