"""Environment instances, random-draw counts and the seed-invariance detector (robustness study)."""

from __future__ import annotations

import numpy as np
import pytest

from gdir import experiments as ex
from gdir.envs import EnvIdError, build_env, split_instance
from gdir.evaluate import run_cell
from gdir.rng import LegacyRandom

# --- env ids --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("env_id", "base", "instance"),
    [
        ("unwalled-maze-100-l7", "unwalled-maze-100", 7),
        ("cartpole-50r-s3", "cartpole-50r", 3),
        ("cartpole-175-s21", "cartpole-175", 21),
        ("mountaincar-s2", "mountaincar", 2),
        ("mountaincar-repeat-s10", "mountaincar-repeat", 10),
        ("unwalled-maze-10", "unwalled-maze-10", 1),
        ("nim-21-k4", "nim-21-k4", 1),
        ("mountaincar-repeat", "mountaincar-repeat", 1),
    ],
)
def test_split_instance(env_id, base, instance):
    assert split_instance(env_id) == (base, instance)
    assert build_env(env_id).env_id == env_id


@pytest.mark.parametrize(
    ("bad", "says"),
    [
        ("unwalled-maze-10-l", "integer >= 2"),
        ("unwalled-maze-10-l1", "instance 1 is the paper's own"),
        ("unwalled-maze-10-l0", "integer >= 2"),
        ("unwalled-maze-10-l02", "integer >= 2"),
        ("cartpole-50-s-1", "integer >= 2"),
        ("cartpole-50-s1", "instance 1 is the paper's own"),
        ("walled-maze-10-l3", "one instance"),
        ("hanoi-3-s2", "one instance"),
        ("nim-11-l2", "one instance"),
        ("cartpole-50-l2", "-sS, not -l"),
        ("unwalled-maze-10-s2", "-lS, not -s"),
        ("unwalled-maze-3-l2", ">= 4"),
    ],
)
def test_bad_instance_ids(bad, says):
    with pytest.raises(EnvIdError) as info:
        split_instance(bad)
    assert bad in str(info.value) and says in str(info.value)


# --- unwalled maze layouts ------------------------------------------------------------------


@pytest.mark.parametrize("n", [10, 20, 100])
def test_layout_seed_changes_the_bricks_only(n):
    paper = build_env(f"unwalled-maze-{n}")
    layouts = [build_env(f"unwalled-maze-{n}-l{s}") for s in (2, 3, 21)]
    for env in layouts:
        assert env.n == n and env.step_limit == n * n
        assert len(env.bricks) == n * n // 10 == len(paper.bricks)
        assert (0, 0) not in env.bricks and (n - 1, n - 1) not in env.bricks
        assert env.bricks != paper.bricks
        assert env.reset().node == 0 and env.door == n * n - 1
    assert len({env.bricks for env in layouts}) == len(layouts)


