"""Claims of Appendix A (TD/Q) and the discrete appendices E-H (Tables 8-29)."""

from __future__ import annotations

from gdir.claims.common import (
    COUNT_AGENTS,
    EC,
    ECG,
    GEC,
    GECG,
    GO_EXPLORE,
    LEARNERS,
    PAPER_ENVS,
    RANGES,
    TABLE_AGENTS,
    UNWALLED,
    WALLED,
    group_best_items,
    no_replay_first_items,
    no_replay_rate_max,
    no_replay_shorter,
    random_agent,
    random_key,
    random_range_sequence,
    solved_item,
    unsolved_item,
)
from gdir.claims.engine import ALL, SOME, TREND, Part, check, claim, fs
from gdir.claims.views import View

W100 = "walled-maze-100"


@claim(
    "C74",
    section="Appendix A.2",
    tables=(*range(8, 36), 37, 38),
    quote="For our agent, the training phase uses $\\epsilon = 1$ to explore the state space, and the testing phase uses $\\epsilon = 0$ to greedily select actions.",
    reading=(
        "with epsilon = 1 in training for both agents (A.1 and A.2), TD-Learning and Q-Learning act uniformly at "
        "random while they learn: their Train rows are the same random walk, identical in every environment of "
        "Tables 8-38 (solve count, first solve run, minimum and maximum steps); only the memory differs."
    ),
    notes=(
        "A consequence the tables decide: the learning-speed comparisons with TD/Q (their Train rows) are "
        "comparisons with random exploration."
    ),
)
def td_q_train_identical(v: View):
    items = []
    for e in PAPER_ENVS:
        a = tuple(v.stat(e, "td-train", c) for c in ("steps_min", "steps_max")) + (
            v.first(e, "td-train"),
            v.solve_count(e, "td-train"),
        )
        b = tuple(v.stat(e, "q-train", c) for c in ("steps_min", "steps_max")) + (
            v.first(e, "q-train"),
            v.solve_count(e, "q-train"),
        )
        same = all(x == y or (x != x and y != y) for x, y in zip(a, b))
        items.append(
            check(
                f"{e}: TD-Learning (Train) vs Q-Learning (Train)",
                same,
                f"first solve {fs(a[2])} vs {fs(b[2])}, solved {a[3]:g} vs {b[3]:g}",
            )
        )
    return Part("identical Train rows", ALL, tuple(items))


@claim(
    "C33",
    section="Appendix E.1",
    tables=(8, 9, 10),
    quote="TD-Learning, Go-Explore-Count and Explore-Count and their GDIR variants perform the best.",
    reading=(
        "in each unwalled maze with replay, each of TD-Learning, Go-Explore-Count, Go-Explore-Count GDIR, "
        "Explore-Count and Explore-Count GDIR first solves in fewer runs than every agent outside this group "
        "(learning runs: TD/Q by their Train rows); tying the best agent outside is a tie."
    ),
    notes="The paper marks 'best' by bold type, lost in the text; the first solve run is the paper's main measure.",
    lenient=(
        "TD-Learning by its Test row (the greedy policy after training), as the bold type may mark",
        lambda v: Part(
            "the group first solves before the others",
            ALL,
            tuple(i for e in UNWALLED for i in group_best_items(v, e, ("td-test", GEC, GECG, EC, ECG), LEARNERS)),
        ),
    ),
)
def unwalled_best_agents(v: View):
    group = ("td-train", GEC, GECG, EC, ECG)
    return Part(
        "the group first solves before the others",
        ALL,
        tuple(i for e in UNWALLED for i in group_best_items(v, e, group, LEARNERS)),
    )


@claim(
    "C75",
    section="Appendix E.2",
    tables=(8, 9, 10, 11, 12, 13),
    quote="It can be seen that hippocampal replay does not affect first solve run and memory size, since hippocampal replay only happens after a successful first solve.",
    reading="for each Go-Explore variant in each unwalled maze, the first solve run and the first-solve memory are the same with replay (Tables 8-10) and without (Tables 11-13).",
)
def unwalled_replay_no_effect(v: View):
    return Part("same first solve run and memory", ALL, tuple(no_replay_first_items(v, UNWALLED)))


@claim(
    "C76",
    section="Appendix E.2",
    tables=(8, 9, 10, 11, 12, 13),
    quote=(
        "After the first solve, having no hippocampal replay causes the agent to explore instead of consolidating "
        "good experiences, which generally leads to lower solve rate and higher maximum solve time step."
    ),
    reading=(
        "over the Go-Explore variants of the unwalled mazes, without replay (a) a lower solve rate (pairs where "
        "either setting solves) and (b) a higher maximum of the solving steps (pairs where both solve), in more "
        "pairs than not ('generally')."
    ),
)
def unwalled_no_replay_rate_max(v: View):
    return no_replay_rate_max(v, UNWALLED, TREND)


