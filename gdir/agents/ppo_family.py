"""The registry records of the PPO baseline (Section 3, Tables 36 and 39).

They live beside :mod:`gdir.agents.ppo`, not in it, so that listing the agents imports neither
the PPO module's numpy nor, through it, torch: the family's protocol is named by a string and
imported when a PPO set is computed.
"""

from __future__ import annotations

from gdir.registry import AgentFamily, AgentSpec, register_agent, register_agent_family

register_agent_family(
    # Tables 36 and 39: PPO under the first-solve protocol, not Algorithm 4; it has no quirks.
    AgentFamily(name="ppo", label="PPO", compute="gdir.agents.ppo:run_ppo_cell", quirks=False, order=3)
)
register_agent(
    AgentSpec(
        "ppo-discrete",
        "ppo",
        "PPO (Discretized State)",
        "#2ca02c",
        13,
        applies_to=("continuous",),
        short_label="PPO (discrete)",
    )
)
register_agent(
    AgentSpec(
        "ppo-continuous",
        "ppo",
        "PPO (Continuous State)",
        "#98df8a",
        14,
        applies_to=("continuous",),
        short_label="PPO (continuous)",
    )
)
