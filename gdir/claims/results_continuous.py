"""Claims of Section 5.2 (continuous state environments, Table 3)."""

from __future__ import annotations

from gdir.claims.common import (
    _LEADERS,
    EC,
    ECG,
    GE,
    GEC,
    GECG,
    GEG,
    LABEL,
    PPO,
    PPO_ENVS,
    TABLE3_AGENTS,
    _best,
    _best_of_table3,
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
    "C12",
    quote="Overall, Go-Explore-Count GDIR performs the best for Cart Pole 50 with a first solve run of 3,",
    where="Section 5.2, First Solve Run (Table 3).",
    strict=(
        "Go-Explore-Count GDIR first solves Cart Pole 50 in run 3, and no agent of Table 3 (PPO: its "
        "10-set average) is lower."
    ),
    ambiguity="Go-Explore-Count and Explore-Count also print 3 (a tie counts as best).",
    compare=lambda: [
        Comparison(
            f"Go-Explore-Count GDIR vs {LABEL[p]}, Cart Pole 50",
            ((("cartpole-50", GECG, True), ("cartpole-50", p, False)),),
        )
        for p in PPO
    ],
)
def cp50_gec_gdir_best(v: View) -> Verdict:
    return _best_of_table3(v, "cartpole-50", GECG, 3)


@claim(
    "C13",
    quote="while Go-Explore GDIR performs the best for Cart Pole 175 with a first solve run of 20.",
    where="Section 5.2, First Solve Run (Table 3).",
    strict="Go-Explore GDIR first solves Cart Pole 175 in run 20, and no agent of Table 3 is lower.",
    ambiguity="none.",
    compare=lambda: [
        Comparison(
            f"Go-Explore GDIR vs {LABEL[p]}, Cart Pole 175",
            ((("cartpole-175", GEG, True), ("cartpole-175", p, False)),),
        )
        for p in PPO
    ],
)
def cp175_ge_gdir_best(v: View) -> Verdict:
    return _best_of_table3(v, "cartpole-175", GEG, 20)


@claim(
    "C14",
    quote="They both perform equally well for Cart Pole 100 with a first solve run of 6.",
    where="Section 5.2, First Solve Run (Table 3).",
    strict=(
        "Go-Explore GDIR and Go-Explore-Count GDIR both first solve Cart Pole 100 in run 6, and no "
        "agent of Table 3 is lower."
    ),
    ambiguity='"perform equally well" is read as "equal first solve run, and the best".',
)
def cp100_both_6(v: View) -> Verdict:
    a, b = v.first("cartpole-100", GEG), v.first("cartpole-100", GECG)
    m, who = _best(v, "cartpole-100", TABLE3_AGENTS)
    nums = {
        "Go-Explore GDIR": _fs(a),
        "Go-Explore-Count GDIR": _fs(b),
        "best of Table 3": f"{_fmt(m)} ({', '.join(LABEL[x] for x in who)})",
    }
    return _verdict(a == b == 6 and a <= m, nums)


@claim(
    "C15",
    quote="Explore-Count GDIR performs the best for Mountain Car with a first solve run of 7.",
    where="Section 5.2, First Solve Run (Table 3).",
    strict="Explore-Count GDIR first solves Mountain Car in run 7, and no agent of Table 3 is lower.",
    ambiguity=(
        "the paper contradicts itself: Table 3 and this sentence print 7, the full Table 37 prints "
        "first solve run 3 (7 is its solve count, 7/100); the published view uses Table 37."
    ),
)
def mc_ec_gdir_best(v: View) -> Verdict:
    return _best_of_table3(v, "mountaincar", ECG, 7)


@claim(
    "C16",
    quote="These all learn faster and are more adaptable than PPO.",
    where="Section 5.2, First Solve Run (Table 3).",
    strict=(
        "each agent the paragraph names, in its environment (Go-Explore-Count GDIR on Cart Pole 50, "
        "Go-Explore GDIR on 175, both on 100, Explore-Count GDIR on Mountain Car), has a lower first "
        "solve run than both PPO agents' 10-set averages there."
    ),
    ambiguity="none.",
    compare=lambda: [
        Comparison(f"Section 5.2 leaders vs {LABEL[p]}", tuple(((e, a, True), (e, p, False)) for e, a in _LEADERS))
        for p in PPO
    ],
)
def leaders_faster_than_ppo(v: View) -> Verdict:
    rows, bad = {}, []
    for e, a in _LEADERS:
        mine, ppo = v.first(e, a), min(v.first(e, p) for p in PPO)
        rows[f"{e} {LABEL[a]}"] = f"{_fs(mine)} vs PPO {_fmt(ppo)}"
        if not mine < ppo:
            bad.append(f"{e} {LABEL[a]}")
    return _verdict(
        not bad,
        {
            "first solve vs best PPO": "; ".join(f"{k}: {t}" for k, t in rows.items()),
            "not faster": ", ".join(bad) or "none",
        },
    )


