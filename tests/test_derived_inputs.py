"""Derived outputs (claims.md, cells.csv, robustness, seed dependence, figures) are stale exactly
when a gdir module their command can import changed content (the import closure's hash against
the code record the rule wrote), never because a file was touched; and figures under another
fidelity are written beside its results, never into paper_figures/.

Planning runs in a copy of the project with the paper grid's results and the clean cells the
claims read; their recorded code hashes are set to the code's (a precondition of planning
nothing, whatever state the committed results are in), and file times are set explicitly:
results oldest, sources newer, rendered outputs newest.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import require_file

from gdir import experiments as ex
from gdir.cell import code_hash
from gdir.sources import hash_files, import_closure, package_data

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))
CLEAN = "results-clean-r100"
#: Snakemake over a copy of the project: the integration run (`python -m pytest -q -m integration`).
pytestmark = pytest.mark.integration


def _env(cwd: Path) -> dict[str, str]:
    return {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}


def _snakemake(cwd: Path, *args: str, timeout: float = 600) -> str:
    out = subprocess.run(
        [SNAKEMAKE, "-c1", *args], cwd=cwd, capture_output=True, text=True, env=_env(cwd), timeout=timeout, check=False
    )
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout + out.stderr


def _planned(cwd: Path, *args: str) -> dict[str, int]:
    counts = {}
    for line in _snakemake(cwd, "-n", *args).splitlines():
        m = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if m:
            counts[m.group(1)] = int(m.group(2))
    counts.pop("total", None)
    return counts


def _make_current(path: Path, cell_id: str, hashes: dict) -> None:
    cell = ex.parse_cell(cell_id)
    modules = ex.cell_modules(cell)
    if modules not in hashes:
        hashes[modules] = code_hash(cell)
    text = path.read_text()
    new = re.sub(r'"code_hash": "[0-9a-f]{16}"', f'"code_hash": "{hashes[modules]}"', text)
    if new != text:
        path.write_text(new)


def _copy_project(dst: Path) -> Path:
    from gdir.claims import clean_cell_ids

    for name in ("Snakefile", "workflow", "profiles", "gdir"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dst / name)
    shutil.copytree(ROOT / "paper_tables" / "published", dst / "paper_tables" / "published")
    shutil.copytree(ROOT / "paper_figures", dst / "paper_figures")
    hashes: dict = {}
    wanted = [("results", c.id) for c in ex.all_cells()] + [(CLEAN, cid) for cid in clean_cell_ids()]
    for root, cid in wanted:
        src = ROOT / root / f"{cid}.json"
        if not src.exists():
            require_file(src, f"committed result {cid}") if root == CLEAN or "/ppo-" not in cid else None
            continue
        out = dst / root / f"{cid}.json"
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, out)
        _make_current(out, cid, hashes)
    t0 = time.time() - 3600
    for name, base in (("results", t0), (CLEAN, t0), ("gdir", t0 + 100), ("workflow", t0 + 100)):
        for p in (dst / name).rglob("*"):
            os.utime(p, (base, base))
    return dst


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    require_file(SNAKEMAKE, "the snakemake executable")
    dst = _copy_project(tmp_path_factory.mktemp("derived"))
    # The derived outputs and their code records, made by the rules themselves.
    _snakemake(dst, "paper_tables/claims.md", "paper_tables/cells.csv")
    return dst


#: The entries of each derived command (workflow/rules/common.smk, DERIVED_CODE).
ENTRIES = {
    "claims": ["gdir.claims.__main__"],
    "robustness": ["gdir.cli:main,cmd_robustness"],
    "seed_dependence": ["gdir.cli:main,cmd_seed_dependence"],
    "cells_csv": ["gdir.cli:main,cmd_frame"],
    "figures": ["gdir.figures.__main__"],
    "beyond": ["gdir.cli:main,cmd_beyond"],
}


def _modules(kind: str, root: Path = ROOT) -> set[str]:
    closure = import_closure(ENTRIES[kind], root)
    return {*closure, *package_data(closure, root)}


def _closure_hash(kind: str, root: Path = ROOT) -> str:
    return hash_files(sorted(_modules(kind, root)), root)


def test_the_rules_record_the_hash_of_the_code_they_import(project):
    assert (project / "paper_tables/code-hash/claims").read_text() == _closure_hash("claims", project) + "\n"
    assert (project / "paper_tables/code-hash/cells_csv").read_text() == _closure_hash("cells_csv", project) + "\n"
    assert _planned(project, "claims", "paper_tables/cells.csv") == {}


#: Each derived command as the rules run it, in a fork of a process that imported only gdir:
#: the gdir modules (and data) it imported must be among those its code input hashes.
PROBE = """
    import contextlib, io, json, os, runpy, sys
    for line in sys.argv[1:]:
        kind, *argv = json.loads(line)
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(r)
            code = 0
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                try:
                    if argv[0] == "gdir":
                        from gdir.cli import main
                        code = main(argv[1:])
                    else:
                        sys.argv = [argv[0], *argv[1:]]
                        runpy.run_module(argv[0], run_name="__main__", alter_sys=True)
                except SystemExit as exc:
                    code = exc.code
            mods = sorted(m.__file__ for n, m in list(sys.modules.items())
                          if (n == "gdir" or n.startswith("gdir.")) and getattr(m, "__file__", None))
            os.write(w, json.dumps({"kind": kind, "code": code, "files": mods}).encode())
            os._exit(0)
        os.close(w)
        with os.fdopen(r) as fh:
            print(fh.read())
        os.waitpid(pid, 0)
