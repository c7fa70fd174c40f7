"""The environment contract shared by every environment of the paper.

An *episode* is a mutable environment instance.  Every environment honours:

- ``valid_actions()``: the valid actions of the current state, in the canonical order;
- ``step(action, rng)``: apply one agent action.  An action that is not valid is replaced by
  ``valid[rng.randint(len(valid))]`` (the only time an environment draws from the generator);
- ``key``: the hashable plain state key used by the memories;
- ``reward`` (extrinsic, 0 or 1), ``done`` and ``steps`` (the step counter);
- ``branch()``: an independent copy, cheap enough for the one-step lookahead;
- ``intrinsic()``: the goal-directed intrinsic reward (GDIR, Tables 6 and 7) of the state;
- ``lookahead()``: for every valid action, ``(action, next_key, next_reward, next_gdir,
  next_episode_or_None)`` — the outcome of branching and stepping that action.  Discrete
  environments answer from a per-state cache (no copy at all); ``None`` in the last place
  means the next episode was not materialised.

Discrete environments are deterministic graphs: a :class:`Graph` names the start node, the
successors of a node, its key, its extrinsic reward, whether it ends the episode and its GDIR.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Hashable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class EnvInfo:
    """Metadata of an environment, rendered into Tables 6 and 7."""

    name: str
    state_space: str
    action_space: str
    start_state: str
    goal_state: str
    max_timestep: str
    extrinsic_reward: str
    intrinsic_reward: str


class Graph:
    """A deterministic discrete environment as a graph over hashable nodes.

    Subclasses set ``start``, ``step_limit``, ``sticky`` and implement ``_successors``,
    ``key_of``, ``goal_of``, ``terminal_of`` and ``gdir_of``.

    ``sticky`` environments (maze, Hanoi) do not check ``done`` in ``step``: stepping after the
    goal moves on, and reward 1 and done stay set.  Non-sticky ones (Nim) ignore a step once done.
    """

    start: Hashable
    step_limit: int
    sticky: bool = True
    env_id: str = ""

    def __init__(self) -> None:
        self._succ: dict[Hashable, tuple[tuple[int, Hashable], ...]] = {}
        self._outcomes: dict[Hashable, tuple[tuple[int, Hashable, int, float, None], ...]] = {}
        self._trans: dict[Hashable, dict] = {}
        self._valid: dict[Hashable, tuple[int, ...]] = {}

    # --- to implement -------------------------------------------------------------------
    def _successors(self, node: Hashable) -> tuple[tuple[int, Hashable], ...]:
        raise NotImplementedError

    def key_of(self, node: Hashable) -> Hashable:
        return node

    def goal_of(self, node: Hashable) -> int:
        raise NotImplementedError

    def terminal_of(self, node: Hashable) -> bool:
        return self.goal_of(node) == 1

    def gdir_of(self, node: Hashable) -> float:
        raise NotImplementedError

    # --- shared ---------------------------------------------------------------------------
    def successors(self, node: Hashable) -> tuple[tuple[int, Hashable], ...]:
        """``(action, next_node)`` for every valid action of ``node``, canonical order (cached)."""
        succ = self._succ.get(node)
        if succ is None:
            succ = self._succ[node] = tuple(self._successors(node))
        return succ

    def actions_of(self, node: Hashable) -> tuple[int, ...]:
        """The valid actions of ``node`` in canonical order (cached)."""
        valid = self._valid.get(node)
        if valid is None:
            valid = self._valid[node] = tuple(a for a, _ in self.successors(node))
        return valid

    def transitions(self, node: Hashable) -> dict[int, tuple]:
        """``{action: (next_node, next_key, next_goal, next_terminal, next_outcomes)}`` (cached).

        ``next_outcomes`` is the next node's lookahead when it ends nothing (else None), so a
        step hands the episode its next lookahead without another lookup.
        """
        trans = self._trans.get(node)
        if trans is None:
            trans = self._trans[node] = {
                a: (n, self.key_of(n), self.goal_of(n), self.terminal_of(n), self._plain_outcomes(n))
                for a, n in self.successors(node)
            }
        return trans

    def _plain_outcomes(self, node: Hashable):
        if self.goal_of(node) or self.terminal_of(node):
            return None
        return self.outcomes(node)

    def outcomes(self, node: Hashable) -> tuple:
        """Cached lookahead of a node reached with reward 0 and not done."""
        out = self._outcomes.get(node)
        if out is None:
            out = self._outcomes[node] = tuple(
                (a, self.key_of(n), self.goal_of(n), self.gdir_of(n), None) for a, n in self.successors(node)
            )
        return out

    def reset(self) -> GraphEpisode:
        """A fresh episode at the start state."""
        start = self.start
        return GraphEpisode(
            self,
            start,
            self.key_of(start),
            0,
            self.goal_of(start),
            self.terminal_of(start),
            self._plain_outcomes(start),
        )

    def info(self) -> EnvInfo:
        raise NotImplementedError


class GraphEpisode:
    """One episode of a :class:`Graph` environment: seven fields, copied in a microsecond.

    ``outs`` holds the cached lookahead of the current node while the episode is at reward 0
    and not done (None otherwise); agents read it directly on the hot path.
    """

    __slots__ = ("done", "graph", "key", "node", "outs", "reward", "steps")

    def __init__(self, graph: Graph, node, key, steps: int, reward: int, done: bool, outs=None) -> None:
        self.graph = graph
        self.node = node
        self.key = key
        self.steps = steps
        self.reward = reward
        self.done = done
        self.outs = outs

    @property
    def state(self) -> Any:
        return self.node

    def valid_actions(self) -> tuple[int, ...]:
        return self.graph.actions_of(self.node)

    def intrinsic(self) -> float:
        return self.graph.gdir_of(self.node)

    def branch(self) -> GraphEpisode:
        return GraphEpisode(self.graph, self.node, self.key, self.steps, self.reward, self.done, self.outs)

    def step(self, action: int, rng) -> None:
        graph = self.graph
        if self.done and not graph.sticky:
            return
        trans = graph._trans.get(self.node) or graph.transitions(self.node)
        t = trans.get(action)
        if t is None:
            if not trans:  # no valid move at all: the agent stays, the clock runs
                self.steps += 1
                return
            succ = graph.successors(self.node)
            t = trans[succ[rng.randint(len(succ))][0]]
        self.node, self.key, goal, terminal, outs = t
        self.steps += 1
        if goal == 1:
            self.reward = 1
        if terminal:
            self.done = True
        self.outs = None if self.reward or self.done else outs

    def lookahead(self) -> tuple:
        if self.outs is not None:
            return self.outs
        if not self.done and not self.reward:
            return self.graph.outcomes(self.node)
        out = []
        for a in self.valid_actions():
            nxt = self.branch()
            nxt.step(a, None)
            out.append((a, nxt.key, nxt.reward, nxt.intrinsic(), nxt))
        return tuple(out)


def shortest_path(graph: Graph) -> list[Hashable] | None:
    """Nodes of a shortest path from the start to a goal node (extrinsic reward 1), start and goal
    included, or None if no goal can be reached.

    Breadth-first search over :meth:`Graph.successors` in the canonical action order (so the path
    is the first shortest one in that order); a terminal node ends a path.  The one BFS of the
    package: the maze figures' optimum, the robustness grid's reachability test of a drawn layout.
    """
    start = graph.start
    parent: dict[Hashable, Hashable | None] = {start: None}
    queue = deque([start])
    while queue:
        node = queue.popleft()
        if graph.goal_of(node) == 1:
            path = []
            while node is not None:
                path.append(node)
                node = parent[node]
            return path[::-1]
        if graph.terminal_of(node):
            continue
        for _, nxt in graph.successors(node):
            if nxt not in parent:
                parent[nxt] = node
                queue.append(nxt)
    return None
