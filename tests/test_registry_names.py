"""No module of gdir/ names an environment family or an agent, except where the names live.

The registry (:mod:`gdir.registry`) holds every fact about a family or an agent; the records
are declared in the environment and agent modules; the paper's own data names them too: the
grid (:mod:`gdir.experiments`: which cells feed which table and figure), the claims' sentences
(:mod:`gdir.claims`) and the quirks (:mod:`gdir.quirks`, which cells each quirk touches).  Every
other module (the cell grammar, the frame, tables, figures, robustness, the gate, the CLI)
takes names, labels, groups and twins from the registry: a string literal that spells one of
them is a second place for a fact, and this test fails on it.

A literal counts as spelling a name when it is the name, or an id that begins with it
(``walled-maze-100``, ``explore-count-random-5``); docstrings are prose and not looked at.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from gdir import registry

REPO = Path(__file__).resolve().parents[1]
GDIR = REPO / "gdir"

#: Where family and agent names may be spelled, and why.
ALLOWED = {
    "gdir/registry.py": "the registry (its index of where the paper's records are declared)",
    "gdir/envs/*.py": "the environment modules declare their families",
    "gdir/agents/*.py": "the agent modules declare their agents",
    "gdir/experiments.py": "the paper's grid: which cells feed which table and figure",
    "gdir/claims/*.py": "the claims' sentences and the cells each claim reads",
    "gdir/quirks.py": "the paper's quirks and the cells each touches",
}
#: Literals a module may still spell, exactly these and no other, and why.  gdir/cell.py is in
#: every Algorithm 4 cell's code hash, and the committed results were computed with its bytes as
#: they are: its re-exported lists ask the registry by family name.  The test fails when an entry
#: is no longer needed, so the next edit of cell.py removes it.
PENDING = {
    "gdir/cell.py": {"tabular", "go-explore", "ppo"},
}
ID = re.compile(r"[a-z0-9]+(?:-[a-z0-9]+)*")


def _names() -> set[str]:
    names = {f.name for f in registry.env_families()} | {f.name for f in registry.agent_families()}
    for spec in registry.agents():
        names.add(spec.name if spec.pattern is None else spec.name.rsplit("-", 1)[0])
    return names


def _allowed(rel: str) -> bool:
    return any(Path(rel).match(pattern) for pattern in ALLOWED)


def _docstrings(tree: ast.AST) -> set[int]:
    ids = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                ids.add(id(body[0].value))
    # attribute docstrings: a string expression right after an assignment
    for node in ast.walk(tree):
        for field in ("body", "orelse"):
            stmts = getattr(node, field, None)
            for stmt in stmts if isinstance(stmts, list) else []:
                if isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant):
                    ids.add(id(stmt.value))
    return ids


def spelled(text: str, names: set[str]) -> str | None:
    """The name ``text`` spells (the name itself, or an id beginning with it), else None."""
    for piece in {text, text.strip("-")}:
        if not ID.fullmatch(piece):
            continue
        for name in sorted(names, key=len, reverse=True):
            if piece == name or piece.startswith(name + "-"):
                return name
    return None


def offences(source: str, names: set[str]) -> list[tuple[int, str, str]]:
    """``(line, literal, name)`` of every string literal (docstrings aside) that spells a name."""
    tree = ast.parse(source)
    skip = _docstrings(tree)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip:
            name = spelled(node.value, names)
            if name is not None:
                out.append((node.lineno, node.value, name))
    return sorted(out)


def _modules() -> list[str]:
    return sorted(p.relative_to(REPO).as_posix() for p in GDIR.rglob("*.py"))


@pytest.mark.parametrize("rel", [m for m in _modules() if not _allowed(m)])
def test_no_module_spells_a_family_or_agent_name(rel):
    found = offences((REPO / rel).read_text(), _names())
    pending = PENDING.get(rel, set())
    if pending:
        assert {text for _, text, _ in found} >= pending, f"{rel}: PENDING lists names it no longer spells"
        found = [f for f in found if f[1] not in pending]
    assert not found, f"{rel} spells registry names (take them from gdir.registry): " + "; ".join(
        f"line {line}: {text!r} ({name})" for line, text, name in found
    )


def test_the_lint_finds_a_planted_name():
    names = _names()
    planted = 'def f(cell):\n    """walled-maze-10 in a docstring is prose."""\n    return cell.agent == "q-test"\n'
    assert offences(planted, names) == [(3, "q-test", "q-test")]
    assert spelled("walled-maze-100", names) == "walled-maze"
    assert spelled("explore-count-random-", names) == "explore-count-random"
    assert spelled("ppo", names) == "ppo"
    assert spelled("random intrinsic reward range", names) is None  # prose, not an id
    assert spelled("gdir/envs/maze.py", names) is None
