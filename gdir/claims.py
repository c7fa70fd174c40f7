"""The claims audit: the paper's sentences, one predicate each, checked four ways.

Each claim is a function registered with :func:`claim`.  Its docstring holds the quoted
sentence (verbatim, first paragraph), then ``Where:`` (section), ``Strict reading:`` and
``Ambiguity:``.  The function is a predicate over a results frame (the columns of
``/work/coord/FRAME.md``, see :mod:`gdir.frame`) and returns a :class:`Verdict`: ``holds``,
``fails`` or ``n/a`` (a cell it reads is not in the frame), with the numbers that decide it.

The four evaluations (:func:`audit`):

1. ``published``: :func:`published_frame`, the paper's own numbers (``paper_tables/published``)
   mapped to frame columns: one row per agent of Tables 8-35, 37, 38, the trials of 20-24 and
   the PPO sets of 36 and 39 (the appendix tables are the cell-level source; where Tables 1-5
   print something else, ``contradictions.md`` says which is authoritative).
2. ``paper``: our regenerated results, trial 0, instance 1 (PPO sets and random-range trials
   are the paper's own repetitions and are all kept).
3. ``clean``: ``results-clean-r100/`` for the Go-Explore variants (the quirks of
   :mod:`gdir.fidelity` switched off); tabular agents and PPO have no quirk, so their cells are
   the paper-fidelity ones.
4. ``seeds`` / ``instances``: one view per extra trial k (trial k replaces trial 0 for every
   cell that has it; a cell recorded as seed-invariant stands for itself) and per environment
   instance S (instance S replaces instance 1 in the unwalled mazes and classic control; the
   walled maze, Hanoi and Nim have one instance); the fraction of views in which the claim
   holds, counting only views in which at least one cell the claim reads differs from the
   paper view.  Claims that compare two agents also get the probability of improvement over
   the seeds (and instances) with a stratified-bootstrap 95 % interval (rliable).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gdir.cell import GO_EXPLORE_AGENTS, PPO_AGENTS, TABULAR_AGENTS, agent_has_replay
from gdir.experiments import AGENT_ROWS, AGENT_TABLES, PPO_TABLES, RANDOM_TABLES, ppo_env

ROOT = Path(__file__).resolve().parent.parent
PUBLISHED = ROOT / "paper_tables" / "published"
CLEAN_ROOT = "results-clean-r100"
BUDGET = 100
#: PPO sets (Tables 36, 39) and random-range trials (Tables 20-24) per cell.
REPETITIONS = 10
REPS = 2000
SEED = 0

HOLDS, FAILS, NA = "holds", "fails", "n/a"

# --- environments and agents ----------------------------------------------------------------

UNWALLED = ("unwalled-maze-10", "unwalled-maze-20", "unwalled-maze-100")
WALLED = ("walled-maze-10", "walled-maze-20", "walled-maze-100")
MAZES = UNWALLED + WALLED
HANOI = ("hanoi-3", "hanoi-7")
NIM = ("nim-11", "nim-21", "nim-1001")
DISCRETE = MAZES + HANOI + NIM
COMPLEX = WALLED + HANOI + NIM
CARTPOLE = ("cartpole-50", "cartpole-50r", "cartpole-100", "cartpole-100r", "cartpole-175", "cartpole-175r")
MOUNTAINCAR = ("mountaincar", "mountaincar-repeat")
CONTINUOUS = CARTPOLE + MOUNTAINCAR
PPO_ENVS = ("cartpole-50", "cartpole-100", "cartpole-175", "mountaincar", "mountaincar-repeat")
#: Environments with more than one instance (``-lS`` / ``-sS``); the others have one.
INSTANCED_FAMILIES = ("unwalled-maze", "cartpole", "mountaincar")

TABLE1_AGENTS = tuple(a for _, a in AGENT_ROWS)
GE = "go-explore"
GEG = "go-explore-gdir"
GEC = "go-explore-count"
GECG = "go-explore-count-gdir"
EC = "explore-count"
ECG = "explore-count-gdir"
TWINS = ((GEG, GE), (GECG, GEC), (ECG, EC))  # (with GDIR, without)
TD_Q = ("td-train", "td-test", "q-train", "q-test")
PPO = PPO_AGENTS  # ("ppo-discrete", "ppo-continuous")
TABLE3_AGENTS = GO_EXPLORE_AGENTS + PPO
RANGES = tuple(sorted(RANDOM_TABLES.values()))  # 1, 5, 10, 20, 50
LABEL = (
    dict((a, lab) for lab, a in AGENT_ROWS)
    | {
        "ppo-discrete": "PPO (Discretized)",
        "ppo-continuous": "PPO (Continuous)",
    }
    | {f"explore-count-random-{r}": f"Explore-Count random [-{r},0]" for r in RANGES}
)


def env_family(env: str) -> str:
    for fam in ("unwalled-maze", "walled-maze", "hanoi", "nim", "cartpole", "mountaincar"):
        if env.startswith(fam):
            return fam
    raise ValueError(env)


def is_ppo(agent: str) -> bool:
    return agent in PPO_AGENTS


def is_random_range(agent: str) -> bool:
    return agent.startswith("explore-count-random-")


def default_replay(agent: str) -> bool:
    """The replay setting of an agent's row in the replay tables (tabular and PPO: none)."""
    return agent_has_replay(agent)


# --- verdicts, the registry -----------------------------------------------------------------


@dataclass(frozen=True)
class Verdict:
    status: str
    numbers: dict = field(default_factory=dict)

    def text(self) -> str:
        return "; ".join(f"{k}: {v}" for k, v in self.numbers.items())


class Missing(LookupError):
    """A cell the claim reads is not in the view."""


@dataclass(frozen=True)
class Comparison:
    """X better than Y on ``metric`` over ``tasks`` (pairs of cell keys), for the rliable verdict."""

    label: str
    tasks: tuple  # ((x_key, y_key), ...), key = (env, agent, replay)
    metric: str = "first_solve_run_budget"
    lower_is_better: bool = True


@dataclass(frozen=True)
class Claim:
    id: str
    name: str
    quote: str
    where: str
    strict: str
    ambiguity: str
    func: Callable
    compare: Callable | None = None

    def __call__(self, frame) -> Verdict:
        return self.func(frame)


CLAIMS: list[Claim] = []


def _parse_doc(doc: str) -> tuple[str, str, str, str]:
    parts = {"quote": [], "where": [], "strict": [], "ambiguity": []}
    key = "quote"
    for line in doc.strip().splitlines():
        s = line.strip()
        for tag, k in (("Where:", "where"), ("Strict reading:", "strict"), ("Ambiguity:", "ambiguity")):
            if s.startswith(tag):
                key, s = k, s[len(tag) :].strip()
                break
        parts[key].append(s)
    text = {k: " ".join(x for x in v if x).strip() for k, v in parts.items()}
    return text["quote"], text["where"], text["strict"], text["ambiguity"] or "none"


def claim(compare: Callable | None = None):
    """Register a claim; the wrapped predicate accepts a frame or a :class:`View`."""

    def deco(func):
        quote, where, strict, ambiguity = _parse_doc(func.__doc__)

        def predicate(frame) -> Verdict:
            v = frame if isinstance(frame, View) else View(frame)
            try:
                return func(v)
            except Missing as exc:
                return Verdict(NA, {"missing": str(exc)})

        predicate.__name__ = func.__name__
        predicate.__doc__ = func.__doc__
        predicate.__wrapped__ = func
        cid = f"C{len(CLAIMS) + 1:02d}"
        CLAIMS.append(Claim(cid, func.__name__, quote, where, strict, ambiguity, predicate, compare))
        predicate.claim_id = cid
        return predicate

    return deco


# --- a view: one row per cell (PPO sets and random-range trials: several) -------------------


def _na(x) -> bool:
    return x is None or (isinstance(x, float) and math.isnan(x)) or x is __import__("pandas").NA


