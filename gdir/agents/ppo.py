"""PPO baseline (Section 3, Tables 36 and 39): stable-baselines3 PPO under the first-solve protocol.

One *run* is ``model.learn(total_timesteps=200)`` — SB3 still collects one full rollout of
``n_steps`` = 2048 steps and trains on it (10 epochs of 32 minibatches) — followed by one
deterministic evaluation episode; the run solved when that episode ends with extrinsic reward
1.  A set stops at its first solve, after at most 100 runs.  ``MlpPolicy`` with SB3's default
hyperparameters.  Observation: the binned state (``ppo-discrete``) or the raw state
(``ppo-continuous``).  Mountain Car Repeat applies each policy action 10 times (the authors'
PPO notebook has no such variant; ours reuses the environment's repeated-action step).

Seeding: set k is seeded with k through SB3's ``seed`` argument at construction (Python's
``random``, numpy's global generator, torch, the action space and the environment), and torch
runs one thread, so a set is repeatable on the same versions.  The authors seeded after
building the model (their policy initialisation was unseeded): their sets are not repeatable.
"""

from __future__ import annotations

import time
from typing import ClassVar

import numpy as np

from gdir.summary import SCHEMA

MAX_RUNS = 100
LEARN_TIMESTEPS = 200


def make_gym_env(env_id: str, observation: str):
    """A gymnasium ``Env`` with the paper's rules, for SB3 (``observation``: binned or raw)."""
    import gymnasium as gym

    from gdir.envs import build_env

    class PaperEnv(gym.Env):
        metadata: ClassVar[dict] = {"render_modes": []}

        def __init__(self) -> None:
            self.base = build_env(env_id)
            raw = self.base._unwrapped.observation_space
            if observation == "binned":
                cap = float(self.base.cap)
                self.observation_space = gym.spaces.Box(-cap, cap, shape=raw.shape, dtype=np.float32)
            else:
                self.observation_space = raw
            self.action_space = gym.spaces.Discrete(len(self.base.actions))
            self.ep = None

        def _obs(self):
            if observation == "binned":
                return self.base.bin_state(self.ep.state).astype(np.float32)
            return np.asarray(self.ep.state, dtype=np.float32)

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            self.ep = self.base.reset()
            return self._obs(), {}

        def step(self, action):
            ep = self.ep
            terminated, truncated = self.base._advance(ep, int(action))
            ep.steps += self.base.repeat
            reward = 0.0
            if terminated or truncated:
                ep.done = True
                ep.reward = 1 if self.base.success(ep.state, ep.steps) else 0
                reward = float(ep.reward)
            return self._obs(), reward, terminated, truncated, {}

    return PaperEnv()


def evaluate_episode(model, env) -> tuple[float, int]:
    """One deterministic episode: ``(final extrinsic reward, steps)``."""
    obs, _ = env.reset()
    reward = 0.0
    while True:
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            return float(reward), int(env.ep.steps)


def run_ppo_cell(cell, max_runs: int | None = None) -> dict:
    """One PPO set (trial k = set k): runs until the first solve, at most ``max_runs``."""
    import torch
    from stable_baselines3 import PPO

    from gdir.evaluate import cell_record
    from gdir.summary import summarise

    torch.set_num_threads(1)
    observation = "binned" if cell.agent == "ppo-discrete" else "raw"
    budget = min(cell.runs, MAX_RUNS) if max_runs is None else max_runs
    train_env = make_gym_env(cell.env, observation)
    eval_env = make_gym_env(cell.env, observation)
    model = PPO("MlpPolicy", train_env, seed=cell.trial, device="cpu", verbose=0)
    records = []
    seconds: list[float] = []
    for _ in range(budget):
        t0 = time.perf_counter()
        model.learn(total_timesteps=LEARN_TIMESTEPS)
        reward, steps = evaluate_episode(model, eval_env)
        records.append(
            {
                "solved": reward == 1.0,
                "steps": steps,
                "memory": None,
                "eval_reward": reward,
            }
        )
        seconds.append(round(time.perf_counter() - t0, 3))
        if reward == 1.0:
            break
    summary = summarise(records)
    summary["runs_budget"] = budget
    return {
        "schema": SCHEMA,
        "cell": cell_record(cell),
        "fidelity": "paper",
        "summary": summary,
        "runs_detail": records,
        "_timing": {"run_seconds": seconds},
    }
