"""The evaluation protocol (Section 4.4, Algorithm 4 as run).

For each of the cell's runs: a fresh start episode; the Go phase (Go-Explore and
Go-Explore-Count, runs after the first); the generator reseeded for the run; the explore
loop until done or the step limit; one final agent call on the final state; the outcome;
hippocampal replay (when on) after a run that solved.  One generator per cell, owned here.
"""

from __future__ import annotations

from collections import Counter

from gdir import registry
from gdir.cell import Cell
from gdir.fidelity import PAPER, Fidelity
from gdir.rng import LegacyRandom
from gdir.summary import SCHEMA, summarise


def make_agent(cell: Cell, fidelity: Fidelity = PAPER):
    """The agent of a cell (a fresh memory), built by its registered spec (:mod:`gdir.registry`)."""
    spec = registry.agent(cell.agent)
    if spec.make is None:
        raise ValueError(
            f"{cell.id}: agent {cell.agent!r} has a protocol of its own; compute it with gdir.compute.compute_cell"
        )
    return registry.resolve(spec.make)(cell, fidelity)


def random_seed(cell: Cell, run: int, fidelity: Fidelity) -> int:
    if cell.random_range is not None and not fidelity.random_intrinsic_coordinates:
        return cell.trial * 100 + run
    return cell.seed(run)


def run_episodes(env, agent, cell: Cell, rng: LegacyRandom, fidelity: Fidelity, replay: bool) -> list[dict]:
    """Algorithm 4: ``cell.runs`` runs of ``agent`` on ``env``; one record per run.

    A record's ``draws`` counts the generator words its run consumed: from the run's reseed
    to the next run's (the next run's Go phase still draws from this run's stream).
    """
    if replay:
        from gdir.agents.replay import hippocampal_replay

    repeated = getattr(env, "repeated", False)
    limit = env.step_limit
    records = []
    for i in range(cell.runs):
        counts = Counter() if repeated else None
        if agent.has_go_phase and i > 0:
            ep, actions = agent.go(env, rng, counts)
        else:
            ep, actions = env.reset(), None
        if records:
            records[-1]["draws"] = rng.draws
        rng.seed(random_seed(cell, i, fidelity))
        act = agent.act
        step = ep.step
        if counts is None:
            while not ep.done and ep.steps < limit:
                a = act(ep, actions, None, False, rng)
                step(a, rng)
                actions = (actions, a)
        else:
            while not ep.done and ep.steps < limit:
                counts[ep.key] += 1
                a = act(ep, actions, counts, False, rng)
                step(a, rng)
                actions = (actions, a)
            counts[ep.key] += 1
        act(ep, actions, counts, False, rng)
        solved = ep.reward == 1
        records.append({"solved": bool(solved), "steps": int(ep.steps), "memory": agent.memory_size()})
        if replay:
            trajectory = agent.solved_trajectory()
            if trajectory is not None and (solved or not fidelity.replay_only_after_solve):
                hippocampal_replay(agent, env, trajectory, rng, fidelity, repeated)
    if records:
        records[-1]["draws"] = rng.draws
    return records


def run_cell(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """Compute a tabular or Go-Explore cell: the result document without provenance.

    PPO cells have their own protocol (:mod:`gdir.agents.ppo`); :func:`gdir.compute.compute_cell`
    dispatches between the two, so that this module never imports the PPO one.
    """
    from gdir.envs import make_env

    spec = registry.agent(cell.agent)
    if spec.make is None:
        raise ValueError(f"{cell.id}: a {spec.family} cell; compute it with gdir.compute.compute_cell")
    env = make_env(cell.env)
    agent = make_agent(cell, fidelity)
    rng = LegacyRandom(0)
    if spec.train_first:
        # Test runs (epsilon 0) continue from the table the Train runs left.
        run_episodes(env, agent, cell, rng, fidelity, False)
        agent.epsilon = 0.0
    records = run_episodes(env, agent, cell, rng, fidelity, cell.replay)
    return {
        "schema": SCHEMA,
        "cell": cell_record(cell),
        "fidelity": fidelity.name,
        "summary": summarise(records),
        "runs_detail": records,
    }


def cell_record(cell: Cell) -> dict:
    return {
        "id": cell.id,
        "env": cell.env,
        "agent": cell.agent,
        "replay": cell.replay,
        "trial": cell.trial,
        "runs": cell.runs,
    }
