"""Experiment cells, their ids, and the paper's grid (which cells feed which table).

A cell id is ``{env}/{agent}/{replay}/trial-{k}``; :func:`cell_id` makes it and
:func:`parse_cell` reads it back (one function each way).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from gdir.envs import EnvIdError, parse_env_id

TABULAR_AGENTS = ("random", "td-train", "td-test", "q-train", "q-test")
GO_EXPLORE_AGENTS = (
    "go-explore",
    "go-explore-gdir",
    "go-explore-count",
    "go-explore-count-gdir",
    "explore-count",
    "explore-count-gdir",
)
PPO_AGENTS = ("ppo-discrete", "ppo-continuous")
AGENT_PATTERNS = TABULAR_AGENTS + GO_EXPLORE_AGENTS + ("explore-count-random-R",) + PPO_AGENTS
REPLAYS = ("replay", "no-replay")
RUNS = 100
RANDOM_RANGES = (1, 5, 10, 20, 50)
RANDOM_TRIALS = 10

_RANDOM = re.compile(r"explore-count-random-(\d+)")
_TRIAL = re.compile(r"trial-(\d+)")


class CellError(ValueError):
    """A malformed cell id or an impossible combination; the message names the part."""


@dataclass(frozen=True)
class Cell:
    """One experiment cell of Algorithm 4: an environment, an agent, replay on/off and a trial."""

    env: str
    """Environment id, e.g. ``walled-maze-100``."""
    agent: str
    """Agent id, e.g. ``explore-count-gdir`` or ``explore-count-random-5``."""
    replay: bool
    """Hippocampal replay on (Go-Explore variants only)."""
    trial: int = 0
    """Trial k: run i is seeded with ``k*100 + i`` (random-R: the coordinate of the draw)."""
    runs: int = RUNS
    """Runs (episodes) per cell."""

    @property
    def id(self) -> str:
        return cell_id(self)

    @property
    def family(self) -> str:
        """``tabular``, ``go-explore`` or ``ppo``."""
        if self.agent in TABULAR_AGENTS:
            return "tabular"
        if self.agent in PPO_AGENTS:
            return "ppo"
        return "go-explore"

    @property
    def random_range(self) -> int | None:
        m = _RANDOM.fullmatch(self.agent)
        return int(m.group(1)) if m else None

    def seed(self, run: int) -> int:
        """The seed of run ``run`` (0-based)."""
        if self.random_range is not None:
            return run
        return self.trial * 100 + run


def cell_id(cell: Cell) -> str:
    return f"{cell.env}/{cell.agent}/{'replay' if cell.replay else 'no-replay'}/trial-{cell.trial}"


def agent_has_replay(agent: str) -> bool:
    return agent in GO_EXPLORE_AGENTS or _RANDOM.fullmatch(agent) is not None


def validate_agent(agent: str) -> None:
    if agent in TABULAR_AGENTS or agent in GO_EXPLORE_AGENTS or agent in PPO_AGENTS:
        return
    m = _RANDOM.fullmatch(agent)
    if m and int(m.group(1)) >= 1 and not m.group(1).startswith("0"):
        return
    raise CellError(f"unknown agent {agent!r}; valid: {', '.join(AGENT_PATTERNS)} (R a positive integer)")


def parse_cell(text: str, runs: int = RUNS) -> Cell:
    """The cell of an id; :class:`CellError` names the offending part and the valid choices."""
    parts = text.strip("/").split("/")
    if len(parts) != 4:
        raise CellError(
            f"malformed cell id {text!r}: expected {{env}}/{{agent}}/{{replay}}/trial-{{k}} (4 parts, got {len(parts)})"
        )
    env, agent, replay, trial = parts
    try:
        family, _ = parse_env_id(env)
    except EnvIdError as exc:
        raise CellError(str(exc)) from None
    validate_agent(agent)
    if replay not in REPLAYS:
        raise CellError(f"unknown replay {replay!r}; valid: {', '.join(REPLAYS)}")
    if replay == "replay" and not agent_has_replay(agent):
        raise CellError(
            f"replay 'replay' is not available for agent {agent!r} (it has no hippocampal replay); valid: no-replay"
        )
    m = _TRIAL.fullmatch(trial)
    if not m or (len(m.group(1)) > 1 and m.group(1).startswith("0")):
        raise CellError(f"malformed trial {trial!r}; valid: trial-K with K a non-negative integer")
    k = int(m.group(1))
    cell = Cell(env, agent, replay == "replay", k, runs)
    if cell.random_range is not None and k >= RANDOM_TRIALS:
        raise CellError(f"trial {trial!r} out of range for {agent!r}: random-range trials are trial-0..trial-9")
    if agent in PPO_AGENTS and family not in ("cartpole", "mountaincar"):
        raise CellError(f"agent {agent!r} runs on cartpole-G[r] and mountaincar[-repeat] only, not {env!r}")
    return cell


# --- the paper's grid -----------------------------------------------------------------------

#: Tables 8-19 and 25-35, 37, 38: (table, env, with replay).  Replay tables list all 11 agents,
#: no-replay tables the 6 Go-Explore variants.
AGENT_TABLES: dict[int, tuple[str, bool]] = {
    8: ("unwalled-maze-10", True),
    9: ("unwalled-maze-20", True),
    10: ("unwalled-maze-100", True),
    11: ("unwalled-maze-10", False),
    12: ("unwalled-maze-20", False),
    13: ("unwalled-maze-100", False),
    14: ("walled-maze-10", True),
    15: ("walled-maze-20", True),
    16: ("walled-maze-100", True),
    17: ("walled-maze-10", False),
    18: ("walled-maze-20", False),
    19: ("walled-maze-100", False),
    25: ("hanoi-3", True),
    26: ("hanoi-7", True),
    27: ("nim-11", True),
    28: ("nim-21", True),
    29: ("nim-1001", True),
    30: ("cartpole-50", True),
    31: ("cartpole-50r", True),
    32: ("cartpole-100", True),
    33: ("cartpole-100r", True),
    34: ("cartpole-175", True),
    35: ("cartpole-175r", True),
    37: ("mountaincar", True),
    38: ("mountaincar-repeat", True),
}

#: Tables 20-24: the random-intrinsic range of each.
RANDOM_TABLES: dict[int, int] = {20: 1, 21: 5, 22: 10, 23: 20, 24: 50}

#: Tables 36 and 39: rows (label, env, agent) of 10 PPO sets each.
PPO_TABLES: dict[int, tuple[tuple[str, str, str], ...]] = {
    36: (
        ("50 (Discrete)", "cartpole-50", "ppo-discrete"),
        ("100 (Discrete)", "cartpole-100", "ppo-discrete"),
        ("175 (Discrete)", "cartpole-175", "ppo-discrete"),
        ("50 (Continuous)", "cartpole-50", "ppo-continuous"),
        ("100 (Continuous)", "cartpole-100", "ppo-continuous"),
        ("175 (Continuous)", "cartpole-175", "ppo-continuous"),
    ),
    39: (
        ("Discrete (Normal)", "mountaincar", "ppo-discrete"),
        ("Continuous (Normal)", "mountaincar", "ppo-continuous"),
        ("Discrete (Repeated)", "mountaincar-repeat", "ppo-discrete"),
        ("Continuous (Repeated)", "mountaincar-repeat", "ppo-continuous"),
    ),
}
PPO_SETS = 10

AGENT_ROWS = (
    ("Random", "random"),
    ("TD-Learning (Train)", "td-train"),
    ("TD-Learning (Test)", "td-test"),
    ("Q-Learning (Train)", "q-train"),
    ("Q-Learning (Test)", "q-test"),
    ("Go-Explore", "go-explore"),
    ("Go-Explore GDIR", "go-explore-gdir"),
    ("Go-Explore-Count", "go-explore-count"),
    ("Go-Explore-Count GDIR", "go-explore-count-gdir"),
    ("Explore-Count", "explore-count"),
    ("Explore-Count GDIR", "explore-count-gdir"),
)


def table_rows(table: int) -> list[tuple[str, Cell]]:
    """``(row label, cell)`` of a per-agent or per-trial table, in the paper's order."""
    if table in AGENT_TABLES:
        env, replay = AGENT_TABLES[table]
        rows = []
        for label, agent in AGENT_ROWS:
            if agent in GO_EXPLORE_AGENTS:
                rows.append((label, Cell(env, agent, replay)))
            elif replay:
                rows.append((label, Cell(env, agent, False)))
        return rows
    if table in RANDOM_TABLES:
        agent = f"explore-count-random-{RANDOM_TABLES[table]}"
        return [(str(k + 1), Cell("walled-maze-100", agent, True, k)) for k in range(RANDOM_TRIALS)]
    if table in PPO_TABLES:
        return [
            (label, Cell(env, agent, False, k))
            for label, env, agent in PPO_TABLES[table]
            for k in range(PPO_SETS)
        ]
    raise KeyError(table)


