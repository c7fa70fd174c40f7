"""Provenance that cannot lie (gdir.sources, gdir.compute): a result's code hash is that of the
bytes its process compiled, and a result whose modules changed on disk while it was computed
is refused (``gdir run``) or recomputed by a fresh process (``compute_or_restart``).

Tests that edit sources edit a copy of the package under ``tmp_path`` (run with that copy first
on ``PYTHONPATH``), never this checkout.  The edit is made from inside the computing process
(a patched ``compute_cell``, or a statement between the imports and the computation), so each
window of time is tested deterministically.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import py_compile
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from conftest import REPO

from gdir import sources
from gdir.cell import cell_modules, code_hash, parse_cell
from gdir.sources import SourcesChanged

NIM = "nim-11/explore-count/replay/trial-0"
NIM2 = "nim-21/explore-count/replay/trial-0"
NIM3 = "nim-11/go-explore/replay/trial-0"


def _reference_hash(modules, root=REPO) -> str:
    """The code hash as results have always recorded it, written out independently."""
    h = hashlib.sha256()
    for rel in modules:
        h.update(rel.encode() + b"\0" + (Path(root) / rel).read_bytes())
    return h.hexdigest()[:16]


def _copy_package(tmp_path: Path) -> Path:
    root = tmp_path / "src"
    shutil.copytree(REPO / "gdir", root / "gdir", ignore=shutil.ignore_patterns("__pycache__"))
    return root


def _run(root: Path, script: str, *args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """``python -c script args`` with the package copy at ``root`` first on the path."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "GDIR_"))}
    env.update(PYTHONPATH=str(root), PYTHONSAFEPATH="1")
    prelude = f"import gdir, sys\nassert gdir.__file__ == {str(root / 'gdir' / '__init__.py')!r}, gdir.__file__\n"
    return subprocess.run(
        [sys.executable, "-c", prelude + textwrap.dedent(script), *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def _edit(path: Path, marker: str = "edited") -> None:
    with open(path, "a") as fh:
        fh.write(f"\n# {marker}\n")


# --- the hook ------------------------------------------------------------------------------


def test_every_gdir_module_is_compiled_by_the_recording_loader():
    out = _run(
        REPO,
        """
        import json
        import gdir.cli, gdir.compute, gdir.evaluate, gdir.frame, gdir.robustness, gdir.agents.go_explore
        import gdir.agents.tabular, gdir.envs.maze, gdir.envs.hanoi, gdir.envs.nim, gdir.envs.classic
        from gdir import sources
        loaders = {n: type(m.__spec__.loader).__name__ for n, m in sys.modules.items() if n.startswith("gdir")}
        print(json.dumps({"loaders": loaders, "unknown": sources._unknown, "compiled": sorted(sources._compiled)}))
        """,
    )
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["unknown"] == {}
    by_other = {n: loader for n, loader in got["loaders"].items() if loader != "_RecordingLoader"}
    # Only the two modules that run before the hook exists; both adopted from their code objects.
    assert set(by_other) == {"gdir", "gdir.sources"}, by_other
    assert {sources.module_path(n) for n in got["loaders"]} == set(got["compiled"])


@pytest.mark.parametrize(
    "cid",
    [
        NIM,
        "unwalled-maze-20-l3/go-explore-count-gdir/replay/trial-0",
        "walled-maze-10/q-test/no-replay/trial-0",
        "hanoi-3/explore-count-random-5/replay/trial-2",
        "cartpole-50-s2/explore-count-gdir/replay/trial-0",
        "mountaincar-repeat/random/no-replay/trial-0",
        "cartpole-50/ppo-discrete/no-replay/trial-0",
    ],
)
def test_the_compiled_hash_is_the_code_hash_results_record(cid):
    cell = parse_cell(cid)
    expected = _reference_hash(cell_modules(cell))
    assert sources.compiled_code_hash(cell) == expected
    assert sources.disk_code_hash(cell) == expected
    assert code_hash(cell) == expected


def test_the_ppo_hash_definition_is_unchanged():
    """A committed PPO set's recorded hash: sha256 over path + NUL + bytes of three files."""
    path = REPO / "results/cartpole-100/ppo-continuous/no-replay/trial-0.json"
    recorded = json.loads(path.read_bytes())["provenance"]["code_hash"]
    modules = ("gdir/summary.py", "gdir/envs/classic.py", "gdir/agents/ppo.py")
    assert cell_modules(parse_cell("cartpole-100/ppo-continuous/no-replay/trial-0")) == modules
    assert _reference_hash(modules) == recorded
    assert sources.compiled_code_hash(parse_cell("cartpole-100/ppo-continuous/no-replay/trial-0")) == recorded


def test_the_hash_is_of_the_bytes_compiled_not_of_the_file_now(tmp_path):
    root = _copy_package(tmp_path)
    out = _run(
        root,
        f"""
        from pathlib import Path
        from gdir.cell import parse_cell
        from gdir.sources import SourcesChanged, check_unchanged, compiled_code_hash, disk_code_hash
        cell = parse_cell({NIM!r})
        before = compiled_code_hash(cell)       # imports gdir.envs.nim and records its bytes
        with open(Path(gdir.__file__).parent / "envs" / "nim.py", "a") as fh:
            fh.write("\\n# edited\\n")
        print(before, compiled_code_hash(cell), disk_code_hash(cell))
        try:
            check_unchanged(["gdir/envs/maze.py", "gdir/envs/nim.py"])
        except SourcesChanged as exc:
            print(exc)
        """,
    )
    assert out.returncode == 0, out.stderr
    first, message = out.stdout.splitlines()
    before, after, disk = first.split()
    assert before == after == _reference_hash(cell_modules(parse_cell(NIM)))
    assert disk != before and disk == _reference_hash(cell_modules(parse_cell(NIM)), root)
    assert message.startswith("sources changed since this process imported them: gdir/envs/nim.py (")


def test_a_module_loaded_outside_the_hook_has_no_known_code():
    with pytest.raises(SourcesChanged, match=r"^the code that ran is unknown: gdir/no_such\.py "):
        sources._unknown["gdir/no_such.py"] = "imported before the recording hook"
        try:
            sources.hash_compiled(["gdir/no_such.py"])
        finally:
            del sources._unknown["gdir/no_such.py"]


def test_a_stale_pyc_of_gdir_init_is_caught(tmp_path):
    """gdir/__init__.py runs before the hook, through Python's own loader: a .pyc whose header
    matches the source (same size and time) but whose code differs is what Python runs."""
    root = _copy_package(tmp_path)
    init = root / "gdir" / "__init__.py"
    text = init.read_text()
    assert '__version__ = "0.1.0"' in text
    stamp = time.time() - 1000
    init.write_text(text.replace('"0.1.0"', '"9.9.9"'))  # same size
    os.utime(init, (stamp, stamp))
    py_compile.compile(str(init), cfile=_cache(init), invalidation_mode=py_compile.PycInvalidationMode.TIMESTAMP)
    init.write_text(text)
    os.utime(init, (stamp, stamp))
    out = _run(
        root,
        f"""
        print(gdir.__version__)
        from gdir.cli import main
        sys.exit(main(["run", {NIM!r}, "--out", "out.json"]))
        """,
    )
    assert out.stdout.splitlines()[0] == "9.9.9"  # the stale .pyc ran, not the source
    assert out.returncode == 1
    assert out.stderr.splitlines() == [
        "gdir: error: the code that ran is unknown: gdir/__init__.py (changed after Python read it (or a stale .pyc))"
    ]
    assert not (root / "out.json").exists()


def _cache(path: Path) -> str:
    import importlib.util

    return importlib.util.cache_from_source(str(path))


def test_an_up_to_date_pyc_of_gdir_init_is_adopted(tmp_path):
    root = _copy_package(tmp_path)
    init = root / "gdir" / "__init__.py"
    py_compile.compile(str(init), cfile=_cache(init))
    out = _run(root, "from gdir import sources; print(sources._unknown, 'gdir/__init__.py' in sources._compiled)")
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["{}", "True"]


# --- gdir run: a planted edit ----------------------------------------------------------------

#: When the edit of gdir/envs/nim.py happens, in the process that computes the cell.
EDITS = {
    # while the cell computes: compute_cell edits, then computes with the code already imported
    "while-computing": """
        import gdir.compute
        _compute = gdir.compute.compute_cell
        def compute_cell(*args):
            edit()
            return _compute(*args)
        gdir.compute.compute_cell = compute_cell
    """,
    # after the cell's modules were imported, before the computation starts
    "after-import": """
        import gdir.evaluate, gdir.envs.nim, gdir.agents.go_explore, gdir.agents.replay
        edit()
    """,
    # before any module of the cell was imported: the new code runs
    "before-import": """
        edit()
    """,
}


@pytest.mark.parametrize("when", EDITS)
def test_gdir_run_refuses_or_records_the_code_that_ran(tmp_path, when):
    root = _copy_package(tmp_path)
    old = _reference_hash(cell_modules(parse_cell(NIM)), root)
    script = f"""
        from pathlib import Path
        def edit():
            with open(Path(gdir.__file__).parent / "envs" / "nim.py", "a") as fh:
                fh.write("\\n# edited\\n")
        {textwrap.indent(textwrap.dedent(EDITS[when]), "        ").strip()}
        from gdir.cli import main
        sys.exit(main(["run", {NIM!r}, "--out", "out.json"]))
    """
    out = _run(root, script)
    new = _reference_hash(cell_modules(parse_cell(NIM)), root)
    assert new != old  # the edit happened
    result = root / "out.json"
    if when == "before-import":
        assert out.returncode == 0, out.stderr
        assert json.loads(result.read_bytes())["provenance"]["code_hash"] == new
    else:
        assert out.returncode == 1, out.stdout + out.stderr
        assert out.stderr.splitlines() == [
            "gdir: error: sources changed since this process imported them: gdir/envs/nim.py"
            " (the result of the code that ran would be stale; not written)"
        ]
        assert not result.exists()
    assert not list(root.glob(".out.json.*"))


# --- a long-lived process: compute_or_restart ------------------------------------------------

LOOP = """
    import json, os
    from pathlib import Path
    from gdir.cell import parse_cell
    from gdir.compute import compute_or_restart
    from gdir.results import write_json_atomic
    import gdir.compute
    with open("starts.log", "a") as fh:
        fh.write(f"{os.getpid()} {os.environ.get('GDIR_SOURCES_RESTARTS', '-')}\\n")
    nim = Path(gdir.__file__).parent / "envs" / "nim.py"
    _compute = gdir.compute.compute_cell
    def compute_cell(cell, *args):
        if cell.id == sys.argv[2] and (sys.argv[1] == "always" or not Path("edited").exists()):
            Path("edited").touch()
            with open(nim, "a") as fh:
                fh.write(f"\\n# edited {time.time_ns()}\\n")
        return _compute(cell, *args)
    import time
    gdir.compute.compute_cell = compute_cell
    for cid in sys.argv[3:]:
        out = Path("out") / f"{cid}.json"
        if out.exists():
            continue
        doc = compute_or_restart(parse_cell(cid))
        doc["ran_edited_code"] = b"# edited" in gdir.sources.compiled_bytes("gdir/envs/nim.py")
        write_json_atomic(out, doc)
"""


def test_a_long_lived_process_restarts_instead_of_writing_old_code(tmp_path):
    root = _copy_package(tmp_path)
    cells = (NIM, NIM2, NIM3)
    old = _reference_hash(cell_modules(parse_cell(NIM)), root)
    out = _run(root, LOOP, "once", NIM2, *cells)
    assert out.returncode == 0, out.stderr
    new = _reference_hash(cell_modules(parse_cell(NIM)), root)
    assert new != old
    docs = {c: json.loads((root / "out" / f"{c}.json").read_bytes()) for c in cells}
    # Never the new hash with the old code: the hash recorded is that of the code that ran.
    for doc in docs.values():
        assert doc["provenance"]["code_hash"] == (new if doc["ran_edited_code"] else old)
    # NIM was computed before the edit; NIM2 (edited while computing) and NIM3 by the fresh process.
    assert {c: d["provenance"]["code_hash"] for c, d in docs.items()} == {NIM: old, NIM2: new, NIM3: new}
    starts = (root / "starts.log").read_text().splitlines()
    pids = {s.split()[0] for s in starts}
    assert [s.split()[1] for s in starts] == ["-", "1"] and len(pids) == 1  # one exec, same process
    assert "gdir/envs/nim.py" in out.stderr and "restarting with the current sources" in out.stderr


def test_a_long_lived_process_gives_up_when_sources_keep_changing(tmp_path):
    root = _copy_package(tmp_path)
    out = _run(root, LOOP, "always", NIM2, NIM, NIM2)
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1].endswith("; gave up after 3 restarts")
    assert len((root / "starts.log").read_text().splitlines()) == 4
    assert (root / "out" / f"{NIM}.json").exists() and not (root / "out" / f"{NIM2}.json").exists()


# --- the declared modules cover what a cell's computation imports ----------------------------

#: gdir modules a cell's computation imports that are not among its code dependencies: they
#: launch, label or write a computation and compute no number of it.
PLUMBING = {
    "gdir/cli.py": "the command line: parses arguments, writes the file",
    "gdir/compute.py": "dispatch by cell.family to evaluate or ppo, and the provenance block; in no "
    "module list, so that provenance changes do not invalidate the PPO sets",
    "gdir/provenance.py": "versions, commit, times",
    "gdir/results.py": "the atomic writer and the result schema's validation",
    "gdir/sources.py": "the import hook and the code hash",
    "gdir/experiments.py": "the paper's grid (the CLI parses the cell id through it)",
    "gdir/protocols.py": "dispatch to an agent family's own protocol (PPO), like compute.py",
}
#: PPO sets keep their code hash (summary.py, classic.py, ppo.py: 1.7 CPU-hours of results), so
#: what ppo.py imports beyond them stays outside its hash: build_env (gdir.envs) and
#: cell_record (gdir.evaluate), with their imports, and the registry's records of the PPO agents
#: and the classic-control families (gdir.registry.AgentFamily.grammar is False for PPO).
#: Listed so that a new gap fails this test.
PPO_FROZEN_GAPS = {
    "gdir/__init__.py",
    "gdir/agents/ppo_family.py",
    "gdir/cell.py",
    "gdir/envs/__init__.py",
    "gdir/envs/base.py",
    "gdir/envs/classic_family.py",
    "gdir/evaluate.py",
    "gdir/fidelity.py",
    "gdir/registry.py",
    "gdir/rng.py",
}
COVERAGE_CELLS = [
    # env family x agent family; instances and the random-range ablation
    "unwalled-maze-10/go-explore-count/replay/trial-0",
    "unwalled-maze-10-l2/explore-count-gdir/no-replay/trial-0",
    "walled-maze-10/q-test/no-replay/trial-0",
    "walled-maze-10/explore-count-random-5/replay/trial-0",
    "hanoi-3/td-train/no-replay/trial-0",
    "hanoi-3/go-explore-gdir/replay/trial-0",
    "nim-11/random/no-replay/trial-0",
    "nim-11/go-explore/no-replay/trial-0",
    "cartpole-50r/random/no-replay/trial-0",
    "cartpole-50-s2/go-explore/replay/trial-0",
    "mountaincar-repeat/explore-count/replay/trial-0",
    "mountaincar-s2/q-train/no-replay/trial-0",
    "cartpole-50/ppo-discrete/no-replay/trial-0",
]

#: Forks one child per cell from a process that imported nothing of gdir but the package: each
#: child computes its cell through `gdir run` (one run) and reports the gdir modules it holds.
PROBE = """
    import json, os
    for cid in sys.argv[1:]:
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(r)
            import io, contextlib
            from gdir.cli import main
            with contextlib.redirect_stdout(io.StringIO()):
                code = main(["run", cid, "--runs", "1", "--out", "-"])
            mods = sorted(n for n in sys.modules if n == "gdir" or n.startswith("gdir."))
            os.write(w, json.dumps({"code": code, "modules": mods}).encode())
            os._exit(0)
        os.close(w)
        with os.fdopen(r) as fh:
            print(json.dumps({"cell": cid, **json.loads(fh.read())}))
        os.waitpid(pid, 0)
"""


def _inert(rel: str) -> bool:
    """A module whose body is a docstring (and __future__ imports): importing it runs nothing."""
    body = ast.parse((REPO / rel).read_bytes()).body
    return all(
        (isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant) and isinstance(n.value.value, str))
        or (isinstance(n, ast.ImportFrom) and n.module == "__future__")
        for n in body
    )


@pytest.fixture(scope="module")
def imported_by_cells():
    out = _run(REPO, PROBE, *COVERAGE_CELLS, timeout=300)
    assert out.returncode == 0, out.stderr
    return {d["cell"]: d for d in map(json.loads, out.stdout.splitlines())}


@pytest.mark.integration
@pytest.mark.parametrize("cid", COVERAGE_CELLS)
def test_a_cells_declared_modules_cover_what_it_imports(imported_by_cells, cid):
    got = imported_by_cells[cid]
    assert got["code"] == 0
    imported = {sources.module_path(m) for m in got["modules"]}
    cell = parse_cell(cid)
    undeclared = {m for m in imported - set(cell_modules(cell)) - set(PLUMBING) if not _inert(m)}
    assert undeclared == (PPO_FROZEN_GAPS if cell.family == "ppo" else set())


def test_the_inert_modules_are_inert():
    assert _inert("gdir/agents/__init__.py")
    assert not _inert("gdir/envs/__init__.py")
