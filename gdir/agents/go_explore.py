"""Go-Explore, Go-Explore-Count and Explore-Count (Section 3, Algorithms 1 and 2, Eq. 1).

The archive ("memory") keeps, per state key, an :class:`Entry`: the extrinsic reward, the
intrinsic value, the moves to reach it, the selection count (Go phase), the visit count
(Explore phase) and the action trajectory.  Entries are kept in insertion order; the Go phase
scores all entries at once with numpy (same operations, same order, same floats).

The behaviour is Algorithm 1 *as run* by the authors (``reference-semantics.md``); each
departure from the printed algorithm is a named quirk of :class:`gdir.fidelity.Fidelity`.
"""

from __future__ import annotations

from collections import Counter
from math import inf, sqrt

from gdir.agents.trajectory import Trajectory, to_list
from gdir.fidelity import PAPER, Fidelity
from gdir.intrinsic import NONE, Intrinsic

#: Eq. 1 weights as run: alpha ER + beta IR + kappa sqrt(moves) - gamma sqrt(selected + visits).
ALPHA, BETA, KAPPA, GAMMA = 1000, 10, 1, 100
#: Discount of the intrinsic value propagated from the best next entry (Algorithm 1, line 20).
DISCOUNT = 0.99

VARIANTS = ("go-explore", "go-explore-count", "explore-count")


def selection_score(reward: float, intrinsic: float, moves: int, selected: int, visits: int) -> float:
    """Eq. 1 as run: ``1000*R + 10*I + sqrt(moves) - 100*sqrt(selected + visits)``."""
    return ALPHA * reward + BETA * intrinsic + KAPPA * sqrt(moves) - GAMMA * sqrt(selected + visits)


class Entry:
    """One archive cell (Algorithm 1's memory entry), with named slots.

    A ``__slots__`` class: reading and updating its attributes costs what list indexing does
    on CPython 3.11, and the hot loop of :meth:`GoExploreAgent.act` reads them at every step.
    """

    __slots__ = ("reward", "intrinsic", "moves", "selected", "visits", "trajectory", "order", "sqrt_moves")

    def __init__(self, reward, intrinsic, moves, trajectory, order) -> None:
        self.reward = reward
        """Extrinsic reward of the state (1 at the goal)."""
        self.intrinsic = intrinsic
        """Intrinsic value: GDIR (or random, or 0) at creation, then the discounted best next value."""
        self.moves = moves
        """Fewest moves known to reach the state (the trajectory's length)."""
        self.selected = 0
        """Times the Go phase chose this entry (Algorithm 2)."""
        self.visits = 0
        """Times the explore loop visited this entry."""
        self.trajectory = trajectory
        """Actions that reach the state (a persistent linked list, :mod:`gdir.agents.trajectory`)."""
        self.order = order
        """Insertion order (the entry's index in :attr:`GoExploreAgent.entries`)."""
        self.sqrt_moves = sqrt(moves)
        """``sqrt(moves)``, kept beside ``moves``: Eq. 1 reads it at every step."""

    def improve(self, moves: int, trajectory) -> None:
        """A shorter (or more rewarding) way in: new moves and trajectory, counts reset."""
        self.moves = moves
        self.sqrt_moves = sqrt(moves)
        self.selected = self.visits = 0
        self.trajectory = trajectory


