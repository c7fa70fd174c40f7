"""Claims of the appendices (E-J, the full results)."""

from __future__ import annotations

import math

from gdir.claims.common import (
    CARTPOLE,
    EC,
    ECG,
    GEC,
    GECG,
    GEG,
    LABEL,
    MAZES,
    PPO,
    TABLE1_AGENTS,
    TWINS,
    UNWALLED,
    WALLED,
    _best,
    _only_solvers,
)
from gdir.claims.engine import (
    Comparison,
    Verdict,
    _envmap,
    _fmt,
    _fs,
    _verdict,
    claim,
)
from gdir.claims.names import (
    GO_EXPLORE_AGENTS,
)
from gdir.claims.views import (
    View,
)


@claim(
    "C28",
    quote=(
        "After the first solve, having no hippocampal replay causes the agent to explore instead of "
        "consolidating good experiences, which generally leads to lower solve rate and higher maximum "
        "solve time step. Increased exploration may be a good thing in the long run, as the agent "
        "generally finds a shorter solution than the corresponding agents with hippocampal replay."
    ),
    where="Appendix E.2 (and F.2), Tables 8-19.",
    strict=(
        "over the Go-Explore variants of the six mazes, among the pairs where both settings solve, the "
        "run without replay has a lower solve rate, a higher maximum steps and a lower minimum steps in "
        "the majority of pairs (each counted separately)."
    ),
    ambiguity='"generally" = in the majority of pairs.',
    compare=lambda: [
        Comparison(
            "no replay vs replay (min steps), mazes",
            tuple(((e, a, False), (e, a, True)) for e in MAZES for a in GO_EXPLORE_AGENTS),
            "steps_min",
        ),
        Comparison(
            "replay vs no replay (solve count), mazes",
            tuple(((e, a, True), (e, a, False)) for e in MAZES for a in GO_EXPLORE_AGENTS),
            "solve_count",
            False,
        ),
    ],
)
def no_replay_shorter_solution(v: View) -> Verdict:
    rate = mx = mn = n = 0
    for e in MAZES:
        for a in GO_EXPLORE_AGENTS:
            if not (v.solved(e, a, True) and v.solved(e, a, False)):
                continue
            n += 1
            rate += v.solve_count(e, a, False) < v.solve_count(e, a, True)
            mx += v.stat(e, a, "steps_max", False) > v.stat(e, a, "steps_max", True)
            mn += v.stat(e, a, "steps_min", False) < v.stat(e, a, "steps_min", True)
    ok = n > 0 and min(rate, mx, mn) > n / 2
    return _verdict(
        ok, {"pairs solved both ways": n, "lower rate / higher max / lower min without replay": f"{rate} / {mx} / {mn}"}
    )


@claim(
    "C29",
    quote=(
        "Here, some of the agents without hippocampal replay even manage to find the shortest path (18, "
        "38, 198 for 10x10, 20x20 and 100x100 maze sizes respectively)."
    ),
    where="Appendix E.2 (Tables 11-13).",
    strict=(
        "in each unwalled maze, the lowest minimum steps among the Go-Explore variants without replay "
        "is 2(N-1) (18, 38, 198), the Manhattan distance from start to door, so it is a shortest path."
    ),
    ambiguity="none.",
)
def no_replay_shortest_path(v: View) -> Verdict:
    rows, bad = {}, []
    for e, n in zip(UNWALLED, (10, 20, 100)):
        vals = [v.stat(e, a, "steps_min", False) for a in GO_EXPLORE_AGENTS]
        finite = [x for x in vals if not math.isnan(x)]
        best = min(finite) if finite else math.nan
        rows[e] = best
        if best != 2 * (n - 1):
            bad.append(e)
    return _verdict(
        not bad, {"lowest min steps without replay": _envmap(rows), "not 18/38/198": ", ".join(bad) or "none"}
    )


@claim(
    "C33",
    quote="TD-Learning, Go-Explore-Count and Explore-Count and their GDIR variants perform the best.",
    where="Appendix E.1 (Tables 8-10).",
    strict=(
        "in each unwalled maze with replay, TD-Learning (its better row), Go-Explore-Count, "
        "Go-Explore-Count GDIR, Explore-Count and Explore-Count GDIR each attain the lowest first solve "
        "run of the table."
    ),
    ambiguity=(
        'the paper marks "best" by bold type, lost in the text; "perform the best" could also mean "are '
        'among the best few".'
    ),
)
def unwalled_best_agents(v: View) -> Verdict:
    bad = []
    for e in UNWALLED:
        m, _ = _best(v, e, TABLE1_AGENTS)
        td = min(v.first(e, "td-train"), v.first(e, "td-test"))
        mine = {"TD-Learning": td} | {LABEL[a]: v.first(e, a) for a in (GEC, GECG, EC, ECG)}
        bad += [f"{e} {a} {_fs(x)} (best {_fmt(m)})" for a, x in mine.items() if x > m]
    return _verdict(not bad, {"not the lowest first solve run": "; ".join(bad) or "none"})


