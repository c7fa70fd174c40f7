"""Mutation testing of the gate, the loader, the summary, the table renderer, the results frame,
the robustness study and the claims engine.

    nice -n 5 python tests/mutation.py                      # every module in MODULES
    nice -n 5 python tests/mutation.py gdir/check.py        # one module
    python tests/mutation.py --list gdir/summary.py         # the mutants, without running them

A small AST mutator (mutmut 3 only mutates code inside functions, so it cannot change the gate's
class order, its significance level or the escapers' tables, which are module constants).  Each
mutant is one change to one node of the module -- a number +1, a string wrapped in ``XX``, a
comparison, arithmetic or boolean operator swapped, ``not`` or unary ``-`` dropped, ``True`` and
``False`` swapped, an element of a literal tuple/list/set/dict dropped or two neighbours swapped,
a keyword argument dropped, a statement replaced by ``pass``, a returned value by ``None``,
``break`` and ``continue`` swapped.  Docstrings (any bare string statement) are not mutated.  Swaps of two elements of a
set literal are listed as ``equivalent`` without running (a set has no order).

The repository is copied to a scratch folder; for each mutant the module is rewritten there and
the module's tests (``MODULES``) run with ``-x`` in a process forked from one that has already
imported the heavy dependencies (numpy, scipy, jinja2, gymnasium, pytest), with the scratch copy
first on ``sys.path`` and on ``PYTHONPATH`` and *this* working copy after it on ``PYTHONPATH``:
another working copy is "installed", and the tests must still test the mutated one
(``conftest.run_gdir``).  A mutant is *killed* when the tests fail (or time out), *survived*
when they pass.  Survivors are listed with line, column and the mutated source line; the JSON
report (``--out``) records every mutant.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import shutil
import signal
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: Module -> the tests that must kill its mutants (fastest first: ``-x`` stops at the first failure).
MODULES: dict[str, list[str]] = {
    "gdir/summary.py": ["tests/test_summary.py", "tests/test_results.py", "tests/test_determinism.py"],
    "gdir/results.py": ["tests/test_results.py", "tests/test_determinism.py", "tests/test_tables.py"],
    "gdir/check.py": ["tests/test_gate.py", "tests/test_golden.py", "tests/test_check.py"],
}
#: The table renderer, split into modules (``gdir/tables/``): each one's mutants must be killed
#: by the table tests (escaping and bolding rules first, then the renders against literal text).
_TABLE_TESTS = ["tests/test_gate.py", "tests/test_tables.py", "tests/test_tables_published.py", "tests/test_golden.py"]
for _name in ("format", "render", "data", "agents", "trials", "ppo", "grid", "ablation", "replay", "spec", "__init__"):
    MODULES[f"gdir/tables/{_name}.py"] = _TABLE_TESTS
#: The results frame, the robustness study's statistics and report, the claims engine and views
#: (run with ``--every``: hundreds of mutants each; MUTATION.md gives the sample).
MODULES["gdir/frame.py"] = ["tests/test_frame.py", "tests/test_derived_outputs.py"]
MODULES["gdir/robustness.py"] = ["tests/test_robustness.py", "tests/test_derived_outputs.py"]
_CLAIMS_TESTS = ["tests/test_claims_engine.py", "tests/test_claims.py"]
MODULES["gdir/claims/engine.py"] = _CLAIMS_TESTS
MODULES["gdir/claims/views.py"] = _CLAIMS_TESTS
COPY = ("gdir", "tests", "paper_tables", "results", "results-clean-r100", "workflow", "Snakefile", "pyproject.toml")
PRELOAD = ("numpy", "scipy.stats", "jinja2", "gymnasium", "pytest", "csv", "decimal", "json", "pandas", "xdist")


@dataclass
class Mutant:
    index: int
    line: int
    col: int
    kind: str
    source_line: str
    status: str = "pending"
    seconds: float = 0.0


# --- generating mutants ------------------------------------------------------------------------

CMP_SWAP = {
    ast.Lt: ast.LtE,
    ast.LtE: ast.Lt,
    ast.Gt: ast.GtE,
    ast.GtE: ast.Gt,
    ast.Eq: ast.NotEq,
    ast.NotEq: ast.Eq,
    ast.In: ast.NotIn,
    ast.NotIn: ast.In,
    ast.Is: ast.IsNot,
    ast.IsNot: ast.Is,
}
BIN_SWAP = {
    ast.Add: ast.Sub,
    ast.Sub: ast.Add,
    ast.Mult: ast.Div,
    ast.Div: ast.Mult,
    ast.FloorDiv: ast.Div,
    ast.Mod: ast.FloorDiv,
    ast.Pow: ast.Mult,
    ast.BitOr: ast.BitAnd,
    ast.BitAnd: ast.BitOr,
}
SIMPLE_STMTS = (ast.Assign, ast.AugAssign, ast.AnnAssign, ast.Expr, ast.Raise, ast.Return, ast.Delete)


def _docstrings(tree: ast.AST) -> set[int]:
    """Every statement that is a bare string (docstrings, and the attribute docstrings below a
    field or a constant): a program never reads one, so replacing or rewording it is equivalent."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
            out.add(id(node))
            out.add(id(node.value))
    return out


