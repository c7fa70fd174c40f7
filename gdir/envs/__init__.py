"""Environment registry: env ids of the cell grammar and their builders.

Discrete: ``unwalled-maze-N``, ``walled-maze-N`` (N >= 4), ``hanoi-N`` (N >= 1), ``nim-N``
(K = 3) and ``nim-N-kK`` (N, K >= 1).  Continuous (gymnasium): ``cartpole-G``, ``cartpole-Gr``
(goal G steps, ``r`` = repeated states), ``mountaincar``, ``mountaincar-repeat``.

Environment instances (the robustness study): the paper fixes one instance of each
environment, and a plain id means exactly that instance (instance 1).  A suffix names another:
``unwalled-maze-N-lS`` (brick layout drawn with generator seed S instead of 1),
``cartpole-G[r]-sS`` and ``mountaincar[-repeat]-sS`` (start state from gymnasium's own
``reset(seed=S)`` instead of the forced start), S >= 2.  Walled Maze, Towers of Hanoi and Nim
have one instance (fixed structure and start) and take no suffix.
"""

from __future__ import annotations

import re
from functools import lru_cache

ENV_PATTERNS = (
    "unwalled-maze-N[-lS]",
    "walled-maze-N",
    "hanoi-N",
    "nim-N",
    "nim-N-kK",
    "cartpole-G[-sS]",
    "cartpole-Gr[-sS]",
    "mountaincar[-sS]",
    "mountaincar-repeat[-sS]",
)

_N = r"(0|[1-9][0-9]*)"  # no leading zeros: one id per environment
_INSTANCE = re.compile(r"(.*)-([ls])([^-]*(?:-.*)?)")
#: Families with instances, and the suffix letter of each.
INSTANCE_SUFFIX = {"unwalled-maze": "l", "cartpole": "s", "mountaincar": "s"}
_RULES = (
    (re.compile(rf"(unwalled|walled)-maze-{_N}"), "maze"),
    (re.compile(rf"hanoi-{_N}"), "hanoi"),
    (re.compile(rf"nim-{_N}(?:-k{_N})?"), "nim"),
    (re.compile(rf"cartpole-{_N}(r?)"), "cartpole"),
    (re.compile(r"mountaincar(-repeat)?"), "mountaincar"),
)


class EnvIdError(ValueError):
    """An env id that the grammar does not know, or a size out of range."""


def split_instance(env_id: str) -> tuple[str, int]:
    """``(plain id, instance)`` of an env id: instance 1 is the paper's (a plain id).

    ``unwalled-maze-100-l7`` gives ``("unwalled-maze-100", 7)``, ``cartpole-50r-s3`` gives
    ``("cartpole-50r", 3)``; :class:`EnvIdError` names a malformed or misplaced suffix.
    """
    m = _INSTANCE.fullmatch(env_id)
    if m is None:
        parse_env_id(env_id)
        return env_id, 1
    base, letter, value = m.groups()
    try:
        family, _ = _parse_plain(base)
    except EnvIdError as exc:
        raise EnvIdError(str(exc).replace(repr(base), repr(env_id), 1)) from None
    kind = "unwalled-maze" if base.startswith("unwalled-maze-") else family
    want = INSTANCE_SUFFIX.get(kind)
    if want is None:
        raise EnvIdError(
            f"env {env_id!r}: {base!r} has one instance (fixed structure and start) and takes no "
            f"suffix; instances exist for unwalled-maze-N-lS, cartpole-G[r]-sS, mountaincar[-repeat]-sS"
        )
    if letter != want:
        raise EnvIdError(f"env {env_id!r}: the instance suffix of {base!r} is -{want}S, not -{letter}")
    if not re.fullmatch(r"[1-9][0-9]*", value):
        raise EnvIdError(
            f"env {env_id!r}: instance seed must be an integer >= 2 without leading zeros, got {value!r}"
        )
    s = int(value)
    if s < 2:
        raise EnvIdError(f"env {env_id!r}: instance 1 is the paper's own, write it as {base!r}; S must be >= 2")
    return base, s


def parse_env_id(env_id: str) -> tuple[str, tuple]:
    """``(family, params)`` of an env id, or :class:`EnvIdError` naming what is wrong.

    An instance suffix is validated and left out of ``params`` (:func:`split_instance`).
    """
    if _INSTANCE.fullmatch(env_id):
        env_id = split_instance(env_id)[0]
    return _parse_plain(env_id)


def _parse_plain(env_id: str) -> tuple[str, tuple]:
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
        f"unknown env {env_id!r}; valid: {', '.join(ENV_PATTERNS)} (N, G, K integers without leading zeros), "
        f"optionally with an instance suffix -lS (unwalled-maze) or -sS (cartpole, mountaincar), S >= 2"
    )


def is_discrete(env_id: str) -> bool:
    return parse_env_id(env_id)[0] in ("maze", "hanoi", "nim")


@lru_cache(maxsize=32)
def make_env(env_id: str):
    """The environment of an env id, shared per process (episodes never share mutable state)."""
    return build_env(env_id)


def build_env(env_id: str):
    """A new environment instance of an env id."""
    base, instance = split_instance(env_id)
    family, params = parse_env_id(base)
    if family == "maze":
        from gdir.envs.maze import UnwalledMaze, WalledMaze

        kind, n = params
        if kind == "unwalled":
            return UnwalledMaze(n, layout_seed=instance)
        return WalledMaze(n)
    if family == "hanoi":
        from gdir.envs.hanoi import Hanoi

        return Hanoi(*params)
    if family == "nim":
        from gdir.envs.nim import Nim

        return Nim(*params)
    if instance != 1:
        from gdir.envs.instances import seeded_start

        return seeded_start(family, params, instance)
    from gdir.envs import classic

    if family == "cartpole":
        return classic.CartPole(*params)
    return classic.MountainCar(*params)
