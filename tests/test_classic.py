"""Cart Pole and Mountain Car (``gdir.envs.classic``) against gymnasium itself.

- Branching equivalence: our field-copy ``branch()`` + ``step()`` (one shared gymnasium env per
  environment, seven fields per episode) against a reference that deep-copies a *whole*
  gymnasium env, over long seeded action sequences with branches taken at random points and
  stepped interleaved with the original: bitwise-equal float64 state, keys, rewards, done
  flags and step counters, step for step.
- The episode contract (reset, valid actions, lookahead, done, success, repeated actions,
  intrinsic reward, keys) and gymnasium's ``check_env`` on the SB3-facing env.
- The exact Cart Pole 50 subset: computed cells against the committed results, the authors'
  notebook traces and published Table 30.
"""

from __future__ import annotations

import copy
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from synthetic import with_provenance

gym = pytest.importorskip("gymnasium")

from conftest import TRACES, require_file

from gdir.envs import build_env

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::UserWarning")

CARTPOLE_BINS = (0.01, 0.001, 0.01, 0.001)
MOUNTAINCAR_BINS = (0.01, 0.001)
MOUNTAINCAR_REPEAT_BINS = (0.01, 0.01)

#: What the reference needs to know about each env id, written down independently of gdir.
SPECS = {
    "cartpole-50": {
        "gym_id": "CartPole-v0",
        "start": (0.0, 0.0, 0.0, 0.0),
        "bins": CARTPOLE_BINS,
        "cap": 42,
        "repeat": 1,
        "goal": 50,
        "actions": (0, 1),
    },
    "cartpole-100r": {
        "gym_id": "CartPole-v0",
        "start": (0.0, 0.0, 0.0, 0.0),
        "bins": CARTPOLE_BINS,
        "cap": 42,
        "repeat": 1,
        "goal": 100,
        "actions": (0, 1),
    },
    "mountaincar": {
        "gym_id": "MountainCar-v0",
        "start": (-0.5, 0.0),
        "bins": MOUNTAINCAR_BINS,
        "cap": 50,
        "repeat": 1,
        "goal": None,
        "actions": (0, 1, 2),
    },
    "mountaincar-repeat": {
        "gym_id": "MountainCar-v0",
        "start": (-0.5, 0.0),
        "bins": MOUNTAINCAR_REPEAT_BINS,
        "cap": 50,
        "repeat": 10,
        "goal": None,
        "actions": (0, 1, 2),
    },
}


def gym_start(family: str, seed: int) -> tuple:
    """The start state of gymnasium's ``reset(seed=seed)``, computed without gymnasium.

    gymnasium seeds ``np.random.Generator(PCG64(SeedSequence(seed)))``; Cart Pole draws four
    values uniform in [-0.05, 0.05), Mountain Car a position uniform in [-0.6, -0.4) and
    velocity 0.
    """
    g = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
    if family == "cartpole":
        return tuple(float(v) for v in g.uniform(-0.05, 0.05, size=(4,)))
    return (float(g.uniform(-0.6, -0.4)), 0.0)


# Other instances (the robustness study): the paper's environment from another start state.
SPECS["cartpole-50-s3"] = {**SPECS["cartpole-50"], "start": gym_start("cartpole", 3)}
SPECS["mountaincar-repeat-s2"] = {**SPECS["mountaincar-repeat"], "start": gym_start("mountaincar", 2)}
ENV_IDS = tuple(SPECS)


def is_cartpole(spec) -> bool:
    return spec["gym_id"].startswith("CartPole")


