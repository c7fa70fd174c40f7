"""The key of a result is what ran (gdir/key.py): observed modules, versions and the cell record.

- A comment or docstring edit keeps a module's hash; a statement changes it; the hash is the
  same under Python 3.11, 3.12 and 3.13.
- Every gdir module a fresh process loads to compute a maze, a MiniGrid (and, in the
  integration tests, a PPO) cell is in the cell's key (or in gdir.key.EXEMPT, which is checked):
  an appended statement in any of them makes the cell stale, an appended comment does not.
- A plugin's modules are in the key whatever its layout (an undeclared helper, a second
  top-level package, a package found by another finder, as setuptools' editable installs are).
- ``gdir run`` and ``gdir run-many`` give the same key for a cell, whatever ran before.
- A cell that cannot run fails alone, with one line, and writes nothing.
- Another run count or fidelity never writes the canonical result, and never passes for it.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from conftest import REPO, checkout_env, run_gdir

from gdir import key, sources
from gdir.cell import parse_cell
from gdir.fidelity import PAPER

MAZE = "walled-maze-10/explore-count-gdir/replay/trial-0"
MINIGRID = "minigrid-doorkey-5x5/explore-count-gdir/replay/trial-0"
PPO = "cartpole-50/ppo-discrete/no-replay/trial-0"


# --- the hash of a module ------------------------------------------------------------------------

SOURCE = b'''"""A module."""
import os

X = f"{os.sep}-{1 + 2!r:>4}"  # a comment


def f(a):
    """Its docstring."""
    y = a + 1
    "a bare string statement"
    return y
'''


def test_comments_docstrings_and_blank_lines_do_not_change_the_hash():
    h = key.source_hash(SOURCE)
    edited = SOURCE.replace(b"# a comment", b"# another comment").replace(b"Its docstring.", b"Other words.")
    edited = edited.replace(b'"a bare string statement"', b'"""two\nlines"""') + b"\n\n# trailing\n"
    assert key.source_hash(edited) == h
    assert key.source_hash(b"# head\n" + SOURCE) == h


@pytest.mark.parametrize(
    "edit",
    [(b"y = a + 1", b"y = a + 2"), (b"return y", b"return -y"), (b"1 + 2", b"1 + 3"), (b"{os.sep}", b"{os.sep}x")],
    ids=["statement", "return", "f-string expression", "f-string text"],
)
def test_a_code_edit_changes_the_hash(edit):
    assert key.source_hash(SOURCE.replace(*edit)) != key.source_hash(SOURCE)


def test_a_statement_after_a_string_statement_on_its_line_counts():
    src = b'def f():\n    "doc"; return 1\n'
    assert key.source_hash(src) != key.source_hash(src.replace(b"return 1", b"return 2"))
    assert key.source_hash(src) == key.source_hash(src.replace(b'"doc"', b'"other words"'))


def test_an_appended_statement_changes_the_hash_and_a_comment_does_not():
    assert key.source_hash(SOURCE + b"Z = 1\n") != key.source_hash(SOURCE)
    assert key.source_hash(SOURCE + b"# Z = 1\n") == key.source_hash(SOURCE)


_OTHER_PYTHONS = [p for p in ("/root/.pyenv/versions/3.12.1/bin/python", "/root/.pyenv/versions/3.13.0/bin/python")]


@pytest.mark.parametrize("python", _OTHER_PYTHONS, ids=lambda p: Path(p).parts[-3])
def test_the_hashes_are_the_same_under_other_pythons(python):
    if not Path(python).exists():
        pytest.skip(f"{python} is not on this machine")
    files = sorted(p.relative_to(REPO).as_posix() for p in (REPO / "gdir").rglob("*.py"))
    here = {rel: key.source_hash((REPO / rel).read_bytes()) for rel in files}
    code = (
        "import json, sys\nfrom pathlib import Path\nfrom gdir import key\n"
        "print(json.dumps({r: key.source_hash(Path(r).read_bytes()) for r in sys.argv[1:]}))"
    )
    out = subprocess.run(
        [python, "-c", code, *files], cwd=REPO, env=checkout_env(), capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == here


# --- the key of a cell: every module that ran ------------------------------------------------------


def _computed(cid: str, runs: int) -> dict:
    return key.compute(parse_cell(cid, runs=runs), PAPER)


@pytest.fixture(scope="module")
def maze_doc():
    return _computed(MAZE, 3)


@pytest.fixture(scope="module")
def minigrid_doc():
    pytest.importorskip("minigrid")
    return _computed(MINIGRID, 2)


#: A fresh process that computes a cell with no key machinery and lists the gdir modules it holds.
_FRESH = """
import json, sys
from gdir.cell import parse_cell
from gdir.compute import compute_cell
compute_cell(parse_cell(sys.argv[1], runs=int(sys.argv[2])))
print(json.dumps(sorted(m for m in sys.modules if m == "gdir" or m.startswith("gdir."))))
"""


def _fresh_modules(cid: str, runs: int) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", _FRESH, cid, str(runs)], cwd=REPO, env=checkout_env(), capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    return {sources.module_path(m) for m in json.loads(out.stdout)}


def _check_every_module(doc: dict, cid: str, runs: int, tmp_path: Path) -> None:
    recorded = doc["provenance"]["key"]["modules"]
    loaded = _fresh_modules(cid, runs)
    assert loaded - set(key.EXEMPT) <= set(recorded), "a module the cell loads is not in its key"
    assert set(recorded) <= loaded | {"gdir/compute.py"}, "the key records a module the cell does not load"
    cell_doc = doc["provenance"]["key"]["cell"]
    assert key.key_reason(doc["provenance"]["key"], cell_doc) is None
    root = tmp_path / "checkout"
    shutil.copytree(REPO / "gdir", root / "gdir", ignore=shutil.ignore_patterns("__pycache__"))
    for rel in recorded:
        if rel.split("/")[0] != "gdir":
            continue
        path = root / rel
        original = path.read_bytes()
        path.write_bytes(original + b"\n_appended_by_a_test = 1\n")
        key.forget_current()
        assert key.key_reason(doc["provenance"]["key"], cell_doc, root=root) == f"module {rel} changed", rel
        path.write_bytes(original + b"\n# a comment appended by a test\n")
        key.forget_current()
        assert key.key_reason(doc["provenance"]["key"], cell_doc, root=root) is None, rel
        path.write_bytes(original)


def test_every_module_a_maze_cell_loads_is_in_its_key(maze_doc, tmp_path):
    _check_every_module(maze_doc, MAZE, 3, tmp_path)
    assert {"gdir/compute.py", "gdir/registry.py", "gdir/__init__.py", "gdir/envs/maze.py"} <= set(
        maze_doc["provenance"]["key"]["modules"]
    )


def test_every_module_a_minigrid_cell_loads_is_in_its_key(minigrid_doc, tmp_path):
    _check_every_module(minigrid_doc, MINIGRID, 2, tmp_path)


def test_the_key_holds_the_versions_of_what_the_code_imports(minigrid_doc, maze_doc):
    from importlib.metadata import version

    dists = minigrid_doc["provenance"]["key"]["distributions"]
    for name in ("minigrid", "gymnasium", "numpy"):
        assert dists[name] == version(name)
    assert minigrid_doc["provenance"]["versions"]["minigrid"] == version("minigrid")
    assert "minigrid" not in maze_doc["provenance"]["key"]["distributions"]
    assert "torch" not in maze_doc["provenance"]["key"]["distributions"]


def test_a_recorded_version_that_differs_makes_the_result_stale(maze_doc):
    k = json.loads(json.dumps(maze_doc["provenance"]["key"]))
    k["distributions"]["numpy"] = "0.0.1"
    assert key.key_reason(k, k["cell"]) == f"numpy 0.0.1 recorded, {maze_doc['provenance']['versions']['numpy']} now"
    k = json.loads(json.dumps(maze_doc["provenance"]["key"]))
    k["modules"]["gdir/no_such_module.py"] = "0" * 16
    assert key.key_reason(k, k["cell"]) == "module gdir/no_such_module.py is gone"
    assert "no observed key" in key.key_reason({"code_hash": "x"}, k["cell"])
    assert key.key_reason({**k, "modules": {}}, k["cell"]) == "its key records no compute (gdir/compute.py)"


def test_the_code_hash_is_the_digest_of_the_key(maze_doc, tmp_path):
    prov = maze_doc["provenance"]
    assert prov["code_hash"] == key.digest(prov["key"])
    forged = {**maze_doc, "provenance": {**prov, "code_hash": "0" * 16}}
    path = tmp_path / f"{MAZE}.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(forged))
    assert key.stale_reason(path, parse_cell(MAZE, runs=3), PAPER) == "its code_hash is not the digest of its key"


#: Modules a key records that may import an exempt module, and why that cannot change a result.
EXEMPT_IMPORTS = {
    "gdir/__init__.py": "installs the recording hook (gdir.sources) before anything else is imported",
    "gdir/registry.py": "a plugin's registration asks gdir.sources.source_file whether its modules path exists",
}


def test_the_exempt_modules_route_or_describe_only(maze_doc):
    """Every exempt module is loaded by a compute process, and no module a key records imports one
    (gdir/__init__.py aside: it installs the recording hook)."""
    loaded = set(sources.ours_loaded().values()) | _fresh_modules(MAZE, 1) | {"gdir/key.py", "gdir/provenance.py"}
    assert set(key.EXEMPT) <= loaded
    exempt_names = {sources.module_name(rel) for rel in key.EXEMPT}
    for rel in maze_doc["provenance"]["key"]["modules"]:
        if rel in EXEMPT_IMPORTS:
            continue
        tree = ast.parse((REPO / rel).read_bytes())
        names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        names |= {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        names |= {
            f"{n.module}.{a.name}" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module for a in n.names
        }
        assert not names & exempt_names, f"{rel} imports {names & exempt_names}"


def test_the_key_is_the_same_whatever_ran_before(maze_doc):
    """A process that computed other cells (and imported other modules) gives the same key."""
    import gdir.claims  # noqa: F401  - modules a compute of a maze cell never loads
    import gdir.frame  # noqa: F401

    _computed("nim-11/q-test/no-replay/trial-0", 2)
    again = _computed(MAZE, 3)
    assert again["provenance"]["key"] == maze_doc["provenance"]["key"]
    assert again["runs_detail"] == maze_doc["runs_detail"]


def test_the_committed_paper_results_are_current():
    """Every committed non-PPO result of the paper's grid is what the code computes now (a change
    to a module a cell runs must come with the recomputed results)."""
    from gdir import experiments as ex
    from gdir.results import result_path

    stale = []
    for cell in ex.discrete_cells() + ex.continuous_cells():
        why = key.stale_reason(result_path(REPO / "results", cell.id), cell, PAPER)
        if why is not None:
            stale.append(f"{cell.id}: {why}")
    assert not stale, f"{len(stale)} stale results, e.g. {stale[:3]}"


# --- options never pass for the canonical result ---------------------------------------------------------


def test_another_run_count_writes_its_own_folder_and_is_stale_for_the_paper(tmp_path):
    cid = "nim-11/explore-count/replay/trial-0"
    out = run_gdir("run", cid, "--runs", "3", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert not (tmp_path / "results").exists()
    written = tmp_path / "results-paper-r3" / f"{cid}.json"
    assert json.loads(written.read_text())["summary"]["runs"] == 3
    (tmp_path / "results" / cid).parent.mkdir(parents=True)
    shutil.copy(written, tmp_path / "results" / f"{cid}.json")  # a hand-made copy under the canonical name
    why = key.stale_reason(tmp_path / "results" / f"{cid}.json", parse_cell(cid), PAPER)
    assert why.startswith("another cell record")
    assert key.stale_reason(written, parse_cell(cid, runs=3), PAPER) is None
    clean = run_gdir("run", cid, "--fidelity", "clean", "--runs", "2", cwd=tmp_path)
    assert clean.returncode == 0 and (tmp_path / "results-clean-r2" / f"{cid}.json").exists()


# --- plugins of every layout; failures one cell at a time ---------------------------------------------------

PLUGIN = '''
import re
from gdir.envs.base import EnvInfo, Graph
from gdir.registry import EnvFamily, register_env
{imports}

class Line(Graph):
    def __init__(self, n):
        super().__init__()
        self.n, self.step_limit, self.env_id, self.start = n, 4 * n, f"{family}-{{n}}", 0
        {build}
    def _successors(self, x):
        return tuple((a, y) for a, y in ((0, x - 1), (1, x + 1)) if 0 <= y < self.n)
    def goal_of(self, x):
        return int(x == self.n - 1)
    def gdir_of(self, x):
        return {gdir}
    def info(self):
        return EnvInfo("Line", "x", "Left, right", "0", "N-1", "4N", "1 at the goal", "distance")

def register():
    register_env(EnvFamily(
        name="{family}", pattern="{family}-N", kind="discrete", label="Line", gdir="distance",
        parse=lambda e: (int(m[1]),) if (m := re.fullmatch(r"{family}-([3-9]|[1-9][0-9]+)", e)) else None,
        build=lambda params, instance: Line(params[0]), modules=()))
'''


def make_plugin(site: Path, family: str, package: str, *, imports="", build="pass", gdir="-(self.n - 1 - x) / (self.n - 1)",
                extra: dict[str, str] | None = None) -> None:
    """A plugin "installed" in ``site`` (a folder for PYTHONPATH): its package, a dist-info with the
    entry point ``gdir.envs`` ``family = package.envs:register``, and ``extra`` files."""
    pkg = site / package
    pkg.mkdir(parents=True, exist_ok=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "envs.py").write_text(PLUGIN.format(family=family, imports=imports, build=build, gdir=gdir))
    for rel, text in (extra or {}).items():
        (site / rel).parent.mkdir(parents=True, exist_ok=True)
        (site / rel).write_text(textwrap.dedent(text))
    info = site / f"{package}-0.1.dist-info"
    info.mkdir(exist_ok=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[gdir.envs]\n{family} = {package}.envs:register\n")


def _env(site: Path) -> dict:
    env = checkout_env()
    env["PYTHONPATH"] = os.pathsep.join([env["PYTHONPATH"], str(site)])
    return env


def _run_many(tmp_path: Path, site: Path, *cells: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "gdir.cli", "run-many", *cells, "--results", str(tmp_path / "results")],
        cwd=tmp_path, env=_env(site), capture_output=True, text=True, timeout=300,
    )


def _statuses(stdout: str) -> dict[str, str]:
    return {d["cell"]: d["status"] for d in map(json.loads, stdout.splitlines())}


def test_a_plugin_in_two_packages_with_an_undeclared_helper_is_keyed_whole(tmp_path):
    site = tmp_path / "site"
    make_plugin(
        site, "twopack", "twopack_envs", imports="from twopack_helper.scale import SCALE",
        gdir="-SCALE * (self.n - 1 - x) / (self.n - 1)",
        extra={"twopack_helper/__init__.py": "", "twopack_helper/scale.py": "SCALE = 1.0\n"},
    )
    cid = "twopack-6/explore-count-gdir/replay/trial-0"
    first = _run_many(tmp_path, site, cid)
    assert first.returncode == 0, first.stderr
    doc = json.loads((tmp_path / "results" / f"{cid}.json").read_text())
    recorded = doc["provenance"]["key"]["modules"]
    for rel in ("twopack_envs/__init__.py", "twopack_envs/envs.py", "twopack_helper/__init__.py", "twopack_helper/scale.py"):
        assert rel in recorded
    assert doc["summary"]["solve_count"] == 100
    (site / "twopack_helper" / "scale.py").write_text("SCALE = 1.0  # a comment changes nothing\n")
    assert _statuses(_run_many(tmp_path, site, cid).stdout) == {cid: "present"}
    (site / "twopack_helper" / "scale.py").write_text("SCALE = -1.0\n")
    again = _run_many(tmp_path, site, cid)
    line = json.loads(again.stdout)
    assert line["status"] == "computed" and line["reason"] == "module twopack_helper/scale.py changed"


#: A process whose sys.meta_path holds a finder for a package outside sys.path, as a setuptools
#: editable install's __editable___*_finder does.
_EDITABLE = """
import importlib.abc, importlib.util, sys
from pathlib import Path
ROOT = Path(sys.argv.pop(1))
class EditableFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path, target=None):
        if fullname.split(".")[0] != "edit_envs":
            return None
        parts = fullname.split(".")
        base = ROOT.joinpath(*parts)
        if base.is_dir():
            return importlib.util.spec_from_file_location(fullname, base / "__init__.py", submodule_search_locations=[str(base)])
        return importlib.util.spec_from_file_location(fullname, base.with_suffix(".py"))