class View:
    """Read access to a frame by ``(env, agent, replay)``; records the keys it was asked for."""

    def __init__(self, frame):
        self.rows: dict[tuple, list[dict]] = {}
        for rec in frame.to_dict("records"):
            key = (str(rec["env_base"]), str(rec["agent"]), bool(rec["replay"]))
            self.rows.setdefault(key, []).append(rec)
        self.accessed: set[tuple] = set()

    def key(self, env: str, agent: str, replay: bool | None = None) -> tuple:
        if is_ppo(agent):
            env = ppo_env(env)
        return (env, agent, default_replay(agent) if replay is None else replay)

    def get(self, env, agent, replay=None) -> list[dict]:
        k = self.key(env, agent, replay)
        self.accessed.add(k)
        name = f"{k[0]}/{k[1]}/{'replay' if k[2] else 'no-replay'}"
        if k not in self.rows:
            raise Missing(name)
        rows = self.rows[k]
        if _own_repetitions(k[1]) and len(rows) < REPETITIONS:
            raise Missing(f"{name} ({len(rows)} of {REPETITIONS} {'sets' if is_ppo(k[1]) else 'trials'})")
        return rows

    def _num(self, rec, col):
        x = rec.get(col)
        return None if _na(x) else float(x)

    def first(self, env, agent, replay=None) -> float:
        """First solve run, unsolved = the run budget; PPO sets and random trials: their mean."""
        rows = self.get(env, agent, replay)
        return float(np.mean([self._budget(r) for r in rows]))

    def _budget(self, r) -> float:
        b = self._num(r, "first_solve_run_budget")
        if b is not None:
            return b
        x = self._num(r, "first_solve_run")
        return float(r.get("runs") or BUDGET) if x is None else x

    def solved(self, env, agent, replay=None) -> bool:
        """Solved at least once (PPO: in at least one set; random range: in at least one trial)."""
        return any(self._num(r, "first_solve_run") is not None for r in self.get(env, agent, replay))

    def sets_solved(self, env, agent, replay=None) -> tuple[int, int]:
        rows = self.get(env, agent, replay)
        return sum(self._num(r, "first_solve_run") is not None for r in rows), len(rows)

    def solve_count(self, env, agent, replay=None) -> float:
        return float(np.mean([self._num(r, "solve_count") for r in self.get(env, agent, replay)]))

    def stat(self, env, agent, col, replay=None) -> float:
        """steps_min / steps_max / steps_avg / first_solve_memory; NaN when unsolved; several
        rows (random-range trials): the mean over the solved ones (the paper's Avg rows)."""
        vals = [self._num(r, col) for r in self.get(env, agent, replay)]
        vals = [x for x in vals if x is not None]
        return float(np.mean(vals)) if vals else math.nan


def _true(x) -> bool:
    """A boolean-dtype cell that is True (not NA)."""
    return not _na(x) and bool(x)


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if math.isnan(x):
            return "-"
        return str(int(x)) if x == int(x) else f"{x:.4g}"
    return str(x)


def _fs(v: float) -> str:
    """A first solve run with the budget rule made visible."""
    return "-" if v >= BUDGET else _fmt(v)


def _envmap(d: dict, f=_fmt) -> str:
    return ", ".join(f"{k} {f(x)}" for k, x in d.items())


def _lt(a: float, b: float) -> bool:
    """a < b where NaN (unsolved) is worst."""
    if math.isnan(a):
        return False
    return math.isnan(b) or a < b


def _le(a: float, b: float) -> bool:
    return math.isnan(b) or (not math.isnan(a) and a <= b)


def _verdict(ok: bool, numbers: dict) -> Verdict:
    return Verdict(HOLDS if ok else FAILS, numbers)


def _best(v: View, env: str, agents, stat=None) -> tuple[float, list[str]]:
    """Lowest first solve run (or stat) among agents in env, and who attains it."""
    vals = {a: (v.first(env, a) if stat is None else v.stat(env, a, stat)) for a in agents}
    finite = [x for x in vals.values() if not math.isnan(x)]
    if not finite:
        return math.nan, []
    m = min(finite)
    return m, [a for a, x in vals.items() if x == m]


def _pairs(envs, twins=TWINS, replay=True):
    return tuple(((e, x, replay), (e, y, replay)) for e in envs for x, y in twins)


# --- the claims -------------------------------------------------------------------------------
# Abstract


@claim(compare=lambda: [Comparison("GDIR vs no GDIR, every variant and environment", _pairs(DISCRETE + CONTINUOUS))])
def abstract_gdir_faster(v: View) -> Verdict:
    """we demonstrate that by incorporating GDIR in the "Go" and "Explore" phases, we can improve
    Go-Explore's performance and enable it to learn faster across multiple environments, for both
    discrete (2D grid maze environments, Towers of Hanoi, Game of Nim) and continuous (Cart Pole
    and Mountain Car) state spaces.

    Where: Abstract.
    Strict reading: for each Go-Explore variant (Go-Explore, Go-Explore-Count, Explore-Count) and
    every environment of Tables 1 and 3 (with replay), the GDIR twin's first solve run
    (unsolved = 100) is not higher than the variant's without GDIR, and it is lower in at least
    one discrete and one continuous environment.
    Ambiguity: "learn faster across multiple environments" may mean on balance (more wins than
    losses) rather than nowhere slower; the wins/ties/losses are given.
    """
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
    compare=lambda: [
        Comparison(f"{LABEL[g]} vs {LABEL[p]}, continuous", tuple(((e, g, True), (e, p, False)) for e in CONTINUOUS))
        for g in (GEG, GECG, ECG)
        for p in PPO
    ]
)
def abstract_faster_than_ppo(v: View) -> Verdict:
    """As a benchmark, we also show that our proposed approaches learn significantly faster than
    traditional extrinsic-reward-based RL algorithms such as Proximal Policy Optimization,
    TD-learning, and Q-learning.

    Where: Abstract (the PPO part; the TD/Q part is checked with the Section 6 sentence).
    Strict reading: in every continuous environment of Table 3, the best Go-Explore variant with
    GDIR has a lower first solve run than both PPO agents' 10-set averages (unsolved sets = 100).
    Ambiguity: "significantly" is not defined for single-seed numbers; across seeds it is read
    as the probability of improvement's 95 % interval lying above 0.5.
    """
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


# Section 5.1


@claim()
def ec_gdir_first_solve_1_or_2(v: View) -> Verdict:
    """Overall, Explore-Count GDIR performs the best, with a first solve run of 1 or 2 for most
    environments, except for Towers of Hanoi with 7 disks where it needs 10.

    Where: Section 5.1, First Solve (Table 1).
    Strict reading: Explore-Count GDIR's first solve run is 1 or 2 in every discrete environment
    but Hanoi 7, and exactly 10 in Hanoi 7.
    Ambiguity: "most environments ... except" names one exception, so every other environment
    is read as 1 or 2.
    """
    fs = {e: v.first(e, ECG) for e in DISCRETE}
    bad = [e for e in DISCRETE if e != "hanoi-7" and fs[e] not in (1, 2)]
    ok = not bad and fs["hanoi-7"] == 10
    return _verdict(ok, {"Explore-Count GDIR first solve": _envmap(fs, _fs), "not 1 or 2": ", ".join(bad) or "none"})


@claim(
    compare=lambda: [
        Comparison(
            f"Explore-Count GDIR vs {LABEL[a]}, discrete",
            tuple(((e, ECG, True), (e, a, default_replay(a))) for e in DISCRETE),
        )
        for a in (GECG, EC)
    ]
)
def ec_gdir_best_first_solve(v: View) -> Verdict:
    """Overall, Explore-Count GDIR performs the best, with a first solve run of 1 or 2 for most
    environments, except for Towers of Hanoi with 7 disks where it needs 10.

    Where: Section 5.1, First Solve (Table 1).
    Strict reading: in every discrete environment no agent of Table 1 has a lower first solve
    run than Explore-Count GDIR (ties allowed).
    Ambiguity: "performs the best" overall could tolerate an environment where another agent is
    faster; the strict reading tolerates none.
    """
    beaten = {}
    for e in DISCRETE:
        m, who = _best(v, e, TABLE1_AGENTS)
        mine = v.first(e, ECG)
        if mine > m:
            beaten[e] = f"{_fs(mine)} vs {', '.join(LABEL[a] for a in who)} {_fs(m)}"
    return _verdict(not beaten, {"beaten in": "; ".join(f"{e}: {t}" for e, t in beaten.items()) or "none"})


@claim()
def gec_gdir_all_but_hanoi7(v: View) -> Verdict:
    """Go-Explore-Count GDIR also does very well, except that it does not solve Towers of Hanoi
    with 7 disks.

    Where: Section 5.1, First Solve (Table 1).
    Strict reading: Go-Explore-Count GDIR solves every discrete environment except Hanoi 7, and
    does not solve Hanoi 7.
    Ambiguity: "does very well" is read only as "solves".
    """
    solved = {e: v.solved(e, GECG) for e in DISCRETE}
    unsolved = [e for e, s in solved.items() if not s]
    return _verdict(unsolved == ["hanoi-7"], {"unsolved": ", ".join(unsolved) or "none"})


@claim(compare=lambda: [Comparison("GDIR vs no GDIR (count variants), discrete", _pairs(DISCRETE, TWINS[1:]))])
def count_without_gdir_more_runs(v: View) -> Verdict:
    """Even without GDIR, Explore-Count and Go-Explore-Count still perform well, but may require
    slightly more runs for first solve.

    Where: Section 5.1, First Solve (Table 1).
    Strict reading: for Explore-Count and Go-Explore-Count in every discrete environment, the
    variant without GDIR solves wherever its GDIR twin does, and never needs fewer runs.
    Ambiguity: "slightly" is not quantified; the largest gap is given.
    """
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