class GoExploreAgent:
    """One of the three Go-Explore variants, owning its archive for one evaluation.

    variant: ``go-explore`` (random explore policy, Go phase), ``go-explore-count`` (best
    scoring action, Go phase) or ``explore-count`` (best scoring action, no Go phase).
    """

    has_replay = True

    def __init__(self, variant: str, intrinsic: Intrinsic = NONE, fidelity: Fidelity = PAPER) -> None:
        if variant not in VARIANTS:
            raise ValueError(f"unknown Go-Explore variant {variant!r}; valid: {', '.join(VARIANTS)}")
        self.variant = variant
        self.intrinsic = intrinsic
        self.fidelity = fidelity
        self.has_go_phase = variant != "explore-count"
        self.random_policy = variant == "go-explore"
        self.inloop = variant == "explore-count" and fidelity.explore_count_inloop_intrinsic
        self._flags = (
            intrinsic.kind == "random",
            intrinsic.kind == "gdir",
            fidelity.visit_before_done_check,
            not fidelity.explore_score_ignores_selected,
            not fidelity.stored_next_intrinsic,
            self.inloop,
            self.random_policy,
        )
        self.index: dict = {}
        self.entries: list[Entry] = []
        self.last_solved = -1

    # --- archive --------------------------------------------------------------------------
    def memory_size(self) -> int:
        return len(self.entries)

    def _add(self, key, reward, intrinsic, moves, actions) -> Entry:
        """A new entry for ``key``, appended in insertion order."""
        entry = Entry(reward, intrinsic, moves, actions, len(self.entries))
        self.index[key] = entry
        self.entries.append(entry)
        if reward == 1:
            self.last_solved = entry.order
        return entry

    def solved_trajectory(self) -> list[int] | None:
        """Actions of the last entry (insertion order) whose reward is 1, or None."""
        if self.last_solved < 0:
            return None
        return to_list(self.entries[self.last_solved].trajectory)

    # --- Algorithm 1 ----------------------------------------------------------------------
    def act(self, ep, actions: Trajectory, counts: Counter | None, replay: bool, rng):
        """One agent call on episode ``ep`` (never mutated); returns the action to take."""
        random_kind, gdir_kind, visit_first, with_selected, fresh, inloop, random_policy = self._flags
        if random_kind:  # drawn at every call, used only for a new entry
            intr = self.intrinsic
            cur_intr = -intr.scale * rng.rand_at(intr.draws, intr.index)
        key = ep.key
        if counts is not None:
            key = (key, counts[key])
        index = self.index
        cur = index.get(key)
        if cur is None:
            if gdir_kind:
                cur_intr = ep.intrinsic()
            elif not random_kind:
                cur_intr = 0.0
            cur = self._add(key, ep.reward, cur_intr, ep.steps, actions)
        done = ep.done
        if visit_first or not done:
            if replay:
                cur.visits = 0
                cur.selected = 0
            else:
                cur.visits += 1
        if done:
            if ep.reward > 0:
                cur.intrinsic = ep.reward
            return None

        moves = ep.steps + 1
        score_next = not (replay or random_policy)
        best_i = -inf
        best_s = -inf
        best_a = None
        outcomes = ep.outs
        if outcomes is None:
            outcomes = ep.lookahead()
        for a, nkey, nrew, ngdir, _ in outcomes:
            if counts is not None:
                nkey = (nkey, counts.get(nkey, 0) + 1)
            e = index.get(nkey)
            if e is None:
                if gdir_kind:
                    ival = ngdir
                elif random_kind:
                    ival = -intr.scale * rng.rand_at(intr.draws, intr.index)
                else:
                    ival = 0.0
                e = self._add(nkey, nrew, ival, moves, (actions, a))
            else:
                r = e.reward
                if nrew == r:
                    if e.moves > moves:
                        e.improve(moves, (actions, a))
                elif nrew > r:
                    e.reward = nrew
                    e.improve(moves, (actions, a))
                    if nrew == 1 and e.order > self.last_solved:
                        self.last_solved = e.order
                if fresh:
                    if gdir_kind:
                        ival = ngdir
                    elif random_kind:
                        ival = self.intrinsic.random_value(rng)
                    else:
                        ival = 0.0
                else:
                    ival = e.intrinsic
            if ival > best_i:
                best_i = ival
            if score_next:
                sc = (
                    1000 * e.reward
                    + 10 * e.intrinsic
                    + e.sqrt_moves
                    - 100 * sqrt(e.visits + e.selected if with_selected else e.visits)
                )
                if sc > best_s:
                    best_s = sc
                    best_a = a
            if inloop:
                cur.intrinsic = DISCOUNT * best_i
        if outcomes and not inloop:
            cur.intrinsic = DISCOUNT * best_i
        if self.random_policy:
            if not outcomes:
                return None
            return outcomes[rng.randint(len(outcomes))][0]
        return best_a

    # --- Algorithm 2: the Go phase ----------------------------------------------------------
    def choose_go_entry(self) -> int:
        """Index of the entry to return to: highest Eq. 1 score, first strict maximum."""
        import numpy as np

        if not self.entries:
            return -1
        table = np.array(
            [(e.reward, e.intrinsic, e.moves, e.selected, e.visits) for e in self.entries], dtype=np.float64
        )
        R = table[:, 0]
        scores = 1000 * R + 10 * table[:, 1] + np.sqrt(table[:, 2]) - 100 * np.sqrt(table[:, 3] + table[:, 4])
        if self.fidelity.go_excludes_solved:
            scores[R == 1] = -inf
        best = int(np.argmax(scores))
        if scores[best] == -inf:
            return -1
        return best

    def go(self, env, rng, counts: Counter | None):
        """Go phase: return to the chosen entry by replaying its actions from a fresh start.

        Returns the episode, the run's action trajectory, and updates ``counts`` (the state
        history of repeated-state environments) with the keys before each replayed action.
        """
        ep = env.reset()
        idx = self.choose_go_entry()
        if idx < 0:
            return ep, None
        entry = self.entries[idx]
        trajectory = entry.trajectory
        for a in to_list(trajectory):
            if counts is not None:
                counts[ep.key] += 1
            ep.step(a, rng)
        entry.selected += 1
        return ep, trajectory