sys.meta_path.append(EditableFinder())
from gdir.cli import main
sys.exit(main())
"""


def test_a_plugin_found_by_another_finder_is_keyed(tmp_path):
    site, code = tmp_path / "site", tmp_path / "elsewhere"
    make_plugin(code, "editable", "edit_envs")
    site.mkdir()
    shutil.move(code / "edit_envs-0.1.dist-info", site / "edit_envs-0.1.dist-info")  # metadata on the path, code not
    cid = "editable-5/explore-count/replay/trial-0"
    out = subprocess.run(
        [sys.executable, "-c", _EDITABLE, str(code), "run", cid, "--out", str(tmp_path / "r.json")],
        cwd=tmp_path, env=_env(site), capture_output=True, text=True, timeout=120,
    )
    assert out.returncode == 0, out.stderr
    recorded = json.loads((tmp_path / "r.json").read_text())["provenance"]["key"]["modules"]
    assert {"edit_envs/__init__.py", "edit_envs/envs.py"} <= set(recorded)


def test_a_cell_that_cannot_run_fails_alone(tmp_path):
    site = tmp_path / "site"
    make_plugin(site, "boom", "boom_envs", build="assert n != 7, 'seven is planted to fail'")
    make_plugin(site, "crash", "crash_envs", build="import os, signal; os.kill(os.getpid(), signal.SIGKILL)")
    good, bad, killed = ("boom-5/random/no-replay/trial-0", "boom-7/random/no-replay/trial-0",
                         "crash-5/random/no-replay/trial-0")
    out = _run_many(tmp_path, site, bad, killed, good)
    assert out.returncode == 1
    assert _statuses(out.stdout) == {bad: "failed", killed: "failed", good: "computed"}
    assert "seven is planted to fail" in out.stderr and "signal 9" in out.stderr
    assert out.stderr.splitlines()[-1] == f"gdir: error: run-many: 2 cell(s) failed: {bad}, {killed}"
    assert sorted(p.name for p in (tmp_path / "results").rglob("*.json")) == ["trial-0.json"]
    one = run_gdir("run", bad, "--out", str(tmp_path / "x.json"), cwd=tmp_path, env=_env(site))
    assert one.returncode == 1 and not (tmp_path / "x.json").exists()
    assert one.stderr.strip().splitlines()[-1] == f"gdir: error: {bad}: seven is planted to fail"


def test_sources_edited_while_a_cell_computes_are_read_again(tmp_path):
    site = tmp_path / "site"
    # The first build edits its own module (once): the result of the bytes that ran is not written;
    # the next attempt reads the edited module, and its key records it.
    build = (
        "import pathlib; p = pathlib.Path(__file__); flag = p.with_name('edited');\n"
        "        (None if flag.exists() else (flag.write_text('1'), p.write_text(p.read_text() + '\\nEDITED = 1\\n')))"
    )
    make_plugin(site, "selfedit", "selfedit_envs", build=build)
    cid = "selfedit-5/random/no-replay/trial-0"
    out = _run_many(tmp_path, site, cid)
    assert out.returncode == 0, out.stderr
    doc = json.loads((tmp_path / "results" / f"{cid}.json").read_text())
    now = key.source_hash((site / "selfedit_envs" / "envs.py").read_bytes())
    assert doc["provenance"]["key"]["modules"]["selfedit_envs/envs.py"] == now


# --- PPO: every module in its key, the same runs under any kernel set the environment asks for -----------


def _need_sb3() -> None:
    """Skip without stable-baselines3, without importing it: torch imported in this process would
    be inherited by the compute process, under this machine's kernels, not the PPO pin."""
    import importlib.util

    if importlib.util.find_spec("stable_baselines3") is None:
        pytest.skip("stable-baselines3 is not installed")


