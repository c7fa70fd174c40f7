"""Computing one cell, whatever its protocol: Algorithm 4 (:mod:`gdir.evaluate`) or PPO.

The one place that knows both protocols, so that neither imports the other.
"""

from __future__ import annotations

import time

from gdir.cell import Cell, code_hash
from gdir.fidelity import PAPER, Fidelity


def compute_cell(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """The result document of ``cell`` without provenance."""
    if cell.family == "ppo":
        from gdir.agents.ppo import run_ppo_cell

        return run_ppo_cell(cell)
    from gdir.evaluate import run_cell

    return run_cell(cell, fidelity)


def timed_compute_cell(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """:func:`compute_cell` plus the provenance block (versions, times, code hash)."""
    from gdir.provenance import provenance

    t0 = time.perf_counter()
    c0 = time.process_time()
    doc = compute_cell(cell, fidelity)
    doc["provenance"] = provenance(time.perf_counter() - t0, time.process_time() - c0)
    doc["provenance"].update(doc.pop("_timing", {}))
    doc["provenance"]["code_hash"] = code_hash(cell)
    return doc
