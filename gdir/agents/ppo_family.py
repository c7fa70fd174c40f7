"""The registry records of the PPO baseline (Section 3, Tables 36 and 39).

They live here, not in :mod:`gdir.agents.ppo`, because the PPO sets' code hash covers that
module byte for byte (``gdir/summary.py``, ``gdir/envs/classic.py``, ``gdir/agents/ppo.py``:
1.7 CPU-hours to recompute).  Nothing here changes what a set computes: names, colours and
which environments PPO applies to.
"""

from __future__ import annotations

from gdir.protocols import Protocol, register_protocol
from gdir.registry import AgentFamily, AgentSpec, register_agent, register_agent_family

register_agent_family(
    AgentFamily(
        name="ppo",
        label="PPO",
        modules=("gdir/agents/ppo.py",),
        common=("gdir/summary.py",),
        grammar=False,
        order=3,
    )
)
# Tables 36 and 39: PPO under the first-solve protocol, not Algorithm 4; it has no quirks.
register_protocol(Protocol("ppo", "gdir.agents.ppo:run_ppo_cell", quirks=False))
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