@claim()
def baselines_fail_complex(v: View) -> Verdict:
    """Random, TD-Learning, Q-Learning and Go-Explore do not perform well for complex
    environments like Walled Maze, Towers of Hanoi, Nim, often failing to solve the environments.

    Where: Section 5.1, First Solve (Table 1).
    Strict reading: each of Random, TD-Learning (Train, Test), Q-Learning (Train, Test) and
    Go-Explore (without GDIR) leaves the majority of the 8 walled-maze, Hanoi and Nim
    environments unsolved.
    Ambiguity: "often" is read as "in the majority".
    """
    agents = ("random",) + TD_Q + (GE,)
    counts = {a: sum(not v.solved(e, a) for e in COMPLEX) for a in agents}
    ok = all(c > len(COMPLEX) / 2 for c in counts.values())
    return _verdict(ok, {"unsolved of 8": ", ".join(f"{LABEL[a]} {c}" for a, c in counts.items())})


@claim()
def ec_gdir_min_steps_walled_nim(v: View) -> Verdict:
    """In terms of minimum steps, Explore-Count GDIR performs the best for Walled Maze and Nim.

    Where: Section 5.1, Minimum Steps (Table 2).
    Strict reading: in each walled maze and each Nim, no agent of Table 2 has lower minimum
    steps than Explore-Count GDIR (ties allowed), and Explore-Count GDIR solves it.
    Ambiguity: ties (all solvers of Nim reach the same minimum) count as "best".
    """
    beaten = {}
    for e in WALLED + NIM:
        m, who = _best(v, e, TABLE1_AGENTS, "steps_min")
        mine = v.stat(e, ECG, "steps_min")
        if math.isnan(mine) or mine > m:
            beaten[e] = f"{_fmt(mine)} vs {', '.join(LABEL[a] for a in who)} {_fmt(m)}"
    return _verdict(not beaten, {"beaten in": "; ".join(f"{e}: {t}" for e, t in beaten.items()) or "none"})


@claim()
def td_min_steps_unwalled(v: View) -> Verdict:
    """For simple environments like Unwalled Maze, TD-Learning performs the best.

    Where: Section 5.1, Minimum Steps (Table 2).
    Strict reading: in each unwalled maze, the better TD-Learning row (Train or Test) has minimum
    steps not above any other agent of Table 2.
    Ambiguity: the paragraph is about minimum steps; TD-Learning's best row is its Test row.
    """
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
    ]
)
def go_variants_higher_min_steps(v: View) -> Verdict:
    """Go variants (Go-Explore, Go-Explore-Count) do not perform very efficiently, often having
    higher minimum steps.

    Where: Section 5.1, Minimum Steps (Table 2).
    Strict reading: over the discrete environments and GDIR settings where a Go variant and the
    Explore-Count agent of the same GDIR setting both solve, the Go variant has higher minimum
    steps in the majority of pairs.
    Ambiguity: "higher" than what is not said; the comparison is with Explore-Count, the
    variant without the "Go" step. "often" = majority; "often" as "frequently" would accept
    exactly half, and ties (every solver of Hanoi 3 and Nim reaches the optimum) decide it.
    """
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
    compare=lambda: [Comparison("Go-Explore-Count vs Go-Explore, discrete", _pairs(DISCRETE, ((GEC, GE), (GECG, GEG))))]
)
def gec_mitigates_go(v: View) -> Verdict:
    """That said, with a more efficient exploration policy using count-based methods,
    Go-Explore-Count mitigates the issues of jumping to the "Go" state and does quite well for
    the environments.

    Where: Section 5.1, Problems with jumping to the "Go" state.
    Strict reading: with and without GDIR, Go-Explore-Count solves more discrete environments
    than Go-Explore and is nowhere slower to first solve.
    Ambiguity: "does quite well" is read as "solves more, never slower".
    """
    nums, ok = {}, True
    for c, g in ((GEC, GE), (GECG, GEG)):
        sc = sum(v.solved(e, c) for e in DISCRETE)
        sg = sum(v.solved(e, g) for e in DISCRETE)
        slower = [e for e in DISCRETE if v.first(e, c) > v.first(e, g)]
        nums[f"{LABEL[c]} vs {LABEL[g]}"] = f"solves {sc} vs {sg} of 11; slower in {', '.join(slower) or 'none'}"
        ok = ok and sc > sg and not slower
    return _verdict(ok, nums)


# Section 5.2


def _best_of_table3(v: View, env: str, agent: str, run: float | None) -> Verdict:
    mine = v.first(env, agent)
    m, who = _best(v, env, TABLE3_AGENTS)
    nums = {
        f"{LABEL[agent]} first solve": _fs(mine),
        "best of Table 3": f"{_fmt(m)} ({', '.join(LABEL[a] for a in who)})",
    }
    ok = mine <= m and (run is None or mine == run)
    return _verdict(ok, nums)


@claim(
    compare=lambda: [
        Comparison(
            f"Go-Explore-Count GDIR vs {LABEL[p]}, Cart Pole 50",
            ((("cartpole-50", GECG, True), ("cartpole-50", p, False)),),
        )
        for p in PPO
    ]
)
def cp50_gec_gdir_best(v: View) -> Verdict:
    """Overall, Go-Explore-Count GDIR performs the best for Cart Pole 50 with a first solve run
    of 3,

    Where: Section 5.2, First Solve Run (Table 3).
    Strict reading: Go-Explore-Count GDIR first solves Cart Pole 50 in run 3, and no agent of
    Table 3 (PPO: its 10-set average) is lower.
    Ambiguity: Go-Explore-Count and Explore-Count also print 3 (a tie counts as best).
    """
    return _best_of_table3(v, "cartpole-50", GECG, 3)


@claim(
    compare=lambda: [
        Comparison(
            f"Go-Explore GDIR vs {LABEL[p]}, Cart Pole 175",
            ((("cartpole-175", GEG, True), ("cartpole-175", p, False)),),
        )
        for p in PPO
    ]
)
def cp175_ge_gdir_best(v: View) -> Verdict:
    """while Go-Explore GDIR performs the best for Cart Pole 175 with a first solve run of 20.

    Where: Section 5.2, First Solve Run (Table 3).
    Strict reading: Go-Explore GDIR first solves Cart Pole 175 in run 20, and no agent of Table 3
    is lower.
    Ambiguity: none.
    """
    return _best_of_table3(v, "cartpole-175", GEG, 20)


@claim()
def cp100_both_6(v: View) -> Verdict:
    """They both perform equally well for Cart Pole 100 with a first solve run of 6.

    Where: Section 5.2, First Solve Run (Table 3).
    Strict reading: Go-Explore GDIR and Go-Explore-Count GDIR both first solve Cart Pole 100 in
    run 6, and no agent of Table 3 is lower.
    Ambiguity: "perform equally well" is read as "equal first solve run, and the best".
    """
    a, b = v.first("cartpole-100", GEG), v.first("cartpole-100", GECG)
    m, who = _best(v, "cartpole-100", TABLE3_AGENTS)
    nums = {
        "Go-Explore GDIR": _fs(a),
        "Go-Explore-Count GDIR": _fs(b),
        "best of Table 3": f"{_fmt(m)} ({', '.join(LABEL[x] for x in who)})",
    }
    return _verdict(a == b == 6 and a <= m, nums)


@claim()
def mc_ec_gdir_best(v: View) -> Verdict:
    """Explore-Count GDIR performs the best for Mountain Car with a first solve run of 7.

    Where: Section 5.2, First Solve Run (Table 3).
    Strict reading: Explore-Count GDIR first solves Mountain Car in run 7, and no agent of
    Table 3 is lower.
    Ambiguity: the paper contradicts itself: Table 3 and this sentence print 7, the full Table 37
    prints first solve run 3 (7 is its solve count, 7/100); the published view uses Table 37.
    """
    return _best_of_table3(v, "mountaincar", ECG, 7)


_LEADERS = (
    ("cartpole-50", GECG),
    ("cartpole-175", GEG),
    ("cartpole-100", GEG),
    ("cartpole-100", GECG),
    ("mountaincar", ECG),
)


@claim(
    compare=lambda: [
        Comparison(f"Section 5.2 leaders vs {LABEL[p]}", tuple(((e, a, True), (e, p, False)) for e, a in _LEADERS))
        for p in PPO
    ]
)
def leaders_faster_than_ppo(v: View) -> Verdict:
    """These all learn faster and are more adaptable than PPO.

    Where: Section 5.2, First Solve Run (Table 3).
    Strict reading: each agent the paragraph names, in its environment (Go-Explore-Count GDIR on
    Cart Pole 50, Go-Explore GDIR on 175, both on 100, Explore-Count GDIR on Mountain Car), has a
    lower first solve run than both PPO agents' 10-set averages there.
    Ambiguity: none.
    """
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