def ref_key(spec, state) -> bytes:
    """The key rule of the reference semantics, written out here on its own."""
    binned = np.clip(np.asarray(state, dtype=np.float64) // np.array(spec["bins"]), -spec["cap"], spec["cap"])
    return binned.tobytes()


def ref_intrinsic(spec, state) -> float:
    s = np.asarray(state, dtype=np.float64)
    if is_cartpole(spec):
        return -0.5 * abs(s[0]) / 2.4 - 0.5 * abs(s[2]) / 0.2095
    return s[0] - 0.5


class RefEpisode:
    """A whole gymnasium env (wrapper stack and all); branching deep-copies it."""

    def __init__(self, spec) -> None:
        self.spec = spec
        self.env = gym.make(spec["gym_id"])
        self.reset()

    def reset(self) -> RefEpisode:
        self.env.reset(seed=0)
        self.env.unwrapped.state = np.array(self.spec["start"], dtype=np.float64)
        self.steps = 0
        self.reward = 0
        self.done = False
        return self

    @property
    def state(self) -> np.ndarray:
        return np.asarray(self.env.unwrapped.state)

    def branch(self) -> RefEpisode:
        return copy.deepcopy(self)

    def step(self, action: int) -> None:
        if self.done:
            return
        terminated = truncated = False
        for _ in range(self.spec["repeat"]):
            _, _, terminated, truncated, _ = self.env.step(int(action))
        self.steps += self.spec["repeat"]
        if terminated or truncated:  # the flags of the *last* inner step
            self.done = True
            if is_cartpole(self.spec):
                self.reward = 1 if self.steps > self.spec["goal"] else 0
            else:
                self.reward = 1 if float(self.state[0]) >= 0.5 else 0


def assert_same(ours, ref: RefEpisode, where: str) -> None:
    so, sr = np.asarray(ours.state), ref.state
    assert so.dtype == np.float64 and sr.dtype == np.float64, where
    assert so.tobytes() == sr.tobytes(), f"{where}: state {so!r} != {sr!r}"
    assert np.array_equal(so, sr), where
    assert ours.key == ref_key(ref.spec, sr), f"{where}: key"
    assert (ours.steps, ours.reward, ours.done) == (ref.steps, ref.reward, ref.done), where
    assert ours.intrinsic() == ref_intrinsic(ref.spec, sr), f"{where}: intrinsic"


def heuristic(spec, state) -> int:
    """A policy that survives (Cart Pole) or reaches the flag (Mountain Car), to cover success."""
    s = np.asarray(state, dtype=np.float64)
    if is_cartpole(spec):
        return int(s[2] + 0.5 * s[3] > 0)
    return 2 if s[1] >= 0 else 0


def choose(spec, rng: np.random.Generator, state, p_random: float) -> int:
    if rng.random() < p_random:
        return int(rng.choice(spec["actions"]))
    return heuristic(spec, state)


def run_equivalence(env_id: str, seed: int, n_actions: int, p_random: float) -> Counter_:
    """Step an original episode and its branches interleaved, each beside its deep-copied twin.

    At every tick one live episode (the original half of the time) is stepped with a seeded
    action; before that, every action is tried on a branch of it (the one-step lookahead);
    now and then a branch is taken off it and kept alive for a random number of its own steps.
    After each tick *every* live episode is compared with its reference.
    """
    spec = SPECS[env_id]
    env = build_env(env_id)
    rng = np.random.default_rng([seed, ENV_IDS.index(env_id)])
    pairs = [[env.reset(), RefEpisode(spec), None]]  # pairs[0] is the original; [ours, ref, life]
    stats = Counter_()
    for t in range(n_actions):
        i = 0 if (len(pairs) == 1 or rng.random() < 0.5) else int(rng.integers(1, len(pairs)))
        ours, ref, _ = pairs[i]
        where = f"{env_id} seq {seed} tick {t} episode {i}"
        if rng.random() < 0.1 and len(pairs) < 6:  # branch off at a random point
            pairs.append([ours.branch(), ref.branch(), int(rng.integers(1, 80))])
            stats["branches"] += 1
        for a in spec["actions"]:  # the one-step lookahead branches
            b, rb = ours.branch(), ref.branch()
            b.step(a, None)
            rb.step(a)
            assert_same(b, rb, f"{where} lookahead {a}")
        a = choose(spec, rng, ours.state, p_random)
        ours.step(a, None)
        ref.step(a)
        # Every live episode (stepped or not) still equals its reference: stepping one through
        # the shared gymnasium env never disturbs another.
        for j, (o, r, _) in enumerate(pairs):
            assert_same(o, r, f"{where} after step {a}, checking episode {j}")
        if ours.done:
            stats["episodes"] += 1
            stats["solved"] += ours.reward
            stats["truncated"] += ours.steps >= 200
        if i == 0:
            if ours.done:
                pairs[0] = [env.reset(), ref.reset(), None]
        else:
            pairs[i][2] -= 1
            if ours.done or pairs[i][2] <= 0:
                pairs.pop(i)
    return stats


class Counter_(dict):
    def __missing__(self, key):
        return 0


P_RANDOM = (1.0, 0.5, 0.2, 0.1, 0.05)


#: The seeds of the long sequences below.  A sequence's first N ticks do not depend on its length
#: (the generator is seeded by (seed, env) and read once per tick), so 300 ticks of these seeds
#: are the start of the 500 below: the branching test runs the other seeds.
LONG_SEEDS = (0, 3)


@pytest.mark.parametrize("seed", [s for s in range(len(P_RANDOM)) if s not in LONG_SEEDS])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_branching_equivalence_with_deep_copies(env_id, seed):
    stats = run_equivalence(env_id, seed, 300, P_RANDOM[seed])
    assert stats["branches"] >= 5


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_equivalence_sequences_cover_success_and_time_limit(env_id):
    """Longer sequences, random and mostly-heuristic, reach both success and the 200-step limit."""
    total = Counter_()
    for seed in LONG_SEEDS:
        stats = run_equivalence(env_id, seed, 500, P_RANDOM[seed])
        assert stats["branches"] >= 5
        for k, v in stats.items():
            total[k] += v
    assert total["solved"] > 0
    assert total["truncated"] > 0


def test_a_sequence_is_the_start_of_a_longer_one(monkeypatch):
    """What lets the branching test leave LONG_SEEDS to the long sequences: the first ticks of a
    sequence are the same whatever its length (same actions, same branches, same checks)."""
    seen: list[list[str]] = []

    def record(ours, ref, where):
        seen[-1].append(f"{where} {np.asarray(ours.state).tobytes().hex()} {ours.key.hex()}")
        return real(ours, ref, where)

    real = assert_same
    monkeypatch.setitem(globals(), "assert_same", record)
    for n in (40, 90):
        seen.append([])
        run_equivalence("mountaincar-repeat", LONG_SEEDS[1], n, P_RANDOM[LONG_SEEDS[1]])
    short, long = seen
    assert len(long) > len(short) > 0 and long[: len(short)] == short


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(5, 25))
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_branching_equivalence_long(env_id, seed):
    run_equivalence(env_id, seed, 1500, P_RANDOM[seed % 5])


