"""What the claims need to know about environments and agents, in one place.

The claims' sentences are paper data and name the paper's environments and agents
(``walled-maze-100``, ``explore-count-gdir``).  Everything else (an environment's family and
kind, an agent's label, its GDIR twin, which agents are tabular, Go-Explore variants or PPO)
comes from the project's records through this module only, so that the claims follow the
registry (:mod:`gdir.registry`) with one edit here.
"""

from __future__ import annotations

from gdir.cell import GO_EXPLORE_AGENTS, PPO_AGENTS, TABULAR_AGENTS, agent_has_replay
from gdir.experiments import AGENT_ROWS, AGENT_TABLES, PPO_TABLES, RANDOM_TABLES, ppo_env

__all__ = [
    "AGENT_ROWS",
    "AGENT_TABLES",
    "GO_EXPLORE_AGENTS",
    "PPO_AGENTS",
    "PPO_TABLES",
    "RANDOM_TABLES",
    "TABULAR_AGENTS",
    "agent_label",
    "default_replay",
    "env_family",
    "env_kind",
    "gdir_twins",
    "is_ppo",
    "is_random_range",
    "ppo_env",
]

#: Environment families in the paper's order, and their kind.
_FAMILIES = (
    ("unwalled-maze", "discrete"),
    ("walled-maze", "discrete"),
    ("hanoi", "discrete"),
    ("nim", "discrete"),
    ("cartpole", "continuous"),
    ("mountaincar", "continuous"),
)

_LABELS = dict((a, lab) for lab, a in AGENT_ROWS) | {
    "ppo-discrete": "PPO (Discretized)",
    "ppo-continuous": "PPO (Continuous)",
}


def env_family(env: str) -> str:
    """The family of a (base) env id: ``walled-maze-100`` -> ``walled-maze``."""
    for fam, _ in _FAMILIES:
        if env == fam or env.startswith(fam + "-"):
            return fam
    raise ValueError(f"no environment family for {env!r}")


def env_kind(env: str) -> str:
    """``discrete`` or ``continuous`` (the paper's two groups of environments)."""
    return dict(_FAMILIES)[env_family(env)]


def agent_label(agent: str) -> str:
    """The agent's label in the paper's words."""
    if is_random_range(agent):
        return f"Explore-Count random [-{agent.rsplit('-', 1)[1]},0]"
    return _LABELS[agent]


def gdir_twins() -> tuple[tuple[str, str], ...]:
    """``(agent with GDIR, the same agent without)`` for the Go-Explore variants."""
    return tuple((a, a.removesuffix("-gdir")) for a in GO_EXPLORE_AGENTS if a.endswith("-gdir"))


def is_ppo(agent: str) -> bool:
    return agent in PPO_AGENTS


def is_random_range(agent: str) -> bool:
    return agent.startswith("explore-count-random-")


def default_replay(agent: str) -> bool:
    """The replay setting of an agent's row in the replay tables (tabular and PPO: none)."""
    return agent_has_replay(agent)
