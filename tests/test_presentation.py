"""Presentation out of compute (issue 22, item 3): labels, colours, order and titles of gdir's
env families and agents live in gdir/presentation.py, which no cell's computation loads, so a
relabel stales no result; the records read it on first access; a plugin's own values win."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import checkout_env

from gdir import key, presentation, registry
from gdir.cell import parse_cell
from gdir.fidelity import PAPER

ROOT = Path(__file__).resolve().parents[1]
MODULE = "gdir/presentation.py"


@pytest.mark.parametrize(
    "cell", ["walled-maze-10/explore-count-gdir/replay/trial-0", "cartpole-50/q-test/no-replay/trial-0"]
)
def test_a_cells_key_does_not_hold_the_presentation(cell):
    doc = key.compute(parse_cell(cell, runs=2), PAPER)
    modules = doc["provenance"]["key"]["modules"]
    assert "gdir/registry.py" in modules and any(m.startswith("gdir/envs/") for m in modules), modules
    assert MODULE not in modules, modules


def test_parsing_the_papers_cells_imports_no_presentation():
    code = """
import sys
import gdir.registry
from gdir import experiments as ex
cells = ex.all_cells() + ex.robustness_cells(lambda c: True, 1, 2)
for c in cells:
    ex.parse_cell(c.id)
for t in range(1, 40):
    try:
        ex.table_cells(t)
    except KeyError:
        pass
print(len(cells), "gdir.presentation" in sys.modules)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=checkout_env(), timeout=300)
    assert out.returncode == 0, out.stderr
    n, imported = out.stdout.split()
    assert int(n) > 300 and imported == "False", out.stdout


def _string_constants(path: Path) -> set[str]:
    """The string literals of a module that are not docstrings (what its code could show), nor
    an environment's own metadata (``EnvInfo(...)``, Tables 6 and 7: the env contract's
    ``info()``, which says, among the rest, its name and its intrinsic reward in words)."""
    tree = ast.parse(path.read_text())
    skip = {
        id(node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "EnvInfo":
            skip |= {id(n) for n in ast.walk(node)}
    return {
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in skip
    }


def test_no_presentation_fact_is_left_in_the_compute_modules():
    facts = set()
    for table in (presentation.ENV_FAMILIES, presentation.AGENT_FAMILIES, presentation.AGENTS):
        for entry in table.values():
            facts |= {v for v in entry.values() if isinstance(v, str) and v != "k"}  # "k": black, too short
    modules = [ROOT / "gdir/registry.py", *sorted((ROOT / "gdir/agents").glob("*.py"))]
    modules += sorted((ROOT / "gdir/envs").glob("*.py"))
    left = {str(p.relative_to(ROOT)): sorted(facts & _string_constants(p)) for p in modules}
    assert not {p: f for p, f in left.items() if f}, left


def test_the_records_read_the_presentation_and_a_plugins_own_values_win():
    registry.load_plugins()
    for f in registry.env_families(plugins=True):
        entry = presentation.ENV_FAMILIES[f.name]
        assert f.label == entry["label"] and f.order == entry.get("order") and f.gdir == entry["gdir"]
        if f.instance is not None:
            assert f.instance.varies == entry["instance"]
    for a in registry.agents():
        entry = presentation.AGENTS[a.name]
        assert (a.label, a.colour, a.order) == (entry["label"], entry["colour"], entry["order"])
        assert a.short_label == entry.get("short_label") and a.accent == entry.get("accent")
    for fam in registry.agent_families():
        assert (fam.label, fam.order) == tuple(presentation.AGENT_FAMILIES[fam.name].values())
    # the records hold no presentation value of their own (vars: what they were built with)
    assert vars(registry.agent("explore-count-gdir"))["label"] is None
    assert vars(registry.env_family("hanoi"))["env_title"] is None
    # a plugin's record passes its own; one without falls back to its name
    own = registry.AgentSpec("x-agent", "tabular", "X Agent", "#000000", 99, short_label="X")
    assert (own.label, own.colour, own.order, own.short_label) == ("X Agent", "#000000", 99, "X")
    bare = registry.AgentSpec("y-agent", "tabular")
    assert (bare.label, bare.colour, bare.accent) == ("y-agent", "k", None)
    assert registry.agents()[-1].order < bare.order  # after the paper's
