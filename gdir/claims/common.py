"""The claims' shared vocabulary: the paper's environments and agents (paper data: the sentences
name them), and the statements several claims make (a GDIR twin is faster, replay keeps the
solve rate, an agent is the best of a table), built as items of :mod:`gdir.claims.engine`."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import replace

from gdir.claims.engine import (
    AGAINST,
    EFFECT,
    FIRST_FLOOR,
    FOR,
    SOLVE_CEILING,
    TIE,
    Comparison,
    Item,
    Part,
    _fmt,
    check,
    compare,
    fs,
)
from gdir.claims.names import (
    AGENT_ROWS,
    GO_EXPLORE_AGENTS,
    PPO_AGENTS,
    RANDOM_TABLES,
    agent_label,
    env_kind,
    gdir_twins,
)
from gdir.claims.views import View

# --- the paper's environments ------------------------------------------------------------------

UNWALLED = ("unwalled-maze-10", "unwalled-maze-20", "unwalled-maze-100")
WALLED = ("walled-maze-10", "walled-maze-20", "walled-maze-100")
MAZES = UNWALLED + WALLED
HANOI = ("hanoi-3", "hanoi-7")
NIM = ("nim-11", "nim-21", "nim-1001")
CARTPOLE = ("cartpole-50", "cartpole-50r", "cartpole-100", "cartpole-100r", "cartpole-175", "cartpole-175r")
CARTPOLE_PLAIN = ("cartpole-50", "cartpole-100", "cartpole-175")
MOUNTAINCAR = ("mountaincar", "mountaincar-repeat")
PAPER_ENVS = MAZES + HANOI + NIM + CARTPOLE + MOUNTAINCAR
#: The paper's two groups (Tables 1-2 and Table 3), by the environments' kind.
DISCRETE = tuple(e for e in PAPER_ENVS if env_kind(e) == "discrete")
CONTINUOUS = tuple(e for e in PAPER_ENVS if env_kind(e) == "continuous")
#: Section 5.1's "complex environments like Walled Maze, Towers of Hanoi, Nim".
COMPLEX = WALLED + HANOI + NIM
#: The environments PPO is run on (Tables 36 and 39); Table 3's R columns reuse the plain sets.
PPO_ENVS = ("cartpole-50", "cartpole-100", "cartpole-175", "mountaincar", "mountaincar-repeat")
#: The discrete families in the order Section 4.1 lists them, with their environments.
DISCRETE_FAMILIES = (("Unwalled Maze", UNWALLED), ("Walled Maze", WALLED), ("Towers of Hanoi", HANOI), ("Nim", NIM))

# --- agents ------------------------------------------------------------------------------------

#: The 11 rows of Tables 1, 2 and 8-38.
TABLE_AGENTS = tuple(a for _, a in AGENT_ROWS)
GE = "go-explore"
GEG = "go-explore-gdir"
GEC = "go-explore-count"
GECG = "go-explore-count-gdir"
EC = "explore-count"
ECG = "explore-count-gdir"
GO_EXPLORE = GO_EXPLORE_AGENTS
GDIR_AGENTS = (GEG, GECG, ECG)
COUNT_AGENTS = (GEC, GECG, EC, ECG)
TWINS = gdir_twins()  # (with GDIR, without)
TD_Q_TRAIN = ("td-train", "q-train")
TD_Q = ("td-train", "td-test", "q-train", "q-test")
PPO = PPO_AGENTS
#: Agents compared on learning speed (first solve run): the Train rows of TD/Q stand for them;
#: their Test rows are greedy runs after a 100-run training phase, not a learning speed.
LEARNERS = ("random", "td-train", "q-train") + GO_EXPLORE
TABLE3_AGENTS = GO_EXPLORE + PPO
RANGES = tuple(sorted(RANDOM_TABLES.values()))  # 1, 5, 10, 20, 50


def lab(agent: str) -> str:
    return agent_label(agent)


def random_key(r: int) -> tuple:
    return ("walled-maze-100", f"explore-count-random-{r}", True)


def random_agent(r: int) -> str:
    return f"explore-count-random-{r}"


# --- items ---------------------------------------------------------------------------------------


def faster(v: View, env: str, a: str, b: str, ra=None, rb=None, label: str | None = None) -> Item:
    """``a`` first solves ``env`` in fewer runs than ``b`` (unsolved = the run budget, 100)."""
    x, y = v.first(env, a, ra), v.first(env, b, rb)
    return compare(label or f"{env}: {lab(a)} vs {lab(b)}", x, y, fmt=fs, forced=FIRST_FLOOR)


def with_r_faster(v: View, env: str, agent: str) -> Item:
    """``agent`` first solves Cart Pole ``env`` with repeated states encoded (``env`` + ``r``)
    in fewer runs than without."""
    return compare(
        f"{env}: {lab(agent)} with R vs without",
        v.first(env + "r", agent),
        v.first(env, agent),
        fmt=fs,
        forced=FIRST_FLOOR,
    )


def _who(names: list[str], limit: int = 3) -> str:
    return ", ".join(names[:limit]) + (f" +{len(names) - limit}" if len(names) > limit else "") if names else "none"


def lower(v: View, env: str, a: str, b: str, col: str, ra=None, rb=None, label: str | None = None) -> Item:
    """``a``'s ``col`` (steps_min, first_solve_memory, ...) lower than ``b``'s (unsolved = worst)."""
    x, y = v.stat(env, a, col, ra), v.stat(env, b, col, rb)
    forced = v.forced_steps(env) if col == "steps_min" else None
    return compare(label or f"{env}: {lab(a)} vs {lab(b)}", x, y, forced=forced)


def twin_items(v: View, envs: Iterable[str], twins=TWINS, replay=True) -> list[Item]:
    """Each GDIR twin faster than the same agent without GDIR, in each environment."""
    return [faster(v, e, g, n, replay, replay, f"{e}: {lab(g)} vs {lab(n)}") for e in envs for g, n in twins]


def present_twin_items(v: View, envs: Iterable[str], twins=TWINS) -> list[Item]:
    """:func:`twin_items` over the pairs the view holds (the new-environments view); where the
    view has score tables (:attr:`View.scores`), each item's detail adds rliable's probability of
    improvement of the GDIR twin over seeds and over instances (:func:`poi_detail`)."""
    items = []
    for e in envs:
        for g, n in twins:
            if not (v.has(e, g) and v.has(e, n)):
                continue
            item = faster(v, e, g, n, label=f"{e}: {lab(g)} vs {lab(n)}")
            poi = poi_detail(v, [(v.key(e, g), v.key(e, n))])
            items.append(replace(item, detail=f"{item.detail}; {poi}") if poi else item)
    return items


def poi_detail(v: View, tasks) -> str:
    """rliable's probability that X first solves sooner than Y (pairs of cell keys ``tasks``,
    averaged over them) with its 95 % interval, over seeds and over instances, from the view's
    score tables: ``PoI 0.71 [0.55, 0.86] over 21 seeds (trials 0-20), ...``; ``""`` without
    score tables or runs.  Pairs are pooled only with pairs of the same runs (the environments
    have different numbers of seeds: Acrobot 3 and trial 0, the others 20): one estimate per
    group, naming its runs and, for several pairs, its environments, so that no environment's
    runs are dropped to fit another's."""
    from gdir.claims.stats import probability_of_improvement_ci, scores

    if v.scores is None or not tasks:
        return ""
    out = []
    for axis in ("seeds", "instances"):
        groups: dict[tuple, list] = {}
        for t in tasks:
            sc = scores(v.scores, Comparison("GDIR twin", (t,)), axis)
            if sc is not None:
                groups.setdefault((tuple(sc[2][0]), tuple(sc[2][1])), []).append(t)
        for (rx, ry), group in sorted(groups.items(), key=lambda kv: (-len(kv[0][0]), -len(kv[0][1]), kv[0])):
            x, y, _, _ = scores(v.scores, Comparison("GDIR twin", tuple(group)), axis)
            p, lo, hi = probability_of_improvement_ci(x, y)
            where = ""
            if len(tasks) > 1:
                envs = sorted({t[0][0] for t in group})
                where = f" in {', '.join(envs)} ({len(group)} pair{'s' * (len(group) > 1)})"
            out.append(f"{p:.2f} [{lo:.2f}, {hi:.2f}] over {_runs(axis, rx, ry)}{where}")
    return "PoI " + ", ".join(out) if out else ""