@pytest.mark.integration
def test_every_module_a_ppo_set_loads_is_in_its_key(tmp_path):
    _need_sb3()
    doc = _computed(PPO, 1)
    _check_every_module(doc, PPO, 1, tmp_path)
    assert {"torch", "stable-baselines3", "gymnasium", "numpy"} <= set(doc["provenance"]["key"]["distributions"])
    machine = doc["provenance"]["machine"]
    assert machine["torch_cpu_capability"] == "DEFAULT" and machine["torch_pin"]["ATEN_CPU_CAPABILITY"] == "default"


@pytest.mark.integration
@pytest.mark.parametrize("cid", ["acrobot/ppo-discrete/no-replay/trial-0", "acrobot/ppo-continuous/no-replay/trial-0"])
def test_ppo_runs_on_acrobot(tmp_path, cid):
    _need_sb3()
    out = run_gdir("run", cid, "--runs", "1", "--out", str(tmp_path / "a.json"), cwd=tmp_path, timeout=600)
    assert out.returncode == 0, out.stderr
    assert json.loads((tmp_path / "a.json").read_text())["summary"]["runs"] == 1


@pytest.mark.integration
def test_a_ppo_set_is_the_same_under_any_kernel_set_the_environment_asks_for(tmp_path):
    _need_sb3()
    runs = {}
    for capability in ("avx2", "default"):
        env = checkout_env({**os.environ, "ATEN_CPU_CAPABILITY": capability})
        out = subprocess.run(
            [sys.executable, "-m", "gdir.cli", "run", PPO, "--runs", "3", "--out", str(tmp_path / f"{capability}.json")],
            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900,
        )
        assert out.returncode == 0, out.stderr
        runs[capability] = json.loads((tmp_path / f"{capability}.json").read_text())["runs_detail"]
    assert runs["avx2"] == runs["default"]


