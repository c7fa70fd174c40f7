"""PPO sets (``gdir.agents.ppo``) are repeatable on the same versions, with a small run budget.

Each run is one SB3 rollout of 2048 steps plus 10 training epochs (~1.5 s on one thread), so
these tests use ``max_runs`` of 1-2.
"""

from __future__ import annotations

import importlib.util
import json
import warnings
from pathlib import Path

import pytest

# Found, not imported: collecting this file (every run of the suite does, deselected or not)
# should not cost torch's import; gdir.agents.ppo imports them when a set is computed.
for _name in ("stable_baselines3", "torch"):
    if importlib.util.find_spec(_name) is None:
        pytest.skip(f"{_name} is not installed", allow_module_level=True)

from conftest import require, require_file

from gdir.agents.ppo import run_ppo_cell
from gdir.experiments import parse_cell
from gdir.results import SCHEMA, SUMMARY_KEYS

ROOT = Path(__file__).resolve().parents[1]
CELL = "cartpole-50/ppo-discrete/no-replay/trial-3"

#: SB3 trains: the integration run (`python -m pytest -q -m integration`).
pytestmark = [
    pytest.mark.integration,
    pytest.mark.filterwarnings("ignore::DeprecationWarning", "ignore::UserWarning"),
]


def run(cid: str, max_runs: int) -> dict:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return run_ppo_cell(parse_cell(cid), max_runs=max_runs)


@pytest.fixture(scope="module")
def twice():
    return run(CELL, 2), run(CELL, 2)


def check_document(doc: dict, cid: str, max_runs: int) -> None:
    assert doc["schema"] == SCHEMA
    assert doc["cell"]["id"] == cid
    assert doc["cell"]["agent"] == parse_cell(cid).agent
    assert doc["fidelity"] == "paper"
    runs = doc["runs_detail"]
    assert 1 <= len(runs) <= max_runs
    for i, r in enumerate(runs):
        assert set(r) >= {"solved", "steps", "memory", "eval_reward"}
        assert r["eval_reward"] in (0.0, 1.0)
        assert r["solved"] == (r["eval_reward"] == 1.0)
        assert r["memory"] is None
        assert isinstance(r["steps"], int) and 1 <= r["steps"] <= 200
        if r["solved"]:
            assert i == len(runs) - 1  # a set stops at its first solve
    s = doc["summary"]
    assert set(SUMMARY_KEYS) <= set(s)
    # a set stops at its first solve, so its summary is known from the last run alone
    last = runs[-1]
    if last["solved"]:
        expected = {"solve_count": 1, "runs": len(runs), "first_solve_run": len(runs)}
        expected |= {"steps_avg": last["steps"], "steps_min": last["steps"], "steps_max": last["steps"]}
    else:
        assert len(runs) == max_runs
        expected = {"solve_count": 0, "runs": max_runs, "first_solve_run": None}
        expected |= {"steps_avg": None, "steps_min": None, "steps_max": None}
    expected["first_solve_memory"] = None
    assert {k: s[k] for k in SUMMARY_KEYS} == expected
    assert s["runs_budget"] == max_runs
    assert "_timing" in doc and len(doc["_timing"]["run_seconds"]) == len(runs)


def test_same_set_twice_is_identical(twice):
    a, b = twice
    assert a["runs_detail"] == b["runs_detail"]
    assert a["summary"] == b["summary"]
    assert {k: v for k, v in a.items() if k != "_timing"} == {k: v for k, v in b.items() if k != "_timing"}


def test_document_shape(twice):
    for doc in twice:
        check_document(doc, CELL, 2)


def test_prefix_of_committed_set(twice):
    """The committed 100-run set starts with the same runs (same versions only)."""
    path = require_file(ROOT / "results" / f"{CELL}.json", "a committed PPO set")
    committed = json.loads(path.read_text())
    import stable_baselines3
    import torch

    versions = committed.get("provenance", {}).get("versions", {})
    require(
        versions.get("torch") == torch.__version__
        and versions.get("stable_baselines3") == stable_baselines3.__version__,
        f"a PPO set made with the installed torch {torch.__version__} and stable-baselines3 "
        f"{stable_baselines3.__version__} ({path} has {versions})",
    )
    ours = twice[0]["runs_detail"]
    assert committed["runs_detail"][: len(ours)] == ours


def test_other_trial_gives_a_valid_document():
    cid = "cartpole-50/ppo-discrete/no-replay/trial-4"
    doc = run(cid, 1)
    check_document(doc, cid, 1)