@claim(
    "C28",
    section="Appendix E.2",
    tables=(8, 9, 10, 11, 12, 13),
    quote="Increased exploration may be a good thing in the long run, as the agent generally finds a shorter solution than the corresponding agents with hippocampal replay.",
    reading="over the Go-Explore variants of the unwalled mazes that solve both ways, the run without replay reaches lower minimum steps in more pairs than not.",
)
def no_replay_shorter_solution(v: View):
    return no_replay_shorter(v, UNWALLED, TREND)


@claim(
    "C29",
    section="Appendix E.2",
    tables=(11, 12, 13),
    quote="Here, some of the agents without hippocampal replay even manage to find the shortest path (18, 38, 198 for 10x10, 20x20 and 100x100 maze sizes respectively).",
    reading="in each unwalled maze, some Go-Explore variant without replay reaches minimum steps 2(N-1) (18, 38, 198), the Manhattan distance from start to door: a shortest path.",
)
def no_replay_shortest_path(v: View):
    items = []
    for e, n in zip(UNWALLED, (10, 20, 100)):
        vals = [v.stat(e, a, "steps_min", False) for a in GO_EXPLORE]
        best = min((x for x in vals if x == x), default=float("nan"))
        items.append(
            check(
                f"{e}: lowest without replay (shortest path {2 * (n - 1)})", best == 2 * (n - 1), f"min steps {best:g}"
            )
        )
    return Part("shortest path found", ALL, tuple(items))


@claim(
    "C34",
    section="Appendix F.1",
    tables=(14, 15, 16),
    quote="Go-Explore-Count and Explore-Count and their GDIR variants perform the best.",
    reading=(
        "in each walled maze with replay, each of Go-Explore-Count, Go-Explore-Count GDIR, Explore-Count and "
        "Explore-Count GDIR first solves in fewer runs than every agent outside this group (TD/Q by their Train rows)."
    ),
)
def walled_best_agents(v: View):
    return Part(
        "the group first solves before the others",
        ALL,
        tuple(i for e in WALLED for i in group_best_items(v, e, COUNT_AGENTS, LEARNERS)),
    )


@claim(
    "C77",
    section="Appendix F.2",
    tables=(14, 15, 16, 17, 18, 19),
    quote="It can be seen that hippocampal replay does not affect first solve run and memory size, since hippocampal replay only happens after a successful first solve.",
    reading="for each Go-Explore variant in each walled maze, the first solve run and the first-solve memory are the same with replay (Tables 14-16) and without (Tables 17-19).",
)
def walled_replay_no_effect(v: View):
    return Part("same first solve run and memory", ALL, tuple(no_replay_first_items(v, WALLED)))


@claim(
    "C78",
    section="Appendix F.2",
    tables=(14, 15, 16, 17, 18, 19),
    quote=(
        "After the first solve, having no hippocampal replay causes the agent to explore instead of consolidating "
        "good experiences, which generally leads to lower solve rate and higher maximum solve time step."
    ),
    reading="as C76, over the walled mazes: without replay a lower solve rate and a higher maximum of the solving steps, in more pairs than not.",
)
def walled_no_replay_rate_max(v: View):
    return no_replay_rate_max(v, WALLED, TREND)


@claim(
    "C79",
    section="Appendix F.2",
    tables=(14, 15, 16, 17, 18, 19),
    quote="Increased exploration may be a good thing in the long run, as the agent generally finds a shorter solution than the corresponding agents with hippocampal replay.",
    reading="as C28, over the walled mazes: without replay lower minimum steps in more pairs than not.",
)
def walled_no_replay_shorter(v: View):
    return no_replay_shorter(v, WALLED, TREND)


_F3 = "It can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the overall solve rate decreases,"


@claim(
    "C80",
    section="Appendix F.3",
    tables=(20, 21, 22, 23, 24),
    quote=_F3,
    reading="as C21 on Tables 20-24: the 10-trial mean solve rate decreases at every step of the range.",
)
def f3_solve_rate(v: View):
    return random_range_sequence(v, "solve rate")


@claim(
    "C81",
    section="Appendix F.3",
    tables=(20, 21, 22, 23, 24),
    quote="first solve run increases,",
    reading="as C22 on Tables 20-24: the 10-trial mean first solve run (unsolved = 100) increases at every step.",
)
def f3_first_solve(v: View):
    return random_range_sequence(v, "first solve run")