def discrete_cells() -> list[Cell]:
    """Every cell of Tables 8-29 (the paper's discrete grid), each once."""
    return _unique(c for t in sorted(AGENT_TABLES) if t <= 29 for _, c in table_rows(t)) + _unique(
        c for t in sorted(RANDOM_TABLES) for _, c in table_rows(t)
    )


def continuous_cells() -> list[Cell]:
    """Every non-PPO cell of Tables 30-35, 37 and 38."""
    return _unique(c for t in sorted(AGENT_TABLES) if t >= 30 for _, c in table_rows(t))


def ppo_cells() -> list[Cell]:
    return _unique(c for t in sorted(PPO_TABLES) for _, c in table_rows(t))


def all_cells() -> list[Cell]:
    return _unique(discrete_cells() + continuous_cells() + ppo_cells())


def table_cells(table: int) -> list[Cell]:
    """The cells a rendered table reads (Tables 1-5 derive from appendix tables)."""
    derived = {
        1: [t for t in AGENT_TABLES if t <= 29 and AGENT_TABLES[t][1]],
        2: [t for t in AGENT_TABLES if t <= 29 and AGENT_TABLES[t][1]],
        3: [t for t in AGENT_TABLES if t >= 30] + list(PPO_TABLES),
        4: [16] + list(RANDOM_TABLES),
        5: [16, 19],
    }
    if table in derived:
        return _unique(c for t in derived[table] for _, c in table_rows(t))
    if table in (6, 7):
        return []
    return [c for _, c in table_rows(table)]


def _unique(cells) -> list[Cell]:
    seen = {}
    for c in cells:
        seen.setdefault(c, None)
    return list(seen)
