"""Experiment cells and their ids.

A cell id is ``{env}/{agent}/{replay}/trial-{k}``; :func:`cell_id` makes it and
:func:`parse_cell` reads it back (one function each way).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from gdir.envs import EnvIdError, parse_env_id, split_instance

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


# --- code dependencies of a cell (what invalidates its cached result) ------------------------

_COMMON_MODULES = (
    "gdir/__init__.py",
    "gdir/rng.py",
    "gdir/fidelity.py",
    "gdir/intrinsic.py",
    "gdir/evaluate.py",
    "gdir/summary.py",
    "gdir/cell.py",
    "gdir/envs/__init__.py",
    "gdir/envs/base.py",
)
_ENV_MODULES = {
    "maze": ("gdir/envs/maze.py",),
    "hanoi": ("gdir/envs/hanoi.py",),
    "nim": ("gdir/envs/nim.py",),
    "cartpole": ("gdir/envs/classic.py",),
    "mountaincar": ("gdir/envs/classic.py",),
}
_AGENT_MODULES = {
    "tabular": ("gdir/agents/tabular.py", "gdir/agents/trajectory.py"),
    "go-explore": ("gdir/agents/go_explore.py", "gdir/agents/replay.py", "gdir/agents/trajectory.py"),
    "ppo": ("gdir/agents/ppo.py",),
}
#: PPO cells use only the PPO protocol, the classic-control environment and the summary: hours
#: of CPU are not thrown away for an edit that cannot change them.
_PPO_COMMON = ("gdir/summary.py",)


def cell_modules(cell: Cell) -> tuple[str, ...]:
    """Source files (relative to the repository root) whose content a cell's result depends on."""
    family, _ = parse_env_id(cell.env)
    common = _PPO_COMMON if cell.family == "ppo" else _COMMON_MODULES
    instance = ("gdir/envs/instances.py",) if family != "maze" and split_instance(cell.env)[1] != 1 else ()
    return common + _ENV_MODULES[family] + instance + _AGENT_MODULES[cell.family]


def code_hash(cell: Cell, root=None) -> str:
    """SHA-256 (first 16 hex digits) of the modules a cell depends on."""
    import hashlib
    from pathlib import Path

    base = Path(root) if root is not None else Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for rel in cell_modules(cell):
        h.update(rel.encode())
        h.update(b"\0")
        h.update((base / rel).read_bytes())
    return h.hexdigest()[:16]
