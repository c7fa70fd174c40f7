"""A deterministic gymnasium environment as a :class:`gdir.envs.base.Graph` (bring your own environment).

Any gymnasium environment whose dynamics are deterministic and whose state can be read and
written back fits: a subclass of :class:`GymGraph` says how to read the state as a hashable
snapshot (:meth:`GymGraph.read`) and how to put a snapshot back into the environment
(:meth:`GymGraph.write`), and gives the goal-directed intrinsic reward of a snapshot
(:meth:`GymGraph.gdir_of`).  The graph's nodes are those snapshots.

``_successors(node)`` writes the node into the one environment the graph owns and calls the
package's real ``env.step(a)`` once for each action, reading back the next snapshot, the reward
and the termination flag.  :class:`~gdir.envs.base.Graph` caches the result per node, so every
new (state, action) pair costs exactly one ``env.step`` and nothing is ever deep-copied; the
lookahead of a state that was seen before is a dictionary lookup (:attr:`GymGraph.env_steps`
counts the real steps).

Rules of the adapter:

- the reward and the termination are functions of the next snapshot (checked on every new pair:
  a node reached once with reward > 0 and once without is an error); success (extrinsic reward
  1) is reward > 0, a node reached with ``terminated`` ends the episode (a hole, lava, the goal);
- the package's own step limit is the graph's ``step_limit`` and gdir's evaluation enforces it:
  the environment's step counter is written back to 0 before each step, and a ``truncated`` from
  the environment itself is an error (its limit must not bite before gdir's);
- ``drop_noops`` (default): an action whose step leaves the snapshot as it was (walking into a
  wall, picking up nothing) is not a valid action of that state, as a move into a brick is not
  one in the paper's mazes; an agent's invalid choice is replaced by a valid one drawn by the
  run's generator (:mod:`gdir.envs.base`);
- a terminal node keeps every action as a step that goes nowhere (no ``env.step`` is made), and
  the graph is not ``sticky``: a step once done is ignored, as gymnasium ends an episode.

The wrapper stack of ``gymnasium.make`` (order enforcing, the passive checker, a time limit) is
not stepped: the adapter steps ``env.unwrapped``, the package's own ``step``.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Any

from gdir.envs.base import Graph


class GymGraph(Graph):
    """A deterministic gymnasium environment whose state can be read and written, as a graph.

    Subclasses implement :meth:`read`, :meth:`write` and :meth:`gdir_of` (and ``info``); the
    constructor takes the environment already reset to its start state.
    """

    sticky = False

    def __init__(self, env, actions: tuple[int, ...], step_limit: int, drop_noops: bool = True) -> None:
        super().__init__()
        self.gym = env
        self.unwrapped = env.unwrapped
        self.actions = tuple(int(a) for a in actions)
        self.step_limit = int(step_limit)
        self.drop_noops = drop_noops
        self.env_steps = 0
        """Real ``env.step`` calls made so far (one per new state-action pair)."""
        self._goal: dict[Hashable, int] = {}
        self._terminal: dict[Hashable, bool] = {}
        self.start = self.read()
        self._goal[self.start] = 0
        self._terminal[self.start] = False

    # --- to implement -------------------------------------------------------------------------
    def read(self) -> Hashable:
        """The environment's current state as a hashable snapshot (the node)."""
        raise NotImplementedError

    def write(self, node: Hashable) -> None:
        """Put ``node`` back into the environment (its step counter at 0)."""
        raise NotImplementedError

    # --- the graph ------------------------------------------------------------------------------
    def step_env(self, node: Hashable, action: int) -> tuple[Hashable, float, bool]:
        """One real ``env.step(action)`` from ``node``: ``(next node, reward, terminated)``."""
        self.write(node)
        _, reward, terminated, truncated, _ = self.unwrapped.step(action)
        self.env_steps += 1
        if truncated:
            raise RuntimeError(
                f"{self.env_id}: the environment truncated the episode itself; gdir enforces the step limit"
            )
        return self.read(), float(reward), bool(terminated)

    def _successors(self, node: Hashable) -> tuple[tuple[int, Hashable], ...]:
        if self._terminal[node]:
            return tuple((a, node) for a in self.actions)
        out = []
        for a in self.actions:
            nxt, reward, terminated = self.step_env(node, a)
            self._record(node, a, nxt, reward, terminated)
            if self.drop_noops and nxt == node:
                continue
            out.append((a, nxt))
        return tuple(out)

    def _record(self, node, action, nxt, reward: float, terminated: bool) -> None:
        goal = int(reward > 0)
        old = self._goal.get(nxt)
        if old is None:
            self._goal[nxt] = goal
            self._terminal[nxt] = terminated
        elif (old, self._terminal[nxt]) != (goal, terminated):
            raise RuntimeError(
                f"{self.env_id}: state {nxt!r} reached by action {action} from {node!r} with reward {reward} and "
                f"terminated={terminated}, earlier with goal={old}, terminated={self._terminal[nxt]}: the reward "
                "and termination must be functions of the next state"
            )

    def goal_of(self, node: Hashable) -> int:
        return self._goal[node]

    def terminal_of(self, node: Hashable) -> bool:
        return self._terminal[node]

    def gdir_of(self, node: Hashable) -> float:
        raise NotImplementedError

    def pairs(self) -> int:
        """The state-action pairs reachable from the start (breadth first; steps each new pair once)."""
        seen, queue, n = {self.start}, [self.start], 0
        while queue:
            node = queue.pop()
            if self._terminal[node]:
                continue
            n += len(self.actions)
            for _, nxt in self.successors(node):
                if nxt not in seen:
                    seen.add(nxt)
                    queue.append(nxt)
        return n


def seeded(gym_id: str, seed: int, **kwargs: Any):
    """``gymnasium.make(gym_id, **kwargs)`` reset with ``seed`` (the instance's layout or start)."""
    import gymnasium as gym

    env = gym.make(gym_id, **kwargs)
    env.reset(seed=seed)
    return env
