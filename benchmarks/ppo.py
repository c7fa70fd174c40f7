"""Benchmark: PPO seconds per run of our first-solve protocol against bare stable-baselines3.

    python benchmarks/ppo.py [--runs 3]

Bare SB3: PPO('MlpPolicy', gymnasium.make('CartPole-v0')).learn(2048 * runs) with one torch
thread.  Ours: gdir.agents.ppo.run_ppo_cell on cartpole-50 (discrete observation), the same
number of runs (each a learn(200) call, i.e. one 2048-step rollout, plus one evaluation).
"""

from __future__ import annotations

import argparse
import time
import warnings


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO

    from gdir.agents.ppo import run_ppo_cell
    from gdir.experiments import parse_cell

    torch.set_num_threads(1)
    steps = 2048 * args.runs
    model = PPO("MlpPolicy", gym.make("CartPole-v0"), seed=0, device="cpu")
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps)
    bare = time.perf_counter() - t0
    print(f"bare SB3 PPO: {steps} steps in {bare:.2f} s = {steps / bare:.0f} steps/s, {bare / args.runs:.2f} s per 2048")
    cell = parse_cell("cartpole-50/ppo-discrete/no-replay/trial-0")
    t0 = time.perf_counter()
    doc = run_ppo_cell(cell, max_runs=args.runs)
    ours = time.perf_counter() - t0
    n = len(doc["runs_detail"])
    print(f"gdir PPO protocol: {n} runs in {ours:.2f} s = {2048 * n / ours:.0f} steps/s, {ours / n:.2f} s per run")


if __name__ == "__main__":
    main()