@claim()
def non_gdir_fail_cp175_mc(v: View) -> Verdict:
    """For Cart Pole 175 and Mountain Car, the non-GDIR methods fail to solve it, while PPO still
    manages to,

    Where: Section 5.2, Repeated States/Actions (Table 3).
    Strict reading: Go-Explore, Go-Explore-Count and Explore-Count (without GDIR) leave Cart
    Pole 175 and Mountain Car unsolved, and each PPO agent solves both in at least one set.
    Ambiguity: "the non-GDIR methods" is read as the Go-Explore variants of Table 3 without GDIR.
    """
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
    compare=lambda: [
        Comparison(
            f"Go variants vs {LABEL[p]}, Cart Pole 175R",
            tuple((("cartpole-175r", a, True), ("cartpole-175", p, False)) for a in (GE, GEG, GEC, GECG)),
        )
        for p in PPO
    ]
)
def cp175r_go_beat_ppo(v: View) -> Verdict:
    """That said, for Cart Pole 175R, Go-Explore and Go-Explore-Count and their GDIR variants have
    a lower first solve run than PPO,

    Where: Section 5.2, Repeated States/Actions (Table 3).
    Strict reading: on Cart Pole 175R each of Go-Explore, Go-Explore GDIR, Go-Explore-Count and
    Go-Explore-Count GDIR has a lower first solve run than both PPO averages (PPO has no
    repeated-state variant; its Cart Pole 175 sets stand for 175R, as in Table 3).
    Ambiguity: none.
    """
    ppo = min(v.first("cartpole-175r", p) for p in PPO)
    fs = {LABEL[a]: v.first("cartpole-175r", a) for a in (GE, GEG, GEC, GECG)}
    bad = [a for a, x in fs.items() if not x < ppo]
    return _verdict(
        not bad, {"first solve": _envmap(fs, _fs), "best PPO": _fmt(ppo), "not lower": ", ".join(bad) or "none"}
    )


@claim(
    compare=lambda: [
        Comparison(
            f"Go-Explore GDIR vs {LABEL[p]}, Mountain Car Repeat",
            ((("mountaincar-repeat", GEG, True), ("mountaincar-repeat", p, False)),),
        )
        for p in PPO
    ]
)
def mcr_ge_gdir_beats_ppo(v: View) -> Verdict:
    """For Mountain Car Repeat, Go-Explore GDIR has a lower first solve run than PPO.

    Where: Section 5.2, Repeated States/Actions (Table 3).
    Strict reading: Go-Explore GDIR's first solve run on Mountain Car Repeat is lower than both
    PPO agents' 10-set averages.
    Ambiguity: none.
    """
    mine = v.first("mountaincar-repeat", GEG)
    ppo = {LABEL[p]: v.first("mountaincar-repeat", p) for p in PPO}
    return _verdict(all(mine < x for x in ppo.values()), {"Go-Explore GDIR": _fs(mine), "PPO averages": _envmap(ppo)})


@claim(
    compare=lambda: [
        Comparison(
            "PPO discretized vs continuous (sets)",
            tuple(((e, "ppo-discrete", False), (e, "ppo-continuous", False)) for e in PPO_ENVS),
        )
    ]
)
def ppo_discretized_better(v: View) -> Verdict:
    """With discretized binning of the continuous states, PPO performs even better, highlighting
    the usefulness of abstracting state space.

    Where: Section 5.2, Improving PPO performance (Tables 3, 36, 39; repeated in Appendices I, J).
    Strict reading: in every PPO environment (Cart Pole 50, 100, 175, Mountain Car, Mountain Car
    Repeat), PPO on the discretized state has a lower 10-set average first solve run than PPO on
    the continuous state.
    Ambiguity: "performs even better" could be on balance; the environments where it is not
    better are listed.
    """
    rows = {e: (v.first(e, "ppo-discrete"), v.first(e, "ppo-continuous")) for e in PPO_ENVS}
    bad = [e for e, (d, c) in rows.items() if not d < c]
    return _verdict(
        not bad,
        {
            "discretized vs continuous": ", ".join(f"{e} {_fmt(d)} vs {_fmt(c)}" for e, (d, c) in rows.items()),
            "not better": ", ".join(bad) or "none",
        },
    )


# Section 5.3


def _random_key(r: int) -> tuple:
    return ("walled-maze-100", f"explore-count-random-{r}", True)


def _adjacent(metric: str, lower: bool):
    return lambda: [
        Comparison(
            f"smaller range vs next larger range ({metric}, 10 trials)",
            tuple((_random_key(a), _random_key(b)) for a, b in zip(RANGES, RANGES[1:])),
            metric=metric,
            lower_is_better=lower,
        )
    ]


def _monotone(vals: dict, direction: int, what: str) -> Verdict:
    seq = list(vals.values())
    steps = [direction * (b - a) for a, b in zip(seq, seq[1:])]
    strict = all(s > 0 for s in steps)
    rho = _spearman(list(vals), seq)
    return _verdict(
        strict,
        {
            f"{what} by range": ", ".join(f"[-{r},0] {_fmt(x)}" for r, x in vals.items()),
            "steps against the claim": ", ".join(
                f"[-{a},0]->[-{b},0]" for (a, b), s in zip(zip(vals, list(vals)[1:]), steps) if s <= 0
            )
            or "none",
            "Spearman rho": f"{rho:.2f}",
        },
    )


def _spearman(x, y) -> float:
    from scipy.stats import spearmanr

    if len(set(y)) < 2:
        return float("nan")
    return float(spearmanr(x, y).statistic)


@claim(compare=_adjacent("solve_count", False))
def random_range_solve_rate(v: View) -> Verdict:
    """it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the
    overall solve rate decreases, first solve run increases, and first solve memory size
    increases, indicating more exploration of the environment.

    Where: Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4; repeated in Appendix F.3).
    Strict reading: the solve rate (10-trial average) strictly decreases at every step of the
    range [-1,0], [-5,0], [-10,0], [-20,0], [-50,0].
    Ambiguity: "as ... increases" may mean an overall trend (Spearman rho < 0) rather than every
    step.
    """
    return _monotone({r: v.solve_count(*_random_key(r)) for r in RANGES}, -1, "solve rate")


@claim(compare=_adjacent("first_solve_run_budget", True))
def random_range_first_solve(v: View) -> Verdict:
    """it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the
    overall solve rate decreases, first solve run increases, and first solve memory size
    increases, indicating more exploration of the environment.

    Where: Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4; repeated in Appendix F.3).
    Strict reading: the first solve run (10-trial average, unsolved = 100) strictly increases at
    every step of the range.
    Ambiguity: as for the solve rate: every step, or a trend.
    """
    return _monotone({r: v.first(*_random_key(r)) for r in RANGES}, 1, "first solve run")


@claim()
def random_range_memory(v: View) -> Verdict:
    """it can be seen that as the magnitude of uninformed (random) intrinsic reward increases, the
    overall solve rate decreases, first solve run increases, and first solve memory size
    increases, indicating more exploration of the environment.

    Where: Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4; repeated in Appendix F.3).
    Strict reading: the first-solve memory size (mean over the solved trials, as Table 4 prints
    it) strictly increases at every step of the range.
    Ambiguity: as for the solve rate: every step, or a trend.
    """
    return _monotone(
        {r: v.stat("walled-maze-100", f"explore-count-random-{r}", "first_solve_memory") for r in RANGES}, 1, "memory"
    )


@claim()
def random_range_lower_min_steps(v: View) -> Verdict:
    """This increased exploration may lead to a lower minimum step, but at the cost of slower
    adaptation or even failing to solve the environment.

    Where: Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4).
    Strict reading: every random range has a lower average minimum steps and a higher average
    first solve run than Explore-Count GDIR with the Manhattan GDIR on Walled Maze 100x100.
    Ambiguity: "may lead" is weak; the strict reading asks it of every range.
    """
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
    compare=lambda: [
        Comparison(
            "Manhattan GDIR vs each random range and no GDIR, Walled Maze 100",
            tuple(
                (("walled-maze-100", ECG, True), k)
                for k in [_random_key(r) for r in RANGES] + [("walled-maze-100", EC, True)]
            ),
        )
    ]
)
def gdir_calibrated_faster(v: View) -> Verdict:
    """Overall, we can see that GDIR can help solve the environment faster if calibrated
    correctly, and is important for fast adaptability to a new environment.

    Where: Section 5.3, What if intrinsic rewards are wrongly calibrated? (Table 4).
    Strict reading: on Walled Maze 100x100, Explore-Count with the Manhattan GDIR has a lower
    first solve run than with every random range, and not a higher one than with no intrinsic
    reward (Table 4's "0" column, i.e. Explore-Count).
    Ambiguity: "faster" than no GDIR would need a strict inequality; Table 4 prints 1 for both.
    """
    man = v.first("walled-maze-100", ECG)
    zero = v.first("walled-maze-100", EC)
    fss = {r: v.first(*_random_key(r)) for r in RANGES}
    ok = all(man < f for f in fss.values()) and man <= zero
    return _verdict(
        ok, {"Manhattan": _fs(man), "0": _fs(zero), "random": ", ".join(f"[-{r},0] {_fmt(x)}" for r, x in fss.items())}
    )