def _runs(axis: str, rx: tuple, ry: tuple) -> str:
    """``21 seeds (trials 0-20)``; two sides with different runs: both named."""
    from gdir.claims.engine import _ranges

    word = "trials" if axis == "seeds" else "draws"
    if rx == ry:
        return f"{len(rx)} {axis} ({word} {_ranges(list(rx))})"
    return f"{len(rx)} vs {len(ry)} {axis} ({word} {_ranges(list(rx))} vs {_ranges(list(ry))})"


def sign_test(items: list[Item]) -> tuple[float, Item]:
    """Two-sided sign test over the items that are not ties; the item: p < 0.05."""
    from scipy.stats import binomtest

    w = sum(i.outcome == FOR for i in items)
    lo = sum(i.outcome == AGAINST for i in items)
    p = 1.0 if w + lo == 0 else float(binomtest(w, w + lo, 0.5).pvalue)
    return p, check("sign test over the pairs that differ", w > lo and p < 0.05, f"{w} for vs {lo} against, p={p:.3g}")


def significance(items: list[Item]) -> Part:
    """'significantly' for one seed: a two-sided sign test over the items that differ."""
    p, item = sign_test(items)
    return Part("significantly (two-sided sign test at 0.05)", "all", (item,))


def best_items(v: View, env: str, agent: str, others: Iterable[str], stat: str | None = None) -> list[Item]:
    """``agent`` better than each of ``others`` in ``env`` (first solve run, or ``stat``)."""
    if stat is None:
        return [faster(v, env, agent, o) for o in others if o != agent]
    return [lower(v, env, agent, o, stat) for o in others if o != agent]


