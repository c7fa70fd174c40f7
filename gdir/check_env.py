"""``gdir check-env ID``: an environment walked against the contract, the counterpart of
gymnasium's ``check_env``.

The rules are those of :data:`gdir.envs.base.RULES`.  Every compute checks the cheap ones on
each state it meets (:meth:`gdir.envs.base.Graph.check_state`) and stops at the first breach;
this walk checks them all, on every state it reaches breadth first from the start (up to
``states``), and reports every breach, one :class:`~gdir.envs.base.ContractError` each:

- the step limit is a positive integer; the start is neither a goal nor an end (and a reset
  gives the same start every time);
- at each state: the reward is 0 or 1 and the same when asked again; a reward of 1 ends the
  episode; the GDIR is finite; the successors are the same, in the same order, when asked again
  and in a second build of the environment;
- an environment with instances: instances 1, 2 and 3 differ from each other.

A discrete environment (a :class:`~gdir.envs.base.Graph`) is walked over its nodes through the
graph's own methods (``goal_of``, ``terminal_of``, ``gdir_of``, ``successors``), so that a
breach does not stop the walk; a continuous one over its episodes' keys (``reset``, ``branch``,
``step``, ``reward``, ``done``, ``intrinsic``).  An exception raised by the environment's code
at a state is a breach too (rule ``runs``).
"""

from __future__ import annotations

import math
import operator
from collections import deque
from collections.abc import Callable
from typing import Any

from gdir.envs.base import ContractError, Graph

#: The rule of an environment method that raised (not a rule of the graph contract itself).
RUNS = "the environment's methods return without an exception"
#: States compared between instances (the start's neighbourhood, breadth first).
INSTANCE_STATES = 25
#: Instances compared with each other (1 is the plain id).
INSTANCES = (1, 2, 3)


def _finite(value) -> bool:
    try:
        return math.isfinite(value)
    except TypeError:
        return False


class _Walk:
    """The breaches found so far: one per state and rule (per detail for the environment as a whole)."""

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id
        self.breaches: list[ContractError] = []
        self._seen: set = set()

    def breach(self, state, rule: str, detail: str = "") -> None:
        mark = (repr(state), rule, detail if state is None else "")
        if mark not in self._seen:
            self._seen.add(mark)
            self.breaches.append(ContractError(self.env_id, state, rule, detail))

    def call(self, state, what: str, fn: Callable, *args) -> tuple[bool, Any]:
        """``(True, fn(*args))``, or ``(False, None)`` and a ``runs`` breach naming ``what``."""
        try:
            return True, fn(*args)
        except Exception as exc:  # the environment's own code failed at this state
            self.breach(state, RUNS, f"{what} raised {type(exc).__name__}: {exc}".splitlines()[0])
            return False, None

    def step_limit(self, limit) -> None:
        try:
            positive = not isinstance(limit, bool) and operator.index(limit) >= 1
        except TypeError:
            positive = False
        if not positive:
            self.breach(None, "step-limit", f"step limit {limit!r}")

    def reward(self, state, goal, again, ends) -> None:
        if goal != 0 and goal != 1:
            self.breach(state, "reward", f"reward {goal!r}")
        elif again != goal:
            self.breach(state, "stable-reward", f"reward {goal!r}, then {again!r}")
        elif goal == 1 and not ends:
            self.breach(state, "goal-ends", "reward 1 but the episode goes on")

    def gdir(self, state, value) -> None:
        if not _finite(value):
            self.breach(state, "gdir-finite", f"GDIR {value!r}")


# --- discrete: a Graph -----------------------------------------------------------------------------


def _graph_state(walk: _Walk, g: Graph, node) -> bool:
    """The per-state rules at ``node``; whether the episode ends there."""
    ok, goal = walk.call(node, "goal_of", g.goal_of, node)
    ok2, again = walk.call(node, "goal_of", g.goal_of, node) if ok else (False, None)
    ok3, ends = walk.call(node, "terminal_of", g.terminal_of, node)
    if ok and ok2 and ok3:
        walk.reward(node, goal, again, ends)
    ok4, value = walk.call(node, "gdir_of", g.gdir_of, node)
    if ok4:
        walk.gdir(node, value)
    walk.call(node, "key_of", lambda n: hash(g.key_of(n)), node)
    return bool(ends) if ok3 else True


def _successors(walk: _Walk, g: Graph, node) -> tuple | None:
    ok, succ = walk.call(node, "successors", g.successors, node)
    return tuple(succ) if ok else None


def _walk_graph(walk: _Walk, g: Graph, twin: Graph, states: int) -> list:
    """Breadth first from the start over ``g``; ``twin`` (a second build) answers every question again."""
    walk.step_limit(getattr(g, "step_limit", None))
    start = g.start
    ok, _ = walk.call(start, "hash", hash, start)
    if not ok:
        return [start]
    ok, goal = walk.call(start, "goal_of", g.goal_of, start)
    ok2, ends = walk.call(start, "terminal_of", g.terminal_of, start)
    if ok and ok2 and (goal or ends):
        walk.breach(start, "start", "the episode would end before its first step")
    if twin.start != start:
        walk.breach(start, "stable-successors", f"a second build starts at {twin.start!r}")
    built = set(twin._succ)  # successors a build computes itself (a maze's), not asked of _successors
    order, seen, queue = [], {start}, deque([start])
    while queue and len(order) < states:
        node = queue.popleft()
        order.append(node)
        ends = _graph_state(walk, g, node)
        succ = _successors(walk, g, node)
        if succ is None:
            continue
        other = _successors(walk, twin, node)
        if other is not None and other != succ:
            walk.breach(node, "stable-successors", f"{succ!r} in one build, {other!r} in another")
        elif other is not None and node not in built:
            ok, again = walk.call(node, "_successors", twin._successors, node)
            if ok and tuple(again) != succ:
                walk.breach(node, "stable-successors", f"{succ!r}, then {tuple(again)!r}")
        if ends and not g.sticky:  # an episode stops here; a sticky one steps on past its goal
            continue
        for _, nxt in succ:
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return order


