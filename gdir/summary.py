"""The summary of a cell's runs (Section 4.4): what the tables print.

Kept apart from file handling (:mod:`gdir.results`) because every cached result depends on it.
"""

from __future__ import annotations

SCHEMA = 1
SUMMARY_KEYS = (
    "solve_count",
    "runs",
    "first_solve_run",
    "first_solve_memory",
    "steps_avg",
    "steps_min",
    "steps_max",
)


def summarise(runs_detail: list[dict]) -> dict:
    """The summary of Algorithm 4's per-run outcomes (``reference-semantics.md``)."""
    solved = [r for r in runs_detail if r["solved"]]
    first = next((i for i, r in enumerate(runs_detail) if r["solved"]), None)
    steps = [r["steps"] for r in solved]
    return {
        "solve_count": len(solved),
        "runs": len(runs_detail),
        "first_solve_run": None if first is None else first + 1,
        "first_solve_memory": None if first is None else runs_detail[first]["memory"],
        "steps_avg": sum(steps) / len(steps) if steps else None,
        "steps_min": min(steps) if steps else None,
        "steps_max": max(steps) if steps else None,
    }