@claim()
def replay_no_effect_first_solve(v: View) -> Verdict:
    """From Table 5, hippocampal replay does not affect first solve run and memory size, since
    hippocampal replay only happens after a successful first solve.

    Where: Section 5.3, What if we remove hippocampal replay? (Table 5; repeated in Appendices E.2, F.2 for all mazes).
    Strict reading: for every Go-Explore variant in every maze (Tables 8-19), the first solve run
    and the first-solve memory size are the same with and without replay.
    Ambiguity: Table 5 shows Walled Maze 100x100 only; the appendix extends it to every maze.
    """
    differ = []
    for e in MAZES:
        for a in GO_EXPLORE_AGENTS:
            x = (v.first(e, a, True), v.stat(e, a, "first_solve_memory", True))
            y = (v.first(e, a, False), v.stat(e, a, "first_solve_memory", False))
            if not all(p == q or (math.isnan(p) and math.isnan(q)) for p, q in zip(x, y)):
                differ.append(f"{e} {LABEL[a]} {_fs(x[0])}/{_fmt(x[1])} vs {_fs(y[0])}/{_fmt(y[1])}")
    return _verdict(not differ, {"pairs": 36, "differ (replay vs none: run/memory)": "; ".join(differ) or "none"})


_TABLE5 = (GEC, GECG, EC, ECG)


@claim(
    compare=lambda: [
        Comparison(
            "replay vs no replay (solve count), Walled Maze 100",
            tuple((("walled-maze-100", a, True), ("walled-maze-100", a, False)) for a in _TABLE5),
            "solve_count",
            False,
        )
    ]
)
def no_replay_lower_rate_higher_max(v: View) -> Verdict:
    """After the first solve, having no hippocampal replay causes the agent to explore, which
    leads to lower solve rate and higher maximum step.

    Where: Section 5.3, What if we remove hippocampal replay? (Table 5).
    Strict reading: for each of the four agents of Table 5 on Walled Maze 100x100, the run without
    replay has a strictly lower solve rate and a strictly higher maximum steps.
    Ambiguity: "lower" could tolerate equal solve rates (Go-Explore-Count prints 100/100 both
    ways); the equal pairs are listed.
    """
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


@claim(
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
    ]
)
def no_replay_shorter_solution(v: View) -> Verdict:
    """After the first solve, having no hippocampal replay causes the agent to explore instead of
    consolidating good experiences, which generally leads to lower solve rate and higher maximum
    solve time step. Increased exploration may be a good thing in the long run, as the agent
    generally finds a shorter solution than the corresponding agents with hippocampal replay.

    Where: Appendix E.2 (and F.2), Tables 8-19.
    Strict reading: over the Go-Explore variants of the six mazes, among the pairs where both
    settings solve, the run without replay has a lower solve rate, a higher maximum steps and a
    lower minimum steps in the majority of pairs (each counted separately).
    Ambiguity: "generally" = in the majority of pairs.
    """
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


@claim()
def no_replay_shortest_path(v: View) -> Verdict:
    """Here, some of the agents without hippocampal replay even manage to find the shortest path
    (18, 38, 198 for 10x10, 20x20 and 100x100 maze sizes respectively).

    Where: Appendix E.2 (Tables 11-13).
    Strict reading: in each unwalled maze, the lowest minimum steps among the Go-Explore variants
    without replay is 2(N-1) (18, 38, 198), the Manhattan distance from start to door, so it is
    a shortest path.
    Ambiguity: none.
    """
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


# Section 6


def _sign_test(wins: int, losses: int) -> float:
    from scipy.stats import binomtest

    if wins + losses == 0:
        return 1.0
    return float(binomtest(wins, wins + losses, 0.5).pvalue)


@claim(compare=lambda: [Comparison("GDIR vs no GDIR, every variant and environment", _pairs(DISCRETE + CONTINUOUS))])
def gdir_significantly_faster(v: View) -> Verdict:
    """Overall, we can see that GDIR enables the Go-Explore variants to learn signficantly faster.

    Where: Section 6, Advantage of GDIR.
    Strict reading: over the Go-Explore variants and the environments of Tables 1 and 3, the GDIR
    twin has the lower first solve run in more pairs than the variant without GDIR, and a
    two-sided sign test over the pairs that differ gives p < 0.05.
    Ambiguity: "significantly" has no test in the paper; the sign test is our reading for one
    seed, the probability of improvement across seeds another.
    """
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
    compare=lambda: [
        Comparison(f"{LABEL[a]} vs {LABEL[t]}, discrete", tuple(((e, a, True), (e, t, False)) for e in DISCRETE))
        for a in (GEC, EC)
        for t in ("td-train", "q-train")
    ]
)
def count_faster_than_td_q(v: View) -> Verdict:
    """For most of the environments, Go-Explore-Count and Explore-Count learns significantly
    faster than traditional RL algorithms such as TD-Learning and Q-Learning, even without GDIR.

    Where: Section 6, Advantage of Count-based Go-Explore and Hippocampal Replay (also the TD/Q part of the Abstract's benchmark sentence).
    Strict reading: each of Go-Explore-Count and Explore-Count (without GDIR) has a lower first
    solve run than every TD-Learning and Q-Learning row (Train and Test) in the majority of the
    11 discrete environments.
    Ambiguity: the Test rows are greedy runs after a 100-run training phase; against the Train
    rows only (the learning runs) the counts are given too. "most" = majority.
    """
    nums, ok = {}, True
    for a in (GEC, EC):
        faster = sum(v.first(e, a) < min(v.first(e, t) for t in TD_Q) for e in DISCRETE)
        faster_train = sum(v.first(e, a) < min(v.first(e, t) for t in ("td-train", "q-train")) for e in DISCRETE)
        nums[LABEL[a]] = f"faster than every TD/Q row in {faster} of 11 (than the Train rows: {faster_train})"
        ok = ok and faster > len(DISCRETE) / 2
    return _verdict(ok, nums)


@claim(
    compare=lambda: [
        Comparison(f"{LABEL[g]} vs {LABEL[p]}, continuous", tuple(((e, g, True), (e, p, False)) for e in CONTINUOUS))
        for g in (GECG, ECG)
        for p in PPO
    ]
)
def count_gdir_faster_than_ppo_everywhere(v: View) -> Verdict:
    """With GDIR, it learns significantly faster than PPO in all continuous environments
    considered.

    Where: Section 6, Advantage of Count-based Go-Explore and Hippocampal Replay.
    Strict reading: in each of the 8 continuous environments of Table 3, the better of
    Go-Explore-Count GDIR and Explore-Count GDIR ("it": the count-based variants) has a lower
    first solve run than both PPO agents' averages.
    Ambiguity: reading "it" as each count variant separately fails wherever one is unsolved;
    the better of the two is the lenient reading used here.
    """
    rows, bad = {}, []
    for e in CONTINUOUS:
        best = min(v.first(e, a) for a in (GECG, ECG))
        ppo = min(v.first(e, p) for p in PPO)
        rows[e] = f"{_fs(best)} vs {_fmt(ppo)}"
        if not best < ppo:
            bad.append(e)
    return _verdict(not bad, {"count GDIR vs best PPO": _envmap(rows, str), "not faster": ", ".join(bad) or "none"})


# Appendices


@claim()
def unwalled_best_agents(v: View) -> Verdict:
    """TD-Learning, Go-Explore-Count and Explore-Count and their GDIR variants perform the best.

    Where: Appendix E.1 (Tables 8-10).
    Strict reading: in each unwalled maze with replay, TD-Learning (its better row),
    Go-Explore-Count, Go-Explore-Count GDIR, Explore-Count and Explore-Count GDIR each attain
    the lowest first solve run of the table.
    Ambiguity: the paper marks "best" by bold type, lost in the text; "perform the best" could
    also mean "are among the best few".
    """
    bad = []
    for e in UNWALLED:
        m, _ = _best(v, e, TABLE1_AGENTS)
        td = min(v.first(e, "td-train"), v.first(e, "td-test"))
        mine = {"TD-Learning": td} | {LABEL[a]: v.first(e, a) for a in (GEC, GECG, EC, ECG)}
        bad += [f"{e} {a} {_fs(x)} (best {_fmt(m)})" for a, x in mine.items() if x > m]
    return _verdict(not bad, {"not the lowest first solve run": "; ".join(bad) or "none"})


@claim()
def walled_best_agents(v: View) -> Verdict:
    """Go-Explore-Count and Explore-Count and their GDIR variants perform the best.

    Where: Appendix F.1 (Tables 14-16).
    Strict reading: in each walled maze with replay, each of Go-Explore-Count, Go-Explore-Count
    GDIR, Explore-Count and Explore-Count GDIR attains the lowest first solve run of the table.
    Ambiguity: as in Appendix E.1 (bold type lost).
    """
    bad = []
    for e in WALLED:
        m, _ = _best(v, e, TABLE1_AGENTS)
        bad += [
            f"{e} {LABEL[a]} {_fs(v.first(e, a))} (best {_fmt(m)})" for a in (GEC, GECG, EC, ECG) if v.first(e, a) > m
        ]
    return _verdict(not bad, {"not the lowest first solve run": "; ".join(bad) or "none"})


