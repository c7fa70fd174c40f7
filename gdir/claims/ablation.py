"""Claims of Section 5.3 (the ablation study, Tables 4 and 5)."""

from __future__ import annotations

import math

from gdir.claims.common import (
    _TABLE5,
    EC,
    ECG,
    LABEL,
    MAZES,
    RANGES,
    _adjacent,
    _monotone,
    _random_key,
)
from gdir.claims.engine import (
    Comparison,
    Verdict,
    _fmt,
    _fs,
    _lt,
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
    "C21",
    quote=(
        "it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the "
        "overall solve rate decreases, first solve run increases, and first solve memory size "
        "increases, indicating more exploration of the environment."
    ),
    where=("Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4; repeated in Appendix F.3)."),
    strict=(
        "the solve rate (10-trial average) strictly decreases at every step of the range [-1,0], "
        "[-5,0], [-10,0], [-20,0], [-50,0]."
    ),
    ambiguity='"as ... increases" may mean an overall trend (Spearman rho < 0) rather than every step.',
    compare=_adjacent("solve_count", False),
)
def random_range_solve_rate(v: View) -> Verdict:
    return _monotone({r: v.solve_count(*_random_key(r)) for r in RANGES}, -1, "solve rate")


@claim(
    "C22",
    quote=(
        "it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the "
        "overall solve rate decreases, first solve run increases, and first solve memory size "
        "increases, indicating more exploration of the environment."
    ),
    where=("Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4; repeated in Appendix F.3)."),
    strict=("the first solve run (10-trial average, unsolved = 100) strictly increases at every step of the range."),
    ambiguity="as for the solve rate: every step, or a trend.",
    compare=_adjacent("first_solve_run_budget", True),
)
def random_range_first_solve(v: View) -> Verdict:
    return _monotone({r: v.first(*_random_key(r)) for r in RANGES}, 1, "first solve run")


@claim(
    "C23",
    quote=(
        "it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the "
        "overall solve rate decreases, first solve run increases, and first solve memory size "
        "increases, indicating more exploration of the environment."
    ),
    where=("Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4; repeated in Appendix F.3)."),
    strict=(
        "the first-solve memory size (mean over the solved trials, as Table 4 prints it) strictly "
        "increases at every step of the range."
    ),
    ambiguity="as for the solve rate: every step, or a trend.",
)
def random_range_memory(v: View) -> Verdict:
    return _monotone(
        {r: v.stat("walled-maze-100", f"explore-count-random-{r}", "first_solve_memory") for r in RANGES}, 1, "memory"
    )


@claim(
    "C24",
    quote=(
        "This increased exploration may lead to a lower minimum step, but at the cost of slower "
        "adaptation or even failing to solve the environment."
    ),
    where="Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4).",
    strict=(
        "every random range has a lower average minimum steps and a higher average first solve run than "
        "Explore-Count GDIR with the Manhattan GDIR on Walled Maze 100x100."
    ),
    ambiguity='"may lead" is weak; the strict reading asks it of every range.',
)
def random_range_lower_min_steps(v: View) -> Verdict:
    man_min, man_fs = v.stat("walled-maze-100", ECG, "steps_min"), v.first("walled-maze-100", ECG)
    mins = {r: v.stat("walled-maze-100", f"explore-count-random-{r}", "steps_min") for r in RANGES}
    fss = {r: v.first(*_random_key(r)) for r in RANGES}
    ok = all(_lt(m, man_min) for m in mins.values()) and all(f > man_fs for f in fss.values())
    return _verdict(
        ok,
        {
            "Manhattan min steps / first solve": f"{_fmt(man_min)} / {_fs(man_fs)}",
            "random min steps": ", ".join(f"[-{r},0] {_fmt(x)}" for r, x in mins.items()),
            "random first solve": ", ".join(f"[-{r},0] {_fmt(x)}" for r, x in fss.items()),
        },
    )


