"""Trajectories for the maze figures: the best solving path of an agent, and the BFS shortest path.

The result JSONs hold per-run outcomes, not trajectories.  :func:`record_runs` recomputes a cell
through :func:`gdir.evaluate.run_episodes` itself (Algorithm 4, unchanged) with the agent wrapped
in a :class:`_Recorder` that notes, at the one final agent call of every run, the run's whole
action trajectory (Go phase plus Explore phase).  Nothing of the evaluation is re-implemented, so
the records it returns are the cell's ``runs_detail``; the tests assert it.
"""

from __future__ import annotations

from gdir import registry
from gdir.agents.trajectory import to_list
from gdir.cell import RUNS, Cell
from gdir.experiments import PAPER_MAZES, PATH_AGENTS
from gdir.fidelity import PAPER
from gdir.sources import compiled_code_hash

__all__ = ["PAPER_MAZES", "PATH_AGENTS", "best_paths", "record_runs", "shortest_path", "walk", "write_paths"]


class _Recorder:
    """A Go-Explore agent seen through a window: records each run's trajectory, changes nothing.

    Algorithm 4 calls the agent once more on the final state of every run (done, or at the step
    limit) with replay off; that call carries the run's full action trajectory.  Every attribute
    and call is forwarded to the wrapped agent.
    """

    def __init__(self, agent, step_limit: int) -> None:
        object.__setattr__(self, "_agent", agent)
        object.__setattr__(self, "_limit", step_limit)
        object.__setattr__(self, "trajectories", [])

    def __getattr__(self, name):
        return getattr(self._agent, name)

    def __setattr__(self, name, value):
        setattr(self._agent, name, value)

    def act(self, ep, actions, counts, replay, rng):
        if not replay and (ep.done or ep.steps >= self._limit):
            self.trajectories.append((int(ep.steps), bool(ep.reward == 1), to_list(actions)))
        return self._agent.act(ep, actions, counts, replay, rng)


def record_runs(cell: Cell, fidelity=PAPER) -> tuple[list[dict], list[list[int]]]:
    """``(records, trajectories)`` of a Go-Explore-family maze cell: Algorithm 4's per-run records
    (``solved``, ``steps``, ``memory``, as in ``runs_detail``) and each run's action list."""
    from gdir.envs import make_env
    from gdir.evaluate import make_agent, run_episodes
    from gdir.rng import LegacyRandom

    if not registry.agent(cell.agent).replay:
        raise ValueError(f"{cell.id}: trajectories are recorded for Go-Explore variants only (agents with replay)")
    env = make_env(cell.env)
    agent = _Recorder(make_agent(cell, fidelity), env.step_limit)
    records = run_episodes(env, agent, cell, LegacyRandom(0), fidelity, cell.replay)
    runs = agent.trajectories
    assert len(runs) == len(records) == cell.runs, (len(runs), len(records))
    for (steps, solved, actions), rec in zip(runs, records, strict=True):
        assert (steps, solved) == (rec["steps"], rec["solved"]) and len(actions) == steps
    return records, [actions for _, _, actions in runs]


def walk(env, actions: list[int]) -> list[int]:
    """The nodes visited by ``actions`` from the start (start included): ``len(actions) + 1``."""
    ep = env.reset()
    nodes = [ep.node]
    for a in actions:
        if a not in ep.valid_actions():
            raise ValueError(f"{env.env_id}: action {a} is not valid at node {ep.node}")
        ep.step(a, None)
        nodes.append(ep.node)
    return nodes


def shortest_path(env) -> list[int]:
    """Nodes of a shortest start-to-door path (:func:`gdir.envs.base.shortest_path`, the one BFS)."""
    from gdir.envs.base import shortest_path as bfs

    path = bfs(env)
    if path is None:
        raise ValueError(f"{env.env_id}: the door cannot be reached")
    return path


def best_paths(env_id: str, agents=PATH_AGENTS, fidelity=PAPER, runs: int = RUNS) -> dict:
    """The path document of a maze: per agent its runs and best solving path, and the BFS path.

    ``agents[a]``: ``cell``, ``code_hash`` (of the code that computed the runs), ``runs``
    (``[solved, steps]`` per run), ``best_run`` (1-based, the first run with the fewest steps
    among solved runs; None if none solved), ``steps`` and ``nodes`` (row * N + column) of that
    run.  ``bfs``: ``steps``, ``nodes``.
    """
    from gdir.envs import build_env

    env = build_env(env_id)
    doc = {"env": env_id, "n": env.n, "agents": {}}
    for agent in agents:
        cell = Cell(env_id, agent, True, runs=runs)
        records, trajectories = record_runs(cell, fidelity)
        solved = [(r["steps"], i) for i, r in enumerate(records) if r["solved"]]
        entry = {
            "cell": cell.id,
            "code_hash": compiled_code_hash(cell),
            "runs": [[r["solved"], r["steps"]] for r in records],
            "best_run": None,
            "steps": None,
            "nodes": [],
        }
        if solved:
            steps, i = min(solved)
            entry.update(best_run=i + 1, steps=steps, nodes=walk(env, trajectories[i]))
        doc["agents"][agent] = entry
    bfs = shortest_path(env)
    doc["bfs"] = {"steps": len(bfs) - 1, "nodes": bfs}
    return doc


def write_paths(env_id: str, out, fidelity=PAPER, runs: int = RUNS) -> dict:
    """Compute :func:`best_paths` (of ``fidelity`` and ``runs``) and write it as JSON (atomically)."""
    from gdir.results import write_json_atomic

    doc = best_paths(env_id, fidelity=fidelity, runs=runs)
    write_json_atomic(out, doc)
    return doc
