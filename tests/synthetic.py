"""Synthetic result files that pass :func:`gdir.results.load_result`.

A table test describes a cell by the summary it wants printed; :func:`runs_for` builds per-run
records whose summary (:func:`gdir.summary.summarise`) has exactly that solve count, first solve
run, first solve memory, min and max, and the average nearest to the one asked for that whole
step counts allow (an average the records cannot reach exactly is rounded to the nearest
reachable one).
"""

from __future__ import annotations

import json
from pathlib import Path

from gdir.summary import SCHEMA, summarise

CODE_HASH = "0123456789abcdef"


def runs_for(solve_count, first, memory, avg, mn, mx, runs: int = 100) -> list[dict]:
    """Records of ``runs`` runs: ``solve_count`` solved, from run ``first`` (1-based) on."""
    records = [{"solved": False, "steps": 1000, "memory": None} for _ in range(runs)]
    if not solve_count:
        return records
    assert first is not None and first - 1 + solve_count <= runs, (solve_count, first, runs)
    mn, mx = int(mn), int(mx)
    if solve_count == 1:
        steps = [mn]
    else:
        steps = [mn] * (solve_count - 1) + [mx]
        target = round(avg * solve_count) if avg is not None else sum(steps)
        extra = max(0, target - sum(steps))
        for i in range(1, solve_count - 1):  # raise the middle runs towards mx
            add = min(extra, mx - mn)
            steps[i] += add
            extra -= add
    for k, s in enumerate(steps):
        records[first - 1 + k] = {"solved": True, "steps": s, "memory": memory}
    return records


def result_doc(cell, records: list[dict], runs: int | None = None) -> dict:
    """A complete, valid result document of ``cell`` (a :class:`gdir.cell.Cell`)."""
    return {
        "schema": SCHEMA,
        "cell": {
            "id": cell.id,
            "env": cell.env,
            "agent": cell.agent,
            "replay": cell.replay,
            "trial": cell.trial,
            "runs": len(records) if runs is None else runs,
        },
        "fidelity": "paper",
        "summary": summarise(records),
        "runs_detail": records,
        "provenance": {"code_hash": CODE_HASH},
    }


def write_result(root: Path, cell, solve_count, first, memory, avg, mn, mx, runs: int = 100) -> dict:
    """Write a valid result of ``cell`` under ``root`` printing (about) the given summary."""
    doc = result_doc(cell, runs_for(solve_count, first, memory, avg, mn, mx, runs))
    path = Path(root) / f"{cell.id}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))
    return doc


def with_provenance(doc: dict) -> dict:
    """A computed document (``run_cell``, no provenance) as it is written to ``results/``."""
    from gdir.cell import code_hash
    from gdir.experiments import parse_cell

    return {**doc, "provenance": {"code_hash": code_hash(parse_cell(doc["cell"]["id"]))}}


#: Agents whose synthetic runs draw random numbers (seed-dependent): the others are seed-invariant.
DRAWING = ("random", "td-train", "q-train", "go-explore", "go-explore-gdir")


def write_cells(root: Path, cells, runs: int = 20, current: bool = True) -> list[str]:
    """A valid result of each cell under ``root``, its numbers drawn from its id (crc32): first
    solve run, solve count, min steps vary by cell, about one cell in seven unsolved; runs of an
    agent in :data:`DRAWING` record random draws.  ``current``: the provenance records the
    cell's code hash (a planner sees the result as up to date)."""
    import zlib

    from gdir.cell import code_hash

    out = []
    for cell in cells:
        h = zlib.crc32(cell.id.encode())
        first = None if h % 7 == 0 else 1 + h % (runs - 2)
        solves = 0 if first is None else 1 + (h >> 3) % (runs - first + 1)
        mn = 60 + (h >> 6) % 40
        records = runs_for(solves, first, 5 if first else None, mn + 10, mn, mn + 30, runs)
        for r in records:
            r["draws"] = 7 if cell.agent in DRAWING else 0
        doc = result_doc(cell, records)
        if current:
            doc["provenance"] = {"code_hash": code_hash(cell)}
        path = Path(root) / f"{cell.id}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(doc))
        out.append(cell.id)
    return out
