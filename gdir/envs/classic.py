"""Cart Pole and Mountain Car (Table 7) on gymnasium's own ``CartPole-v0`` / ``MountainCar-v0``.

The physics is gymnasium's.  Around it: the start state forced after reset (all zeros for Cart
Pole, (-0.5, 0) for Mountain Car, float64), the sparse extrinsic reward, the binned state key,
repeated states (Cart Pole ``r``) and repeated actions (Mountain Car Repeat, 10 per action).

Branching for the lookahead copies a few fields: the float64 physical state, the time-limit
counter, Cart Pole's ``steps_beyond_terminated``, the step counter, reward and done.  Stepping
loads them into one shared gymnasium environment, steps it and reads them back; the wrapper
stack is never deep-copied (``tests/test_classic.py`` proves the equivalence to deep copies).

Keys: numpy floor division ``state // bin`` per dimension (not ``floor(state / bin)``), clipped
to ±cap, kept as the bytes of the float64 array so that ``-0.`` stays distinct from ``0.`` (the
authors keyed on the printed array, where they differ).
"""

from __future__ import annotations

import numpy as np

from gdir.envs.base import EnvInfo

CARTPOLE_BINS = (0.01, 0.001, 0.01, 0.001)
CARTPOLE_CAP = 42
MOUNTAINCAR_BINS = (0.01, 0.001)
MOUNTAINCAR_REPEAT_BINS = (0.01, 0.01)
MOUNTAINCAR_CAP = 50
REPEAT = 10
STEP_LIMIT = 200


def _time_limit(env):
    from gymnasium.wrappers import TimeLimit

    e = env
    while not isinstance(e, TimeLimit):
        e = e.env
    return e