@claim(
    "C17",
    quote=("For Cart Pole 175 and Mountain Car, the non-GDIR methods fail to solve it, while PPO still manages to,"),
    where="Section 5.2, Repeated States/Actions (Table 3).",
    strict=(
        "Go-Explore, Go-Explore-Count and Explore-Count (without GDIR) leave Cart Pole 175 and Mountain "
        "Car unsolved, and each PPO agent solves both in at least one set."
    ),
    ambiguity='"the non-GDIR methods" is read as the Go-Explore variants of Table 3 without GDIR.',
)
def non_gdir_fail_cp175_mc(v: View) -> Verdict:
    solved = [f"{e} {LABEL[a]}" for e in ("cartpole-175", "mountaincar") for a in (GE, GEC, EC) if v.solved(e, a)]
    ppo = {f"{e} {LABEL[p]}": v.sets_solved(e, p) for e in ("cartpole-175", "mountaincar") for p in PPO}
    ok = not solved and all(s > 0 for s, _ in ppo.values())
    return _verdict(
        ok,
        {
            "solved without GDIR": ", ".join(solved) or "none",
            "PPO sets solved": ", ".join(f"{k} {s}/{n}" for k, (s, n) in ppo.items()),
        },
    )


@claim(
    "C18",
    quote=(
        "That said, for Cart Pole 175R, Go-Explore and Go-Explore-Count and their GDIR variants have a "
        "lower first solve run than PPO,"
    ),
    where="Section 5.2, Repeated States/Actions (Table 3).",
    strict=(
        "on Cart Pole 175R each of Go-Explore, Go-Explore GDIR, Go-Explore-Count and Go-Explore-Count "
        "GDIR has a lower first solve run than both PPO averages (PPO has no repeated-state variant; "
        "its Cart Pole 175 sets stand for 175R, as in Table 3)."
    ),
    ambiguity="none.",
    compare=lambda: [
        Comparison(
            f"Go variants vs {LABEL[p]}, Cart Pole 175R",
            tuple((("cartpole-175r", a, True), ("cartpole-175", p, False)) for a in (GE, GEG, GEC, GECG)),
        )
        for p in PPO
    ],
)
def cp175r_go_beat_ppo(v: View) -> Verdict:
    ppo = min(v.first("cartpole-175r", p) for p in PPO)
    fs = {LABEL[a]: v.first("cartpole-175r", a) for a in (GE, GEG, GEC, GECG)}
    bad = [a for a, x in fs.items() if not x < ppo]
    return _verdict(
        not bad, {"first solve": _envmap(fs, _fs), "best PPO": _fmt(ppo), "not lower": ", ".join(bad) or "none"}
    )


@claim(
    "C19",
    quote="For Mountain Car Repeat, Go-Explore GDIR has a lower first solve run than PPO.",
    where="Section 5.2, Repeated States/Actions (Table 3).",
    strict=("Go-Explore GDIR's first solve run on Mountain Car Repeat is lower than both PPO agents' 10-set averages."),
    ambiguity="none.",
    compare=lambda: [
        Comparison(
            f"Go-Explore GDIR vs {LABEL[p]}, Mountain Car Repeat",
            ((("mountaincar-repeat", GEG, True), ("mountaincar-repeat", p, False)),),
        )
        for p in PPO
    ],
)
def mcr_ge_gdir_beats_ppo(v: View) -> Verdict:
    mine = v.first("mountaincar-repeat", GEG)
    ppo = {LABEL[p]: v.first("mountaincar-repeat", p) for p in PPO}
    return _verdict(all(mine < x for x in ppo.values()), {"Go-Explore GDIR": _fs(mine), "PPO averages": _envmap(ppo)})


@claim(
    "C20",
    quote=(
        "With discretized binning of the continuous states, PPO performs even better, highlighting the "
        "usefulness of abstracting state space."
    ),
    where="Section 5.2, Improving PPO performance (Tables 3, 36, 39; repeated in Appendices I, J).",
    strict=(
        "in every PPO environment (Cart Pole 50, 100, 175, Mountain Car, Mountain Car Repeat), PPO on "
        "the discretized state has a lower 10-set average first solve run than PPO on the continuous "
        "state."
    ),
    ambiguity=('"performs even better" could be on balance; the environments where it is not better are listed.'),
    compare=lambda: [
        Comparison(
            "PPO discretized vs continuous (sets)",
            tuple(((e, "ppo-discrete", False), (e, "ppo-continuous", False)) for e in PPO_ENVS),
        )
    ],
)
def ppo_discretized_better(v: View) -> Verdict:
    rows = {e: (v.first(e, "ppo-discrete"), v.first(e, "ppo-continuous")) for e in PPO_ENVS}
    bad = [e for e, (d, c) in rows.items() if not d < c]
    return _verdict(
        not bad,
        {
            "discretized vs continuous": ", ".join(f"{e} {_fmt(d)} vs {_fmt(c)}" for e, (d, c) in rows.items()),
            "not better": ", ".join(bad) or "none",
        },
    )
