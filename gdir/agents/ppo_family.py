"""The registry records of the PPO baseline (Section 3, Tables 36 and 39).

They live beside :mod:`gdir.agents.ppo`, not in it, so that listing the agents imports neither
the PPO module's numpy nor, through it, torch: the family's protocol is named by a string and
imported when a PPO set is computed.
"""

from __future__ import annotations

from gdir.registry import AgentFamily, AgentSpec, register_agent, register_agent_family

# Labels, colours and order: gdir/presentation.py (no cell's computation imports it).
register_agent_family(
    # Tables 36 and 39: PPO under the first-solve protocol, not Algorithm 4; it has no quirks.
    AgentFamily(name="ppo", compute="gdir.agents.ppo:run_ppo_cell", quirks=False)
)
register_agent(AgentSpec("ppo-discrete", "ppo", applies_to=("continuous",)))
register_agent(AgentSpec("ppo-continuous", "ppo", applies_to=("continuous",)))