def _graph_signature(g: Graph, limit: int = INSTANCE_STATES) -> tuple:
    """The start's neighbourhood: nodes, their successors and rewards, breadth first."""
    out, seen, queue = [], {g.start}, deque([g.start])
    while queue and len(out) < limit:
        node = queue.popleft()
        succ = tuple(g.successors(node))
        out.append((node, succ, g.goal_of(node)))
        for _, nxt in succ:
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return tuple(out)


# --- continuous: episodes ----------------------------------------------------------------------------


def _episode_state(walk: _Walk, ep, key) -> None:
    walk.reward(key, ep.reward, ep.reward, ep.done)  # stability: two branches stepped alike (_walk_episodes)
    ok, value = walk.call(key, "intrinsic", ep.intrinsic)
    if ok:
        walk.gdir(key, value)


def _walk_episodes(walk: _Walk, env, states: int) -> list:
    walk.step_limit(getattr(env, "step_limit", None))
    ok, ep = walk.call(None, "reset", env.reset)
    if not ok:
        return []
    ok, again = walk.call(None, "reset", env.reset)
    if ok and (again.key != ep.key or _raw(again) != _raw(ep)):
        walk.breach(ep.key, "stable-successors", "two resets give different starts")
    if ep.reward or ep.done:
        walk.breach(ep.key, "start", "the episode would end before its first step")
    order, seen, queue = [], {ep.key}, deque([ep])
    while queue and len(order) < states:
        ep = queue.popleft()
        key = ep.key
        order.append(key)
        _episode_state(walk, ep, key)
        if ep.done:
            continue
        ok, actions = walk.call(key, "valid_actions", ep.valid_actions)
        for a in actions if ok else ():
            one, two = ep.branch(), ep.branch()
            ok1, _ = walk.call(key, f"step({a})", one.step, a, None)
            ok2, _ = walk.call(key, f"step({a})", two.step, a, None)
            if not (ok1 and ok2):
                continue
            if (one.key, one.reward, one.done, _raw(one)) != (two.key, two.reward, two.done, _raw(two)):
                walk.breach(key, "stable-successors", f"action {a} leads to two different states")
            if one.key not in seen:
                seen.add(one.key)
                queue.append(one)
    return order


def _raw(ep) -> bytes:
    state = getattr(ep, "state", None)
    try:
        import numpy as np

        return np.asarray(state, dtype=np.float64).tobytes()
    except (TypeError, ValueError):
        return repr(state).encode()


def _episode_signature(env, limit: int = INSTANCE_STATES) -> tuple:
    ep = env.reset()
    out = [_raw(ep)]
    for a in (env.actions * limit)[:limit]:  # one fixed walk from the start
        ep.step(a, None)
        out.append(_raw(ep))
        if ep.done:
            break
    return tuple(out)


# --- the command -------------------------------------------------------------------------------------


def _instances(walk: _Walk, env_id: str, signature: Callable) -> None:
    from gdir import registry
    from gdir.envs import build_env

    family, _, instance = registry.lookup_env(env_id)
    if family.instance is None or instance != 1:
        return
    seen: dict[tuple, int] = {}
    for s in INSTANCES:
        other = env_id if s == 1 else f"{env_id}-{family.instance.letter}{s}"
        ok, env = walk.call(None, f"build of {other}", build_env, other)
        if not ok:
            continue
        ok, sig = walk.call(None, f"walk of {other}", signature, env)
        if not ok:
            continue
        if sig in seen:
            walk.breach(None, "instances-differ", f"instance {s} is instance {seen[sig]} again ({other})")
        seen.setdefault(sig, s)


def check_env(env_id: str, states: int = 10_000) -> tuple[list[ContractError], int]:
    """``(breaches, states walked)`` of ``env_id`` (an unknown id: :class:`gdir.registry.EnvIdError`)."""
    from gdir import registry
    from gdir.envs import build_env

    registry.lookup_env(env_id)
    walk = _Walk(env_id)
    ok, env = walk.call(None, "build", build_env, env_id)
    if not ok:
        return walk.breaches, 0
    if isinstance(env, Graph):
        ok, twin = walk.call(None, "second build", build_env, env_id)
        order = _walk_graph(walk, env, twin, states) if ok else []
        _instances(walk, env_id, _graph_signature)
    else:
        order = _walk_episodes(walk, env, states)
        _instances(walk, env_id, _episode_signature)
    return walk.breaches, len(order)


def main(args) -> int:
    """Print one line per breach and exit 1, or one line that every rule holds and exit 0."""
    breaches, walked = check_env(args.env, args.states)
    for b in breaches:
        print(b)
    if breaches:
        print(f"gdir check-env: {args.env}: {len(breaches)} breach(es) in {walked} state(s) walked")
        return 1
    print(f"gdir check-env: {args.env}: every rule holds on {walked} state(s) walked")
    return 0
