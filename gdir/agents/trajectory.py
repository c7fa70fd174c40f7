"""Action trajectories as persistent linked lists.

A trajectory is ``None`` (empty) or ``(parent, action)``.  Appending is O(1) and never changes
an existing trajectory, so an archive entry can hold "a copy of the run's list plus one action"
without copying anything: the run's later appends build new nodes and leave the entry alone.
"""

from __future__ import annotations

Trajectory = tuple["Trajectory", int] | None


def to_list(node: Trajectory) -> list[int]:
    """The actions of a trajectory, first to last."""
    out = []
    while node is not None:
        node, action = node
        out.append(action)
    out.reverse()
    return out


def from_list(actions) -> Trajectory:
    node = None
    for a in actions:
        node = (node, a)
    return node
