"""Random, TD-Learning and Q-Learning agents (Section 3; Appendix A.1 and A.2 as run).

Both learners use a one-step model-based lookahead, gamma 0.99 and alpha 1; epsilon is 1 in
the Train runs and 0 in the Test runs, which continue from the Train runs' table.  Reading a
missing key of a table inserts it (as the notebooks' ``defaultdict`` did), so the memory size
counts every key ever read or written.
"""

from __future__ import annotations

from collections import Counter

from gdir.agents.trajectory import Trajectory

GAMMA = 0.99


class RandomAgent:
    """Chooses a valid move uniformly at random; it has no memory (reported as '-')."""

    has_go_phase = False
    has_replay = False

    def act(self, ep, actions: Trajectory, counts: Counter | None, replay: bool, rng):
        valid = ep.valid_actions()
        if not valid:
            return None
        return valid[rng.randint(len(valid))]

    def memory_size(self) -> None:
        return None


class TDAgent:
    """Online TD-Learning over state values (Appendix A.2, Eq. 4-5)."""

    has_go_phase = False
    has_replay = False

    def __init__(self, epsilon: float = 1.0) -> None:
        self.epsilon = epsilon
        self.V: dict = {}

    def memory_size(self) -> int:
        return len(self.V)

    def act(self, ep, actions: Trajectory, counts: Counter | None, replay: bool, rng):
        V = self.V
        key = ep.key
        if counts is not None:
            key = (key, counts[key])
        if ep.reward == 1:
            V[key] = 1
            return None
        best = -1
        best_a = None
        outcomes = ep.outs
        if outcomes is None:
            outcomes = ep.lookahead()
        for a, nkey, _, _, _ in outcomes:
            if counts is not None:
                nkey = (nkey, counts.get(nkey, 0) + 1)
            v = V.setdefault(nkey, 0)
            if v > best:
                best = v
                best_a = a
        u = rng.rand()
        if self.epsilon > u and outcomes:
            best_a = outcomes[rng.randint(len(outcomes))][0]
        V[key] = ep.reward + GAMMA * best
        return best_a


class QAgent:
    """Online Q-Learning over (state, action) values (Appendix A.1, Eq. 2-3)."""

    has_go_phase = False
    has_replay = False

    def __init__(self, epsilon: float = 1.0) -> None:
        self.epsilon = epsilon
        self.Q: dict = {}

    def memory_size(self) -> int:
        return len(self.Q)

    def act(self, ep, actions: Trajectory, counts: Counter | None, replay: bool, rng):
        read = self.Q.setdefault  # reading a missing pair inserts it
        key = ep.key
        if counts is not None:
            key = (key, counts[key])
        valid = ep.valid_actions()
        if ep.reward == 1:
            for a in valid:
                self.Q[(key, a)] = 1
            return None
        u = rng.rand()
        if self.epsilon > u:
            action = valid[rng.randint(len(valid))]
        else:
            best = -1
            action = None
            for a in valid:
                q = read((key, a), 0)
                if q > best:
                    best = q
                    action = a
        nxt = ep.branch()
        nxt.step(action, rng)
        nkey = nxt.key
        if counts is not None:
            nkey = (nkey, counts.get(nkey, 0) + 1)
        best_next = -1
        for b in nxt.valid_actions():
            q = read((nkey, b), 0)
            if q > best_next:
                best_next = q
        self.Q[(key, action)] = ep.reward + GAMMA * best_next
        return action


# --- the registry records (gdir.registry) ---------------------------------------------------------


def make_random(cell, fidelity) -> RandomAgent:
    return RandomAgent()


def make_td(cell, fidelity) -> TDAgent:
    """TD-Learning, epsilon 1 (a Test cell sets 0 after its Train runs, Algorithm 4)."""
    return TDAgent(epsilon=1.0)


def make_q(cell, fidelity) -> QAgent:
    return QAgent(epsilon=1.0)


def _register() -> None:
    from gdir.registry import ALGORITHM4_MODULES, AgentFamily, AgentSpec, register_agent, register_agent_family

    register_agent_family(
        AgentFamily(
            name="tabular",
            label="Tabular",
            modules=("gdir/agents/tabular.py", "gdir/agents/trajectory.py"),
            common=ALGORITHM4_MODULES,
            order=1,
        )
    )
    for order, (name, label, colour, make, test) in enumerate(
        (
            ("random", "Random", "#7f7f7f", make_random, False),
            ("td-train", "TD-Learning (Train)", "#bcbd22", make_td, False),
            ("td-test", "TD-Learning (Test)", "#17becf", make_td, True),
            ("q-train", "Q-Learning (Train)", "#8c564b", make_q, False),
            ("q-test", "Q-Learning (Test)", "#e377c2", make_q, True),
        ),
        start=1,
    ):
        register_agent(AgentSpec(name, "tabular", label, colour, order, make=make, train_first=test))


_register()