def group_best_items(v: View, env: str, group: Iterable[str], outside: Iterable[str]) -> list[Item]:
    """Each agent of ``group`` first solves ``env`` before every agent outside it: for; it ties
    the best agent outside: tie; an agent outside is faster: against."""
    out = []
    outside = [a for a in outside if a not in group]
    best_out = min(v.first(env, a) for a in outside)
    who = [lab(a) for a in outside if v.first(env, a) == best_out]
    for a in group:
        x = v.first(env, a)
        out.append(
            compare(f"{env}: {lab(a)} vs the best other agent ({_who(who)})", x, best_out, fmt=fs, forced=FIRST_FLOOR)
        )
    return out


def unsolved_item(v: View, env: str, agent: str, replay=None) -> Item:
    """For when the agent leaves ``env`` unsolved."""
    return check(f"{env}: {lab(agent)}", not v.solved(env, agent, replay), _solved_text(v, env, agent, replay))


def solved_item(v: View, env: str, agent: str, replay=None) -> Item:
    """For when the agent solves ``env`` (a 10-set agent: in at least one set)."""
    return check(f"{env}: {lab(agent)}", v.solved(env, agent, replay), _solved_text(v, env, agent, replay))


def _solved_text(v: View, env: str, agent: str, replay=None) -> str:
    rows = v.get(env, agent, replay)
    if len(rows) > 1:
        s, n = v.sets_solved(env, agent, replay)
        return f"{s}/{n} {'sets' if agent in PPO else 'trials'} solve, mean first solve {_fmt(v.first(env, agent, replay))}"
    first = v.first(env, agent, replay)
    return "unsolved" if first >= 100 and not v.solved(env, agent, replay) else f"first solve {fs(first)}"


def solved_fraction(v: View, envs: Iterable[str], agents: Iterable[str] = TABLE_AGENTS) -> tuple[float, int, int]:
    """The fraction of (environment, agent) cells solved: (fraction, solved, cells)."""
    cells = [(e, a) for e in envs for a in agents]
    n = sum(v.solved(e, a) for e, a in cells)
    return n / len(cells), n, len(cells)


