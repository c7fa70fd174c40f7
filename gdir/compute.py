"""Computing one cell, whatever its protocol: Algorithm 4 (:mod:`gdir.evaluate`) or PPO.

The one place that dispatches on the agent family's protocol (:attr:`gdir.registry.AgentFamily.compute`).  It computes the
result document without provenance; :func:`gdir.key.compute` runs it in a process of its own and
adds the provenance and the observed key.
"""

from __future__ import annotations

from gdir.cell import Cell
from gdir.fidelity import PAPER, Fidelity

__all__ = ["compute_cell"]


def compute_cell(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """The result document of ``cell`` without provenance: its agent family's own protocol
    (PPO), else Algorithm 4."""
    from gdir import registry

    own = registry.agent_family(cell.family).compute
    if own is not None:
        return registry.resolve(own)(cell)
    from gdir.evaluate import run_cell

    return run_cell(cell, fidelity)