@claim(
    "C82",
    section="Appendix F.3",
    tables=(20, 21, 22, 23, 24),
    quote="first solve memory size increases indicating more exploration of the environment.",
    reading="as C23 on Tables 20-24: the first-solve memory (mean over the solved trials) increases at every step.",
)
def f3_memory(v: View):
    return random_range_sequence(v, "first-solve memory")


@claim(
    "C83",
    section="Appendix F.3",
    tables=(16, 20, 21, 22, 23, 24),
    quote=(
        "Explore-Count GDIR with random intrinsic rewards generally achieve a lower minimum solve time step compared "
        "to the actual Manhattan intrinsic reward for Walled Maze 100x100 (see Table 16), due to their increased "
        "exploration leading to a higher chance of finding a shorter path."
    ),
    reading=(
        "over the 50 random-range trials, more reach lower minimum steps than the Manhattan GDIR's (Table 16) than "
        "do not (an unsolved trial reaches none: against)."
    ),
)
def random_trials_lower_min(v: View):
    man = v.stat(W100, ECG, "steps_min")
    items = []
    for r in RANGES:
        for row in v.get(*random_key(r)):
            m = row.get("steps_min")
            ok = m is not None and m == m and m < man
            items.append(
                check(
                    f"[-{r},0] trial {row['trial'] + 1} vs Manhattan {man:g}",
                    ok,
                    "unsolved" if m is None or m != m else f"min steps {m:g}",
                )
            )
    return Part("lower minimum steps than Manhattan", TREND, tuple(items))


@claim(
    "C84",
    section="Appendix F.3",
    tables=(16, 20, 21, 22, 23, 24),
    quote="This, however, comes at the cost of slower adaptation and sometimes even failing to solve the environment.",
    reading="(a) every random range has a higher mean first solve run than the Manhattan GDIR; (b) sometimes failing: some trial is unsolved.",
)
def random_trials_slower(v: View):
    man = v.first(W100, ECG)
    a = [
        check(
            f"[-{r},0] vs Manhattan: first solve run",
            v.first(*random_key(r)) > man,
            f"{v.first(*random_key(r)):.3g} vs {fs(man)}",
        )
        for r in RANGES
    ]
    b = []
    for r in RANGES:
        s, n = v.sets_solved(W100, random_agent(r))
        b.append(check(f"[-{r},0]", s < n, f"{n - s} of {n} trials unsolved"))
    return [Part("slower adaptation", ALL, tuple(a)), Part("sometimes failing", SOME, tuple(b))]


@claim(
    "C85",
    section="Appendix G",
    tables=(25, 26),
    quote="From the results, we can see that Explore-Count and Explore-Count GDIR perform the best",
    reading=(
        "on Hanoi 3 and 7, Explore-Count and Explore-Count GDIR each first solve in fewer runs than every other agent "
        "(TD/Q by their Train rows); tying the best other agent is a tie."
    ),
)
def hanoi_ec_best(v: View):
    return Part(
        "first solve before the others",
        ALL,
        tuple(i for e in ("hanoi-3", "hanoi-7") for i in group_best_items(v, e, (EC, ECG), LEARNERS)),
    )


@claim(
    "C35",
    section="Appendix G",
    tables=(26,),
    quote="and are the only agents which can solve the task with 7 disks.",
    reading="of the 11 agents of Table 26, Explore-Count and Explore-Count GDIR solve Hanoi 7 and no other does.",
)
def hanoi7_only_ec(v: View):
    items = [solved_item(v, "hanoi-7", a) if a in (EC, ECG) else unsolved_item(v, "hanoi-7", a) for a in TABLE_AGENTS]
    return Part("only Explore-Count and its GDIR twin solve", ALL, tuple(items))


_NIM = ("nim-11", "nim-21", "nim-1001")


@claim(
    "C86",
    section="Appendix H",
    tables=(27, 28, 29),
    quote="From the results, we see that Go-Explore-Count and Explore-Count, as well as their GDIR variants perform the best",
    reading=(
        "in each Nim, each of Go-Explore-Count, Explore-Count and their GDIR twins first solves in fewer runs than "
        "every agent outside this group (TD/Q by their Train rows)."
    ),
)
def nim_count_best(v: View):
    return Part(
        "the group first solves before the others",
        ALL,
        tuple(i for e in _NIM for i in group_best_items(v, e, COUNT_AGENTS, LEARNERS)),
    )


@claim(
    "C36",
    section="Appendix H",
    tables=(29,),
    quote="and are able to solve the complex Nim environment with 1001 matchsticks.",
    reading="Go-Explore-Count, Explore-Count and their GDIR twins all solve Nim 1001.",
)
def nim1001_count_variants(v: View):
    return Part("solve Nim 1001", ALL, tuple(solved_item(v, "nim-1001", a) for a in COUNT_AGENTS))
