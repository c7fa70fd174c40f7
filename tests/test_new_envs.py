"""Environments the paper never tried, registered through gdir's own entry points (pyproject.toml).

- The entry points: gdir's ``pyproject.toml`` declares them in ``gdir.envs``; loading them as
  the registry loads any plugin registers the families whose ids begin with each entry point's
  name, and changes no paper cell's code hash.
- The adapter (:mod:`gdir.envs.gym_graph`): against a reference that deep-copies the whole
  gymnasium environment at every state (never the adapter's read/write), breadth first over
  the reachable states: the same valid actions, outcomes, rewards and ends; one real
  ``env.step`` per new state-action pair, counted.
- The discrete contract of :mod:`gdir.envs.base` (``tests/test_envs.py``) on every new
  discrete id, and the classic contract (``tests/test_classic.py``) on Acrobot, against deep copies.
- A cell of each environment through ``gdir run``.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
import tomllib
from collections import deque
from importlib.metadata import EntryPoint
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO, checkout_env, shipped_limits_lifted
from test_envs import reachable, snapshot

from gdir import registry
from gdir.rng import LegacyRandom

pytest.importorskip("minigrid")
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::UserWarning")

ENTRY_POINTS = {
    "acrobot": "gdir.envs.acrobot:register",
    "frozenlake": "gdir.envs.frozenlake:register",
    "minigrid": "gdir.envs.minigrid_envs:register",
}
FAMILIES = {
    "acrobot": ("acrobot",),
    "frozenlake": ("frozenlake",),
    "minigrid": ("minigrid-doorkey", "minigrid-fourrooms", "minigrid-multiroom"),
}
DISCRETE = (
    "minigrid-doorkey-5x5",
    "minigrid-doorkey-8x8",
    "minigrid-doorkey-8x8-l2",
    "minigrid-multiroom-n2-s4",
    "minigrid-multiroom-n2-s4-l3",
    "frozenlake-4x4",
    "frozenlake-8x8",
    "frozenlake-8x8-l5",
)
#: The reference's deep-copy walk is slow (milliseconds a copy): the smaller layouts only.
REFERENCE_IDS = ("minigrid-doorkey-5x5", "minigrid-multiroom-n2-s4", "frozenlake-8x8", "frozenlake-8x8-l5")
#: Written down from the packages' documentation, not read from gdir.
STEP_LIMITS = {
    "minigrid-doorkey-8x8": 640,
    "minigrid-fourrooms": 100,
    "minigrid-multiroom-n4-s5": 80,
    "minigrid-multiroom-n2-s4": 40,
    "frozenlake-8x8": 200,
    "frozenlake-4x4": 100,
    "acrobot": 500,
}
GYM_IDS = {
    "minigrid-doorkey-5x5": ("MiniGrid-DoorKey-5x5-v0", {}),
    "minigrid-doorkey-8x8": ("MiniGrid-DoorKey-8x8-v0", {}),
    "minigrid-multiroom-n2-s4": ("MiniGrid-MultiRoom-N2-S4-v0", {}),
    "frozenlake-8x8": ("FrozenLake8x8-v1", {"is_slippery": False}),
}


def _pyproject_entry_points() -> dict[str, str]:
    doc = tomllib.loads((REPO / "pyproject.toml").read_text())
    return doc["project"]["entry-points"][registry.ENTRY_POINT_GROUP]


@pytest.fixture(scope="module", autouse=True)
def plugins():
    """gdir's own entry points, loaded as the registry loads an installed one; forgotten afterwards."""
    eps = [EntryPoint(name, value, registry.ENTRY_POINT_GROUP) for name, value in _pyproject_entry_points().items()]
    fresh = [ep for ep in eps if ep.name not in registry._LOADED_PLUGINS]
    for ep in fresh:
        registry._load_plugin(ep)
    yield
    for ep in fresh:
        for name in FAMILIES[ep.name]:
            registry.unregister_env(name)
        registry._LOADED_PLUGINS.discard(ep.name)


def make(env_id):
    """A fresh environment (``make_env`` caches one per id, with its graph already explored)."""
    from gdir.envs import build_env

    return build_env(env_id)


# --- registration -----------------------------------------------------------------------------


