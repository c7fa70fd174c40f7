"""Env ids of the cell grammar and their builders, read from the registry (:mod:`gdir.registry`).

The paper's families: discrete ``unwalled-maze-N``, ``walled-maze-N`` (N >= 4), ``hanoi-N``
(N >= 1), ``nim-N`` (K = 3) and ``nim-N-kK`` (N, K >= 1); continuous (gymnasium)
``cartpole-G``, ``cartpole-Gr`` (goal G steps, ``r`` = repeated states), ``mountaincar``,
``mountaincar-repeat``.  A plugin's families (entry-point group ``gdir.envs``) are ids like
any other.

Environment instances (the robustness study): the paper fixes one instance of each
environment, and a plain id means exactly that instance (instance 1).  A family with an
instance suffix (:attr:`gdir.registry.EnvFamily.instance`) names another as ``{id}-{letter}S``,
S >= 2: ``unwalled-maze-N-lS`` (brick layout drawn with generator seed S instead of 1),
``cartpole-G[r]-sS`` and ``mountaincar[-repeat]-sS`` (start state from gymnasium's own
``reset(seed=S)`` instead of the forced start).  Walled Maze, Towers of Hanoi and Nim have one
instance (fixed structure and start) and take no suffix.
"""

from __future__ import annotations

from functools import lru_cache

from gdir import registry
from gdir.registry import EnvIdError

__all__ = [
    "ENV_PATTERNS",
    "INSTANCE_SUFFIX",
    "EnvIdError",
    "build_env",
    "env_family",
    "env_info",
    "env_label",
    "env_title",
    "is_discrete",
    "make_env",
    "parse_env_id",
    "split_instance",
]


def __getattr__(name: str):
    # Derived on each access, so that a family registered later (a plugin) is included.
    if name == "ENV_PATTERNS":
        return tuple(f.full_pattern for f in registry.env_families())
    if name == "INSTANCE_SUFFIX":
        return {f.name: f.instance.letter for f in registry.env_families() if f.instance}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def env_family(env_id: str) -> registry.EnvFamily:
    """The registered family of an env id (instance suffix allowed)."""
    return registry.lookup_env(env_id)[0]


def split_instance(env_id: str) -> tuple[str, int]:
    """``(plain id, instance)`` of an env id: instance 1 is the paper's (a plain id).

    ``unwalled-maze-100-l7`` gives ``("unwalled-maze-100", 7)``, ``cartpole-50r-s3`` gives
    ``("cartpole-50r", 3)``; :class:`EnvIdError` names a malformed or misplaced suffix.
    """
    _, _, instance = registry.lookup_env(env_id)
    if instance == 1:
        return env_id, 1
    return env_id.rsplit("-", 1)[0], instance


def parse_env_id(env_id: str) -> tuple[str, tuple]:
    """``(family name, params)`` of an env id, or :class:`EnvIdError` naming what is wrong.

    An instance suffix is validated and left out of ``params`` (:func:`split_instance`).
    """
    family, params, _ = registry.lookup_env(env_id)
    return family.name, params


def is_discrete(env_id: str) -> bool:
    return env_family(env_id).kind == "discrete"


def env_label(env_id: str) -> str:
    """An environment's name in figures: ``Walled Maze 100x100``, ``Cart Pole 50R (instance 3)``."""
    family, params, instance = registry.lookup_env(env_id)
    return family.label_of(params) + ("" if instance == 1 else f" (instance {instance})")


def env_title(env_id: str) -> str:
    """An environment's name in a table caption: ``Towers of Hanoi with 3 disks``."""
    family, params, instance = registry.lookup_env(env_id)
    return family.title_of(params) + ("" if instance == 1 else f" (instance {instance})")


def env_info(env_id: str):
    """The Table-6-style metadata (:class:`gdir.envs.base.EnvInfo`) of an env id."""
    family = env_family(env_id)
    env = make_env(env_id)
    return env.info() if family.info is None else registry.resolve(family.info)(env)


@lru_cache(maxsize=32)
def make_env(env_id: str):
    """The environment of an env id, shared per process (episodes never share mutable state)."""
    return build_env(env_id)


def build_env(env_id: str):
    """A new environment instance of an env id."""
    family, params, instance = registry.lookup_env(env_id)
    return family.make(params, instance)