def _skip(node: ast.AST, parents: dict[int, ast.AST]) -> bool:
    """Nodes not worth mutating: ``from __future__``, imports, type annotations, ``__all__``."""
    p = node
    while p is not None:
        if isinstance(p, ast.Import | ast.ImportFrom):
            return True
        parent = parents.get(id(p))
        if isinstance(parent, ast.arg) and p is parent.annotation:
            return True
        if isinstance(parent, ast.FunctionDef) and p is parent.returns:
            return True
        if isinstance(parent, ast.AnnAssign) and p is parent.annotation:
            return True
        p = parent
    return False


def mutations(node: ast.AST, docstrings: set[int]) -> list[str]:
    """The kinds of mutation that apply to ``node``."""
    out = []
    if isinstance(node, ast.Constant) and id(node) not in docstrings:
        v = node.value
        if isinstance(v, bool):
            out.append("bool")
        elif isinstance(v, int | float):
            out.append("number+1")
        elif isinstance(v, str):
            out.append("string")
    elif isinstance(node, ast.Compare):
        out += [f"cmp{i}" for i, op in enumerate(node.ops) if type(op) in CMP_SWAP]
    elif isinstance(node, ast.BinOp) and type(node.op) in BIN_SWAP:
        out.append("binop")
    elif isinstance(node, ast.AugAssign) and type(node.op) in BIN_SWAP:
        out.append("augop")
    elif isinstance(node, ast.BoolOp):
        out.append("boolop")
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not | ast.USub):
        out.append("unary")
    elif isinstance(node, ast.Break | ast.Continue):
        out.append("loopjump")
    elif isinstance(node, ast.IfExp):
        out.append("ifexp-body")
        out.append("ifexp-orelse")
    if isinstance(node, ast.Tuple | ast.List | ast.Set) and len(node.elts) >= 2:
        if not any(isinstance(e, ast.Starred) for e in node.elts) and isinstance(
            getattr(node, "ctx", ast.Load()), ast.Load
        ):
            out += [f"drop{i}" for i in range(len(node.elts))]
            # swapping two elements of a set literal changes nothing: listed, never run
            swap = "setswap" if isinstance(node, ast.Set) else "swap"
            out += [f"{swap}{i}" for i in range(len(node.elts) - 1)]
    if isinstance(node, ast.Dict) and len(node.keys) >= 1 and None not in node.keys:
        out += [f"dropkey{i}" for i in range(len(node.keys))]
    if isinstance(node, ast.Call):
        out += [f"dropkw{i}" for i, kw in enumerate(node.keywords) if kw.arg is not None]
    if isinstance(node, SIMPLE_STMTS) and id(node) not in docstrings:
        out.append("pass")
    if (
        isinstance(node, ast.Return)
        and node.value is not None
        and not (isinstance(node.value, ast.Constant) and node.value.value is None)
    ):
        out.append("return-none")
    return out


