"""``gdir.summary.summarise`` on hand-written runs, every number worked out by hand."""

from __future__ import annotations

from gdir.summary import SCHEMA, SUMMARY_KEYS, summarise


def run(solved: bool, steps: int, memory=None) -> dict:
    return {"solved": solved, "steps": steps, "memory": memory}


def test_schema_and_keys_are_pinned():
    assert SCHEMA == 1
    assert SUMMARY_KEYS == (
        "solve_count",
        "runs",
        "first_solve_run",
        "first_solve_memory",
        "steps_avg",
        "steps_min",
        "steps_max",
    )


def test_summary_of_mixed_runs():
    # runs 1, 2 unsolved; run 3 solves first (memory 12); runs 3, 5, 6 solve in 40, 31, 60 steps
    runs = [run(False, 500, 3), run(False, 500, 7), run(True, 40, 12), run(False, 500, 15)]
    runs += [run(True, 31, 20), run(True, 60, 21)]
    assert summarise(runs) == {
        "solve_count": 3,
        "runs": 6,
        "first_solve_run": 3,
        "first_solve_memory": 12,
        "steps_avg": 131 / 3,
        "steps_min": 31,
        "steps_max": 60,
    }
    assert list(summarise(runs)) == list(SUMMARY_KEYS)


def test_summary_of_no_solve():
    assert summarise([run(False, 200, 5)] * 4) == {
        "solve_count": 0,
        "runs": 4,
        "first_solve_run": None,
        "first_solve_memory": None,
        "steps_avg": None,
        "steps_min": None,
        "steps_max": None,
    }
    assert summarise([])["runs"] == 0 and summarise([])["first_solve_run"] is None


def test_summary_first_run_solves_with_memory_zero():
    s = summarise([run(True, 7, 0), run(True, 9, 4)])
    assert (s["first_solve_run"], s["first_solve_memory"]) == (1, 0)
    assert (s["steps_avg"], s["steps_min"], s["steps_max"]) == (8.0, 7, 9)
    assert isinstance(s["steps_min"], int) and isinstance(s["steps_avg"], float)


def test_summary_of_the_random_agent_has_no_memory():
    s = summarise([run(False, 100), run(True, 55), run(True, 53)])
    assert s["first_solve_run"] == 2 and s["first_solve_memory"] is None
    assert (s["solve_count"], s["steps_avg"], s["steps_min"], s["steps_max"]) == (2, 54.0, 53, 55)