def test_pyproject_declares_the_entry_points_and_each_registers_its_prefix():
    assert _pyproject_entry_points() == ENTRY_POINTS
    for name, families in FAMILIES.items():
        for fam in families:
            family = registry.env_family(fam)
            assert family.source == f"plugin {name} ({ENTRY_POINTS[name]})"
            assert fam == name or fam.startswith(name + "-")
            for example in family.examples:
                assert registry.lookup_env(example)[0] is family


def test_ids_and_errors():
    assert registry.lookup_env("minigrid-doorkey-8x8-l7")[1:] == ((8,), 7)
    assert registry.lookup_env("minigrid-multiroom-n4-s5-l2")[1:] == ((4, 5), 2)
    assert registry.lookup_env("acrobot-s3")[1:] == ((), 3)
    for bad, says in (
        ("minigrid-doorkey-7x7", "DoorKey comes in 5x5, 6x6, 8x8, 16x16"),
        ("minigrid-multiroom-n3-s5", "MultiRoom comes as n2-s4, n4-s5"),
        ("frozenlake-8x8-s2", "the instance suffix of 'frozenlake-8x8' is -lS"),
        ("minigrid-fourrooms-l1", "instance 1 is the paper's own"),
    ):
        with pytest.raises(registry.EnvIdError, match=says):
            registry.lookup_env(bad)


def test_registering_changes_no_paper_cells_code_hash():
    """In a fresh process: paper cells' code hashes and modules before and after every entry point loads."""
    cells = [
        "walled-maze-10/explore-count-gdir/replay/trial-0",
        "unwalled-maze-20-l3/go-explore/replay/trial-0",
        "hanoi-3/q-test/no-replay/trial-0",
        "nim-11/random/no-replay/trial-0",
        "cartpole-50-s2/explore-count-gdir/replay/trial-0",
        "mountaincar-repeat/go-explore-count/replay/trial-0",
        "cartpole-100/ppo-continuous/no-replay/trial-0",
    ]
    code = f"""
import json
from importlib.metadata import EntryPoint
from gdir import registry
from gdir.cell import cell_modules, code_hash, parse_cell
cells = {cells!r}
def hashes():
    return {{c: [code_hash(parse_cell(c)), list(cell_modules(parse_cell(c)))] for c in cells}}
before = hashes()
for name, value in {ENTRY_POINTS!r}.items():
    registry._load_plugin(EntryPoint(name, value, registry.ENTRY_POINT_GROUP))
registry._clear_caches()
after = hashes()
print(json.dumps([before, after, sorted(registry.sources())]))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=checkout_env(), timeout=300)
    assert out.returncode == 0, out.stderr
    before, after, names = json.loads(out.stdout)
    assert before == after
    assert {"minigrid-doorkey", "frozenlake", "acrobot"} <= set(names)
    assert not any("gym_graph" in m or "minigrid" in m for _, mods in after.values() for m in mods)


# --- the adapter against deep copies of the real environment --------------------------------------


def _truth(env_id, u):
    """The environment's state read independently of the adapter: every grid cell's encoding."""
    if env_id.startswith("frozenlake"):
        return int(u.s)
    carrying = None if u.carrying is None else u.carrying.encode()
    return (tuple(int(v) for v in u.agent_pos), int(u.agent_dir), carrying, u.grid.encode().tobytes())


@pytest.mark.parametrize("env_id", REFERENCE_IDS)
def test_adapter_equals_deep_copies_of_the_environment(env_id):
    """Breadth first over the reachable states with a deep copy of the real environment kept at
    each: the adapter's valid actions are those that change the state, its next states, goals and
    ends are the copy's after ``env.step``, and its nodes and the true states are in bijection."""
    env = make(env_id)
    gym_env = env.gym.unwrapped
    ref = copy.deepcopy(gym_env)
    start = env.reset()
    node_of, truth_of = {}, {}

    def same(node, truth):
        assert node_of.setdefault(truth, node) == node and truth_of.setdefault(node, truth) == truth

    same(start.node, _truth(env_id, ref))
    queue, seen = deque([(start, ref)]), {start.node}
    while queue:
        ep, ref = queue.popleft()
        if ep.done:
            continue
        valid = []
        for a in env.actions:
            r = copy.deepcopy(ref)
            _, reward, terminated, truncated, _ = r.step(a)
            assert not truncated
            truth = _truth(env_id, r)
            if truth == _truth(env_id, ref):
                continue
            valid.append(a)
            nxt = ep.branch()
            nxt.step(a, None)
            same(nxt.node, truth)
            assert (nxt.reward, nxt.done) == (int(reward > 0), terminated), f"{env_id} {ep.node} action {a}"
            if nxt.node not in seen:
                seen.add(nxt.node)
                queue.append((nxt, r))
        assert ep.valid_actions() == tuple(valid), f"{env_id} state {ep.node}"
    assert len(seen) > 10