def apply(node: ast.AST, kind: str, parent: ast.AST) -> None:
    """Mutate ``node`` in place (or in ``parent``)."""

    def replace(new: ast.AST) -> None:
        for field, value in ast.iter_fields(parent):
            if value is node:
                setattr(parent, field, new)
                return
            if isinstance(value, list):
                for i, item in enumerate(value):
                    if item is node:
                        value[i] = new
                        return
        raise AssertionError("node not found in its parent")

    if kind == "bool":
        node.value = not node.value
    elif kind == "number+1":
        node.value = node.value + 1
    elif kind == "string":
        node.value = f"XX{node.value}XX"
    elif kind.startswith("cmp"):
        i = int(kind[3:])
        node.ops[i] = CMP_SWAP[type(node.ops[i])]()
    elif kind in ("binop", "augop"):
        node.op = BIN_SWAP[type(node.op)]()
    elif kind == "boolop":
        node.op = ast.Or() if isinstance(node.op, ast.And) else ast.And()
    elif kind == "unary":
        replace(node.operand)
    elif kind == "loopjump":
        replace(ast.Continue() if isinstance(node, ast.Break) else ast.Break())
    elif kind == "ifexp-body":
        replace(node.body)
    elif kind == "ifexp-orelse":
        replace(node.orelse)
    elif kind.startswith("dropkey"):
        i = int(kind[7:])
        del node.keys[i]
        del node.values[i]
    elif kind.startswith("dropkw"):
        del node.keywords[int(kind[6:])]
    elif kind.startswith("drop"):
        del node.elts[int(kind[4:])]
    elif kind.startswith(("swap", "setswap")):
        i = int(kind.removeprefix("set")[4:])
        node.elts[i], node.elts[i + 1] = node.elts[i + 1], node.elts[i]
    elif kind == "pass":
        replace(ast.Pass())
    elif kind == "return-none":
        node.value = ast.Constant(None)
    else:
        raise ValueError(kind)


def _walk(tree: ast.AST):
    """Nodes in a fixed order with their parents (``ast.walk`` order, deterministic)."""
    parents: dict[int, ast.AST] = {}
    for parent in ast.walk(tree):
        for child in ast.iter_child_nodes(parent):
            parents[id(child)] = parent
    return list(ast.walk(tree)), parents


def enumerate_mutants(source: str) -> list[tuple[int, str, Mutant]]:
    tree = ast.parse(source)
    docstrings = _docstrings(tree)
    nodes, parents = _walk(tree)
    lines = source.splitlines()
    out = []
    for ni, node in enumerate(nodes):
        if not hasattr(node, "lineno") or _skip(node, parents):
            continue
        for kind in mutations(node, docstrings):
            m = Mutant(len(out), node.lineno, node.col_offset, kind, lines[node.lineno - 1].strip())
            out.append((ni, kind, m))
    return out


def mutated_source(source: str, node_index: int, kind: str) -> str | None:
    tree = ast.parse(source)
    nodes, parents = _walk(tree)
    node = nodes[node_index]
    apply(node, kind, parents.get(id(node)))
    ast.fix_missing_locations(tree)
    try:
        text = ast.unparse(tree)
        compile(text, "<mutant>", "exec")
    except (SyntaxError, ValueError, TypeError):
        return None  # e.g. an empty body after dropping a statement
    return text


# --- running ---------------------------------------------------------------------------------


def make_scratch(root: Path) -> Path:
    dst = Path(tempfile.mkdtemp(prefix="gdir-mutants-")) / "repo"
    dst.mkdir()
    for name in COPY:
        src = root / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__", ".locks", "*.tmp"))
        elif src.exists():
            shutil.copy2(src, dst / name)
    return dst


def run_tests(scratch: Path, tests: list[str], timeout: float) -> tuple[str, float]:
    """Fork; the child runs pytest on the scratch copy.  Returns (killed|survived|timeout, s)."""
    start = time.monotonic()
    pid = os.fork()
    if pid == 0:  # child
        try:
            os.chdir(scratch)
            for name in [m for m in sys.modules if m == "gdir" or m.startswith("gdir.") or m == "conftest"]:
                del sys.modules[name]
            sys.path.insert(0, str(scratch))
            import pytest

            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull, 2)
            code = pytest.main(["-x", "-q", "-n", "0", "-p", "no:cacheprovider", *[str(scratch / t) for t in tests]])
            os._exit(int(code))
        except BaseException:
            os._exit(99)
    deadline = start + timeout
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            return "timeout", time.monotonic() - start
        time.sleep(0.05)
    code = os.waitstatus_to_exitcode(status)
    seconds = time.monotonic() - start
    if code == 0:
        return "survived", seconds
    if code == 5:  # no tests collected: a broken selection, not a kill
        raise SystemExit(f"no tests collected from {tests}")
    return "killed", seconds


