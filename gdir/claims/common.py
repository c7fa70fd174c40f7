"""Shared vocabulary of the claims: the paper's environment and agent groups, and helpers that
several claims use (best of a table, twin pairs, monotone sequences)."""

from __future__ import annotations

import math

from gdir.claims.engine import Comparison, Verdict, _fmt, _fs, _verdict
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

# --- the paper's environments (paper data: the sentences name them) ----------------------------

UNWALLED = ("unwalled-maze-10", "unwalled-maze-20", "unwalled-maze-100")
WALLED = ("walled-maze-10", "walled-maze-20", "walled-maze-100")
MAZES = UNWALLED + WALLED
HANOI = ("hanoi-3", "hanoi-7")
NIM = ("nim-11", "nim-21", "nim-1001")
CARTPOLE = ("cartpole-50", "cartpole-50r", "cartpole-100", "cartpole-100r", "cartpole-175", "cartpole-175r")
MOUNTAINCAR = ("mountaincar", "mountaincar-repeat")
PAPER_ENVS = MAZES + HANOI + NIM + CARTPOLE + MOUNTAINCAR
#: The paper's two groups (Tables 1-2 and Table 3), by the environments' kind.
DISCRETE = tuple(e for e in PAPER_ENVS if env_kind(e) == "discrete")
CONTINUOUS = tuple(e for e in PAPER_ENVS if env_kind(e) == "continuous")
COMPLEX = WALLED + HANOI + NIM
PPO_ENVS = ("cartpole-50", "cartpole-100", "cartpole-175", "mountaincar", "mountaincar-repeat")

# --- agents ------------------------------------------------------------------------------------

TABLE1_AGENTS = tuple(a for _, a in AGENT_ROWS)
GE = "go-explore"
GEG = "go-explore-gdir"
GEC = "go-explore-count"
GECG = "go-explore-count-gdir"
EC = "explore-count"
ECG = "explore-count-gdir"
TWINS = gdir_twins()  # (with GDIR, without)
TD_Q = ("td-train", "td-test", "q-train", "q-test")
PPO = PPO_AGENTS  # ("ppo-discrete", "ppo-continuous")
TABLE3_AGENTS = GO_EXPLORE_AGENTS + PPO
RANGES = tuple(sorted(RANDOM_TABLES.values()))  # 1, 5, 10, 20, 50


class _Labels(dict):
    def __missing__(self, agent):
        return agent_label(agent)


LABEL = _Labels()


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


def _best_of_table3(v: View, env: str, agent: str, run: float | None) -> Verdict:
    mine = v.first(env, agent)
    m, who = _best(v, env, TABLE3_AGENTS)
    nums = {
        f"{LABEL[agent]} first solve": _fs(mine),
        "best of Table 3": f"{_fmt(m)} ({', '.join(LABEL[a] for a in who)})",
    }
    ok = mine <= m and (run is None or mine == run)
    return _verdict(ok, nums)


_LEADERS = (
    ("cartpole-50", GECG),
    ("cartpole-175", GEG),
    ("cartpole-100", GEG),
    ("cartpole-100", GECG),
    ("mountaincar", ECG),
)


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


_TABLE5 = (GEC, GECG, EC, ECG)


def _sign_test(wins: int, losses: int) -> float:
    from scipy.stats import binomtest

    if wins + losses == 0:
        return 1.0
    return float(binomtest(wins, wins + losses, 0.5).pvalue)


def _only_solvers(v: View, env: str, agents, expected) -> Verdict:
    solvers = sorted((a for a in agents if v.solved(env, a)), key=list(agents).index)
    return _verdict(
        set(solvers) == set(expected), {f"agents that solve {env}": ", ".join(LABEL[a] for a in solvers) or "none"}
    )