def _counting(env):
    calls = []
    real = env.unwrapped.step

    def step(action):
        calls.append(action)
        return real(action)

    env.unwrapped.step = step
    return calls


@pytest.mark.parametrize("env_id", ["minigrid-doorkey-8x8", "minigrid-multiroom-n2-s4", "frozenlake-8x8"])
def test_one_env_step_per_new_state_action_pair(env_id):
    env = make(env_id)
    calls = _counting(env)
    # random walks with the lookahead at every step (what the agents do), twice over
    rng = LegacyRandom(3)
    for _ in range(20):
        ep = env.reset()
        while not ep.done and ep.steps < env.step_limit:
            ep.lookahead()
            ep.step(rng.randint(8), rng)
    walked = len(calls)
    expanded = [n for n in env._succ if not env.terminal_of(n)]
    assert walked == env.env_steps == len(env.actions) * len(expanded)
    # every reachable pair once; a second walk over all of them steps nothing
    pairs = env.pairs()
    assert len(calls) == env.env_steps == pairs
    assert env.pairs() == pairs and len(calls) == pairs
    for ep in reachable(env, 10**6):
        ep.lookahead()
    assert len(calls) == pairs
    # no deep copy: the graph holds one gymnasium environment
    assert walked > 0 and pairs >= walked


# --- the discrete contract -----------------------------------------------------------------------


@pytest.mark.parametrize("env_id", DISCRETE)
def test_discrete_contract(env_id):
    """``tests/test_envs.py``'s contract, where the semantics of a step is the reference test's above."""
    env = make(env_id)
    start = env.reset()
    assert (start.steps, start.reward, start.done) == (0, 0, False)
    assert env.reset() is not start and env.sticky is False
    rng, twin = LegacyRandom(17), LegacyRandom(17)
    for ep in reachable(env):
        before = snapshot(ep)
        valid = ep.valid_actions()
        assert isinstance(valid, tuple) and list(valid) == sorted(set(valid)) and set(valid) <= set(env.actions)
        hash(ep.key)
        assert ep.branch().key == ep.key
        look = ep.lookahead()
        assert tuple(o[0] for o in look) == valid
        for a, nkey, nrew, ngdir, _ in look:
            nxt = ep.branch()
            nxt.step(a, None)
            assert (nkey, nrew, ngdir) == (nxt.key, nxt.reward, nxt.intrinsic())
        assert snapshot(ep) == before
        for a in valid:
            b = ep.branch()
            b.step(a, None)
            assert snapshot(ep) == before
            assert snapshot(b) == before if ep.done else b.steps == ep.steps + 1
            again = ep.branch()
            again.step(a, None)
            assert snapshot(again) == snapshot(b)
            ep.branch().step(a, rng)
            assert rng.rand() == twin.rand()
        for bad in (-1, 4, 6, 7):
            if bad in valid or ep.done:
                continue
            got, want = ep.branch(), ep.branch()
            got.step(bad, rng)
            want.step(valid[twin.randint(len(valid))], None)
            assert snapshot(got) == snapshot(want)
            assert rng.rand() == twin.rand()
        g = ep.intrinsic()
        assert -1.0 <= g <= 0.0 and (g == 0.0) == (ep.reward == 1)


@pytest.mark.parametrize("env_id", DISCRETE)
def test_random_walk_is_deterministic_across_builds(env_id):
    def walk():
        env = make(env_id)
        chooser, rng = LegacyRandom(123), LegacyRandom(5)
        ep, trace = env.reset(), []
        for _ in range(env.step_limit + 5):
            ep.step(chooser.randint(8) - 1, rng)
            trace.append(snapshot(ep))
        return trace

    assert walk() == walk()