def sequence_items(values: dict, direction: int, name) -> list[Item]:
    """Each step of an ordered sequence moves in ``direction`` (+1 up, -1 down), strictly."""
    keys = list(values)
    out = []
    for a, b in zip(keys, keys[1:]):
        x, y = values[a], values[b]
        label = f"{name(a)} -> {name(b)}"
        detail = f"{_fmt(x)} -> {_fmt(y)}"
        if x == y:
            out.append(Item(label, TIE, detail))
        else:
            out.append(Item(label, FOR if direction * (y - x) > 0 else AGAINST, detail))
    return out


def repeats_solution(v: View, env: str, agent: str, replay=True) -> Item:
    """After its first solve, the agent solves every run: solve count = runs - first + 1."""
    first = v.first(env, agent, replay)
    count = v.solve_count(env, agent, replay)
    expect = 100 - first + 1
    return check(
        f"{env}: {lab(agent)}",
        count == expect,
        f"first solve {fs(first)}, {_fmt(count)}/100 solved, every run from the first: {_fmt(expect)}",
    )


def replay_pairs(v: View, envs: Iterable[str], agents: Iterable[str] = GO_EXPLORE) -> list[tuple[str, str]]:
    """(env, agent) where the agent solves with or without replay."""
    return [(e, a) for e in envs for a in agents if v.solved(e, a, True) or v.solved(e, a, False)]


def comparison(label: str, pairs, metric: str = "first_solve_run_budget", lower_is_better: bool = True):
    """A rliable comparison (callable, as the registry stores it) of X over Y on ``pairs``."""
    return lambda: [Comparison(label, tuple(pairs), metric, lower_is_better)]


def twin_pairs(envs, twins=TWINS, replay=True) -> tuple:
    return tuple(((e, x, replay), (e, y, replay)) for e in envs for x, y in twins)


def finite_min(values: Iterable[float]) -> float:
    vals = [x for x in values if not math.isnan(x)]
    return min(vals) if vals else math.nan


# --- statements several sentences make -------------------------------------------------------------


def gdir_faster(v: View, envs=DISCRETE + CONTINUOUS) -> Part:
    """Each GDIR twin first solves before the same agent without GDIR (Tables 1 and 3)."""
    return Part("the GDIR twin first solves in fewer runs", EFFECT, tuple(twin_items(v, envs)))


def multiple_environments(v: View) -> Part:
    """'across multiple environments, for both discrete and continuous': in at least two
    environments of each kind some GDIR twin first solves in fewer runs."""
    items = []
    for kind, envs in (("discrete", DISCRETE), ("continuous", CONTINUOUS)):
        won = [e for e in envs if any(i.outcome == FOR for i in twin_items(v, (e,)))]
        items.append(check(f"{kind}: GDIR faster in two environments or more", len(won) >= 2, ", ".join(won) or "none"))
    return Part("across multiple environments of both kinds", "all", tuple(items))


def replay_rate_items(v: View, envs, agents: Iterable[str] = GO_EXPLORE) -> list[Item]:
    """With replay a higher solve rate than without, where the agent solves either way."""
    return [
        compare(
            f"{e}: {lab(a)} with vs without replay",
            v.solve_count(e, a, True),
            v.solve_count(e, a, False),
            lower_is_better=False,
            forced=SOLVE_CEILING,
        )
        for e, a in replay_pairs(v, envs, agents)
    ]


def no_replay_first_items(v: View, envs, agents=GO_EXPLORE) -> list[Item]:
    """First solve run and first-solve memory the same with and without replay."""
    out = []
    for e in envs:
        for a in agents:
            x = (v.first(e, a, True), v.stat(e, a, "first_solve_memory", True))
            y = (v.first(e, a, False), v.stat(e, a, "first_solve_memory", False))
            same = all(p == q or (math.isnan(p) and math.isnan(q)) for p, q in zip(x, y))
            out.append(
                check(
                    f"{e}: {lab(a)} with vs without replay",
                    same,
                    f"run {fs(x[0])} vs {fs(y[0])}, memory {_fmt(x[1])} vs {_fmt(y[1])}",
                )
            )
    return out


