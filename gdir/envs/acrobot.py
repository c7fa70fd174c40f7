"""Acrobot (gymnasium's own ``Acrobot-v1``) under the rules of the paper's Cart Pole and Mountain Car.

The physics is gymnasium's; the episode class, branching (a few fields copied, one shared
gymnasium environment stepped) and the binned key are those of :mod:`gdir.envs.classic`, reused
unchanged.

- Env id ``acrobot``: the start state forced to all zeros (both links hanging down, at rest),
  as the paper forces Cart Pole's; instance S >= 2 (``acrobot-sS``) starts where gymnasium's own
  ``reset(seed=S)`` puts it (each value uniform in [-0.1, 0.1]).
- State (theta1, theta2, dtheta1, dtheta2), float64; actions 0, 1, 2 (torque -1, 0, +1).
- Success: gymnasium's termination, the tip above the bar (``-cos(theta1) - cos(theta1 + theta2)
  > 1``), before its time limit of 500 steps; the sparse extrinsic reward is 1 then, 0 otherwise
  (gymnasium's own reward is -1 per step and 0 at the goal, so reaching the goal is the success).
- Key: ``state // bin`` per dimension with bins (0.1, 0.1, 0.2, 0.2), clipped to ±150 (no clip
  at the velocity bounds of 4 pi and 9 pi).
- GDIR: the tip height above the goal, ``-cos(theta1) - cos(theta1 + theta2) - 1`` (in [-3, 1];
  positive only at the goal), as Mountain Car's ``x - 0.5``.
"""

from __future__ import annotations

import math
import re

import numpy as np

from gdir.envs.base import EnvInfo
from gdir.envs.classic import ClassicEnv

ACROBOT_BINS = (0.1, 0.1, 0.2, 0.2)
ACROBOT_CAP = 150
ACROBOT_STEP_LIMIT = 500


class Acrobot(ClassicEnv):
    """``Acrobot-v1``: succeed by swinging the tip above the bar."""

    gym_id = "Acrobot-v1"
    bins = ACROBOT_BINS
    cap = ACROBOT_CAP
    actions = (0, 1, 2)

    def __init__(self, instance: int = 1) -> None:
        super().__init__()
        self.step_limit = self._limit._max_episode_steps
        self.instance = instance
        self.env_id = "acrobot" if instance == 1 else f"acrobot-s{instance}"
        if instance == 1:
            start = np.zeros(4, dtype=np.float64)
        else:
            self._gym.reset(seed=instance)
            start = np.array(self._unwrapped.state, dtype=np.float64)
            self._gym.reset(seed=0)  # as every environment is left after construction
        start.setflags(write=False)
        self._start = start

    def start_state(self) -> np.ndarray:
        return self._start.copy()

    def success(self, state, steps: int) -> bool:
        return -math.cos(state[0]) - math.cos(state[1] + state[0]) > 1.0

    def gdir_of(self, state) -> float:
        return -math.cos(float(state[0])) - math.cos(float(state[1]) + float(state[0])) - 1.0

    def info(self) -> EnvInfo:
        return EnvInfo(
            name="Acrobot",
            state_space="Angles and angular velocities of the two links",
            action_space="Torque -1, 0, +1 on the joint between the links",
            start_state="All state values at 0 (instance S: gymnasium's reset(seed=S))",
            goal_state="Tip above the bar: -cos(theta1) - cos(theta1 + theta2) > 1",
            max_timestep=str(self.step_limit),
            extrinsic_reward="1 if the goal is reached before the step limit, 0 otherwise",
            intrinsic_reward="-cos(theta1) - cos(theta1 + theta2) - 1",
        )


# --- the registry record (entry point ``acrobot`` of gdir's pyproject.toml) ----------------------


def parse_id(env_id: str) -> tuple | None:
    """``acrobot`` -> ``()``."""
    return () if re.fullmatch("acrobot", env_id) else None


def build(params: tuple, instance: int) -> Acrobot:
    return Acrobot(instance)


def register() -> None:
    """Register the Acrobot family (the entry point ``acrobot``)."""
    from gdir.registry import EnvFamily, InstanceSuffix, register_env

    register_env(
        EnvFamily(
            name="acrobot",
            pattern="acrobot",
            parse=parse_id,
            build=build,
            kind="continuous",
            label="Acrobot",
            gdir="-cos(theta1) - cos(theta1 + theta2) - 1",
            modules=("gdir/envs/classic.py", "gdir/envs/acrobot.py"),
            instance=InstanceSuffix("s", "the start state: where gymnasium's own reset(seed=S) puts it"),
            examples=("acrobot",),
        )
    )