# --- keys -----------------------------------------------------------------------------------


def test_key_keeps_negative_zero_distinct():
    env = build_env("cartpole-50")
    zero = np.zeros(4)
    neg = np.array([0.0, -0.0, 0.0, 0.0])
    assert np.array_equal(zero, neg)  # equal as numbers ...
    assert env.key_of(neg) != env.key_of(zero)  # ... but different keys
    assert env.key_of(np.array([-0.0, 0.0, 0.0, 0.0])) != env.key_of(zero)
    mc = build_env("mountaincar")
    assert mc.key_of(np.array([-0.0, 0.0])) != mc.key_of(np.array([0.0, 0.0]))
    assert mc.key_of(np.array([0.0, -0.0])) != mc.key_of(np.array([0.0, 0.0]))


def test_key_uses_floor_division():
    assert 0.03 // 0.01 == 2.0 and np.floor(0.03 / 0.01) == 3.0
    env = build_env("cartpole-50")
    binned = env.bin_state(np.array([0.03, 0.0, 0.0, 0.0]))
    assert binned[0] == 2.0
    assert env.key_of(np.array([0.03, 0.0, 0.0, 0.0])) == np.array([2.0, 0.0, 0.0, 0.0]).tobytes()
    assert env.key_of(np.array([0.03, 0.0, 0.0, 0.0])) != np.array([3.0, 0.0, 0.0, 0.0]).tobytes()
    mc = build_env("mountaincar")
    assert mc.bin_state(np.array([0.03, 0.003]))[0] == 2.0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_key_bins_and_cap(env_id):
    spec = SPECS[env_id]
    env = build_env(env_id)
    rng = np.random.default_rng(7)
    n = len(spec["start"])
    for _ in range(200):
        state = rng.normal(0, 0.5, n) * rng.choice([1e-3, 1e-2, 1, 100], n)
        assert env.key_of(state) == ref_key(spec, state)
        binned = env.bin_state(state)
        assert binned.dtype == np.float64
        assert np.all(np.abs(binned) <= spec["cap"])
    big = np.full(n, 1e6)
    assert np.array_equal(env.bin_state(big), np.full(n, float(spec["cap"])))
    assert np.array_equal(env.bin_state(-big), np.full(n, -float(spec["cap"])))
    # -1e-9 // bin is -1, not -0: the floor, bin by bin
    assert np.array_equal(env.bin_state(np.full(n, -1e-9)), np.full(n, -1.0))
    unit = np.array(spec["bins"]) * 5.5
    assert np.array_equal(env.bin_state(unit), np.full(n, 5.0))