def no_replay_rate_max(v: View, envs, quantifier: str) -> list[Part]:
    """Without replay a lower solve rate and a higher maximum of the solving steps."""
    rate = [
        compare(
            f"{e}: {lab(a)} without vs with replay",
            v.solve_count(e, a, False),
            v.solve_count(e, a, True),
            fmt=_fmt,
            forced=SOLVE_CEILING,
        )
        for e, a in replay_pairs(v, envs)
    ]
    both = [(e, a) for e in envs for a in GO_EXPLORE if v.solved(e, a, True) and v.solved(e, a, False)]
    mx = [
        compare(
            f"{e}: {lab(a)} without vs with replay",
            v.stat(e, a, "steps_max", False),
            v.stat(e, a, "steps_max", True),
            lower_is_better=False,
        )
        for e, a in both
    ]
    return [
        Part("lower solve rate without replay", quantifier, tuple(rate)),
        Part("higher maximum steps without replay", quantifier, tuple(mx)),
    ]


def no_replay_shorter(v: View, envs, quantifier: str) -> Part:
    """Without replay a lower minimum of the solving steps (where both settings solve)."""
    both = [(e, a) for e in envs for a in GO_EXPLORE if v.solved(e, a, True) and v.solved(e, a, False)]
    items = [lower(v, e, a, a, "steps_min", False, True, f"{e}: {lab(a)} without vs with replay") for e, a in both]
    return Part("shorter solution (min steps) without replay", quantifier, tuple(items))


def random_range_sequence(v: View, what: str) -> Part:
    """Table 4 / Tables 20-24 along the range [-1,0] .. [-50,0]: solve rate down, first solve
    up, first-solve memory up (each step strictly)."""
    if what == "solve rate":
        vals, d = {r: v.solve_count(*random_key(r)) for r in RANGES}, -1
    elif what == "first solve run":
        vals, d = {r: v.first(*random_key(r)) for r in RANGES}, 1
    else:
        vals, d = {r: v.stat(*random_key(r)[:2], "first_solve_memory") for r in RANGES}, 1
    word = "decreases" if d < 0 else "increases"
    return Part(f"{what} {word} with the range", EFFECT, tuple(sequence_items(vals, d, lambda r: f"[-{r},0]")))


def ppo_discretized(v: View, envs) -> Part:
    """PPO on the discretized state first solves in fewer runs (10-set mean) than on the continuous state."""
    items = [faster(v, e, "ppo-discrete", "ppo-continuous") for e in envs]
    return Part("discretized PPO faster than continuous PPO", EFFECT, tuple(items))


def ppo_solves(v: View, envs, agents=PPO, quantifier: str = "all") -> Part:
    """Each PPO agent solves each environment in at least one of its 10 sets (its mean is a
    number, not the paper's '-')."""
    return Part("PPO solves", quantifier, tuple(solved_item(v, e, p) for e in envs for p in agents))


def strict_best(v: View, env: str, agent: str, others, stat: str | None = None, label: str | None = None) -> Item:
    """``agent``'s value against the best of ``others`` in ``env``: better (for), equal (tie: a
    shared best is not 'the best'), worse (against).  First solve run, or ``stat`` (lower is better)."""
    others = [o for o in others if o != agent]
    if stat is None:
        vals = {o: v.first(env, o) for o in others}
        mine = v.first(env, agent)
        fmt, forced = fs, FIRST_FLOOR
    else:
        vals = {o: v.stat(env, o, stat) for o in others}
        mine = v.stat(env, agent, stat)
        fmt, forced = _fmt, v.forced_steps(env) if stat == "steps_min" else None
    best = finite_min(vals.values())
    who = [lab(o) for o, x in vals.items() if x == best] if not math.isnan(best) else []
    return compare(label or f"{env}: {lab(agent)} vs the best other ({_who(who)})", mine, best, fmt=fmt, forced=forced)


