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
    LABEL,
    NIM,
    TABLE1_AGENTS,
    TD_Q,
    TWINS,
    UNWALLED,
    WALLED,
    _best,
    _pairs,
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
    default_replay,
)
from gdir.claims.views import (
    View,
)


@claim(
    "C03",
    quote=(
        "Overall, Explore-Count GDIR performs the best, with a first solve run of 1 or 2 for most "
        "environments, except for Towers of Hanoi with 7 disks where it needs 10."
    ),
    where="Section 5.1, First Solve (Table 1).",
    strict=(
        "Explore-Count GDIR's first solve run is 1 or 2 in every discrete environment but Hanoi 7, and "
        "exactly 10 in Hanoi 7."
    ),
    ambiguity=('"most environments ... except" names one exception, so every other environment is read as 1 or 2.'),
)
def ec_gdir_first_solve_1_or_2(v: View) -> Verdict:
    fs = {e: v.first(e, ECG) for e in DISCRETE}
    bad = [e for e in DISCRETE if e != "hanoi-7" and fs[e] not in (1, 2)]
    ok = not bad and fs["hanoi-7"] == 10
    return _verdict(ok, {"Explore-Count GDIR first solve": _envmap(fs, _fs), "not 1 or 2": ", ".join(bad) or "none"})


@claim(
    "C04",
    quote=(
        "Overall, Explore-Count GDIR performs the best, with a first solve run of 1 or 2 for most "
        "environments, except for Towers of Hanoi with 7 disks where it needs 10."
    ),
    where="Section 5.1, First Solve (Table 1).",
    strict=(
        "in every discrete environment no agent of Table 1 has a lower first solve run than "
        "Explore-Count GDIR (ties allowed)."
    ),
    ambiguity=(
        '"performs the best" overall could tolerate an environment where another agent is faster; the '
        "strict reading tolerates none."
    ),
    compare=lambda: [
        Comparison(
            f"Explore-Count GDIR vs {LABEL[a]}, discrete",
            tuple(((e, ECG, True), (e, a, default_replay(a))) for e in DISCRETE),
        )
        for a in (GECG, EC)
    ],
)
def ec_gdir_best_first_solve(v: View) -> Verdict:
    beaten = {}
    for e in DISCRETE:
        m, who = _best(v, e, TABLE1_AGENTS)
        mine = v.first(e, ECG)
        if mine > m:
            beaten[e] = f"{_fs(mine)} vs {', '.join(LABEL[a] for a in who)} {_fs(m)}"
    return _verdict(not beaten, {"beaten in": "; ".join(f"{e}: {t}" for e, t in beaten.items()) or "none"})


@claim(
    "C05",
    quote=("Go-Explore-Count GDIR also does very well, except that it does not solve Towers of Hanoi with 7 disks."),
    where="Section 5.1, First Solve (Table 1).",
    strict=("Go-Explore-Count GDIR solves every discrete environment except Hanoi 7, and does not solve Hanoi 7."),
    ambiguity='"does very well" is read only as "solves".',
)
def gec_gdir_all_but_hanoi7(v: View) -> Verdict:
    solved = {e: v.solved(e, GECG) for e in DISCRETE}
    unsolved = [e for e, s in solved.items() if not s]
    return _verdict(unsolved == ["hanoi-7"], {"unsolved": ", ".join(unsolved) or "none"})


@claim(
    "C06",
    quote=(
        "Even without GDIR, Explore-Count and Go-Explore-Count still perform well, but may require "
        "slightly more runs for first solve."
    ),
    where="Section 5.1, First Solve (Table 1).",
    strict=(
        "for Explore-Count and Go-Explore-Count in every discrete environment, the variant without GDIR "
        "solves wherever its GDIR twin does, and never needs fewer runs."
    ),
    ambiguity='"slightly" is not quantified; the largest gap is given.',
    compare=lambda: [Comparison("GDIR vs no GDIR (count variants), discrete", _pairs(DISCRETE, TWINS[1:]))],
)
def count_without_gdir_more_runs(v: View) -> Verdict:
    fewer, unsolved, gap = [], [], 0.0
    for e in DISCRETE:
        for g, n in TWINS[1:]:
            a, b = v.first(e, g), v.first(e, n)
            if v.solved(e, g) and not v.solved(e, n):
                unsolved.append(f"{e} {LABEL[n]}")
            elif b < a:
                fewer.append(f"{e} {LABEL[n]} {_fs(b)} vs {_fs(a)}")
            elif v.solved(e, n):
                gap = max(gap, b - a)
    return _verdict(
        not fewer and not unsolved,
        {
            "unsolved without GDIR where GDIR solves": ", ".join(unsolved) or "none",
            "fewer runs without GDIR": ", ".join(fewer) or "none",
            "largest extra runs": _fmt(gap),
        },
    )


@claim(
    "C07",
    quote=(
        "Random, TD-Learning, Q-Learning and Go-Explore do not perform well for complex environments "
        "like Walled Maze, Towers of Hanoi, Nim, often failing to solve the environments."
    ),
    where="Section 5.1, First Solve (Table 1).",
    strict=(
        "each of Random, TD-Learning (Train, Test), Q-Learning (Train, Test) and Go-Explore (without "
        "GDIR) leaves the majority of the 8 walled-maze, Hanoi and Nim environments unsolved."
    ),
    ambiguity='"often" is read as "in the majority".',
)
def baselines_fail_complex(v: View) -> Verdict:
    agents = ("random",) + TD_Q + (GE,)
    counts = {a: sum(not v.solved(e, a) for e in COMPLEX) for a in agents}
    ok = all(c > len(COMPLEX) / 2 for c in counts.values())
    return _verdict(ok, {"unsolved of 8": ", ".join(f"{LABEL[a]} {c}" for a, c in counts.items())})