# --- the registry records (gdir.registry) ---------------------------------------------------------

#: Trials of the random-range ablation (Tables 20-24): one draw coordinate each.
RANDOM_TRIALS = 10


def make_variant(cell, fidelity: Fidelity = PAPER) -> GoExploreAgent:
    """The Go-Explore variant of a cell, with GDIR (Tables 6, 7) or without."""
    from gdir.intrinsic import GDIR
    from gdir.registry import agent

    spec = agent(cell.agent)
    return GoExploreAgent(spec.base or spec.name, GDIR if spec.gdir else NONE, fidelity)


def make_random_range(cell, fidelity: Fidelity = PAPER) -> GoExploreAgent:
    """Explore-Count with a random intrinsic reward in [-R, 0] (Tables 20-24)."""
    r = cell.random_range
    if fidelity.random_intrinsic_coordinates:
        intrinsic = Intrinsic("random", r, cell.trial, RANDOM_TRIALS)
    else:
        intrinsic = Intrinsic("random", r, 0, 1)
    return GoExploreAgent("explore-count", intrinsic, fidelity)


def _register() -> None:
    from gdir.registry import ALGORITHM4_MODULES, AgentFamily, AgentSpec, register_agent, register_agent_family

    register_agent_family(
        AgentFamily(
            name="go-explore",
            label="Go-Explore",
            modules=("gdir/agents/go_explore.py", "gdir/agents/replay.py", "gdir/agents/trajectory.py"),
            common=ALGORITHM4_MODULES,
            order=2,
        )
    )
    colours = {"go-explore": "#9467bd", "go-explore-count": "#1f77b4", "explore-count": "#d62728"}
    labels = {"go-explore": "Go-Explore", "go-explore-count": "Go-Explore-Count", "explore-count": "Explore-Count"}
    order = 6
    for variant in VARIANTS:
        for gdir in (False, True):
            name = f"{variant}-gdir" if gdir else variant
            register_agent(
                AgentSpec(
                    name,
                    "go-explore",
                    labels[variant] + (" GDIR" if gdir else ""),
                    colours[variant],
                    order,
                    replay=True,
                    gdir=gdir,
                    base=variant if gdir else None,
                    accent="#ff7f0e" if name == "explore-count-gdir" else None,
                    make=make_variant,
                )
            )
            order += 1
    register_agent(
        AgentSpec(
            "explore-count-random-R",
            "go-explore",
            "Explore-Count random [-{R},0]",
            "k",
            order,
            replay=True,
            base="explore-count",
            make=make_random_range,
            pattern=r"explore-count-random-(?P<R>[1-9][0-9]*)",
            max_trials=RANDOM_TRIALS,
        )
    )


_register()
