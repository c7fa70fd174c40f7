"""Hippocampal replay (Section 3, Algorithm 3 as run).

Pre-play walks the solving trajectory forward from a fresh start, calling the agent in replay
mode on every state reached; replay then calls it again on every state before each action, in
reverse order.  Replay mode resets the visit (and selection) counts of the entry and lets the
intrinsic value of the goal propagate back along the path, discounted by 0.99 per step.
"""

from __future__ import annotations

from collections import Counter

from gdir.agents.trajectory import Trajectory
from gdir.fidelity import Fidelity


def hippocampal_replay(agent, env, trajectory: list[int], rng, fidelity: Fidelity, repeated: bool) -> None:
    """Replay ``trajectory`` into ``agent``'s archive (Algorithm 3)."""
    ep = env.reset()
    counts: Counter | None = Counter({ep.key: 1}) if repeated else None
    remembered: list[tuple[object, Trajectory, Counter | None]] = []
    actions: Trajectory = None
    one_behind = fidelity.preplay_one_behind
    for a in trajectory:
        remembered.append(
            (ep.branch(), actions, counts.copy() if counts is not None and not fidelity.replay_shared_lists else counts)
        )
        ep.step(a, rng)
        if counts is not None:
            counts[ep.key] += 1
        if one_behind:
            agent.act(ep, actions, counts, True, rng)
            actions = (actions, a)
        else:
            actions = (actions, a)
            agent.act(ep, actions, counts, True, rng)
    shared = fidelity.replay_shared_lists
    for before, acts_then, counts_then in reversed(remembered):
        if shared:
            agent.act(before, actions, counts, True, rng)
        else:
            agent.act(before, acts_then, counts_then, True, rng)
