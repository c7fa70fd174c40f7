"""An agent of a user's own for gdir (the README's plugin-agent example).

Greedy GDIR: from each state, the valid action whose next state has the highest GDIR (the
lookahead's fourth field), ties broken by the generator; it remembers nothing.  Registered
through the entry-point group ``gdir.agents`` (``greedy = "greedy_agent:register"``): an
:class:`~gdir.registry.AgentFamily` and one :class:`~gdir.registry.AgentSpec`.
"""

from gdir.registry import AgentFamily, AgentSpec, register_agent, register_agent_family


class GreedyAgent:
    has_go_phase = False  # no Go phase (Go-Explore's return to a cell)
    has_replay = False  # no hippocampal replay

    def act(self, ep, actions, counts, replay, rng):
        """The action to take from episode ``ep`` (never mutated), or None when it is done."""
        if ep.done:
            return None
        outcomes = ep.outs if ep.outs is not None else ep.lookahead()
        if not outcomes:
            return None
        best = max(o[3] for o in outcomes)
        ties = [o[0] for o in outcomes if o[3] == best]
        return ties[rng.randint(len(ties))]

    def memory_size(self):
        return None  # reported as '-'


def make(cell, fidelity) -> GreedyAgent:
    return GreedyAgent()


def register() -> None:
    register_agent_family(
        AgentFamily(name="greedy", label="Greedy")
    )
    register_agent(
        AgentSpec(
            name="greedy-gdir",
            family="greedy",
            label="Greedy GDIR",
            colour="#000000",
            order=100,
            applies_to=("discrete",),
            gdir=True,
            make=make,
        )
    )