def test_mountaincar_repeat_bins_velocity_by_001():
    mc, rep = build_env("mountaincar"), build_env("mountaincar-repeat")
    s = np.array([-0.5, 0.0123])
    assert mc.bin_state(s)[1] == 12.0
    assert rep.bin_state(s)[1] == 1.0


# --- the episode contract ---------------------------------------------------------------------


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reset(env_id):
    spec = SPECS[env_id]
    env = build_env(env_id)
    ep = env.reset()
    assert (ep.steps, ep.reward, ep.done) == (0, 0, False)
    state = np.asarray(ep.state)
    assert state.dtype == np.float64
    assert np.array_equal(state, np.array(spec["start"])) and state.tobytes() == np.array(spec["start"]).tobytes()
    assert ep.key == ref_key(spec, spec["start"])
    assert env.step_limit == 200
    # a reset is fresh: stepping one episode leaves a new one at the start
    ep.step(0, None)
    ep2 = env.reset()
    assert np.array_equal(np.asarray(ep2.state), np.array(spec["start"])) and ep2.steps == 0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_valid_actions(env_id):
    env = build_env(env_id)
    ep = env.reset()
    expected = (0, 1) if env_id.startswith("cartpole") else (0, 1, 2)
    assert tuple(ep.valid_actions()) == expected
    ep.step(1, None)
    assert tuple(ep.valid_actions()) == expected


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_lookahead_equals_branch_and_step(env_id):
    spec = SPECS[env_id]
    env = build_env(env_id)
    rng = np.random.default_rng(11)
    ep = env.reset()
    checked = 0
    while not ep.done:
        before = (np.asarray(ep.state).tobytes(), ep.steps, ep.reward, ep.done)
        outs = ep.lookahead()
        assert (np.asarray(ep.state).tobytes(), ep.steps, ep.reward, ep.done) == before  # untouched
        assert [o[0] for o in outs] == list(spec["actions"])
        for a, key, reward, gdir_value, nxt in outs:
            b = ep.branch()
            b.step(a, None)
            assert key == b.key
            assert reward == b.reward
            assert gdir_value == b.intrinsic()
            assert nxt is not None
            assert np.asarray(nxt.state).tobytes() == np.asarray(b.state).tobytes()
            assert (nxt.steps, nxt.reward, nxt.done) == (b.steps, b.reward, b.done)
            checked += 1
        ep.step(choose(spec, rng, ep.state, 0.3), None)
    assert checked > 0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_once_done_is_ignored(env_id):
    spec = SPECS[env_id]
    env = build_env(env_id)
    ep = env.reset()
    while not ep.done:
        ep.step(1, None)
    frozen = (np.asarray(ep.state).tobytes(), ep.key, ep.steps, ep.reward, ep.done)
    for a in spec["actions"]:
        ep.step(a, None)
        assert (np.asarray(ep.state).tobytes(), ep.key, ep.steps, ep.reward, ep.done) == frozen
    # lookahead of a done episode: every branch stays where it is
    for _, key, reward, _, nxt in ep.lookahead():
        assert key == frozen[1] and reward == frozen[3] and nxt.steps == frozen[2]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_invalid_action_is_replaced_by_a_draw(env_id):
    spec = SPECS[env_id]
    env = build_env(env_id)
    ep = env.reset()
    ep.step(1, None)
    rs = np.random.RandomState(5)
    expected_action = spec["actions"][np.random.RandomState(5).randint(len(spec["actions"]))]
    b = ep.branch()
    b.step(99, rs)
    ref = ep.branch()
    ref.step(expected_action, None)
    assert np.asarray(b.state).tobytes() == np.asarray(ref.state).tobytes()


