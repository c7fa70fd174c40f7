"""The registry records of Cart Pole and Mountain Car (Table 7).

They live here, not in :mod:`gdir.envs.classic`, because the PPO sets' code hash covers that
module byte for byte (``gdir/summary.py``, ``gdir/envs/classic.py``, ``gdir/agents/ppo.py``:
1.7 CPU-hours to recompute): declaring the families there would change it.  The PPO agent
family hashes no grammar module (:attr:`gdir.registry.AgentFamily.grammar`), so this module is
part of the code hash of the Algorithm 4 cells on these environments only.
"""

from __future__ import annotations

import re

from gdir.registry import EnvFamily, EnvIdError, InstanceSuffix, register_env

_N = r"(0|[1-9][0-9]*)"
_START = InstanceSuffix("s", "the start state: where gymnasium's own reset(seed=S) puts it instead of the forced start")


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


register_env(
    EnvFamily(
        name="cartpole",
        pattern="cartpole-G[r]",
        parse=parse_cartpole,
        build=build_cartpole,
        kind="continuous",
        label="Cart Pole",
        gdir="-0.5|x_c|/2.4 - 0.5|p_theta|/0.2095",
        modules=("gdir/envs/classic.py",),
        order=5,
        instance=_START,
        instance_modules=("gdir/envs/instances.py",),
        env_label=lambda p: f"Cart Pole {p[0]}{'R' if p[1] else ''}",
        env_title=lambda p: f"Cart Pole with {p[0]} timesteps{' and repeated states' if p[1] else ''} (binary reward)",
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
        label="Mountain Car",
        gdir="x - 0.5",
        modules=("gdir/envs/classic.py",),
        order=6,
        instance=_START,
        instance_modules=("gdir/envs/instances.py",),
        env_label=lambda p: "Mountain Car" + (" (repeated actions)" if p[0] else ""),
        env_title=lambda p: (
            "Mountain Car with 10 repeated actions (binary reward)" if p[0] else "Mountain Car (binary reward)"
        ),
        fields=lambda p: {"repeated": p[0]},
        examples=("mountaincar", "mountaincar-repeat"),
    )
)
