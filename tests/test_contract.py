"""The environment contract of gdir/envs/base.py, checked inside every compute (issue 23).

A corridor of five cells (start 0, goal 4) is broken one rule at a time; each breach must stop
the first episode that meets the broken state with one :class:`ContractError` naming the env,
the state and the rule, and the well-formed corridor must run.
"""

from __future__ import annotations

import math
import pickle

import pytest

from gdir.envs.base import RULES, ContractError, Graph


class Corridor(Graph):
    """Cells 0..4, actions 0 (left) and 1 (right); ``breach`` names the rule it breaks."""

    def __init__(self, breach: str = "") -> None:
        super().__init__()
        self.breach_kind = breach
        self.start = 0
        self.step_limit = {"zero-limit": 0, "float-limit": 20.0}.get(breach, 20)
        self.env_id = f"corridor-{breach or 'ok'}"
        self.calls = 0

    def _successors(self, x):
        return tuple((a, y) for a, y in ((0, x - 1), (1, x + 1)) if 0 <= y < 5)

    def goal_of(self, x):
        kind = self.breach_kind
        if kind == "goal-start" and x == 0:
            return 1
        if kind == "minus-one" and x == 2:
            return -1
        if x != 4:
            return 0
        if kind == "alternating":
            self.calls += 1
            return self.calls % 2
        return {"half": 0.5, "two": 2}.get(kind, 1)

    def terminal_of(self, x) -> bool:
        if self.breach_kind == "no-end":
            return False
        return super().terminal_of(x)

    def gdir_of(self, x) -> float:
        if self.breach_kind == "nan" and x == 3:
            return math.nan
        if self.breach_kind == "inf" and x == 1:
            return -math.inf
        return -(4 - x) / 4


def walk(graph: Graph) -> tuple:
    """Step right to the goal, asking the lookahead at each state, as the agents do."""
    ep = graph.reset()
    while not ep.done and ep.steps < graph.step_limit:
        ep.lookahead()
        ep.step(1, None)
    return ep.reward, ep.done, ep.steps


def test_well_formed_corridor_runs():
    assert walk(Corridor()) == (1, True, 4)


@pytest.mark.parametrize(
    ("breach", "rule", "state"),
    [
        ("half", "reward", 4),
        ("two", "reward", 4),
        ("minus-one", "reward", 2),
        ("alternating", "stable-reward", 4),
        ("no-end", "goal-ends", 4),
        ("nan", "gdir-finite", 3),
        ("inf", "gdir-finite", 1),
        ("goal-start", "start", 0),
        ("zero-limit", "step-limit", None),
        ("float-limit", "step-limit", None),
    ],
)
def test_breach_stops_the_first_episode(breach, rule, state):
    with pytest.raises(ContractError) as info:
        walk(Corridor(breach))
    err = info.value
    assert (err.env, err.rule, err.state) == (f"corridor-{breach}", rule, state)
    text = str(err)
    assert "\n" not in text
    assert f"corridor-{breach}" in text and RULES[rule] in text
    assert (state is None) == ("at state" not in text)
    again = pickle.loads(pickle.dumps(err))  # crosses a process boundary intact
    assert (again.env, again.state, again.rule, str(again)) == (err.env, err.state, err.rule, text)


def test_each_state_is_checked_once():
    """The check runs on a state's first visit only: a second episode checks nothing."""
    graph = Corridor()
    checked = []
    check_state = graph.check_state
    graph.check_state = lambda x: checked.append(x) or check_state(x)
    walk(graph)
    assert sorted(checked) == [0, 1, 2, 3, 4]
    graph.check_state = lambda x: pytest.fail(f"state {x} checked again")
    graph.check_start = lambda: pytest.fail("start checked again")
    assert walk(graph) == (1, True, 4)
