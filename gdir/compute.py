"""Computing one cell, whatever its protocol: Algorithm 4 (:mod:`gdir.evaluate`) or PPO.

The one place that knows both protocols, so that neither imports the other.

:func:`timed_compute_cell` records the code hash of the bytes this process compiled for the
cell's modules (:mod:`gdir.sources`), taken before computing, and raises
:class:`SourcesChanged` when a module's file on disk differs from those bytes, before or after
computing: a result is never labelled with code that did not compute it, and never written
when it is already stale.  A process that computes many cells calls
:func:`compute_or_restart`, which replaces the process by a fresh one instead.
"""

from __future__ import annotations

import os
import sys
import time

from gdir.cell import Cell, cell_modules
from gdir.fidelity import PAPER, Fidelity
from gdir.sources import SourcesChanged, check_unchanged, hash_compiled

__all__ = ["SourcesChanged", "compute_cell", "compute_or_restart", "timed_compute_cell"]

#: Restarts in a row (without a cell computed in between) after which compute_or_restart gives up.
MAX_RESTARTS = 3
RESTARTS_ENV = "GDIR_SOURCES_RESTARTS"


def compute_cell(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """The result document of ``cell`` without provenance: its agent family's own protocol
    (:mod:`gdir.protocols`, PPO), else Algorithm 4."""
    from gdir import protocols, registry

    own = protocols.protocol(cell.family)
    if own is not None:
        return registry.resolve(own.compute)(cell)
    from gdir.evaluate import run_cell

    return run_cell(cell, fidelity)


def timed_compute_cell(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """:func:`compute_cell` plus the provenance block (versions, times, code hash).

    ``provenance.code_hash`` is the hash of the bytes this process compiled for the cell's
    modules (imported here first if need be); :class:`SourcesChanged` when a module's file
    differs from them, checked before and after computing.
    """
    from gdir.provenance import provenance

    modules = cell_modules(cell)
    code = hash_compiled(modules)
    check_unchanged(modules)
    t0 = time.perf_counter()
    c0 = time.process_time()
    doc = compute_cell(cell, fidelity)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    check_unchanged(modules)
    doc["provenance"] = provenance(wall, cpu)
    doc["provenance"].update(doc.pop("_timing", {}))
    doc["provenance"]["code_hash"] = code
    return doc


def compute_or_restart(cell: Cell, fidelity: Fidelity = PAPER) -> dict:
    """:func:`timed_compute_cell` for a process that computes many cells (``gdir run-many``).

    When the sources changed since this process imported them, the process is replaced by a
    fresh one with the same command line (``os.execv``), which imports the code as it is now
    and starts again: the caller must skip cells already written with the current hash.  After
    :data:`MAX_RESTARTS` restarts in a row without a cell computed, :class:`SourcesChanged` is
    raised instead (sources that keep changing, or a module whose code cannot be known).
    """
    try:
        doc = timed_compute_cell(cell, fidelity)
    except SourcesChanged as exc:
        restarts = int(os.environ.get(RESTARTS_ENV, "0") or 0)
        if restarts >= MAX_RESTARTS:
            raise SourcesChanged(f"{exc}; gave up after {restarts} restarts") from None
        os.environ[RESTARTS_ENV] = str(restarts + 1)
        print(f"gdir: {exc}; restarting with the current sources", file=sys.stderr, flush=True)
        sys.stdout.flush()
        _reexec()
    os.environ.pop(RESTARTS_ENV, None)
    return doc


def _reexec() -> None:
    """Replace this process by the same command line in a fresh interpreter."""
    argv = [sys.executable, *sys.orig_argv[1:]]
    os.execv(sys.executable, argv)