@pytest.mark.parametrize("env_id", ["cartpole-50", "cartpole-100r"])
def test_cartpole_success_rule(env_id):
    goal = SPECS[env_id]["goal"]
    env = build_env(env_id)
    assert env.success(np.zeros(4), goal + 1) and not env.success(np.zeros(4), goal)
    assert env.repeated == env_id.endswith("r")
    # early termination before the goal: reward 0
    ep = env.reset()
    while not ep.done:
        ep.step(1, None)
    assert ep.steps <= goal and ep.reward == 0
    assert abs(ep.state[2]) > 0.2095 or abs(ep.state[0]) > 2.4
    # balance past the goal, then push the pole over: terminated with steps > goal, reward 1
    ep = env.reset()
    while ep.steps < goal + 5:
        ep.step(heuristic(SPECS[env_id], ep.state), None)
        assert not ep.done
    assert ep.reward == 0  # no reward before the episode ends
    while not ep.done:
        ep.step(1, None)
    assert goal < ep.steps < 200 and ep.reward == 1
    # balance to the 200-step time limit: truncated, reward 1
    ep = env.reset()
    while not ep.done:
        ep.step(heuristic(SPECS[env_id], ep.state), None)
    assert ep.steps == 200 and ep.reward == 1


@pytest.mark.parametrize("env_id", ["mountaincar", "mountaincar-repeat"])
def test_mountaincar_success_rule(env_id):
    spec = SPECS[env_id]
    env = build_env(env_id)
    assert env.success((0.5, 0.0), 3) and not env.success((0.4999, 0.07), 3)
    ep = env.reset()
    while not ep.done:
        ep.step(heuristic(spec, ep.state), None)
    assert ep.steps < 200 and float(ep.state[0]) >= 0.5 and ep.reward == 1
    ep = env.reset()
    while not ep.done:
        ep.step(1, None)  # never accelerate: the time limit ends it away from the flag
    assert ep.steps == 200 and float(ep.state[0]) < 0.5 and ep.reward == 0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_steps_advance_by_repeat(env_id):
    repeat = SPECS[env_id]["repeat"]
    env = build_env(env_id)
    ep = env.reset()
    assert env.repeat == repeat
    for k in range(1, 4):
        ep.step(1, None)
        assert ep.steps == k * repeat
    if env_id == "mountaincar-repeat":
        # one action = 10 inner gymnasium steps of the same action
        ref = RefEpisode(SPECS["mountaincar"])  # the same physics, one inner step per action
        ep = env.reset()
        ep.step(2, None)
        for _ in range(10):
            ref.step(2)
        assert np.asarray(ep.state).tobytes() == ref.state.tobytes()
        # 20 actions reach the 200-step limit
        ep = env.reset()
        n = 0
        while not ep.done:
            ep.step(1, None)
            n += 1
        assert n == 20 and ep.steps == 200


