"""Other instances of the classic-control environments (the robustness study, not the paper).

The paper forces one start state (Cart Pole all zeros, Mountain Car (-0.5, 0)).  Instance S
(env id ``cartpole-G[r]-sS``, ``mountaincar[-repeat]-sS``) starts where gymnasium's own
``reset(seed=S)`` puts it (Cart Pole: each value uniform in [-0.05, 0.05]; Mountain Car:
position uniform in [-0.6, -0.4], velocity 0); everything else is the paper's environment.

Kept out of :mod:`gdir.envs.classic` so that the PPO sets, which depend on that module, keep
their code hash; only cells of an instance id depend on this module (:func:`gdir.cell.cell_modules`).
"""

from __future__ import annotations

import numpy as np


def seeded_start(family: str, params: tuple, seed: int):
    """The ``family`` environment with ``params`` whose start state is gymnasium's ``reset(seed=seed)``."""
    from gdir.envs import classic

    env = classic.CartPole(*params) if family == "cartpole" else classic.MountainCar(*params)
    env._gym.reset(seed=seed)
    start = np.array(env._unwrapped.state, dtype=np.float64)
    env._gym.reset(seed=0)  # as every environment is left after construction
    start.setflags(write=False)
    env.start_state = start.copy  # a fresh array per episode, as the forced start gives
    env.start_seed = seed
    env.env_id = f"{env.env_id}-s{seed}"
    return env
