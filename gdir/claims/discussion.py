"""Claims of Section 6 (discussion)."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    DISCRETE,
    EC,
    ECG,
    GEC,
    GECG,
    LABEL,
    PPO,
    TD_Q,
    TWINS,
    _pairs,
    _sign_test,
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
from gdir.claims.views import (
    View,
)


@claim(
    "C30",
    quote="Overall, we can see that GDIR enables the Go-Explore variants to learn signficantly faster.",
    where="Section 6, Advantage of GDIR.",
    strict=(
        "over the Go-Explore variants and the environments of Tables 1 and 3, the GDIR twin has the "
        "lower first solve run in more pairs than the variant without GDIR, and a two-sided sign test "
        "over the pairs that differ gives p < 0.05."
    ),
    ambiguity=(
        '"significantly" has no test in the paper; the sign test is our reading for one seed, the '
        "probability of improvement across seeds another."
    ),
    compare=lambda: [Comparison("GDIR vs no GDIR, every variant and environment", _pairs(DISCRETE + CONTINUOUS))],
)
def gdir_significantly_faster(v: View) -> Verdict:
    wins = losses = ties = 0
    for e in DISCRETE + CONTINUOUS:
        for g, n in TWINS:
            a, b = v.first(e, g), v.first(e, n)
            wins += a < b
            losses += a > b
            ties += a == b
    p = _sign_test(wins, losses)
    return _verdict(
        wins > losses and p < 0.05,
        {"GDIR faster / slower / tie": f"{wins} / {losses} / {ties}", "sign test p": f"{p:.3g}"},
    )


@claim(
    "C31",
    quote=(
        "For most of the environments, Go-Explore-Count and Explore-Count learns significantly faster "
        "than traditional RL algorithms such as TD-Learning and Q-Learning, even without GDIR."
    ),
    where=(
        "Section 6, Advantage of Count-based Go-Explore and Hippocampal Replay (also the TD/Q part of "
        "the Abstract's benchmark sentence)."
    ),
    strict=(
        "each of Go-Explore-Count and Explore-Count (without GDIR) has a lower first solve run than "
        "every TD-Learning and Q-Learning row (Train and Test) in the majority of the 11 discrete "
        "environments."
    ),
    ambiguity=(
        "the Test rows are greedy runs after a 100-run training phase; against the Train rows only (the "
        'learning runs) the counts are given too. "most" = majority.'
    ),
    compare=lambda: [
        Comparison(f"{LABEL[a]} vs {LABEL[t]}, discrete", tuple(((e, a, True), (e, t, False)) for e in DISCRETE))
        for a in (GEC, EC)
        for t in ("td-train", "q-train")
    ],
)
def count_faster_than_td_q(v: View) -> Verdict:
    nums, ok = {}, True
    for a in (GEC, EC):
        faster = sum(v.first(e, a) < min(v.first(e, t) for t in TD_Q) for e in DISCRETE)
        faster_train = sum(v.first(e, a) < min(v.first(e, t) for t in ("td-train", "q-train")) for e in DISCRETE)
        nums[LABEL[a]] = f"faster than every TD/Q row in {faster} of 11 (than the Train rows: {faster_train})"
        ok = ok and faster > len(DISCRETE) / 2
    return _verdict(ok, nums)


@claim(
    "C32",
    quote="With GDIR, it learns significantly faster than PPO in all continuous environments considered.",
    where="Section 6, Advantage of Count-based Go-Explore and Hippocampal Replay.",
    strict=(
        "in each of the 8 continuous environments of Table 3, the better of Go-Explore-Count GDIR and "
        'Explore-Count GDIR ("it": the count-based variants) has a lower first solve run than both PPO '
        "agents' averages."
    ),
    ambiguity=(
        'reading "it" as each count variant separately fails wherever one is unsolved; the better of '
        "the two is the lenient reading used here."
    ),
    compare=lambda: [
        Comparison(f"{LABEL[g]} vs {LABEL[p]}, continuous", tuple(((e, g, True), (e, p, False)) for e in CONTINUOUS))
        for g in (GECG, ECG)
        for p in PPO
    ],
)
def count_gdir_faster_than_ppo_everywhere(v: View) -> Verdict:
    rows, bad = {}, []
    for e in CONTINUOUS:
        best = min(v.first(e, a) for a in (GECG, ECG))
        ppo = min(v.first(e, p) for p in PPO)
        rows[e] = f"{_fs(best)} vs {_fmt(ppo)}"
        if not best < ppo:
            bad.append(e)
    return _verdict(not bad, {"count GDIR vs best PPO": _envmap(rows, str), "not faster": ", ".join(bad) or "none"})
