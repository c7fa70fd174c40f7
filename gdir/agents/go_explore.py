"""Go-Explore, Go-Explore-Count and Explore-Count (Section 3, Algorithms 1 and 2, Eq. 1).

The archive ("memory") keeps, per state key: the extrinsic reward, the intrinsic value, the
moves to reach it, the selection count (Go phase), the visit count (Explore phase) and the
action trajectory.  It is stored as parallel lists indexed by insertion order; the Go phase
scores all entries at once with numpy (same operations, same order, same floats).

The behaviour is Algorithm 1 *as run* by the authors (``reference-semantics.md``); each
departure from the printed algorithm is a named quirk of :class:`gdir.fidelity.Fidelity`.
"""

from __future__ import annotations

from collections import Counter
from math import inf, sqrt

import numpy as np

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
        self.index: dict = {}
        self.R: list[int] = []
        self.I: list[float] = []
        self.M: list[int] = []
        self.S: list[int] = []
        self.V: list[int] = []
        self.A: list[Trajectory] = []
        self.last_solved = -1

    # --- archive --------------------------------------------------------------------------
    def memory_size(self) -> int:
        return len(self.R)

    def _add(self, key, reward, intrinsic, moves, actions) -> int:
        idx = len(self.R)
        self.index[key] = idx
        self.R.append(reward)
        self.I.append(intrinsic)
        self.M.append(moves)
        self.S.append(0)
        self.V.append(0)
        self.A.append(actions)
        if reward == 1:
            self.last_solved = idx
        return idx

    def solved_trajectory(self) -> list[int] | None:
        """Actions of the last entry (insertion order) whose reward is 1, or None."""
        if self.last_solved < 0:
            return None
        return to_list(self.A[self.last_solved])

    # --- Algorithm 1 ----------------------------------------------------------------------
    def act(self, ep, actions: Trajectory, counts: Counter | None, replay: bool, rng):
        """One agent call on episode ``ep`` (never mutated); returns the action to take."""
        fid = self.fidelity
        intr = self.intrinsic
        kind = intr.kind
        if kind == "random":
            cur_intr = intr.random_value(rng)
        elif kind == "gdir":
            cur_intr = ep.intrinsic()
        else:
            cur_intr = 0.0
        key = ep.key
        if counts is not None:
            key = (key, counts[key])
        index = self.index
        R, I, M, S, V, A = self.R, self.I, self.M, self.S, self.V, self.A
        idx = index.get(key)
        if idx is None:
            idx = self._add(key, ep.reward, cur_intr, ep.steps, actions)
        done = ep.done
        if fid.visit_before_done_check or not done:
            if replay:
                V[idx] = 0
                S[idx] = 0
            else:
                V[idx] += 1
        if done:
            if ep.reward > 0:
                I[idx] = ep.reward
            return None

        moves = ep.steps + 1
        score_next = not replay and not self.random_policy
        with_selected = not fid.explore_score_ignores_selected
        fresh = not fid.stored_next_intrinsic
        inloop = self.inloop
        best_i = -inf
        best_s = -inf
        best_a = None
        outcomes = ep.lookahead()
        for a, nkey, nrew, ngdir, _ in outcomes:
            if counts is not None:
                nkey = (nkey, counts.get(nkey, 0) + 1)
            j = index.get(nkey)
            if j is None:
                if kind == "gdir":
                    nval = ngdir
                elif kind == "random":
                    nval = intr.random_value(rng)
                else:
                    nval = 0.0
                j = self._add(nkey, nrew, nval, moves, (actions, a))
                nint = nval
            else:
                if nrew > R[j]:
                    R[j] = nrew
                    M[j] = moves
                    S[j] = V[j] = 0
                    A[j] = (actions, a)
                    if nrew == 1 and j > self.last_solved:
                        self.last_solved = j
                elif nrew == R[j] and M[j] > moves:
                    M[j] = moves
                    S[j] = V[j] = 0
                    A[j] = (actions, a)
                nint = None
            if fresh:
                if kind == "gdir":
                    ival = ngdir
                elif kind == "random":
                    ival = nint if nint is not None else intr.random_value(rng)
                else:
                    ival = 0.0
            else:
                ival = I[j]
            if ival > best_i:
                best_i = ival
            if score_next:
                counted = V[j] + S[j] if with_selected else V[j]
                sc = 1000 * R[j] + 10 * I[j] + sqrt(M[j]) - 100 * sqrt(counted)
                if sc > best_s:
                    best_s = sc
                    best_a = a
            if inloop:
                I[idx] = DISCOUNT * best_i
        if outcomes and not inloop:
            I[idx] = DISCOUNT * best_i
        if self.random_policy:
            if not outcomes:
                return None
            return outcomes[rng.randint(len(outcomes))][0]
        return best_a

    # --- Algorithm 2: the Go phase ----------------------------------------------------------
    def choose_go_entry(self) -> int:
        """Index of the entry to return to: highest Eq. 1 score, first strict maximum."""
        n = len(self.R)
        if n == 0:
            return -1
        R = np.array(self.R, dtype=np.float64)
        scores = (
            1000 * R
            + 10 * np.array(self.I, dtype=np.float64)
            + np.sqrt(np.array(self.M, dtype=np.float64))
            - 100 * np.sqrt(np.array(self.S, dtype=np.float64) + np.array(self.V, dtype=np.float64))
        )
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
        trajectory = self.A[idx]
        for a in to_list(trajectory):
            if counts is not None:
                counts[ep.key] += 1
            ep.step(a, rng)
        self.S[idx] += 1
        return ep, trajectory