def test_instances_vary_the_layout_and_instance_1_is_seed_1():
    from gdir.envs.base import shortest_path

    one, two = make("minigrid-doorkey-8x8"), make("minigrid-doorkey-8x8-l2")
    assert (one.seed, two.seed) == (1, 2)
    assert (one.start, one.goal) != (two.start, two.goal)
    import gymnasium as gym

    ref = gym.make("MiniGrid-DoorKey-8x8-v0").unwrapped
    ref.reset(seed=1)
    assert one.start[:3] == (*map(int, ref.agent_pos), ref.agent_dir)
    lakes = [make(e).desc for e in ("frozenlake-8x8", "frozenlake-8x8-l2", "frozenlake-8x8-l3")]
    assert len(set(lakes)) == 3
    for env_id in ("minigrid-doorkey-8x8", "minigrid-fourrooms", "minigrid-multiroom-n4-s5", "frozenlake-8x8"):
        assert shortest_path(make(env_id)) is not None


@pytest.mark.parametrize("env_id", sorted(STEP_LIMITS))
def test_step_limits_and_metadata(env_id):
    env = make(env_id)
    assert env.step_limit == STEP_LIMITS[env_id]
    info = env.info()
    assert info.max_timestep == str(STEP_LIMITS[env_id])
    assert all(isinstance(v, str) and v for v in vars(info).values())


def test_doorkey_gdir_is_deceptive():
    """On the shortest path of DoorKey 8x8 the guide gets worse before the door: the key lies away from the goal."""
    from gdir.envs.base import shortest_path

    env = make("minigrid-doorkey-8x8")
    gdir = [env.gdir_of(n) for n in shortest_path(env)]
    assert gdir[-1] == 0.0
    assert any(b < a for a, b in zip(gdir, gdir[1:]))


# --- Acrobot: the classic contract against deep copies ------------------------------------------------


def test_acrobot_equals_deep_copies_of_gymnasium():
    """Seeded action sequences with lookahead branches, each against a deep copy of ``Acrobot-v1``
    stepped the same way: bitwise-equal float64 states, keys, rewards and ends."""
    import gymnasium as gym

    env = make("acrobot")
    ref = gym.make("Acrobot-v1")
    ref.reset(seed=0)
    ref.unwrapped.state = np.zeros(4)
    bins = np.array((0.1, 0.1, 0.2, 0.2))
    gen = np.random.default_rng(7)
    solved = 0
    for _ in range(4):
        ep, r = env.reset(), copy.deepcopy(ref)
        while not ep.done:
            for a in (0, 1, 2):
                b, rb = ep.branch(), copy.deepcopy(r)
                b.step(a, None)
                _, _, term, trunc, _ = rb.step(a)
                assert np.array_equal(b.state, rb.unwrapped.state)
                assert b.done == (term or trunc) and b.reward == int(term)
                assert b.key == np.clip(rb.unwrapped.state // bins, -150, 150).tobytes()
                s = rb.unwrapped.state
                assert b.intrinsic() == -np.cos(s[0]) - np.cos(s[1] + s[0]) - 1
            # a swinging policy: torque with the second link's velocity, now and then at random
            a = int(gen.integers(3)) if gen.random() < 0.2 else (2 if ep.state[3] >= 0 else 0)
            ep.step(a, None)
            _, _, term, trunc, _ = r.step(a)
            assert np.array_equal(ep.state, r.unwrapped.state) and ep.done == (term or trunc)
            solved += ep.reward
        assert ep.steps <= 500
    assert solved == 4


def test_acrobot_episode_contract():
    import gymnasium as gym

    env = make("acrobot")
    ep = env.reset()
    assert ep.valid_actions() == (0, 1, 2) and np.array_equal(ep.state, np.zeros(4)) and ep.intrinsic() == -3.0
    look = ep.lookahead()
    assert [o[0] for o in look] == [0, 1, 2]
    rng, twin = LegacyRandom(4), LegacyRandom(4)
    got, want = ep.branch(), ep.branch()
    got.step(7, rng)
    want.step((0, 1, 2)[twin.randint(3)], None)
    assert np.array_equal(got.state, want.state) and rng.rand() == twin.rand()
    while not ep.done:
        ep.step(1, None)
    assert (ep.steps, ep.reward) == (500, 0)  # no torque: it never swings up
    frozen = (ep.state.copy(), ep.steps)
    ep.step(0, None)
    assert np.array_equal(ep.state, frozen[0]) and ep.steps == frozen[1]
    other = make("acrobot-s3").reset()
    g = gym.make("Acrobot-v1")
    g.reset(seed=3)
    assert np.array_equal(other.state, np.asarray(g.unwrapped.state, dtype=np.float64))


# --- cells through gdir run ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def entry_point_site(tmp_path_factory) -> Path:
    """A ``gdir`` distribution record carrying pyproject.toml's entry points, first on the path of
    the ``gdir run`` processes (as ``pip install -e .`` of this checkout would write it)."""
    site = tmp_path_factory.mktemp("gdir-entry-points")
    info = site / "gdir-0.1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: gdir\nVersion: 0.1.0\n")
    lines = [f"{k} = {v}" for k, v in _pyproject_entry_points().items()]
    (info / "entry_points.txt").write_text(f"[{registry.ENTRY_POINT_GROUP}]\n" + "\n".join(lines) + "\n")
    return site