"""


def test_each_derived_command_imports_only_what_its_code_input_hashes(project):
    import json
    import textwrap

    commands = [
        ["claims", "gdir.claims", "--results", "results", "--clean", CLEAN, "--out", "probe/claims.md"],
        [
            "robustness",
            "gdir",
            "robustness",
            "--results",
            "results",
            "--out-md",
            "probe/r.md",
            "--out-tex",
            "probe/r.tex",
            "--out-json",
            "probe/r.json",
        ],
        ["seed_dependence", "gdir", "seed-dependence", "--results", "results", "--out", "probe/sd.csv"],
        ["cells_csv", "gdir", "frame", "--results", "results", "--out", "probe/cells.csv"],
        ["figures", "gdir.figures", "render", "robustness", "--results", "results", "--png", "probe/r.png"],
        [
            "beyond",
            "gdir",
            "beyond",
            "--env",
            "walled-maze-10",
            "--seeds",
            "0",
            "--results",
            "results",
            "--out-md",
            "probe/b.md",
            "--out-tex",
            "probe/b.tex",
            "--png",
            "probe/b.png",
        ],
        ["figures", "gdir.figures", "paths", "walled-maze-10", "--out", "probe/p.json"],
        ["figures", "gdir.figures", "table-html", str(ROOT / "paper_tables/table_08.md"), "--out", "probe/t.html"],
    ]
    out = subprocess.run(
        [sys.executable, "-c", "import gdir, sys\n" + textwrap.dedent(PROBE), *map(json.dumps, commands)],
        cwd=project,
        env={**_env(project), "MPLBACKEND": "Agg"},
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    for line in filter(None, out.stdout.splitlines()):
        got = json.loads(line)
        assert got["code"] in (0, None), got
        imported = {Path(f).resolve().relative_to(project).as_posix() for f in got["files"]}
        assert imported <= _modules(got["kind"], project), (got["kind"], imported - _modules(got["kind"], project))
        assert imported, got


def test_touching_every_module_plans_nothing(project):
    # Without .snakemake/ (a fresh clone): no checksums of earlier inputs to fall back on.
    shutil.rmtree(project / ".snakemake")
    later = time.time() + 10
    for p in (project / "gdir").rglob("*.py"):
        os.utime(p, (later, later))
    assert _planned(project, "claims", "paper_tables/cells.csv") == {}


BOOTSTRAP = "    return np.random.choice(runs, (reps, arrays, *shape), replace=True)\n"


#: (module, old text, new text, what `snakemake -n claims paper_tables/cells.csv` plans then)
EDITS = [
    # the bootstrap the claims' intervals use: claims.md is stale, cells.csv (no robustness) is not
    ("gdir/robustness.py", BOOTSTRAP, BOOTSTRAP.replace("replace=True", "replace=bool(1)"), {"claims": 1}),
    # the frame: both
    ("gdir/frame.py", "def _float(x)", "def _float(x: object)", {"claims": 1, "cells_csv": 1}),
    # a module neither imports
    ("gdir/quirks.py", '"""', '""" ', {}),
]


def test_a_content_change_plans_exactly_the_outputs_that_import_it(project):
    for module, old, new, planned in EDITS:
        path = project / module
        text = path.read_text()
        assert old in text
        stat = path.stat()
        try:
            path.write_text(text.replace(old, new, 1))
            assert _planned(project, "claims", "paper_tables/cells.csv") == planned, module
        finally:
            path.write_text(text)
            os.utime(path, (stat.st_atime, stat.st_mtime))
    assert _planned(project, "claims", "paper_tables/cells.csv") == {}  # the records hold the old code's hash


def test_a_rerun_records_the_new_hash_and_plans_nothing_after(project):
    path = project / "gdir" / "frame.py"
    record = project / "paper_tables/code-hash/cells_csv"
    text, old = path.read_text(), record.read_text()
    try:
        path.write_text(text + "\n# edited\n")
        assert _planned(project, "paper_tables/cells.csv") == {"cells_csv": 1}
        _snakemake(project, "paper_tables/cells.csv")
        assert record.read_text() == _closure_hash("cells_csv", project) + "\n" != old
        assert _planned(project, "paper_tables/cells.csv") == {}
    finally:
        path.write_text(text)
        record.write_text(old)  # as the rule wrote it for this code (cells.csv is the same)


def _jobs(text: str) -> list[dict]:
    """Rule, input, output and shell command of each job a dry run (-p) prints."""
    jobs = []
    for block in re.split(r"\n(?=(?:local)?(?:rule|checkpoint) \w+:\n)", text):
        m = re.match(r"(?:local)?(?:rule|checkpoint) (\w+):\n", block)
        if not m:
            continue
        job = {"rule": m.group(1), "input": [], "output": [], "shell": ""}
        for key in ("input", "output"):
            km = re.search(rf"^    {key}: (.*)$", block, re.M)
            job[key] = km.group(1).split(", ") if km else []
        sm = re.search(r"^Shell command: (.*)$", block, re.M)
        job["shell"] = sm.group(1) if sm else ""
        jobs.append(job)
    return jobs


DERIVED_RULES = {"claims", "cells_csv", "seed_dependence", "robustness", "maze_paths", "table_html", "page_html"}


def test_no_derived_rule_reads_a_source_file_and_each_records_its_code(project):
    text = _snakemake(project, "-n", "-p", "--forceall", "claims", "paper_tables/cells.csv", "robustness", "figures")
    jobs = [j for j in _jobs(text) if j["rule"] in DERIVED_RULES or j["rule"].startswith("figure_")]
    assert {j["rule"] for j in jobs} >= DERIVED_RULES | {"figure_maze", "figure_steps", "figure_ppo", "figure_sizes"}
    for job in jobs:
        assert not [p for p in job["input"] if p.startswith("gdir/")], job
        records = [p for p in job["output"] if "/code-hash/" in p]
        assert len(records) == 1, job
        assert re.search(r"&& printf '%s\\n' [0-9a-f]{16} > " + re.escape(records[0]) + "$", job["shell"]), job


def test_figures_under_clean_fidelity_read_and_write_beside_its_results(project):
    text = _snakemake(project, "-n", "-p", "--forceall", "figures", "--config", "fidelity=clean")
    jobs = _jobs(text)
    figure_jobs = [
        j for j in jobs if j["rule"].startswith("figure_") or j["rule"] in ("maze_paths", "table_html", "page_html")
    ]
    import yaml

    beyond = bool(yaml.safe_load((ROOT / "workflow" / "config.yaml").read_text()).get("extra_envs"))
    assert (
        len(figure_jobs) == 2 * 6 + 4 + 5 + 39 + 2 + beyond
    )  # paths and mazes, runs figures, the others, table and audit pages, the shipped extra_envs' beyond page
    assert [j["rule"] for j in jobs].count("beyond_outputs") == beyond  # its outputs: beside the clean results
    for job in jobs:
        for out in job["output"]:
            assert not out.startswith(("paper_figures/", "paper_tables/", "results/")), job
    for job in figure_jobs:
        assert all(o.startswith("paper_figures-clean-r100/") for o in job["output"]), job
        assert "results/" not in " ".join(job["input"]).replace(f"{CLEAN}/", ""), job
        if job["rule"].startswith("figure_") and job["rule"] != "figure_maze":
            assert f"--results {CLEAN} " in job["shell"], job
    paths = next(j for j in figure_jobs if j["rule"] == "maze_paths")
    assert "--fidelity clean --runs 100 " in paths["shell"]


def test_a_figure_under_clean_fidelity_never_touches_paper_figures(project):
    before = {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in (project / "paper_figures").rglob("*") if p.is_file()}
    _snakemake(
        project,
        "paper_figures-clean-r100/maze_walled-maze-10.png",
        "paper_figures-clean-r100/tables/table_06.html",
        "--config",
        "fidelity=clean",
    )
    after = {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in (project / "paper_figures").rglob("*") if p.is_file()}
    assert after == before
    tagged = project / "paper_figures-clean-r100"
    for rel in (
        "maze_walled-maze-10.png",
        "maze_walled-maze-10.pdf",
        "data/paths/walled-maze-10.json",
        "tables/table_06.html",
        "code-hash/maze_walled-maze-10",
        "code-hash/paths_walled-maze-10",
    ):
        assert (tagged / rel).is_file(), rel
    # the trajectories were computed under clean fidelity: they differ from the paper's
    assert (tagged / "data/paths/walled-maze-10.json").read_bytes() != (
        project / "paper_figures/data/paths/walled-maze-10.json"
    ).read_bytes()
