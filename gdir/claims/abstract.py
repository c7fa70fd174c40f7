"""Claims of the abstract."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    DISCRETE,
    ECG,
    GECG,
    GEG,
    LABEL,
    PPO,
    TWINS,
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
from gdir.claims.views import (
    View,
)


@claim(
    "C01",
    quote=(
        'we demonstrate that by incorporating GDIR in the "Go" and "Explore" phases, we can improve '
        "Go-Explore's performance and enable it to learn faster across multiple environments, for both "
        "discrete (2D grid maze environments, Towers of Hanoi, Game of Nim) and continuous (Cart Pole "
        "and Mountain Car) state spaces."
    ),
    where="Abstract.",
    strict=(
        "for each Go-Explore variant (Go-Explore, Go-Explore-Count, Explore-Count) and every "
        "environment of Tables 1 and 3 (with replay), the GDIR twin's first solve run (unsolved = 100) "
        "is not higher than the variant's without GDIR, and it is lower in at least one discrete and "
        "one continuous environment."
    ),
    ambiguity=(
        '"learn faster across multiple environments" may mean on balance (more wins than losses) rather '
        "than nowhere slower; the wins/ties/losses are given."
    ),
    compare=lambda: [Comparison("GDIR vs no GDIR, every variant and environment", _pairs(DISCRETE + CONTINUOUS))],
)
def abstract_gdir_faster(v: View) -> Verdict:
    wins, ties, losses = {"discrete": 0, "continuous": 0}, 0, []
    for e in DISCRETE + CONTINUOUS:
        for g, n in TWINS:
            a, b = v.first(e, g), v.first(e, n)
            if a < b:
                wins["discrete" if e in DISCRETE else "continuous"] += 1
            elif a == b:
                ties += 1
            else:
                losses.append(f"{e} {LABEL[g]} {_fs(a)} vs {_fs(b)}")
    ok = not losses and wins["discrete"] > 0 and wins["continuous"] > 0
    return _verdict(
        ok,
        {
            "GDIR faster": f"{wins['discrete']} discrete + {wins['continuous']} continuous pairs",
            "ties": ties,
            "GDIR slower": f"{len(losses)} ({'; '.join(losses) or 'none'})",
        },
    )


@claim(
    "C02",
    quote=(
        "As a benchmark, we also show that our proposed approaches learn significantly faster than "
        "traditional extrinsic-reward-based RL algorithms such as Proximal Policy Optimization, "
        "TD-learning, and Q-learning."
    ),
    where="Abstract (the PPO part; the TD/Q part is checked with the Section 6 sentence).",
    strict=(
        "in every continuous environment of Table 3, the best Go-Explore variant with GDIR has a lower "
        "first solve run than both PPO agents' 10-set averages (unsolved sets = 100)."
    ),
    ambiguity=(
        '"significantly" is not defined for single-seed numbers; across seeds it is read as the '
        "probability of improvement's 95 % interval lying above 0.5."
    ),
    compare=lambda: [
        Comparison(f"{LABEL[g]} vs {LABEL[p]}, continuous", tuple(((e, g, True), (e, p, False)) for e in CONTINUOUS))
        for g in (GEG, GECG, ECG)
        for p in PPO
    ],
)
def abstract_faster_than_ppo(v: View) -> Verdict:
    bad, rows = [], {}
    for e in CONTINUOUS:
        best = min(v.first(e, a) for a in (GEG, GECG, ECG))
        ppo = min(v.first(e, p) for p in PPO)
        rows[e] = f"{_fs(best)} vs {_fmt(ppo)}"
        if not best < ppo:
            bad.append(e)
    return _verdict(
        not bad, {"best GDIR variant vs best PPO": _envmap(rows, str), "not faster": ", ".join(bad) or "none"}
    )