# --- plugin layouts end to end: cells and a beyond report -------------------------------------------------


def _cells_and_beyond(tmp_path: Path, env_id: str, command: list[str], env: dict) -> dict:
    """Every agent row of the paper on ``env_id`` through ``command`` (a python -m gdir.cli or its
    stand-in), then ``gdir beyond`` over them; the keys of the results, by cell."""
    cells = subprocess.run([*command, "cells", "--env", env_id], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert cells.returncode == 0, cells.stderr
    (tmp_path / "cells.txt").write_text(cells.stdout)
    many = subprocess.run(
        [*command, "run-many", "--from", "cells.txt", "--results", "res"], cwd=tmp_path, env=env,
        capture_output=True, text=True, timeout=600,
    )
    assert many.returncode == 0, many.stderr
    report = subprocess.run(
        [*command, "beyond", "--env", env_id, "--results", "res", "--seeds", "0", "--instances", "0",
         "--out-md", "b.md", "--out-tex", "b.tex"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )
    assert report.returncode == 0, report.stderr
    assert env_id in (tmp_path / "b.md").read_text()
    return {p.relative_to(tmp_path / "res").as_posix(): json.loads(p.read_text())["provenance"]["key"]["modules"]
            for p in (tmp_path / "res").rglob("*.json")}


@pytest.mark.integration
def test_a_plugin_in_two_top_level_packages_runs_cells_and_a_beyond_report(tmp_path):
    site = tmp_path / "site"
    make_plugin(site, "twopack", "twopack_envs", imports="from twopack_helper.scale import SCALE",
                gdir="-SCALE * (self.n - 1 - x) / (self.n - 1)",
                extra={"twopack_helper/__init__.py": "", "twopack_helper/scale.py": "SCALE = 1.0\n"})
    keys = _cells_and_beyond(tmp_path, "twopack-6", [sys.executable, "-m", "gdir.cli"], _env(site))
    assert len(keys) == 17 and all("twopack_helper/scale.py" in k for k in keys.values())


@pytest.mark.integration
def test_a_plugin_installed_editable_by_setuptools_runs_cells_and_a_beyond_report(tmp_path):
    """A real ``pip install -e`` (setuptools' editable finder, into a prefix of its own)."""
    project = tmp_path / "proj"
    (project / "ed_envs").mkdir(parents=True)
    (project / "ed_envs" / "__init__.py").write_text("")
    (project / "ed_envs" / "envs.py").write_text(
        PLUGIN.format(family="edline", imports="", build="pass", gdir="-(self.n - 1 - x) / (self.n - 1)")
    )
    (project / "pyproject.toml").write_text(textwrap.dedent("""
        [build-system]
        requires = ["setuptools>=61"]
        build-backend = "setuptools.build_meta"
        [project]
        name = "ed-envs"
        version = "0.1"
        [project.entry-points."gdir.envs"]
        edline = "ed_envs.envs:register"
        [tool.setuptools]
        packages = ["ed_envs"]
    """))
    prefix = tmp_path / "prefix"
    pip = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "--prefix", str(prefix),
         "-e", str(project)], capture_output=True, text=True, timeout=300,
    )
    assert pip.returncode == 0, pip.stderr
    site_dir = next(prefix.rglob("site-packages"))
    assert list(site_dir.glob("__editable__*finder.py")), "setuptools wrote no editable finder"
    shim = f"import site, sys; site.addsitedir({str(site_dir)!r}); from gdir.cli import main; sys.exit(main())"
    keys = _cells_and_beyond(tmp_path, "edline-5", [sys.executable, "-c", shim], checkout_env())
    assert len(keys) == 17 and all("ed_envs/envs.py" in k for k in keys.values())