def mutate_module(module: str, scratch: Path, timeout: float, only: set[int] | None, log) -> list[Mutant]:
    tests = [t for t in MODULES[module] if (REPO / t).exists()]
    target = scratch / module
    original = (REPO / module).read_text()
    found = enumerate_mutants(original)
    # the unmutated module must pass its tests, else every mutant would count as killed
    target.write_text(original)
    status, secs = run_tests(scratch, tests, timeout)
    if status != "survived":
        raise SystemExit(f"{module}: the tests fail without any mutation ({status}); fix them first")
    log(f"{module}: {len(found)} mutants, tests {' '.join(tests)} (clean run {secs:.1f} s)")
    out = []
    t0 = time.monotonic()
    try:
        for ni, kind, m in found:
            if only is not None and m.index not in only:
                continue
            if kind.startswith("setswap"):
                m.status = "equivalent"
                out.append(m)
                continue
            text = mutated_source(original, ni, kind)
            if text is None:
                m.status = "invalid"
                out.append(m)
                continue
            target.write_text(text)
            m.status, m.seconds = run_tests(scratch, tests, timeout)
            out.append(m)
            if len(out) % 50 == 0:
                log(f"  ... {len(out)} of {len(found)} ({time.monotonic() - t0:.0f} s)")
            if m.status == "survived":
                log(f"  SURVIVED #{m.index} {module}:{m.line}:{m.col} {m.kind}: {m.source_line}")
    finally:
        target.write_text(original)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("modules", nargs="*", default=list(MODULES))
    ap.add_argument("--list", action="store_true", help="print the mutants and stop")
    ap.add_argument("--only", help="comma-separated mutant indices (one module)")
    ap.add_argument(
        "--every", type=int, default=1, help="deterministic sample: run only mutants whose index is OFFSET mod EVERY"
    )
    ap.add_argument("--offset", type=int, default=0, help="see --every")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant")
    ap.add_argument("--out", default=None, help="JSON report path")
    args = ap.parse_args(argv)
    for module in args.modules:
        if module not in MODULES:
            ap.error(f"unknown module {module!r}; valid: {', '.join(MODULES)}")
    if args.list:
        for module in args.modules:
            for ni, kind, m in enumerate_mutants((REPO / module).read_text()):
                ok = mutated_source((REPO / module).read_text(), ni, kind) is not None
                print(f"{module}:{m.line}:{m.col} #{m.index} {kind}{'' if ok else ' (invalid)'}: {m.source_line}")
        return 0
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ["PYTHONDONTWRITEBYTECODE"] = "1"
    sys.dont_write_bytecode = True
    scratch = make_scratch(REPO)
    # another working copy (this one) on PYTHONPATH, after the scratch copy under test
    os.environ["PYTHONPATH"] = os.pathsep.join([str(scratch), str(REPO)])
    for name in PRELOAD:
        __import__(name)
    only = {int(i) for i in args.only.split(",")} if args.only else None
    if args.every > 1:
        sample = {i for i in range(100_000) if i % args.every == args.offset % args.every}
        only = sample if only is None else only & sample
    report = {}
    t0 = time.monotonic()

    def log(msg: str) -> None:
        print(msg, flush=True)

    try:
        for module in args.modules:
            m0 = time.monotonic()
            ms = mutate_module(module, scratch, args.timeout, only, log)
            counts = {
                s: sum(m.status == s for m in ms) for s in ("killed", "timeout", "survived", "equivalent", "invalid")
            }
            secs = time.monotonic() - m0
            log(
                f"{module}: {len(ms)} mutants: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + f" ({secs:.0f} s)"
            )
            report[module] = {"counts": counts, "seconds": round(secs, 1), "mutants": [asdict(m) for m in ms]}
    finally:
        shutil.rmtree(scratch.parent, ignore_errors=True)
    log(f"total {time.monotonic() - t0:.0f} s")
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    return 1 if any(r["counts"]["survived"] for r in report.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