@claim(
    "C08",
    quote="In terms of minimum steps, Explore-Count GDIR performs the best for Walled Maze and Nim.",
    where="Section 5.1, Minimum Steps (Table 2).",
    strict=(
        "in each walled maze and each Nim, no agent of Table 2 has lower minimum steps than "
        "Explore-Count GDIR (ties allowed), and Explore-Count GDIR solves it."
    ),
    ambiguity='ties (all solvers of Nim reach the same minimum) count as "best".',
)
def ec_gdir_min_steps_walled_nim(v: View) -> Verdict:
    beaten = {}
    for e in WALLED + NIM:
        m, who = _best(v, e, TABLE1_AGENTS, "steps_min")
        mine = v.stat(e, ECG, "steps_min")
        if math.isnan(mine) or mine > m:
            beaten[e] = f"{_fmt(mine)} vs {', '.join(LABEL[a] for a in who)} {_fmt(m)}"
    return _verdict(not beaten, {"beaten in": "; ".join(f"{e}: {t}" for e, t in beaten.items()) or "none"})


@claim(
    "C09",
    quote="For simple environments like Unwalled Maze, TD-Learning performs the best.",
    where="Section 5.1, Minimum Steps (Table 2).",
    strict=(
        "in each unwalled maze, the better TD-Learning row (Train or Test) has minimum steps not above "
        "any other agent of Table 2."
    ),
    ambiguity="the paragraph is about minimum steps; TD-Learning's best row is its Test row.",
)
def td_min_steps_unwalled(v: View) -> Verdict:
    rows, bad = {}, []
    for e in UNWALLED:
        td = min(
            (v.stat(e, a, "steps_min") for a in ("td-train", "td-test")), key=lambda x: math.inf if math.isnan(x) else x
        )
        m, who = _best(v, e, TABLE1_AGENTS, "steps_min")
        rows[e] = f"TD {_fmt(td)}, best {_fmt(m)} ({', '.join(LABEL[a] for a in who)})"
        if math.isnan(td) or td > m:
            bad.append(e)
    return _verdict(
        not bad, {"min steps": "; ".join(f"{e}: {t}" for e, t in rows.items()), "TD not best": ", ".join(bad) or "none"}
    )


@claim(
    "C10",
    quote=(
        "Go variants (Go-Explore, Go-Explore-Count) do not perform very efficiently, often having higher minimum steps."
    ),
    where="Section 5.1, Minimum Steps (Table 2).",
    strict=(
        "over the discrete environments and GDIR settings where a Go variant and the Explore-Count "
        "agent of the same GDIR setting both solve, the Go variant has higher minimum steps in the "
        "majority of pairs."
    ),
    ambiguity=(
        '"higher" than what is not said; the comparison is with Explore-Count, the variant without the '
        '"Go" step. "often" = majority; "often" as "frequently" would accept exactly half, and ties '
        "(every solver of Hanoi 3 and Nim reaches the optimum) decide it."
    ),
    compare=lambda: [
        Comparison(
            "Explore-Count vs Go variants (min steps), discrete",
            tuple(
                ((e, ec, True), (e, go, True))
                for e in DISCRETE
                for go, ec in ((GE, EC), (GEG, ECG), (GEC, EC), (GECG, ECG))
            ),
            metric="steps_min",
        )
    ],
)
def go_variants_higher_min_steps(v: View) -> Verdict:
    higher = equal = lower = 0
    for e in DISCRETE:
        for go, ec in ((GE, EC), (GEG, ECG), (GEC, EC), (GECG, ECG)):
            a, b = v.stat(e, go, "steps_min"), v.stat(e, ec, "steps_min")
            if math.isnan(a) or math.isnan(b):
                continue
            higher += a > b
            equal += a == b
            lower += a < b
    n = higher + equal + lower
    return _verdict(
        n > 0 and higher > n / 2, {"Go variant higher / equal / lower": f"{higher} / {equal} / {lower} of {n} pairs"}
    )


@claim(
    "C11",
    quote=(
        "That said, with a more efficient exploration policy using count-based methods, "
        'Go-Explore-Count mitigates the issues of jumping to the "Go" state and does quite well for the '
        "environments."
    ),
    where='Section 5.1, Problems with jumping to the "Go" state.',
    strict=(
        "with and without GDIR, Go-Explore-Count solves more discrete environments than Go-Explore and "
        "is nowhere slower to first solve."
    ),
    ambiguity='"does quite well" is read as "solves more, never slower".',
    compare=lambda: [
        Comparison("Go-Explore-Count vs Go-Explore, discrete", _pairs(DISCRETE, ((GEC, GE), (GECG, GEG))))
    ],
)
def gec_mitigates_go(v: View) -> Verdict:
    nums, ok = {}, True
    for c, g in ((GEC, GE), (GECG, GEG)):
        sc = sum(v.solved(e, c) for e in DISCRETE)
        sg = sum(v.solved(e, g) for e in DISCRETE)
        slower = [e for e in DISCRETE if v.first(e, c) > v.first(e, g)]
        nums[f"{LABEL[c]} vs {LABEL[g]}"] = f"solves {sc} vs {sg} of 11; slower in {', '.join(slower) or 'none'}"
        ok = ok and sc > sg and not slower
    return _verdict(ok, nums)
