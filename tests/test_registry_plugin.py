"""Bring your own environment, end to end: a package outside gdir/ (tests/byo_pkg) registers a
corridor through the entry-point group ``gdir.envs``; pip installs it (a real ``.dist-info`` with
``entry_points.txt``) into a folder put on ``PYTHONPATH``; its cells then run through ``gdir run``,
the frame, a per-agent table, a figure and the robustness report, with no file of gdir/ edited.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPO, checkout_env, shipped_limits_lifted

PLUGIN = Path(__file__).resolve().parent / "byo_pkg"
ENV = "corridor-10"
AGENT_ROWS_REPLAY = [
    "random/no-replay",
    "td-train/no-replay",
    "td-test/no-replay",
    "q-train/no-replay",
    "q-test/no-replay",
    "go-explore/replay",
    "go-explore-gdir/replay",
    "go-explore-count/replay",
    "go-explore-count-gdir/replay",
    "explore-count/replay",
    "explore-count-gdir/replay",
]
SEEDS, INSTANCES = 2, 2
#: End to end (pip, `gdir run-many`, the frame, a table, a figure, the report, Snakemake): the
#: integration run (`python -m pytest -q -m integration`).
pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The plugin pip-installed into a folder of its own (built from a copy: no build files in tests/)."""
    tmp = tmp_path_factory.mktemp("byo")
    src = shutil.copytree(PLUGIN, tmp / "src", ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    target = tmp / "site"
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(src),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert (next(target.glob("*.dist-info")) / "entry_points.txt").read_text().split() == [
        "[gdir.envs]",
        "corridor",
        "=",
        "byo_pkg.envs:register",
    ]
    return target


def _env(site: Path | None) -> dict[str, str]:
    env = checkout_env()
    if site is not None:
        env["PYTHONPATH"] = env["PYTHONPATH"] + ":" + str(site)
    return env


def _gdir(site, *args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "gdir.cli", *args], capture_output=True, text=True, env=_env(site), cwd=cwd, timeout=600
    )


def _cells() -> list[str]:
    base = [f"{ENV}/{row}/trial-0" for row in AGENT_ROWS_REPLAY]
    base += [
        f"{ENV}/{a}/no-replay/trial-0" for a in ("go-explore", "go-explore-gdir", "explore-count", "explore-count-gdir")
    ]
    seeds = [f"{ENV}/{a}/replay/trial-{k}" for a in ("go-explore", "go-explore-gdir") for k in range(1, SEEDS + 1)]
    inst = [f"{ENV}-s{s}/{row}/trial-0" for row in AGENT_ROWS_REPLAY for s in range(2, INSTANCES + 2)]
    return base + seeds + inst


@pytest.fixture(scope="module")
def results(site, tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("byo-results")
    out = _gdir(site, "run-many", *_cells(), "--results", str(root / "results"), cwd=root)
    assert out.returncode == 0, out.stdout + out.stderr
    return root / "results"


def test_the_plugin_is_found_through_its_entry_point_only(site, tmp_path):
    listed = _gdir(site, "envs", cwd=tmp_path)
    assert listed.returncode == 0, listed.stderr
    row = [line for line in listed.stdout.splitlines() if line.startswith("corridor\t")]
    assert row == [
        "corridor\tcorridor-N[-sS]\tdiscrete\t-sS: the start cell: S mod (N-1)\tplugin corridor (byo_pkg.envs:register)"
    ]
    # without the installed package, the id is unknown: one line, exit 2, nothing written
    bare = _gdir(None, "run", f"{ENV}/random/no-replay/trial-0", cwd=tmp_path)
    assert bare.returncode == 2 and bare.stderr.startswith(f"gdir: error: unknown env '{ENV}'")
    assert list(tmp_path.iterdir()) == []
    # gdir/ knows nothing of the plugin
    assert not [p for p in (REPO / "gdir").rglob("*.py") if "corridor" in p.read_text()]


def test_plugin_cells_run_and_record_the_plugins_code(site, results):
    code = f"""
import json, sys
from pathlib import Path
from gdir.experiments import parse_cell, cell_modules, code_hash
out = {{}}
for p in sorted(Path({str(results)!r}).glob("**/*.json")):
    doc = json.loads(p.read_text())
    cell = parse_cell(doc["cell"]["id"])
    out[cell.id] = [doc["provenance"]["code_hash"] == code_hash(cell), "byo_pkg/envs.py" in cell_modules(cell),
                    doc["summary"]["solve_count"]]
print(json.dumps(out))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(site), timeout=300)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert set(got) == set(_cells())
    assert all(same and declared for same, declared, _ in got.values())
    assert got[f"{ENV}/explore-count-gdir/replay/trial-0"][2] == 100  # GDIR walks the corridor straight


def test_plugin_cells_through_the_frame_a_table_a_figure_and_the_robustness_report(site, results):
    code = f"""
import json
import matplotlib
matplotlib.use("Agg")
from gdir import experiments as ex
from gdir.frame import load_frame, load_runs
from gdir.tables import env_table, render
from gdir.figures import plots
from gdir.robustness import robustness_report, render_md

root = {str(results)!r}
frame = load_frame(root)
table = render(env_table({ENV!r}, True, root), "md")
runs = load_runs(root, [c.id for _, c in ex.agent_rows({ENV!r}, True)])
fig = plots.steps_per_run(runs, [{ENV!r}], "steps")
rows = [(None, label, c) for replay in (True, False) for label, c in ex.agent_rows({ENV!r}, replay)]
report = robustness_report(frame, {{}}, {SEEDS}, {INSTANCES}, rows=rows)
print(json.dumps(dict(
    families=sorted(set(frame["env_family"].astype(str))),
    env_base=[str(e) for e in frame["env_base"].cat.categories][-1],
    sizes=sorted(set(int(s) for s in frame["size"])),
    instances=sorted(set(int(s) for s in frame["instance"])),
    table=table,
    lines=len(fig.axes[0].get_lines()),
    title=fig.axes[0].get_title(),
    report=render_md(report),
    seeds={{e["agent"]: None if e["seeds"] is None else e["seeds"]["n"] for e in report["cells"] if e["replay"]}},
    instances_n={{e["agent"]: e["instances"]["n"] for e in report["cells"] if isinstance(e["instances"], dict)}},
)))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(site), timeout=300)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert got["families"] == ["corridor"] and got["env_base"] == ENV
    assert got["sizes"] == [10] and got["instances"] == [1, 2, 3]
    assert got["table"].startswith("Performance results for Corridor 10\n")  # no paper table number
    assert "| Explore-Count GDIR |" in got["table"] and got["table"].count("\n| ") == 1 + len(AGENT_ROWS_REPLAY)
    assert got["lines"] == len(AGENT_ROWS_REPLAY) and got["title"] == "Corridor 10"
    assert got["seeds"]["go-explore"] == SEEDS
    assert set(got["instances_n"].values()) == {INSTANCES}
    assert f"| {ENV} | Explore-Count GDIR |" in got["report"]