def _only_solvers(v: View, env: str, agents, expected) -> Verdict:
    solvers = sorted((a for a in agents if v.solved(env, a)), key=list(agents).index)
    return _verdict(
        set(solvers) == set(expected), {f"agents that solve {env}": ", ".join(LABEL[a] for a in solvers) or "none"}
    )


@claim()
def hanoi7_only_ec(v: View) -> Verdict:
    """From the results, we can see that Explore-Count and Explore-Count GDIR perform the best and
    are the only agents which can solve the task with 7 disks.

    Where: Appendix G (Table 26).
    Strict reading: of the 11 agents of Table 26, exactly Explore-Count and Explore-Count GDIR
    solve Hanoi 7.
    Ambiguity: none.
    """
    return _only_solvers(v, "hanoi-7", TABLE1_AGENTS, (EC, ECG))


@claim()
def nim1001_count_variants(v: View) -> Verdict:
    """From the results, we see that Go-Explore-Count and Explore-Count, as well as their GDIR
    variants perform the best and are able to solve the complex Nim environment with 1001
    matchsticks.

    Where: Appendix H (Table 29).
    Strict reading: Go-Explore-Count, Explore-Count and their GDIR twins all solve Nim 1001, and
    no other agent of Table 29 has a lower first solve run than the best of them.
    Ambiguity: it does not say "only"; another solver that is not faster is allowed.
    """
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


@claim()
def cartpole_fewer_solvers(v: View) -> Verdict:
    """From the results, we can see that as the Cart Pole goal timesteps to balance increases,
    the number of algorithms which can solve it decreases.

    Where: Appendix I, Overall (Tables 30-35).
    Strict reading: the number of the 11 agents of Tables 30-35 that solve Cart Pole G strictly
    decreases from G = 50 to 100 to 175, with and without repeated states.
    Ambiguity: "decreases" could allow a plateau (non-increasing); the counts are given.
    """
    counts = {e: sum(v.solved(e, a) for a in TABLE1_AGENTS) for e in CARTPOLE}
    plain = [counts[e] for e in ("cartpole-50", "cartpole-100", "cartpole-175")]
    rep = [counts[e] for e in ("cartpole-50r", "cartpole-100r", "cartpole-175r")]
    ok = all(a > b for s in (plain, rep) for a, b in zip(s, s[1:]))
    return _verdict(ok, {"solvers of 11": _envmap(counts)})


@claim()
def cartpole_gdir_except_ec(v: View) -> Verdict:
    """GDIR variants tend to solve the environment faster in general, except for Explore-Count
    which tends to make it worse,

    Where: Appendix I, Overall (Tables 30-35).
    Strict reading: over the six Cart Pole tables, GDIR lowers the first solve run in more
    environments than it raises it for Go-Explore and for Go-Explore-Count, and raises it in more
    than it lowers it for Explore-Count.
    Ambiguity: "tend to" = more often than not (ties are neither).
    """
    nums, ok = {}, True
    for g, n in TWINS:
        better = sum(v.first(e, g) < v.first(e, n) for e in CARTPOLE)
        worse = sum(v.first(e, g) > v.first(e, n) for e in CARTPOLE)
        nums[LABEL[n]] = f"GDIR faster in {better}, slower in {worse} of 6"
        ok = ok and ((worse > better) if n == EC else (better > worse))
    return _verdict(ok, nums)


@claim(
    compare=lambda: [
        Comparison(
            "repeated states vs plain, Go-Explore variants",
            tuple(((e + "r", a, True), (e, a, True)) for e in CARTPOLE[::2] for a in GO_EXPLORE_AGENTS),
        )
    ]
)
def cartpole_repeated_states_help(v: View) -> Verdict:
    """From the results, we can see that having repeated states lead to generally increased
    solve rate for the Go-Explore variants, and lower first solve run.

    Where: Appendix I, Repeated States (Tables 30-35).
    Strict reading: over the 6 Go-Explore variants and G = 50, 100, 175, Cart Pole Gr has a higher
    solve rate than Cart Pole G in more pairs than a lower one, and a lower first solve run in
    more pairs than a higher one.
    Ambiguity: "generally" = more often than not.
    """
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


@claim()
def ppo_cartpole_harder(v: View) -> Verdict:
    """Similar to the other algorithms, PPO also has a higher first solve run the higher the goal
    timesteps to balance for Cart Pole.

    Where: Appendix I, PPO (Table 36).
    Strict reading: for each PPO agent, the 10-set average first solve run strictly increases from
    Cart Pole 50 to 100 to 175.
    Ambiguity: none.
    """
    rows, ok = {}, True
    for p in PPO:
        seq = [v.first(e, p) for e in ("cartpole-50", "cartpole-100", "cartpole-175")]
        rows[LABEL[p]] = " < ".join(_fmt(x) for x in seq)
        ok = ok and all(a < b for a, b in zip(seq, seq[1:]))
    return _verdict(ok, {"50 / 100 / 175": "; ".join(f"{k}: {t}" for k, t in rows.items())})


@claim()
def mc_only_ec_gdir(v: View) -> Verdict:
    """From the results, we can see that Explore-Count GDIR is the only algorithm which solves
    Mountain Car, indicating that it is indeed a difficult problem.

    Where: Appendix J, Overall (Table 37).
    Strict reading: of the 11 agents of Table 37, only Explore-Count GDIR solves Mountain Car.
    Ambiguity: PPO (Table 39) solves it too; "algorithm" is read as the agents of Table 37.
    """
    return _only_solvers(v, "mountaincar", TABLE1_AGENTS, (ECG,))


@claim()
def mcr_all_gdir_solve(v: View) -> Verdict:
    """If we were to relax the constraints and allow for 10 repeated actions (to reduce the search
    space), we can see that all Go-Explore variants with GDIR can solve the environment, with
    Go-Explore GDIR performing the best.

    Where: Appendix J, Overall (Table 38).
    Strict reading: Go-Explore GDIR, Go-Explore-Count GDIR and Explore-Count GDIR all solve Mountain
    Car Repeat, and no agent of Table 38 has a lower first solve run than Go-Explore GDIR.
    Ambiguity: "performing the best" among Table 38's agents (PPO, in Table 39, is not compared).
    """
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


@claim()
def count_most_effective_discrete(v: View) -> Verdict:
    """The proposed count-based approach is most effective for discrete state and action spaces.

    Where: Section 7, Incorporating Neural Networks for Generalization.
    Strict reading: the count-based variants (Go-Explore-Count, Explore-Count, with and without
    GDIR) solve a larger fraction of the discrete environments (Table 1) than of the continuous
    ones (Table 3).
    Ambiguity: "most effective" has no metric; the solved fraction is our reading.
    """
    four = (GEC, GECG, EC, ECG)
    d = sum(v.solved(e, a) for e in DISCRETE for a in four) / (len(DISCRETE) * 4)
    c = sum(v.solved(e, a) for e in CONTINUOUS for a in four) / (len(CONTINUOUS) * 4)
    return _verdict(d > c, {"solved fraction discrete / continuous": f"{d:.2f} / {c:.2f}"})


# --- frames: published, paper, clean, seeds, instances -----------------------------------------

FRAME_COLUMNS = (
    "cell_id",
    "root",
    "fidelity",
    "env",
    "env_base",
    "env_family",
    "instance",
    "agent",
    "replay",
    "trial",
    "runs",
    "solve_count",
    "solve_rate",
    "first_solve_run",
    "first_solve_run_budget",
    "first_solve_memory",
    "steps_avg",
    "steps_min",
    "steps_max",
    "seed_invariant",
)


def make_row(
    env,
    agent,
    replay=None,
    trial=0,
    instance=1,
    solve_count=None,
    first_solve_run=None,
    memory=None,
    steps_avg=None,
    steps_min=None,
    steps_max=None,
    runs=BUDGET,
    root="synthetic",
    fidelity="paper",
    seed_invariant=None,
) -> dict:
    """One frame row (FRAME.md columns the audit reads); unsolved = ``first_solve_run`` None."""
    replay = default_replay(agent) if replay is None else replay
    if solve_count is None:
        solve_count = 0 if first_solve_run is None else 1
    env_full = env if instance == 1 else f"{env}-{'l' if env.startswith('unwalled') else 's'}{instance}"
    return {
        "cell_id": f"{env_full}/{agent}/{'replay' if replay else 'no-replay'}/trial-{trial}",
        "root": root,
        "fidelity": fidelity,
        "env": env_full,
        "env_base": env,
        "env_family": env_family(env),
        "instance": instance,
        "agent": agent,
        "replay": replay,
        "trial": trial,
        "runs": runs,
        "solve_count": solve_count,
        "solve_rate": solve_count / runs,
        "first_solve_run": first_solve_run,
        "first_solve_run_budget": runs if first_solve_run is None else first_solve_run,
        "first_solve_memory": memory,
        "steps_avg": steps_avg,
        "steps_min": steps_min,
        "steps_max": steps_max,
        "seed_invariant": seed_invariant,
    }