def test_layout_seed_follows_randomstate():
    """Layout S draws each brick as free cell ``randint(#free)`` of RandomState(S)."""
    n, seed = 10, 5
    rs = np.random.RandomState(seed)
    bricks: set = set()
    for _ in range(n * n // 10):
        free = [(r, c) for r in range(n) for c in range(n) if (r, c) not in bricks and (r, c) not in ((0, 0), (9, 9))]
        bricks.add(free[rs.randint(len(free))])
    assert build_env("unwalled-maze-10-l5").bricks == frozenset(bricks)


# --- classic-control start states -------------------------------------------------------------


@pytest.mark.parametrize("env_id", ["cartpole-50", "cartpole-100r", "cartpole-175"])
def test_cartpole_start_seed_within_gymnasium_range(env_id):
    starts = [np.asarray(build_env(f"{env_id}-s{s}").reset().state) for s in range(2, 12)]
    for st in starts:
        assert st.dtype == np.float64 and st.shape == (4,)
        assert np.all(np.abs(st) <= 0.05) and np.any(st != 0)
    assert len({st.tobytes() for st in starts}) == len(starts)


@pytest.mark.parametrize("env_id", ["mountaincar", "mountaincar-repeat"])
def test_mountaincar_start_seed_within_gymnasium_range(env_id):
    starts = [np.asarray(build_env(f"{env_id}-s{s}").reset().state) for s in range(2, 12)]
    for st in starts:
        assert -0.6 <= st[0] < -0.4 and st[1] == 0.0 and st[0] != -0.5
    assert len({float(st[0]) for st in starts}) == len(starts)


def test_start_state_is_fresh_per_episode():
    env = build_env("cartpole-50-s4")
    first = env.reset()
    first.step(1, None)
    again = env.reset()
    assert again.steps == 0 and np.array_equal(again.state, build_env("cartpole-50-s4").reset().state)
    assert not np.array_equal(first.state, again.state)


def test_plain_ids_keep_their_instance():
    assert build_env("unwalled-maze-10").bricks == build_env("unwalled-maze-10").bricks
    assert np.array_equal(build_env("cartpole-50").reset().state, np.zeros(4))
    assert np.array_equal(build_env("mountaincar").reset().state, np.array([-0.5, 0.0]))


def test_instance_cells_depend_on_the_instance_module():
    plain = ex.parse_cell("cartpole-50/explore-count/replay/trial-0")
    seeded = ex.parse_cell("cartpole-50-s2/explore-count/replay/trial-0")
    maze = ex.parse_cell("unwalled-maze-10-l2/explore-count/replay/trial-0")
    assert "gdir/envs/instances.py" not in ex.cell_modules(plain)
    assert "gdir/envs/instances.py" in ex.cell_modules(seeded)
    assert ex.cell_modules(maze) == ex.cell_modules(ex.parse_cell("unwalled-maze-10/explore-count/replay/trial-0"))
    ppo = ex.parse_cell("cartpole-50/ppo-discrete/no-replay/trial-0")
    assert ex.cell_modules(ppo) == ("gdir/summary.py", "gdir/envs/classic.py", "gdir/agents/ppo.py")


# --- random draws ---------------------------------------------------------------------------


def test_draws_count_words():
    rng = LegacyRandom(7)
    assert rng.draws == 0
    rng.randint(1)  # RandomState consumes nothing for randint(1)
    assert rng.draws == 0
    rng.rand()
    assert rng.draws == 2
    rng.rand_at(10, 3)
    assert rng.draws == 22
    rng.randint(8)  # a power of two: one masked word, never rejected
    assert rng.draws == 23
    for _ in range(3000):  # across block refills (2048 words)
        rng.randint(2)
    assert rng.draws == 3023
    rng.rand_at(1500, 0)  # a refill that keeps the unread words
    assert rng.draws == 6023
    rng.seed(7)
    assert rng.draws == 0


def test_draws_count_rejections_like_randomstate():
    """randint(3) masks to 2 bits and rejects 3: the words consumed equal RandomState's."""
    ours = LegacyRandom(11)
    values = [ours.randint(3) for _ in range(1000)]
    mt = np.random.MT19937(0)
    mt._legacy_seeding(11)
    words = mt.random_raw(ours.draws).tolist()
    expected = [w & 3 for w in words if w & 3 <= 2]
    assert values == expected and ours.draws > 1000


CHEAP = {
    "invariant": "walled-maze-10/explore-count-gdir/replay/trial-0",
    "dependent": "walled-maze-10/go-explore/replay/trial-0",
}


def test_seed_invariance_detector():
    invariant = run_cell(ex.parse_cell(CHEAP["invariant"]))
    dependent = run_cell(ex.parse_cell(CHEAP["dependent"]))
    assert all(r["draws"] == 0 for r in invariant["runs_detail"]) and ex.seed_invariant(invariant)
    assert sum(r["draws"] for r in dependent["runs_detail"]) > 0 and not ex.seed_invariant(dependent)
    with pytest.raises(ValueError, match="draws"):
        ex.seed_invariant({"cell": {"id": "x"}, "runs_detail": [{"solved": True, "steps": 1, "memory": 1}]})


def test_seed_invariant_cells_do_not_change_with_the_trial():
    """The evidence behind reporting a seed-invariant cell once: another trial is identical."""
    base = run_cell(ex.parse_cell(CHEAP["invariant"]))
    other = run_cell(ex.parse_cell(CHEAP["invariant"].replace("trial-0", "trial-7")))
    assert other["runs_detail"] == base["runs_detail"]
    dep0 = run_cell(ex.parse_cell(CHEAP["dependent"]))
    dep7 = run_cell(ex.parse_cell(CHEAP["dependent"].replace("trial-0", "trial-7")))
    assert dep7["runs_detail"] != dep0["runs_detail"]


# --- the robustness grid --------------------------------------------------------------------


def test_robustness_grid_shape():
    from gdir import registry

    base = ex.robustness_base_cells()
    # the rows of Tables 8-19, 25-35, 37, 38: every table agent with replay, the agents that have
    # replay without it (245 in the paper)
    with_replay = sum(replay for _, replay in ex.AGENT_TABLES.values())
    n_replay = sum(registry.agent(a).replay for a in ex.TABLE_AGENTS)
    rows = with_replay * len(ex.TABLE_AGENTS) + (len(ex.AGENT_TABLES) - with_replay) * n_replay
    assert len(base) == rows == 245 and not any(c.random_range or c.family == "ppo" for c in base)
    cells = ex.robustness_cells(lambda c: c.agent == "random", seeds=3, instances=2)
    randoms = [c for c in base if c.agent == "random"]
    seeds = [c for c in cells if c.trial > 0]
    assert len(seeds) == 3 * len(randoms) and {c.trial for c in seeds} == {1, 2, 3}
    inst = [c for c in cells if c.trial == 0]
    with_instances = [c for c in base if ex.has_instances(c.env)]
    assert len(inst) == 2 * len(with_instances) == 2 * (3 * 17 + 8 * 11)
    numbers = {c.env: split_instance(c.env)[1] for c in inst}
    assert {n for e, n in numbers.items() if not e.startswith("unwalled-maze-100")} == {2, 3}
    # unwalled-maze-100-l2 walls the door in: the grid skips it and takes 3 and 4
    assert {n for e, n in numbers.items() if e.startswith("unwalled-maze-100")} == {3, 4}
    assert not any(c.env == "unwalled-maze-100-l2" for c in inst)
    assert not any(c.env.startswith(("walled", "hanoi", "nim")) for c in inst)


@pytest.mark.parametrize(
    ("env_id", "reachable"),
    [
        ("unwalled-maze-10", True),
        ("unwalled-maze-10-l10", False),  # the start is boxed in: no valid action at all
        ("unwalled-maze-20-l15", False),
        ("unwalled-maze-100-l2", False),
        ("unwalled-maze-100-l9", False),
        ("unwalled-maze-100-l3", True),
        ("walled-maze-4", False),  # the paper's rule leaves no path at N = 4
        ("walled-maze-10", True),
        ("hanoi-3", True),
    ],
)
def test_door_reachable(env_id, reachable):
    assert ex.door_reachable(env_id) is reachable


def test_instance_numbers_skip_unreachable_layouts():
    assert ex.instance_numbers("unwalled-maze-100", 20) == tuple([3, 4, 5, 6, 7, 8] + list(range(10, 24)))
    assert ex.skipped_instances("unwalled-maze-100", 20) == [2, 9]
    assert ex.instance_numbers("cartpole-50", 3) == (2, 3, 4) and ex.skipped_instances("cartpole-50", 3) == []
    assert ex.instance_numbers("walled-maze-10", 20) == ()
