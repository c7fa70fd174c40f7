"""Environment registry: env ids of the cell grammar and their builders.

Discrete: ``unwalled-maze-N``, ``walled-maze-N`` (N >= 4), ``hanoi-N`` (N >= 1), ``nim-N``
(K = 3) and ``nim-N-kK`` (N, K >= 1).  Continuous (gymnasium): ``cartpole-G``, ``cartpole-Gr``
(goal G steps, ``r`` = repeated states), ``mountaincar``, ``mountaincar-repeat``.
"""

from __future__ import annotations

import re
from functools import lru_cache

ENV_PATTERNS = (
    "unwalled-maze-N",
    "walled-maze-N",
    "hanoi-N",
    "nim-N",
    "nim-N-kK",
    "cartpole-G",
    "cartpole-Gr",
    "mountaincar",
    "mountaincar-repeat",
)

_N = r"(0|[1-9][0-9]*)"  # no leading zeros: one id per environment
_RULES = (
    (re.compile(rf"(unwalled|walled)-maze-{_N}"), "maze"),
    (re.compile(rf"hanoi-{_N}"), "hanoi"),
    (re.compile(rf"nim-{_N}(?:-k{_N})?"), "nim"),
    (re.compile(rf"cartpole-{_N}(r?)"), "cartpole"),
    (re.compile(r"mountaincar(-repeat)?"), "mountaincar"),
)


class EnvIdError(ValueError):
    """An env id that the grammar does not know, or a size out of range."""


def parse_env_id(env_id: str) -> tuple[str, tuple]:
    """``(family, params)`` of an env id, or :class:`EnvIdError` naming what is wrong."""
    for pattern, family in _RULES:
        m = pattern.fullmatch(env_id)
        if not m:
            continue
        if family == "maze":
            n = int(m.group(2))
            if n < 4:
                raise EnvIdError(f"env {env_id!r}: maze size N must be >= 4, got {n}")
            return family, (m.group(1), n)
        if family == "hanoi":
            n = int(m.group(1))
            if n < 1:
                raise EnvIdError(f"env {env_id!r}: Hanoi needs N >= 1 disks, got {n}")
            return family, (n,)
        if family == "nim":
            n = int(m.group(1))
            k = int(m.group(2)) if m.group(2) is not None else 3
            if n < 1 or k < 1:
                raise EnvIdError(f"env {env_id!r}: Nim needs N >= 1 matches and K >= 1, got N={n}, K={k}")
            if m.group(2) is not None and k == 3:
                raise EnvIdError(f"env {env_id!r}: write K = 3 as 'nim-{n}' (one id per environment)")
            return family, (n, k)
        if family == "cartpole":
            g = int(m.group(1))
            if not 1 <= g <= 199:
                raise EnvIdError(f"env {env_id!r}: Cart Pole goal G must be in 1..199 (200-step limit), got {g}")
            return family, (g, m.group(2) == "r")
        return family, (m.group(1) is not None,)
    raise EnvIdError(
        f"unknown env {env_id!r}; valid: {', '.join(ENV_PATTERNS)} (N, G, K integers without leading zeros)"
    )


def is_discrete(env_id: str) -> bool:
    return parse_env_id(env_id)[0] in ("maze", "hanoi", "nim")


@lru_cache(maxsize=32)
def make_env(env_id: str):
    """The environment of an env id, shared per process (episodes never share mutable state)."""
    return build_env(env_id)


def build_env(env_id: str):
    """A new environment instance of an env id."""
    family, params = parse_env_id(env_id)
    if family == "maze":
        from gdir.envs.maze import UnwalledMaze, WalledMaze

        kind, n = params
        return (UnwalledMaze if kind == "unwalled" else WalledMaze)(n)
    if family == "hanoi":
        from gdir.envs.hanoi import Hanoi

        return Hanoi(*params)
    if family == "nim":
        from gdir.envs.nim import Nim

        return Nim(*params)
    from gdir.envs import classic

    if family == "cartpole":
        return classic.CartPole(*params)
    return classic.MountainCar(*params)