def to_frame(rows):
    import pandas as pd

    f = pd.DataFrame(list(rows), columns=list(FRAME_COLUMNS))
    for c in ("first_solve_run", "first_solve_memory", "instance"):
        f[c] = f[c].astype("Int64")
    for c in ("steps_avg", "steps_min", "steps_max"):
        f[c] = f[c].astype(float)
    return f


def _num(text: str):
    return None if text.strip() == "-" else float(text)


def published_frame(root: Path = PUBLISHED):
    """The paper's printed numbers as frame rows (fidelity ``published``)."""
    cells: dict[tuple, dict] = {}

    def read(n):
        with open(root / f"table_{n:02d}.csv", newline="") as fh:
            return list(csv.DictReader(fh))

    label_agent = dict(AGENT_ROWS)
    for n, (env, replay) in sorted(AGENT_TABLES.items()):
        for r in read(n):
            agent = label_agent[r["row"]]
            rp = replay if agent in GO_EXPLORE_AGENTS else False
            cells.setdefault((env, agent, rp, 0), {})[r["column"]] = r["value"]
    for n, rr in sorted(RANDOM_TABLES.items()):
        for r in read(n):
            if r["row"].isdigit():
                cells.setdefault(("walled-maze-100", f"explore-count-random-{rr}", True, int(r["row"]) - 1), {})[
                    r["column"]
                ] = r["value"]
    rows = []
    for (env, agent, replay, trial), c in sorted(cells.items()):
        fs = _num(c["First Solve Run"])
        rows.append(
            make_row(
                env,
                agent,
                replay,
                trial,
                solve_count=int(c["Solve Rate"].split("/")[0]),
                first_solve_run=None if fs is None else int(fs),
                memory=None if _num(c["Memory Size"]) is None else int(_num(c["Memory Size"])),
                steps_avg=_num(c["Avg"]),
                steps_min=_num(c["Min"]),
                steps_max=_num(c["Max"]),
                root=str(root),
                fidelity="published",
            )
        )
    for n, spec in sorted(PPO_TABLES.items()):
        by_label = {label: (env, agent) for label, env, agent in spec}
        for r in read(n):
            if r["column"].isdigit():
                env, agent = by_label[r["row"]]
                fs = _num(r["value"])
                rows.append(
                    make_row(
                        env,
                        agent,
                        False,
                        int(r["column"]) - 1,
                        first_solve_run=None if fs is None else int(fs),
                        root=str(root),
                        fidelity="published",
                    )
                )
    return to_frame(rows)


def load(root: str):
    """``gdir.frame.load_frame(root)`` (an empty frame if the folder does not exist)."""
    if not (ROOT / root).exists() and not Path(root).exists():
        return to_frame([])
    from gdir.frame import load_frame

    return load_frame(root)


def _str_cols(f):
    f = f.copy()
    for c in ("agent", "env_base", "env_family", "fidelity"):
        if c in f:
            f[c] = f[c].astype(str)
    return f


def _own_repetitions(agent: str) -> bool:
    """PPO sets and random-range trials are the paper's own repetitions of one cell."""
    return is_ppo(agent) or is_random_range(agent)


def paper_view(frame):
    """Trial 0 of instance 1 (all PPO sets and random-range trials)."""
    f = _str_cols(frame)
    keep = (f["instance"] == 1) & ((f["trial"] == 0) | f["agent"].map(_own_repetitions))
    return f[keep]


def clean_view(clean_frame, paper_frame):
    """Clean Go-Explore-variant cells; tabular and PPO cells (no quirk applies) from paper."""
    c = paper_view(clean_frame)
    p = paper_view(paper_frame)
    p = p[p["agent"].isin(TABULAR_AGENTS + PPO_AGENTS)]
    import pandas as pd

    return pd.concat([c[~c["agent"].isin(TABULAR_AGENTS + PPO_AGENTS)], p], ignore_index=True)


def seed_trials(frame) -> list[int]:
    f = _str_cols(frame)
    f = f[(f["instance"] == 1) & (f["trial"] >= 1) & ~f["agent"].map(_own_repetitions)]
    return sorted(int(k) for k in set(f["trial"]))


def instances(frame) -> list[int]:
    f = _str_cols(frame)
    return sorted(int(s) for s in set(f["instance"].dropna()) if s >= 2)


def seed_view(frame, k: int):
    """Trial k for every cell that has it; seed-invariant cells stand for themselves.

    Returns ``(view_frame, varied)``: ``varied`` the keys whose row is a trial-k row.
    """
    f = _str_cols(frame)
    base = paper_view(f)
    tk = f[(f["instance"] == 1) & (f["trial"] == k) & ~f["agent"].map(_own_repetitions)]
    tk_keys = {(e, a, bool(r)) for e, a, r in zip(tk["env_base"], tk["agent"], tk["replay"])}
    rows, varied = [tk], set(tk_keys)
    for rec in base.to_dict("records"):
        key = (rec["env_base"], rec["agent"], bool(rec["replay"]))
        if key in tk_keys:
            continue
        if _own_repetitions(rec["agent"]) or _true(rec.get("seed_invariant")):
            rows.append(base[base["cell_id"] == rec["cell_id"]])
    import pandas as pd

    return pd.concat(rows, ignore_index=True), varied


def instance_view(frame, s: int):
    """Instance s (trial 0) in the instanced environments; the others keep their one instance."""
    f = _str_cols(frame)
    base = paper_view(f)
    inst = f[(f["instance"] == s) & (f["trial"] == 0)]
    inst_keys = {(e, a, bool(r)) for e, a, r in zip(inst["env_base"], inst["agent"], inst["replay"])}
    keep_base = ~base["env_family"].isin(INSTANCED_FAMILIES)
    import pandas as pd

    return pd.concat([inst, base[keep_base]], ignore_index=True), inst_keys


# --- statistics (rliable) ----------------------------------------------------------------------