def test_a_registration_plans_no_paper_cell(site, tmp_path):
    """The workflow with the plugin installed and its env in ``extra_envs`` plans exactly the
    paper cells it plans without (none, once results are current): a paper cell's code hash
    covers its own families' modules only."""
    from test_workflow import SNAKEMAKE, _copy_project, _planned_cells, _results_complete

    if not Path(SNAKEMAKE).exists() or not _results_complete():
        pytest.skip("snakemake or a committed result of every cell is missing")
    (tmp_path / "project").mkdir()
    project = _copy_project(tmp_path / "project")

    def planned(with_plugin: bool) -> set[str]:
        env = {"PYTHONPATH": str(project), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
        env["HOME"] = str(project)
        args = [SNAKEMAKE, "-n", "all"]
        if with_plugin:
            env["PYTHONPATH"] += ":" + str(site)
            args += ["--config", f"extra_envs=[{ENV}]", shipped_limits_lifted()]  # the shipped caps: not ENV's
        out = subprocess.run(args, cwd=project, capture_output=True, text=True, env=env, timeout=600)
        assert out.returncode == 0, out.stdout + out.stderr
        return _planned_cells(out.stdout + out.stderr, project)

    without = planned(False)
    assert planned(True) == without
    assert not any(c.startswith("corridor") for c in without)


def test_plugin_cells_through_gdir_beyond(site, results, tmp_path):
    """`gdir beyond --env corridor-10`: the grid's missing cells (seeds of the cells whose trial 0
    drew random numbers) computed by run-many, then the report and figure, the BFS optimum of the
    corridor included; with a cell removed, one line naming it."""
    root = tmp_path / "results"
    shutil.copytree(results, root)
    code = f"""
import json
from gdir import experiments as ex
from gdir.frame import load_frame
f = load_frame({str(root)!r})
dependent = set(f.loc[~f["seed_invariant"].astype(bool), "cell_id"])
grid = ex.beyond_base_cells([{ENV!r}]) + ex.beyond_cells([{ENV!r}], lambda c: c.id in dependent, {SEEDS}, {INSTANCES})
print("\\n".join(c.id for c in grid))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(site), timeout=300)
    assert out.returncode == 0, out.stderr
    (tmp_path / "grid.txt").write_text(out.stdout)
    ran = _gdir(site, "run-many", "--from", str(tmp_path / "grid.txt"), "--results", str(root), cwd=tmp_path)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    args = ["beyond", "--env", ENV, "--results", str(root), "--seeds", str(SEEDS), "--instances", str(INSTANCES)]
    args += ["--out-md", "b.md", "--out-tex", "b.tex", "--png", "b.png"]
    got = _gdir(site, *args, cwd=tmp_path)
    assert got.returncode == 0, got.stderr
    md = (tmp_path / "b.md").read_text()
    assert f"## Corridor 10 (`{ENV}`)" in md and "BFS optimum 9 steps" in md
    assert f"discrete; BFS optimum 9 steps; {INSTANCES} other instances (2-{INSTANCES + 1})." in md
    assert "| Explore-Count GDIR | 1 | 9 / 9 |" in md  # GDIR walks the corridor straight from run 1
    assert "| Explore-Count GDIR over Explore-Count |" in md and (tmp_path / "b.png").stat().st_size > 0
    (root / f"{ENV}-s2/random/no-replay/trial-0.json").unlink()
    gone = _gdir(site, *args, cwd=tmp_path)
    assert gone.returncode == 2 and len(gone.stderr.splitlines()) == 1
    assert f"(first: {ENV}-s2/random/no-replay/trial-0)" in gone.stderr