def tie_as_for(item: Item) -> Item:
    """The lenient reading of a superlative: a shared best counts as the best."""
    return Item(item.label, FOR, item.detail) if item.outcome == TIE else item


# --- the same statements over the new environments (the registry's environments beyond the paper) --


def beyond_gdir_faster(quantifier: str, kind: str | None = None):
    """GDIR twins faster, over the twins present in the view (of one kind, or all)."""

    def predicate(v: View) -> Part:
        envs = [e for e in v.envs() if kind is None or env_kind(e) == kind]
        items = tuple(present_twin_items(v, envs))
        pairs = [(v.key(e, g), v.key(e, n)) for e in envs for g, n in TWINS if v.has(e, g) and v.has(e, n)]
        poi = poi_detail(v, pairs)
        note = f"rliable over the {len(pairs)} pairs, pooled where the runs are the same: {poi}" if poi else ""
        return Part("the GDIR twin first solves in fewer runs", quantifier, items, note)

    return predicate


def beyond_solve_chance(v: View) -> Part:
    items = [
        compare(
            f"{e}: {lab(g)} vs {lab(n)}: runs solved",
            v.solve_count(e, g),
            v.solve_count(e, n),
            lower_is_better=False,
            forced=SOLVE_CEILING,
        )
        for e in v.envs()
        for g, n in TWINS
        if v.has(e, g) and v.has(e, n)
    ]
    return Part("GDIR solves more runs", "some", tuple(items))


def beyond_repeats(v: View) -> Part:
    items = [
        repeats_solution(v, e, a) for e in v.envs() for a in GO_EXPLORE if v.has(e, a, True) and v.solved(e, a, True)
    ]
    return Part("with replay, every run after the first solve solves", EFFECT, tuple(items))


def beyond_replay_rate(v: View) -> Part:
    pairs = [(e, a) for e in v.envs() for a in GO_EXPLORE if v.has(e, a, True) and v.has(e, a, False)]
    items = [
        compare(
            f"{e}: {lab(a)} with vs without replay",
            v.solve_count(e, a, True),
            v.solve_count(e, a, False),
            lower_is_better=False,
            forced=SOLVE_CEILING,
        )
        for e, a in pairs
        if v.solved(e, a, True) or v.solved(e, a, False)
    ]
    return Part("higher solve rate with replay", EFFECT, tuple(items))


def beyond_count_discrete(v: View) -> Part:
    cells = {
        k: [(e, a) for e in v.envs() if env_kind(e) == k for a in COUNT_AGENTS if v.has(e, a)]
        for k in ("discrete", "continuous")
    }
    if not cells["discrete"] or not cells["continuous"]:
        return Part("solves more of the discrete environments", "all", ())
    d = sum(v.solved(e, a) for e, a in cells["discrete"]) / len(cells["discrete"])
    c = sum(v.solved(e, a) for e, a in cells["continuous"]) / len(cells["continuous"])
    return Part(
        "solves more of the discrete environments",
        "all",
        (check("solved fraction, discrete vs continuous", d > c, f"{d:.2f} vs {c:.2f}"),),
    )


def beyond_random_worst(v: View) -> Part:
    items = []
    for e in v.envs():
        if not v.has(e, "random"):
            continue
        r = v.first(e, "random")
        items += [
            check(f"{e}: {lab(a)} vs Random", v.first(e, a) <= r, f"{fs(v.first(e, a))} vs {fs(r)}")
            for a in LEARNERS[1:]
            if v.has(e, a)
        ]
    return Part("no agent slower than Random", "all", tuple(items))


def beyond_count_vs_td_q(v: View) -> Part:
    items = []
    for e in v.envs():
        tdq = [v.first(e, t) for t in TD_Q_TRAIN if v.has(e, t)]
        if not tdq:
            continue
        items += [
            compare(f"{e}: {lab(a)} vs TD/Q (Train)", v.first(e, a), min(tdq), fmt=fs, forced=FIRST_FLOOR)
            for a in (GEC, EC)
            if v.has(e, a)
        ]
    return Part("faster than TD/Q", "most", tuple(items))