@claim(
    "C34",
    quote="Go-Explore-Count and Explore-Count and their GDIR variants perform the best.",
    where="Appendix F.1 (Tables 14-16).",
    strict=(
        "in each walled maze with replay, each of Go-Explore-Count, Go-Explore-Count GDIR, "
        "Explore-Count and Explore-Count GDIR attains the lowest first solve run of the table."
    ),
    ambiguity="as in Appendix E.1 (bold type lost).",
)
def walled_best_agents(v: View) -> Verdict:
    bad = []
    for e in WALLED:
        m, _ = _best(v, e, TABLE1_AGENTS)
        bad += [
            f"{e} {LABEL[a]} {_fs(v.first(e, a))} (best {_fmt(m)})" for a in (GEC, GECG, EC, ECG) if v.first(e, a) > m
        ]
    return _verdict(not bad, {"not the lowest first solve run": "; ".join(bad) or "none"})


@claim(
    "C35",
    quote=(
        "From the results, we can see that Explore-Count and Explore-Count GDIR perform the best and "
        "are the only agents which can solve the task with 7 disks."
    ),
    where="Appendix G (Table 26).",
    strict="of the 11 agents of Table 26, exactly Explore-Count and Explore-Count GDIR solve Hanoi 7.",
    ambiguity="none.",
)
def hanoi7_only_ec(v: View) -> Verdict:
    return _only_solvers(v, "hanoi-7", TABLE1_AGENTS, (EC, ECG))


@claim(
    "C36",
    quote=(
        "From the results, we see that Go-Explore-Count and Explore-Count, as well as their GDIR "
        "variants perform the best and are able to solve the complex Nim environment with 1001 "
        "matchsticks."
    ),
    where="Appendix H (Table 29).",
    strict=(
        "Go-Explore-Count, Explore-Count and their GDIR twins all solve Nim 1001, and no other agent of "
        "Table 29 has a lower first solve run than the best of them."
    ),
    ambiguity='it does not say "only"; another solver that is not faster is allowed.',
)
def nim1001_count_variants(v: View) -> Verdict:
    four = (GEC, GECG, EC, ECG)
    unsolved = [LABEL[a] for a in four if not v.solved("nim-1001", a)]
    m4 = min(v.first("nim-1001", a) for a in four)
    others = {LABEL[a]: v.first("nim-1001", a) for a in TABLE1_AGENTS if a not in four}
    faster = [a for a, x in others.items() if x < m4]
    return _verdict(
        not unsolved and not faster,
        {
            "count variants unsolved": ", ".join(unsolved) or "none",
            "best count variant": _fs(m4),
            "others faster": ", ".join(faster) or "none",
        },
    )


@claim(
    "C37",
    quote=(
        "From the results, we can see that as the Cart Pole goal timesteps to balance increases, the "
        "number of algorithms which can solve it decreases."
    ),
    where="Appendix I, Overall (Tables 30-35).",
    strict=(
        "the number of the 11 agents of Tables 30-35 that solve Cart Pole G strictly decreases from G = "
        "50 to 100 to 175, with and without repeated states."
    ),
    ambiguity='"decreases" could allow a plateau (non-increasing); the counts are given.',
)
def cartpole_fewer_solvers(v: View) -> Verdict:
    counts = {e: sum(v.solved(e, a) for a in TABLE1_AGENTS) for e in CARTPOLE}
    plain = [counts[e] for e in ("cartpole-50", "cartpole-100", "cartpole-175")]
    rep = [counts[e] for e in ("cartpole-50r", "cartpole-100r", "cartpole-175r")]
    ok = all(a > b for s in (plain, rep) for a, b in zip(s, s[1:]))
    return _verdict(ok, {"solvers of 11": _envmap(counts)})


@claim(
    "C38",
    quote=(
        "GDIR variants tend to solve the environment faster in general, except for Explore-Count which "
        "tends to make it worse,"
    ),
    where="Appendix I, Overall (Tables 30-35).",
    strict=(
        "over the six Cart Pole tables, GDIR lowers the first solve run in more environments than it "
        "raises it for Go-Explore and for Go-Explore-Count, and raises it in more than it lowers it for "
        "Explore-Count."
    ),
    ambiguity='"tend to" = more often than not (ties are neither).',
)
def cartpole_gdir_except_ec(v: View) -> Verdict:
    nums, ok = {}, True
    for g, n in TWINS:
        better = sum(v.first(e, g) < v.first(e, n) for e in CARTPOLE)
        worse = sum(v.first(e, g) > v.first(e, n) for e in CARTPOLE)
        nums[LABEL[n]] = f"GDIR faster in {better}, slower in {worse} of 6"
        ok = ok and ((worse > better) if n == EC else (better > worse))
    return _verdict(ok, nums)


