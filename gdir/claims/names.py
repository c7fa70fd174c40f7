"""What the claims need to know about environments and agents, read from the registry.

The claims' sentences are paper data and name the paper's environments and agents
(``walled-maze-100``, ``explore-count-gdir``); everything else (an environment's family and
kind, an agent's label and family, its GDIR twin, whether hippocampal replay applies) comes
from :mod:`gdir.registry` through this module only.  The paper's grid (which cells feed which
table) is paper data in :mod:`gdir.experiments`.
"""

from __future__ import annotations

from gdir import registry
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

TABULAR_AGENTS: tuple[str, ...] = registry.agent_names("tabular")
GO_EXPLORE_AGENTS: tuple[str, ...] = registry.agent_names("go-explore")
PPO_AGENTS: tuple[str, ...] = registry.agent_names("ppo")


def env_family(env: str) -> str:
    """The family of an env id: ``walled-maze-100`` -> ``walled-maze``."""
    return registry.lookup_env(env)[0].name


def env_kind(env: str) -> str:
    """``discrete`` or ``continuous`` (the paper's two groups of environments)."""
    return registry.lookup_env(env)[0].kind


def agent_label(agent: str) -> str:
    """The agent's label in the paper's words."""
    return registry.agent_label(agent)


def gdir_twins() -> tuple[tuple[str, str], ...]:
    """``(agent with GDIR, the same agent without)`` of every GDIR agent, in the paper's order."""
    return registry.gdir_twins()


def is_ppo(agent: str) -> bool:
    return registry.agent(agent).family == "ppo"


def is_random_range(agent: str) -> bool:
    """The random-range ablation (``explore-count-random-R``): a parametrised agent."""
    return registry.agent(agent).pattern is not None


def default_replay(agent: str) -> bool:
    """The replay setting of an agent's row in the replay tables (tabular and PPO: none)."""
    return registry.agent(agent).replay
