"""The registry records of Cart Pole and Mountain Car (Table 7).

They live here, not in :mod:`gdir.envs.classic`, so that listing or parsing the env ids
imports neither gymnasium nor numpy: the builders are named by strings, imported when an
environment is built.
"""

from __future__ import annotations

import re

from gdir.registry import EnvFamily, EnvIdError, InstanceSuffix, register_env

_N = r"(0|[1-9][0-9]*)"
_START = InstanceSuffix("s")


def parse_cartpole(env_id: str) -> tuple | None:
    """``cartpole-G`` or ``cartpole-Gr`` (goal G in 1..199, ``r`` repeated states) -> ``(G, repeated)``."""
    m = re.fullmatch(rf"cartpole-{_N}(r?)", env_id)
    if m is None:
        return None
    g = int(m.group(1))
    if not 1 <= g <= 199:
        raise EnvIdError(f"env {env_id!r}: Cart Pole goal G must be in 1..199 (200-step limit), got {g}")
    return (g, m.group(2) == "r")


def parse_mountaincar(env_id: str) -> tuple | None:
    """``mountaincar`` or ``mountaincar-repeat`` (10 repeated actions) -> ``(repeat,)``."""
    m = re.fullmatch(r"mountaincar(-repeat)?", env_id)
    return None if m is None else (m.group(1) is not None,)


def build_cartpole(params: tuple, instance: int):
    if instance != 1:
        from gdir.envs.instances import seeded_start

        return seeded_start("cartpole", params, instance)
    from gdir.envs.classic import CartPole

    return CartPole(*params)


def build_mountaincar(params: tuple, instance: int):
    if instance != 1:
        from gdir.envs.instances import seeded_start

        return seeded_start("mountaincar", params, instance)
    from gdir.envs.classic import MountainCar

    return MountainCar(*params)


# Labels, order, titles and the words of Table 7: gdir/presentation.py (no cell's computation imports it).
register_env(
    EnvFamily(
        name="cartpole",
        pattern="cartpole-G[r]",
        parse=parse_cartpole,
        build=build_cartpole,
        kind="continuous",
        modules=("gdir/envs/classic.py",),
        instance=_START,
        fields=lambda p: {"size": p[0], "repeated": p[1]},
        examples=("cartpole-50", "cartpole-50r", "cartpole-100", "cartpole-100r", "cartpole-175", "cartpole-175r"),
    )
)
register_env(
    EnvFamily(
        name="mountaincar",
        pattern="mountaincar[-repeat]",
        parse=parse_mountaincar,
        build=build_mountaincar,
        kind="continuous",
        modules=("gdir/envs/classic.py",),
        instance=_START,
        fields=lambda p: {"repeated": p[0]},
        examples=("mountaincar", "mountaincar-repeat"),
    )
)