@claim(
    "C25",
    quote=(
        "Overall, we can see that GDIR can help solve the environment faster if calibrated correctly, "
        "and is important for fast adaptability to a new environment."
    ),
    where="Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4).",
    strict=(
        "on Walled Maze 100x100, Explore-Count with the Manhattan GDIR has a lower first solve run than "
        'with every random range, and not a higher one than with no intrinsic reward (Table 4\'s "0" '
        "column, i.e. Explore-Count)."
    ),
    ambiguity='"faster" than no GDIR would need a strict inequality; Table 4 prints 1 for both.',
    compare=lambda: [
        Comparison(
            "Manhattan GDIR vs each random range and no GDIR, Walled Maze 100",
            tuple(
                (("walled-maze-100", ECG, True), k)
                for k in [_random_key(r) for r in RANGES] + [("walled-maze-100", EC, True)]
            ),
        )
    ],
)
def gdir_calibrated_faster(v: View) -> Verdict:
    man = v.first("walled-maze-100", ECG)
    zero = v.first("walled-maze-100", EC)
    fss = {r: v.first(*_random_key(r)) for r in RANGES}
    ok = all(man < f for f in fss.values()) and man <= zero
    return _verdict(
        ok, {"Manhattan": _fs(man), "0": _fs(zero), "random": ", ".join(f"[-{r},0] {_fmt(x)}" for r, x in fss.items())}
    )


@claim(
    "C26",
    quote=(
        "From Table 5, hippocampal replay does not affect first solve run and memory size, since "
        "hippocampal replay only happens after a successful first solve."
    ),
    where=(
        "Section 5.3, What if we remove hippocampal replay? (Table 5; repeated in Appendices E.2, F.2 for all mazes)."
    ),
    strict=(
        "for every Go-Explore variant in every maze (Tables 8-19), the first solve run and the "
        "first-solve memory size are the same with and without replay."
    ),
    ambiguity="Table 5 shows Walled Maze 100x100 only; the appendix extends it to every maze.",
)
def replay_no_effect_first_solve(v: View) -> Verdict:
    differ = []
    for e in MAZES:
        for a in GO_EXPLORE_AGENTS:
            x = (v.first(e, a, True), v.stat(e, a, "first_solve_memory", True))
            y = (v.first(e, a, False), v.stat(e, a, "first_solve_memory", False))
            if not all(p == q or (math.isnan(p) and math.isnan(q)) for p, q in zip(x, y)):
                differ.append(f"{e} {LABEL[a]} {_fs(x[0])}/{_fmt(x[1])} vs {_fs(y[0])}/{_fmt(y[1])}")
    return _verdict(not differ, {"pairs": 36, "differ (replay vs none: run/memory)": "; ".join(differ) or "none"})


@claim(
    "C27",
    quote=(
        "After the first solve, having no hippocampal replay causes the agent to explore, which leads "
        "to lower solve rate and higher maximum step."
    ),
    where="Section 5.3, What if we remove hippocampal replay? (Table 5).",
    strict=(
        "for each of the four agents of Table 5 on Walled Maze 100x100, the run without replay has a "
        "strictly lower solve rate and a strictly higher maximum steps."
    ),
    ambiguity=(
        '"lower" could tolerate equal solve rates (Go-Explore-Count prints 100/100 both ways); the '
        "equal pairs are listed."
    ),
    compare=lambda: [
        Comparison(
            "replay vs no replay (solve count), Walled Maze 100",
            tuple((("walled-maze-100", a, True), ("walled-maze-100", a, False)) for a in _TABLE5),
            "solve_count",
            False,
        )
    ],
)
def no_replay_lower_rate_higher_max(v: View) -> Verdict:
    rows, bad = {}, []
    e = "walled-maze-100"
    for a in _TABLE5:
        sr, sn = v.solve_count(e, a, True), v.solve_count(e, a, False)
        mr, mn = v.stat(e, a, "steps_max", True), v.stat(e, a, "steps_max", False)
        rows[LABEL[a]] = f"rate {_fmt(sr)} vs {_fmt(sn)}, max {_fmt(mr)} vs {_fmt(mn)}"
        if not (sn < sr and _lt(mr, mn) and not math.isnan(mn)):
            bad.append(LABEL[a])
    return _verdict(
        not bad,
        {
            "replay vs none": "; ".join(f"{k}: {t}" for k, t in rows.items()),
            "not lower rate and higher max": ", ".join(bad) or "none",
        },
    )