@pytest.mark.parametrize(
    "cid",
    [
        "minigrid-doorkey-8x8/explore-count-gdir/replay/trial-0",
        "minigrid-fourrooms-l2/q-train/no-replay/trial-0",
        "minigrid-multiroom-n4-s5/go-explore/replay/trial-0",
        "frozenlake-8x8/go-explore-count-gdir/replay/trial-1",
        "acrobot/explore-count-gdir/replay/trial-0",
    ],
)
def test_a_cell_runs_through_gdir_run(cid, entry_point_site, tmp_path):
    env = checkout_env()
    env["PYTHONPATH"] = env["PYTHONPATH"] + ":" + str(entry_point_site)
    out_path = tmp_path / "results" / (cid + ".json")
    out = subprocess.run(
        [sys.executable, "-m", "gdir.cli", "run", cid, "--runs", "3", "--out", str(out_path)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    doc = json.loads(out_path.read_text())
    assert doc["cell"]["id"] == cid and doc["summary"]["runs"] == 3
    from gdir.cell import cell_modules, code_hash, parse_cell

    cell = parse_cell(cid)
    assert doc["provenance"]["code_hash"] == code_hash(cell)
    own = registry.lookup_env(cell.env)[0].modules
    assert set(own) <= set(cell_modules(cell))


@pytest.mark.integration
def test_the_workflow_with_the_new_envs_plans_no_paper_cell(entry_point_site, tmp_path):
    """``snakemake -n all`` with the new envs in ``extra_envs`` plans exactly the paper cells it
    plans without them (none, once results are current): their registration touches no paper
    cell's code hash (as ``tests/test_registry_plugin.py`` shows for a user's package)."""
    from test_workflow import SNAKEMAKE, _copy_project, _planned_cells, _results_complete

    if not Path(SNAKEMAKE).exists() or not _results_complete():
        pytest.skip("snakemake or a committed result of every cell is missing")
    (tmp_path / "project").mkdir()
    project = _copy_project(tmp_path / "project")

    def planned(extra: list[str]) -> set[str]:
        env = {
            "PYTHONPATH": f"{project}:{entry_point_site}",
            "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin",
        }
        env["HOME"] = str(project)
        args = [SNAKEMAKE, "-n", "all", "--config", f"extra_envs=[{','.join(extra)}]", shipped_limits_lifted()]
        out = subprocess.run(args, cwd=project, capture_output=True, text=True, env=env, timeout=900)
        assert out.returncode == 0, out.stdout + out.stderr
        return _planned_cells(out.stdout + out.stderr, project)

    new = tuple(ENTRY_POINTS)
    without = planned([])
    assert {
        c for c in planned(["minigrid-doorkey-8x8", "frozenlake-8x8", "acrobot"]) if not c.startswith(new)
    } == without
    assert not any(c.startswith(new) for c in without)
