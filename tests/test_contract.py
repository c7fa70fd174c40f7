"""The environment contract of gdir/envs/base.py (issue 23): checked inside every compute, and
walked by ``gdir check-env`` (gdir/check_env.py).

- A corridor of five cells (start 0, goal 4) is broken one rule at a time; each breach must stop
  the first episode that meets the broken state with one :class:`ContractError` naming the env,
  the state and the rule, and the well-formed corridor must run.
- The six breaches issue 23 measured, as a plugin (``tests/contract_pkg/breach_envs``): ``gdir
  run`` exits 1 with one line naming the env and the rule and writes no result; ``gdir
  check-env`` names the same rule at the same state; the healthy key-and-door plugin runs and
  passes.
- ``gdir check-env`` passes on every shipped environment (every registered family's example ids).
"""

from __future__ import annotations

import importlib
import math
import pickle
import sys

import pytest
from conftest import CONTRACT_PKG, plugin_env, readme_example, run_gdir

from gdir import registry
from gdir.check_env import check_env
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


# --- the six breaches as a plugin, through the command line ------------------------------------------

sys.path.insert(0, str(CONTRACT_PKG))
BREACHES = importlib.import_module("breach_envs").BREACHES
#: The state at which each breach shows (breach_envs): the goal, or the one state it breaks.
BREACH_STATE = {"half": 4, "two": 4, "flip": 4, "noend": 4, "minus": 2, "nan": 2}


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return tmp_path_factory.mktemp("contract-site")


@pytest.mark.parametrize("kind", sorted(BREACHES))
def test_gdir_run_refuses_a_breach_with_one_line_and_writes_nothing(kind, site, tmp_path):
    env = plugin_env(site, "breach", "keydoor")
    out = run_gdir("run", f"breach-{kind}/explore-count-gdir/replay/trial-0", cwd=tmp_path, env=env)
    assert out.returncode == 1, out.stdout + out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert f"env 'breach-{kind}'" in lines[0] and RULES[BREACHES[kind]] in lines[0]
    assert f"at state {BREACH_STATE[kind]}" in lines[0]
    assert out.stdout == ""
    assert not list(tmp_path.rglob("*.json")), "a result was written"


def test_the_well_formed_plugin_runs_and_passes_check_env(site, tmp_path):
    env = plugin_env(site, "breach", "keydoor")
    out = run_gdir("run", "keydoor-12/explore-count-gdir/replay/trial-0", cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "results" / "keydoor-12" / "explore-count-gdir" / "replay" / "trial-0.json").exists()
    out = run_gdir("check-env", "keydoor-12", cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout.startswith("gdir check-env: keydoor-12: every rule holds on 23 state(s)")


def test_gdir_check_env_prints_one_line_per_breach(site, tmp_path):
    env = plugin_env(site, "breach")
    out = run_gdir("check-env", "breach-minus", cwd=tmp_path, env=env)
    assert out.returncode == 1
    lines = out.stdout.strip().splitlines()
    assert lines == [
        "env 'breach-minus' breaks the contract at state 2: the reward is 0 or 1 (reward -1)",
        "gdir check-env: breach-minus: 1 breach(es) in 5 state(s) walked",
    ]
    out = run_gdir("check-env", "breach-nine", cwd=tmp_path, env=env)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
    assert "closest: breach-nan" in out.stderr


@pytest.fixture
def breach_family():
    module = importlib.import_module("breach_envs")
    module.register()
    yield module
    registry.unregister_env("breach")


@pytest.mark.parametrize("kind", sorted(BREACHES))
def test_check_env_and_the_compute_name_the_same_breach(kind, breach_family):
    """The walk and the in-compute check agree: one rule, one state (they cannot drift apart)."""
    breaches, walked = check_env(f"breach-{kind}")
    assert walked == 5
    assert [(b.rule, b.state) for b in breaches] == [(BREACHES[kind], BREACH_STATE[kind])]
    with pytest.raises(ContractError) as info:
        walk(breach_family.Breach(kind))
    assert (info.value.rule, info.value.state) == (BREACHES[kind], BREACH_STATE[kind])


class Shuffled(Corridor):
    """Successors in another order on every call: only the walk sees it (the compute caches them)."""

    def _successors(self, x):
        self.calls += 1
        succ = super()._successors(x)
        return succ[::-1] if self.calls % 2 else succ


class Twins(Corridor):
    """Instances that are all the same corridor."""


def test_check_env_sees_unstable_successors_and_equal_instances():
    from gdir.registry import EnvFamily, InstanceSuffix

    for name, cls in (("shuffled", Shuffled), ("twins", Twins)):
        registry.register_env(
            EnvFamily(
                name=name,
                pattern=name,
                parse=lambda e, name=name: () if e == name else None,
                build=lambda params, instance, cls=cls: cls(),
                kind="discrete",
                label=name,
                gdir="-",
                modules=(),
                instance=InstanceSuffix("s", "nothing") if cls is Twins else None,
            )
        )
    try:
        breaches, _ = check_env("shuffled")
        assert {b.rule for b in breaches} == {"stable-successors"}
        breaches, _ = check_env("twins")
        assert [(b.rule, b.detail) for b in breaches] == [
            ("instances-differ", "instance 2 is instance 1 again (twins-s2)"),
            ("instances-differ", "instance 3 is instance 1 again (twins-s3)"),
        ]
    finally:
        registry.unregister_env("shuffled")
        registry.unregister_env("twins")


# --- every shipped environment passes ----------------------------------------------------------------

#: States walked per shipped environment: every state of the small ones, the start's neighbourhood
#: of the large ones (a full walk of maze 100 or Acrobot takes seconds to minutes).
SHIPPED_STATES = 300


def _shipped() -> list[str]:
    return [e for f in registry.env_families(plugins=True) for e in f.examples]


@pytest.mark.parametrize("env_id", _shipped())
def test_every_shipped_environment_passes_check_env(env_id):
    breaches, walked = check_env(env_id, SHIPPED_STATES)
    assert breaches == []
    assert walked >= min(SHIPPED_STATES, 12)


# --- the README's example --------------------------------------------------------------------------


def test_the_readme_example_passes_check_env(tmp_path):
    module = readme_example(tmp_path, "# my_envs/corridor.py")
    sys.path.insert(0, str(tmp_path))
    try:
        module.register()
        assert check_env("corridor-10") == ([], 10)
    finally:
        sys.path.remove(str(tmp_path))
        registry.unregister_env("corridor")
        for name in [m for m in sys.modules if m == "my_envs" or m.startswith("my_envs.")]:
            del sys.modules[name]