def poi(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) + P(X = Y)/2 per task, averaged over tasks (= rliable's
    ``metrics.probability_of_improvement``, vectorised); x, y are (runs x tasks)."""
    gt = (x[:, None, :] > y[None, :, :]).mean(axis=(0, 1))
    eq = (x[:, None, :] == y[None, :, :]).mean(axis=(0, 1))
    return float(np.mean(gt + 0.5 * eq))


def probability_of_improvement_ci(x: np.ndarray, y: np.ndarray, reps: int = REPS, seed: int = SEED):
    """Point estimate and stratified-bootstrap 95 % interval (percentile) of the probability that
    X improves on Y; higher scores are better.

    X and Y are resampled independently within each task, as rliable's
    ``StratifiedIndependentBootstrap`` does (from numpy's global generator, which rliable seeds
    nowhere: here it is seeded with ``seed``), so they may have different numbers of runs.  The
    computation is :func:`gdir.robustness.probability_of_improvement`, which equals rliable's
    ``get_interval_estimates`` resample for resample, vectorised.
    """
    from gdir.robustness import probability_of_improvement

    e = probability_of_improvement(x, y, name="claims", reps=reps, seed=seed)
    return e.value, e.lo, e.hi


def _scores(frame, comp: Comparison, axis: str):
    """Score matrices (runs x tasks) of X and Y over seeds (run k = trial k, PPO set k; a
    seed-invariant cell has the same value in every run) or instances (run s = instance s of
    the unwalled mazes and classic control).  Each side keeps the runs in which all its task
    cells exist.  Returns (x, y, (runs of x, runs of y), tasks) or None."""
    f = _str_cols(frame)
    sign = -1.0 if comp.lower_is_better else 1.0
    table: dict[tuple, dict[int, float]] = {}
    invariant: dict[tuple, float] = {}
    for rec in f.to_dict("records"):
        key = (rec["env_base"], rec["agent"], bool(rec["replay"]))
        val = _metric(rec, comp.metric)
        if axis == "seeds":
            if rec["instance"] != 1:
                continue
            table.setdefault(key, {})[int(rec["trial"])] = val
            if rec["trial"] == 0 and _true(rec.get("seed_invariant")) and not _own_repetitions(rec["agent"]):
                invariant[key] = val
        else:
            if rec["trial"] != 0 or _own_repetitions(rec["agent"]) or rec["env_family"] not in INSTANCED_FAMILIES:
                continue
            table.setdefault(key, {})[int(rec["instance"])] = val
    tasks = [t for t in comp.tasks if all(k in table for k in t)]
    if not tasks:
        return None
    every = sorted(set().union(*(table[k].keys() for t in tasks for k in t)))

    def side(i):
        keys = [t[i] for t in tasks]

        def value(k, r):
            return table[k].get(r, invariant.get(k))

        runs = [r for r in every if all(value(k, r) is not None for k in keys)]
        return np.array([[sign * value(k, r) for k in keys] for r in runs]).reshape(len(runs), len(keys)), runs

    (x, rx), (y, ry) = side(0), side(1)
    if len(rx) == 0 or len(ry) == 0 or (len(rx) < 2 and len(ry) < 2):
        return None
    return x, y, (len(rx), len(ry)), len(tasks)


def _metric(rec, metric: str) -> float:
    x = rec.get(metric)
    if _na(x):
        if metric == "first_solve_run_budget":
            return float(rec.get("runs") or BUDGET)
        return math.inf if metric.startswith("steps") else 0.0
    return float(x)


# --- the audit ----------------------------------------------------------------------------------


@dataclass
class Audit:
    claim: Claim
    published: Verdict
    paper: Verdict
    clean: Verdict
    seeds: dict
    instances: dict
    rliable: list


def _across(claim_: Claim, views) -> dict:
    counts = {HOLDS: 0, FAILS: 0, NA: 0}
    failing = []
    for label, (frame, varied) in views:
        v = View(frame)
        verdict = claim_(v)
        if verdict.status != NA and not (v.accessed & varied):
            continue  # nothing the claim reads differs from the paper view
        counts[verdict.status] += 1
        if verdict.status == FAILS:
            failing.append(label)
    return {"counts": counts, "failing": failing}


def audit(paper_frame=None, clean_frame=None, pub=None, reps: int = REPS, claims=None) -> list[Audit]:
    paper_frame = load("results") if paper_frame is None else paper_frame
    clean_frame = load(CLEAN_ROOT) if clean_frame is None else clean_frame
    pub = published_frame() if pub is None else pub
    pv, cv = paper_view(paper_frame), clean_view(clean_frame, paper_frame)
    seed_views = [(f"trial {k}", seed_view(paper_frame, k)) for k in seed_trials(paper_frame)]
    inst_views = [(f"instance {s}", instance_view(paper_frame, s)) for s in instances(paper_frame)]
    out = []
    for c in CLAIMS if claims is None else claims:
        stats = []
        for comp in c.compare() if c.compare else []:
            for axis in ("seeds", "instances"):
                sc = _scores(paper_frame, comp, axis)
                if sc is None:
                    stats.append((comp.label, axis, None))
                    continue
                x, y, runs, ntasks = sc
                p, lo, hi = probability_of_improvement_ci(x, y, reps=reps)
                stats.append((comp.label, axis, (p, lo, hi, runs, ntasks)))
        out.append(Audit(c, c(pub), c(pv), c(cv), _across(c, seed_views), _across(c, inst_views), stats))
    return out


def claim_cells(c: Claim, pub=None) -> set[tuple]:
    """The (env, agent, replay) keys a claim reads (on the published view, where all exist),
    and those of its comparisons."""
    v = View(published_frame() if pub is None else pub)
    c(v)
    keys = set(v.accessed)
    for comp in c.compare() if c.compare else []:
        keys |= {k for t in comp.tasks for k in t}
    return keys


def needed_cells() -> list[tuple]:
    """Every (env, agent, replay) some claim reads."""
    pub = published_frame()
    return sorted(set().union(*(claim_cells(c, pub) for c in CLAIMS)))


def clean_cell_ids() -> list[str]:
    """The ``results-clean-r100/`` cells the claims need: their Go-Explore-variant cells
    (tabular agents and PPO have no quirk), random-range trials 0-9."""
    from gdir.cell import RANDOM_TRIALS, Cell

    ids = []
    for env, agent, replay in needed_cells():
        if agent in TABULAR_AGENTS or agent in PPO_AGENTS:
            continue
        trials = range(RANDOM_TRIALS) if is_random_range(agent) else (0,)
        ids += [Cell(env, agent, replay, k).id for k in trials]
    return sorted(ids)


# --- rendering ---------------------------------------------------------------------------------


def _poi_text(label, axis, st) -> str:
    if st is None:
        return f"{label} ({axis}): n/a (no cell of it varies: fewer than 2 runs)"
    p, lo, hi, (nx, ny), t = st
    word = "X better" if lo > 0.5 else ("Y better" if hi < 0.5 else "no clear difference")
    return f"{label} ({axis}; {nx} vs {ny} runs, {t} tasks): PoI {p:.2f} [{lo:.2f}, {hi:.2f}], {word}"


def _across_text(a: dict, what: str) -> str:
    c = a["counts"]
    n = c[HOLDS] + c[FAILS]
    if n == 0 and c[NA] == 0:
        return f"n/a (no {what} varies a cell it reads)"
    s = f"holds in {c[HOLDS]}/{n} {what}s"
    if c[NA]:
        s += f" ({c[NA]} n/a: a cell missing)"
    if a["failing"]:
        s += "; fails in " + ", ".join(a["failing"])
    return s


def _esc(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def render(audits: list[Audit], paper_frame=None) -> str:
    lines = [
        "# Claims audit: does the paper hold?",
        "",
        "Generated by `snakemake claims` (`gdir/claims.py`); do not edit. One claim per sentence of the",
        "paper (abstract, Sections 5-7, appendix discussions), each a predicate over the results frame,",
        "evaluated four ways: on the **published** numbers (the appendix tables, `paper_tables/published/`),",
        "on our **paper**-fidelity results (trial 0, instance 1), under **clean** fidelity",
        "(`results-clean-r100/`: the Go-Explore variants with every quirk of `gdir/fidelity.py` off;",
        "tabular agents and PPO have no quirk and keep their paper cells), and **across seeds and",
        "instances** (the fraction of extra trials k / environment instances S in which the claim holds,",
        "counting the views in which a cell it reads changes; trial k replaces trial 0, a seed-invariant",
        "cell stands for itself; instances vary the unwalled mazes and classic control, the walled maze,",
        "Hanoi and Nim have one instance). Where a claim compares agents, the probability of improvement",
        f"(PoI) of X over Y with a stratified-bootstrap 95 % interval (rliable, {REPS} resamples, seed {SEED});",
        "run k of a cell is trial k (PPO: set k; random range: its paper trial), complete cases only;",
        "unsolved first solve = 100 runs, unsolved min steps = worst.",
        "A claim that fails is a finding about the paper (or about our reading), not a bug.",
        "",
    ]
    summary = {w: {HOLDS: 0, FAILS: 0, NA: 0} for w in ("published", "paper", "clean")}
    for a in audits:
        for w in summary:
            summary[w][getattr(a, w).status] += 1
    lines += ["| evaluation | holds | fails | n/a |", "|---|---:|---:|---:|"]
    lines += [f"| {w} | {s[HOLDS]} | {s[FAILS]} | {s[NA]} |" for w, s in summary.items()]
    lines += [
        "",
        "## Overview",
        "",
        "| id | claim | where | published | paper | clean | seeds | instances |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for a in audits:
        c = a.claim

        def short(d):
            k = d["counts"]
            n = k[HOLDS] + k[FAILS]
            return f"{k[HOLDS]}/{n}" if n else "n/a"

        lines.append(
            f"| [{c.id}](#{c.id.lower()}) | `{c.name}` | {_esc(c.where.split(' (')[0].rstrip('.'))} | {a.published.status} | {a.paper.status} | {a.clean.status} | {short(a.seeds)} | {short(a.instances)} |"
        )
    for a in audits:
        c = a.claim
        lines += [
            "",
            f"## {c.id}",
            "",
            f"`{c.name}`: {c.where}",
            "",
            f"> {c.quote}",
            "",
            f"- **Strict reading**: {c.strict}",
            f"- **Ambiguity**: {c.ambiguity}",
            f"- **Published**: {a.published.status}. {a.published.text()}",
            f"- **Paper fidelity**: {a.paper.status}. {a.paper.text()}",
            f"- **Clean fidelity**: {a.clean.status}. {a.clean.text()}",
            f"- **Across seeds**: {_across_text(a.seeds, 'trial')}",
            f"- **Across instances**: {_across_text(a.instances, 'instance')}",
        ]
        for label, axis, st in a.rliable:
            lines.append(f"- **rliable**: {_poi_text(label, axis, st)}")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    import argparse

    p = argparse.ArgumentParser(description="Render the claims audit (paper_tables/claims.md).")
    p.add_argument("--results", default="results")
    p.add_argument("--clean", default=CLEAN_ROOT)
    p.add_argument("--out", default="paper_tables/claims.md")
    p.add_argument("--list-clean-cells", action="store_true", help="print the clean cells the claims need and exit")
    args = p.parse_args(argv)
    if args.list_clean_cells:
        print("\n".join(clean_cell_ids()))
        return 0
    text = render(audit(load(args.results), load(args.clean)))
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