class ClassicEnv:
    """A gymnasium classic-control environment under the paper's rules."""

    gym_id: str
    bins: tuple[float, ...]
    cap: int
    actions: tuple[int, ...]
    repeat: int = 1
    repeated: bool = False
    sticky = False

    def __init__(self) -> None:
        import gymnasium as gym

        self.step_limit = STEP_LIMIT
        self._gym = gym.make(self.gym_id)
        self._gym.reset(seed=0)
        self._unwrapped = self._gym.unwrapped
        self._limit = _time_limit(self._gym)
        self._bins = np.array(self.bins, dtype=np.float64)

    # -- the paper's rules -------------------------------------------------------------------
    def start_state(self) -> np.ndarray:
        raise NotImplementedError

    def success(self, state: np.ndarray, steps: int) -> bool:
        raise NotImplementedError

    def gdir_of(self, state) -> float:
        raise NotImplementedError

    def bin_state(self, state) -> np.ndarray:
        """The binned state: ``state // bin`` clipped to ±cap (float64, signed zeros kept)."""
        return np.clip(np.asarray(state, dtype=np.float64) // self._bins, -self.cap, self.cap)

    def key_of(self, state) -> bytes:
        return self.bin_state(state).tobytes()

    def reset(self) -> ClassicEpisode:
        return ClassicEpisode(self, self.start_state(), 0, None, 0, 0, False)

    # -- physics (gymnasium) -------------------------------------------------------------------
    def _advance(self, ep: ClassicEpisode, action: int) -> tuple[bool, bool]:
        """Load ``ep`` into the gymnasium env, apply ``action`` ``repeat`` times, read back.

        Returns ``(terminated, truncated)`` as the *last* inner step reports them.
        """
        u = self._unwrapped
        u.state = ep.state
        self._limit._elapsed_steps = ep.elapsed
        if hasattr(u, "steps_beyond_terminated"):
            u.steps_beyond_terminated = ep.beyond
        terminated = truncated = False
        step = self._gym.step
        for _ in range(self.repeat):
            _, _, terminated, truncated, _ = step(action)
        ep.state = u.state
        ep.elapsed = self._limit._elapsed_steps
        ep.beyond = getattr(u, "steps_beyond_terminated", None)
        return bool(terminated), bool(truncated)


class ClassicEpisode:
    """One episode of a :class:`ClassicEnv`; branching copies seven fields."""

    __slots__ = ("beyond", "done", "elapsed", "env", "reward", "state", "steps")
    outs = None  # no cached lookahead: agents call lookahead()

    def __init__(self, env, state, elapsed, beyond, steps, reward, done) -> None:
        self.env = env
        self.state = state
        self.elapsed = elapsed
        self.beyond = beyond
        self.steps = steps
        self.reward = reward
        self.done = done

    @property
    def key(self) -> bytes:
        return self.env.key_of(self.state)

    def valid_actions(self) -> tuple[int, ...]:
        return self.env.actions

    def intrinsic(self) -> float:
        return self.env.gdir_of(self.state)

    def branch(self) -> ClassicEpisode:
        return ClassicEpisode(self.env, self.state, self.elapsed, self.beyond, self.steps, self.reward, self.done)

    def step(self, action, rng) -> None:
        if self.done:
            return
        env = self.env
        if action not in env.actions:
            action = env.actions[rng.randint(len(env.actions))]
        terminated, truncated = env._advance(self, action)
        self.steps += env.repeat
        if terminated or truncated:
            self.done = True
            self.reward = 1 if env.success(self.state, self.steps) else 0

    def lookahead(self) -> tuple:
        out = []
        for a in self.env.actions:
            nxt = self.branch()
            nxt.step(a, None)
            out.append((a, nxt.key, nxt.reward, nxt.intrinsic(), nxt))
        return tuple(out)


class CartPole(ClassicEnv):
    """``CartPole-v0``: succeed by ending the episode after more than ``goal`` steps."""

    gym_id = "CartPole-v0"
    bins = CARTPOLE_BINS
    cap = CARTPOLE_CAP
    actions = (0, 1)

    def __init__(self, goal: int, repeated: bool = False) -> None:
        self.goal = goal
        self.repeated = repeated
        self.env_id = f"cartpole-{goal}{'r' if repeated else ''}"
        super().__init__()

    def start_state(self) -> np.ndarray:
        return np.zeros(4, dtype=np.float64)

    def success(self, state, steps: int) -> bool:
        return steps > self.goal

    def gdir_of(self, state) -> float:
        return -0.5 * abs(float(state[0])) / 2.4 - 0.5 * abs(float(state[2])) / 0.2095

    def info(self) -> EnvInfo:
        return EnvInfo(
            name="Cart Pole",
            state_space="Cart x-position, cart velocity, pole angle, pole angular velocity",
            action_space="Push cart left or right",
            start_state="All state values at 0",
            goal_state="Not reach early termination for N timesteps",
            max_timestep=str(STEP_LIMIT),
            extrinsic_reward="1 if the goal is reached before the step limit or early termination, 0 otherwise",
            intrinsic_reward="-0.5|x_c|/2.4 - 0.5|p_theta|/0.2095",
        )


class MountainCar(ClassicEnv):
    """``MountainCar-v0``: succeed by ending the episode at position >= 0.5."""

    gym_id = "MountainCar-v0"
    cap = MOUNTAINCAR_CAP
    actions = (0, 1, 2)

    def __init__(self, repeat_actions: bool = False) -> None:
        self.repeat = REPEAT if repeat_actions else 1
        self.bins = MOUNTAINCAR_REPEAT_BINS if repeat_actions else MOUNTAINCAR_BINS
        self.env_id = "mountaincar-repeat" if repeat_actions else "mountaincar"
        super().__init__()

    def start_state(self) -> np.ndarray:
        return np.array([-0.5, 0.0], dtype=np.float64)

    def success(self, state, steps: int) -> bool:
        return float(state[0]) >= 0.5

    def gdir_of(self, state) -> float:
        return float(state[0]) - 0.5

    def info(self) -> EnvInfo:
        return EnvInfo(
            name="Mountain Car",
            state_space="Car x-position, car velocity",
            action_space="Accelerate to the left, don't accelerate, accelerate to the right",
            start_state="x at -0.5, v at 0",
            goal_state="Car at 0.5 x-position",
            max_timestep=str(STEP_LIMIT),
            extrinsic_reward="1 if the goal is reached before the step limit, 0 otherwise",
            intrinsic_reward="x - 0.5",
        )