@claim(
    "C39",
    quote=(
        "From the results, we can see that having repeated states lead to generally increased solve "
        "rate for the Go-Explore variants, and lower first solve run."
    ),
    where="Appendix I, Repeated States (Tables 30-35).",
    strict=(
        "over the 6 Go-Explore variants and G = 50, 100, 175, Cart Pole Gr has a higher solve rate than "
        "Cart Pole G in more pairs than a lower one, and a lower first solve run in more pairs than a "
        "higher one."
    ),
    ambiguity='"generally" = more often than not.',
    compare=lambda: [
        Comparison(
            "repeated states vs plain, Go-Explore variants",
            tuple(((e + "r", a, True), (e, a, True)) for e in CARTPOLE[::2] for a in GO_EXPLORE_AGENTS),
        )
    ],
)
def cartpole_repeated_states_help(v: View) -> Verdict:
    up = down = faster = slower = 0
    for e in CARTPOLE[::2]:
        for a in GO_EXPLORE_AGENTS:
            r, p = v.solve_count(e + "r", a), v.solve_count(e, a)
            up, down = up + (r > p), down + (r < p)
            fr, fp = v.first(e + "r", a), v.first(e, a)
            faster, slower = faster + (fr < fp), slower + (fr > fp)
    ok = up > down and faster > slower
    return _verdict(
        ok,
        {
            "solve rate higher / lower with R": f"{up} / {down} of 18",
            "first solve lower / higher with R": f"{faster} / {slower} of 18",
        },
    )


@claim(
    "C40",
    quote=(
        "Similar to the other algorithms, PPO also has a higher first solve run the higher the goal "
        "timesteps to balance for Cart Pole."
    ),
    where="Appendix I, PPO (Table 36).",
    strict=(
        "for each PPO agent, the 10-set average first solve run strictly increases from Cart Pole 50 to 100 to 175."
    ),
    ambiguity="none.",
)
def ppo_cartpole_harder(v: View) -> Verdict:
    rows, ok = {}, True
    for p in PPO:
        seq = [v.first(e, p) for e in ("cartpole-50", "cartpole-100", "cartpole-175")]
        rows[LABEL[p]] = " < ".join(_fmt(x) for x in seq)
        ok = ok and all(a < b for a, b in zip(seq, seq[1:]))
    return _verdict(ok, {"50 / 100 / 175": "; ".join(f"{k}: {t}" for k, t in rows.items())})


@claim(
    "C41",
    quote=(
        "From the results, we can see that Explore-Count GDIR is the only algorithm which solves "
        "Mountain Car, indicating that it is indeed a difficult problem."
    ),
    where="Appendix J, Overall (Table 37).",
    strict="of the 11 agents of Table 37, only Explore-Count GDIR solves Mountain Car.",
    ambiguity='PPO (Table 39) solves it too; "algorithm" is read as the agents of Table 37.',
)
def mc_only_ec_gdir(v: View) -> Verdict:
    return _only_solvers(v, "mountaincar", TABLE1_AGENTS, (ECG,))


@claim(
    "C42",
    quote=(
        "If we were to relax the constraints and allow for 10 repeated actions (to reduce the search "
        "space), we can see that all Go-Explore variants with GDIR can solve the environment, with "
        "Go-Explore GDIR performing the best."
    ),
    where="Appendix J, Overall (Table 38).",
    strict=(
        "Go-Explore GDIR, Go-Explore-Count GDIR and Explore-Count GDIR all solve Mountain Car Repeat, "
        "and no agent of Table 38 has a lower first solve run than Go-Explore GDIR."
    ),
    ambiguity='"performing the best" among Table 38\'s agents (PPO, in Table 39, is not compared).',
)
def mcr_all_gdir_solve(v: View) -> Verdict:
    unsolved = [LABEL[a] for a in (GEG, GECG, ECG) if not v.solved("mountaincar-repeat", a)]
    m, who = _best(v, "mountaincar-repeat", TABLE1_AGENTS)
    mine = v.first("mountaincar-repeat", GEG)
    return _verdict(
        not unsolved and mine <= m,
        {
            "GDIR variants unsolved": ", ".join(unsolved) or "none",
            "Go-Explore GDIR": _fs(mine),
            "best of Table 38": f"{_fmt(m)} ({', '.join(LABEL[a] for a in who)})",
        },
    )
