"""FrozenLake (gymnasium's own ``FrozenLake-v1`` / ``FrozenLake8x8-v1``, ``is_slippery=False``) through the adapter.

Env ids ``frozenlake-4x4`` and ``frozenlake-8x8``: the package's named maps (instance 1); instance
S >= 2 (suffix ``-lS``) is the map ``generate_random_map(size=N, seed=S)`` draws (the frozen
path from start to goal that it guarantees is checked again by breadth-first search).

- State: the agent's cell ``row * N + column``; start top left, goal bottom right.
- Actions: gymnasium's 0 left, 1 down, 2 right, 3 up; a move against the edge changes nothing and
  is not valid there (the adapter's rule, as in the paper's mazes).
- Reward and step limit as gymnasium defines them: reward 1 on the goal (success), a hole ends
  the episode with 0; 100 steps (4x4) and 200 (8x8), the registered time limits.
- GDIR: ``-(Manhattan distance of agent to goal)/(2N-2)``, as the paper's mazes; holes are not
  walls, so the guide leads along the holes.
"""

from __future__ import annotations

import re

from gdir.envs.base import EnvInfo
from gdir.envs.gym_graph import GymGraph, seeded

SIZES = {4: "FrozenLake-v1", 8: "FrozenLake8x8-v1"}


class FrozenLake(GymGraph):
    """A deterministic FrozenLake map as a graph over the agent's cell."""

    def __init__(self, n: int, instance: int = 1) -> None:
        import gymnasium as gym

        kwargs = {"is_slippery": False}
        if instance != 1:
            from gymnasium.envs.toy_text.frozen_lake import generate_random_map

            kwargs["desc"] = generate_random_map(size=n, seed=instance)
        env = seeded(SIZES[n], 0, **kwargs)
        self.n, self.instance = n, instance
        self.env_id = f"frozenlake-{n}x{n}" + (f"-l{instance}" if instance != 1 else "")
        self.desc = tuple(bytes(row).decode() for row in env.unwrapped.desc)
        goal = [(r, c) for r, row in enumerate(self.desc) for c, ch in enumerate(row) if ch == "G"]
        self.goal = goal[0]
        super().__init__(env, (0, 1, 2, 3), gym.spec(SIZES[n]).max_episode_steps)

    def read(self) -> int:
        return int(self.unwrapped.s)

    def write(self, node: int) -> None:
        self.unwrapped.s = node

    def gdir_of(self, node: int) -> float:
        r, c = divmod(node, self.n)
        return -(abs(r - self.goal[0]) + abs(c - self.goal[1])) / (2 * self.n - 2)

    def position(self, node: int) -> tuple[int, int]:
        return divmod(node, self.n)

    def info(self) -> EnvInfo:
        return EnvInfo(
            name="FrozenLake",
            state_space="Agent position (row, column)",
            action_space="Left, Down, Right, Up (not slippery); a move off the map is not valid",
            start_state="Top left (0, 0); the package's map (instance S: generate_random_map(seed=S))",
            goal_state="Agent reaches the goal (bottom right); a hole ends the episode",
            max_timestep=str(self.step_limit),
            extrinsic_reward="1 if the goal is reached before the step limit, 0 otherwise",
            intrinsic_reward="-(Manhattan distance of agent to goal)/(2N-2)",
        )


# --- the registry record (entry point ``frozenlake`` of gdir's pyproject.toml) ----------------------


def parse_id(env_id: str) -> tuple | None:
    """``frozenlake-NxN`` (N in 4, 8) -> ``(N,)``."""
    from gdir.registry import EnvIdError

    m = re.fullmatch(r"frozenlake-(0|[1-9][0-9]*)x(0|[1-9][0-9]*)", env_id)
    if m is None:
        return None
    w, h = int(m.group(1)), int(m.group(2))
    if w != h or w not in SIZES:
        raise EnvIdError(f"env {env_id!r}: FrozenLake comes in {', '.join(f'{n}x{n}' for n in SIZES)}")
    return (w,)


def build(params: tuple, instance: int) -> FrozenLake:
    return FrozenLake(params[0], instance)


def env_label(params: tuple) -> str:
    return f"FrozenLake {params[0]}x{params[0]}"


def fields(params: tuple) -> dict:
    return {"size": params[0]}


def register() -> None:
    """Register the FrozenLake family (the entry point ``frozenlake``)."""
    from gdir.registry import EnvFamily, InstanceSuffix, register_env

    register_env(
        EnvFamily(
            name="frozenlake",
            pattern="frozenlake-NxN",
            parse=parse_id,
            build=build,
            kind="discrete",
            label="FrozenLake",
            gdir="-(Manhattan distance of agent to goal)/(2N-2)",
            modules=("gdir/envs/gym_graph.py", "gdir/envs/frozenlake.py"),
            instance=InstanceSuffix(
                "l", "the map: gymnasium's generate_random_map(size=N, seed=S)", check_reachable=True
            ),
            env_label=env_label,
            fields=fields,
            examples=("frozenlake-8x8",),
        )
    )