def find_unnoticed_termination(max_seeds: int = 400) -> list[int]:
    """Actions of a Mountain Car Repeat episode whose last action terminates at an inner step
    that the 10th inner step no longer reports (found with a plain gymnasium env)."""
    spec = SPECS["mountaincar"]
    for seed in range(max_seeds):
        rng = np.random.default_rng(seed)
        ref = RefEpisode(spec)
        actions = []
        for _ in range(20):
            s = ref.state
            a = 0 if s[0] > 0.3 + 0.2 * rng.random() else heuristic(spec, s)
            if rng.random() < 0.2:
                a = int(rng.integers(3))
            flags = [ref.env.step(a)[2] for _ in range(10)]
            actions.append(a)
            if any(flags[:-1]) and not flags[-1]:
                return actions
            if flags[-1]:
                break
    pytest.skip("no unnoticed termination found")


def test_mountaincar_repeat_done_is_the_last_inner_steps_flag():
    actions = find_unnoticed_termination()
    env = build_env("mountaincar-repeat")
    ep = env.reset()
    ref = RefEpisode(SPECS["mountaincar-repeat"])
    for a in actions:
        assert not ep.done
        ep.step(a, None)
        ref.step(a)
        assert_same(ep, ref, f"action {a}")
    # the car terminated inside the last action, but the 10th inner step did not say so
    assert not ep.done and ep.reward == 0 and ep.steps == 10 * len(actions) < 200
    assert float(ep.state[0]) >= 0.5 and float(ep.state[1]) < 0
    while not ep.done:  # the episode goes on, and still ends under the same rules
        ep.step(1, None)
        ref.step(1)
        assert_same(ep, ref, "after")


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_intrinsic(env_id):
    env = build_env(env_id)
    ep = env.reset()
    rng = np.random.default_rng(3)
    for _ in range(50):
        b = ep.branch()
        if env_id.startswith("cartpole"):
            b.state = rng.uniform(-3, 3, 4)
            x, theta = b.state[0], b.state[2]
            assert b.intrinsic() == pytest.approx(-0.5 * abs(x) / 2.4 - 0.5 * abs(theta) / 0.2095, rel=0, abs=1e-15)
        else:
            b.state = (rng.uniform(-1.2, 0.6), rng.uniform(-0.07, 0.07))
            assert b.intrinsic() == pytest.approx(b.state[0] - 0.5, rel=0, abs=1e-15)
    start = SPECS[env_id]["start"]
    if env_id.startswith("cartpole"):
        assert ep.intrinsic() == pytest.approx(-0.5 * abs(start[0]) / 2.4 - 0.5 * abs(start[2]) / 0.2095, rel=0, abs=1e-15)
        ep.state = np.array([2.4, 5.0, -0.2095, 5.0])
        assert ep.intrinsic() == pytest.approx(-1.0)
    else:
        assert ep.intrinsic() == pytest.approx(start[0] - 0.5, rel=0, abs=1e-15)
        ep.state = (0.5, 0.0)
        assert ep.intrinsic() == 0.0


# --- the SB3-facing env -----------------------------------------------------------------------


@pytest.mark.parametrize("observation", ["binned", "raw"])
@pytest.mark.parametrize("env_id", ["cartpole-50", "mountaincar"])
def test_gym_env_passes_check_env(env_id, observation):
    from gymnasium.utils.env_checker import check_env

    from gdir.agents.ppo import make_gym_env

    env = make_gym_env(env_id, observation)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env, skip_render_check=True)
    obs, _ = env.reset()
    assert env.observation_space.contains(obs)
    spec = SPECS[env_id]
    if observation == "binned":
        assert np.array_equal(obs, np.frombuffer(ref_key(spec, spec["start"])).astype(np.float32))
    else:
        assert np.array_equal(obs, np.array(spec["start"], dtype=np.float32))


