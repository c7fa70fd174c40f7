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
    shared = fidelity.replay_shared_lists
    one_behind = fidelity.preplay_one_behind
    act = agent.act
    remembered = []
    actions: Trajectory = None
    for a in trajectory:
        if shared:  # the replay pass will see the final lists, not these
            remembered.append(ep.branch())
        else:
            remembered.append((ep.branch(), actions, None if counts is None else counts.copy()))
        ep.step(a, rng)
        if counts is not None:
            counts[ep.key] += 1
        if one_behind:
            act(ep, actions, counts, True, rng)
            actions = (actions, a)
        else:
            actions = (actions, a)
            act(ep, actions, counts, True, rng)
    if shared:
        for before in reversed(remembered):
            act(before, actions, counts, True, rng)
    else:
        for before, acts_then, counts_then in reversed(remembered):
            act(before, acts_then, counts_then, True, rng)