@pytest.mark.parametrize("env_id", ["cartpole-50", "mountaincar"])
def test_gym_env_rewards_follow_the_paper(env_id):
    from gdir.agents.ppo import make_gym_env

    spec = SPECS[env_id]
    env = make_gym_env(env_id, "raw")
    env.reset()
    total, done = 0.0, False
    while not done:
        _, r, term, trunc, _ = env.step(heuristic(spec, env.ep.state))
        total += r
        done = term or trunc
        if not done:
            assert r == 0.0
    assert total == 1.0 and env.ep.reward == 1


# --- the exact Cart Pole 50 subset ----------------------------------------------------------

EXACT_CELLS = (
    ("cartpole-50/random/no-replay/trial-0", "Random"),
    ("cartpole-50/td-train/no-replay/trial-0", "TD-Learning (Train)"),
    ("cartpole-50/q-train/no-replay/trial-0", "Q-Learning (Train)"),
    ("cartpole-50/go-explore-count/replay/trial-0", "Go-Explore-Count"),
    ("cartpole-50/explore-count-gdir/replay/trial-0", "Explore-Count GDIR"),
)
_COMPUTED: dict[str, dict] = {}


def computed(cid: str) -> dict:
    if cid not in _COMPUTED:
        from gdir.evaluate import run_cell
        from gdir.experiments import parse_cell

        _COMPUTED[cid] = run_cell(parse_cell(cid))
    return _COMPUTED[cid]


@pytest.mark.parametrize("cid", [c for c, _ in EXACT_CELLS])
def test_cartpole_cell_equals_committed_result(cid):
    path = require_file(ROOT / "results" / f"{cid}.json", "a committed result")
    committed = json.loads(path.read_text())
    doc = computed(cid)
    assert doc["runs_detail"] == committed["runs_detail"]
    assert doc["summary"] == committed["summary"]


@pytest.mark.parametrize("cid", [c for c, _ in EXACT_CELLS])
def test_cartpole_cell_equals_notebook_trace(cid):
    traces = json.loads(
        require_file(TRACES, "the authors' reference traces (set GDIR_REFERENCE to their folder)").read_text()
    )
    assert cid in traces, f"{TRACES} has no trace for {cid}"
    doc = computed(cid)
    runs = [[r["solved"], r["steps"]] for r in doc["runs_detail"]]
    assert runs == traces[cid]["runs"]
    assert doc["summary"]["first_solve_memory"] == traces[cid]["first_solve_memory"]


def test_cartpole_cells_reproduce_table_30(tmp_path):
    from gdir.check import equal_as_printed, load_published
    from gdir.results import result_path, write_json_atomic
    from gdir.tables import MISSING, table_data

    for cid, _ in EXACT_CELLS:
        write_json_atomic(result_path(tmp_path, cid), with_provenance(computed(cid)))
    # and any committed Table 30 result of the other rows
    from gdir.experiments import table_rows

    for _, cell in table_rows(30):
        src = ROOT / "results" / f"{cell.id}.json"
        if src.exists() and not result_path(tmp_path, cell.id).exists():
            write_json_atomic(result_path(tmp_path, cell.id), json.loads(src.read_text()))
    published = {k: v for k, v in load_published(ROOT / "paper_tables" / "published").items() if k[0] == 30}
    data = table_data(30, tmp_path)
    compared_rows = set()
    for label, values in data.rows:
        if MISSING in values:
            continue
        compared_rows.add(label)
        for column, value in zip(data.columns, values, strict=True):
            pub = published[(30, label, column)]
            assert equal_as_printed(pub, value), f"Table 30 {label} / {column}: published {pub}, ours {value}"
    assert {label for _, label in EXACT_CELLS} <= compared_rows
