"""Guides (issue 24, gdir/guides.py) and the guide study (gdir/guide_study.py).

- The guided agents are gdir's own ``gdir.agents`` plugin (pyproject.toml); loading it registers
  the three pattern agents and nothing else, and no paper cell loads it.
- The exact guide is the paper's GDIR cell, byte for byte (every GDIR agent, three paper
  environments, 10 runs), through the guided view (not a shortcut); ``none`` is the twin.
- Each shipped guide does what its docstring says: the decoy K steps off, the noise fixed per
  state and drawn per trial and instance, the breadth-first distance, the inversion; offsets do
  not apply to Hanoi.
- The study's report on results made up here: the break-even error, the opening answer (five
  sentences at most, its numbers the report's), the table compiled by pdflatex, the figure's
  panels, bands and lines on the Figure object.
- A user's guide, registered through ``gdir.guides`` from a package on PYTHONPATH, runs through
  ``gdir run`` and the study's renderer with no file of gdir/ edited.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
from dataclasses import replace
from importlib.metadata import EntryPoint
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO, checkout_env

from gdir import guide_study as gs
from gdir import guides as gd
from gdir import registry
from gdir.cell import parse_cell

ENTRY_POINTS = {
    "go-explore-gdir-guide": "gdir.guides:register_go_explore",
    "go-explore-count-gdir-guide": "gdir.guides:register_go_explore_count",
    "explore-count-gdir-guide": "gdir.guides:register_explore_count",
}
GDIR_AGENTS = ("go-explore-gdir", "go-explore-count-gdir", "explore-count-gdir")
PAPER_ENVS = ("walled-maze-10", "unwalled-maze-20", "hanoi-3")


def _pyproject() -> dict:
    return tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["entry-points"]


@pytest.fixture(scope="module", autouse=True)
def guided_agents():
    """gdir's own gdir.agents entry points, loaded as the registry loads an installed plugin."""
    eps = [EntryPoint(n, v, registry.AGENT_ENTRY_POINT_GROUP) for n, v in _pyproject()["gdir.agents"].items()]
    fresh = [ep for ep in eps if f"{ep.group}:{ep.name}" not in registry._LOADED_PLUGINS]
    for ep in fresh:
        assert registry._load_plugin(ep), registry.broken_plugins()
    yield
    for ep in fresh:
        registry.unregister_agent(ep.name + "-G")
        registry._LOADED_PLUGINS.discard(f"{ep.group}:{ep.name}")


def _compute(cell_id: str, runs: int = 10) -> dict:
    from gdir.compute import compute_cell

    return compute_cell(parse_cell(cell_id, runs=runs))


# --- registration -------------------------------------------------------------------------------------


def test_pyproject_declares_the_guided_agents_each_under_its_prefix():
    assert _pyproject()["gdir.agents"] == ENTRY_POINTS
    for name in ENTRY_POINTS:
        spec = registry.agent(f"{name}-offset-4")
        assert spec.name == f"{name}-G" and spec.family == gd.FAMILY
        assert spec.source == f"plugin {name} ({ENTRY_POINTS[name]})"
        assert registry.agent_params(f"{name}-noise-30") == {"guide": "noise-30"}
    # Not a twin pair of the paper's tables.
    assert all(gd.SEPARATOR not in a for pair in registry.gdir_twins() for a in pair)


def test_the_paper_cells_do_not_load_the_guides():
    from gdir import key
    from gdir.fidelity import PAPER

    doc = key.compute(parse_cell("walled-maze-10/explore-count-gdir/replay/trial-0", runs=2), PAPER)
    assert "gdir/guides.py" not in doc["provenance"]["key"]["modules"]


# --- done when 1: the exact guide is the paper's GDIR cell -----------------------------------------------


@pytest.mark.parametrize("env", PAPER_ENVS)
@pytest.mark.parametrize("agent", GDIR_AGENTS)
def test_the_exact_guide_is_the_paper_gdir_cell(agent, env):
    cell = parse_cell(f"{env}/{agent}-guide-exact/replay/trial-0", runs=10)
    made = gd.make_guided(cell, __import__("gdir.fidelity").fidelity.PAPER)
    assert isinstance(made, gd.guided_agent_class())  # through the guided view, not a shortcut
    paper = _compute(f"{env}/{agent}/replay/trial-0")
    exact = _compute(cell.id)
    assert exact["runs_detail"] == paper["runs_detail"] and exact["summary"] == paper["summary"]
    twin = dict(gd.GUIDED_AGENTS)[agent]
    assert (
        _compute(f"{env}/{agent}-guide-none/replay/trial-0")["runs_detail"]
        == _compute(f"{env}/{twin}/replay/trial-0")["runs_detail"]
    )
    assert gd.alias(f"{agent}-guide-exact") == agent and gd.alias(f"{agent}-guide-none") == twin


def test_offset_0_is_the_exact_guide_and_a_far_decoy_is_not():
    paper = _compute("unwalled-maze-20/go-explore-count-gdir/replay/trial-3", runs=20)
    assert _compute("unwalled-maze-20/go-explore-count-gdir-guide-offset-0/replay/trial-3", runs=20) == {
        **paper,
        "cell": {
            **paper["cell"],
            "id": paper["cell"]["id"].replace("gdir/", "gdir-guide-offset-0/"),
            "agent": "go-explore-count-gdir-guide-offset-0",
        },
    }
    assert gd.alias("go-explore-count-gdir-guide-offset-0") == "go-explore-count-gdir"
    far = _compute("unwalled-maze-20/go-explore-count-gdir-guide-offset-d2/replay/trial-3", runs=20)
    assert far["runs_detail"] != paper["runs_detail"]


# --- the guides ------------------------------------------------------------------------------------------


def _ctx(env_id: str, guide_id: str, trial: int = 0):
    from gdir.envs import build_env

    env = build_env(env_id)
    return env, gd.GuideContext(env, guide_id, trial, registry.lookup_env(env_id)[2])


def test_an_offset_is_a_decoy_k_steps_from_the_goal_drawn_per_trial_and_instance():
    env, ctx = _ctx("walled-maze-10", "offset-4")
    goal, scale = gd.geometry(env)
    assert goal == (9, 9) and scale == 18.0
    decoys = {gd.decoy(gd.GuideContext(env, "offset-4", k, 1), 4) for k in range(12)}
    assert len(decoys) > 1 and all(abs(r - 9) + abs(c - 9) == 4 for r, c in decoys)
    assert gd.decoy(ctx, 4) == gd.decoy(_ctx("walled-maze-10", "offset-4")[1], 4)  # the same cell, the same decoy
    value = gd.guide("offset-4")[0].build(ctx, {"K": "4"})
    r, c = gd.decoy(ctx, 4)
    assert value(r * 10 + c) == 0.0 and value(0) == -(r + c) / 18
    assert gd.offset_steps({"K": "d2"}, scale) == 9 and gd.offset_steps({"K": "d4"}, scale) == 4
    assert gd.error_of("offset-d2", env) == 0.5
    other = _ctx("unwalled-maze-10-l3", "offset-4")[1]
    assert other.instance == 3


def test_noise_is_fixed_per_state_and_drawn_per_trial():
    env, ctx = _ctx("walled-maze-10", "noise-30")
    build = gd.guide("noise-30")[0].build
    a = build(ctx, {"P": "30"})
    b = build(_ctx("walled-maze-10", "noise-30")[1], {"P": "30"})
    c = build(_ctx("walled-maze-10", "noise-30", trial=1)[1], {"P": "30"})
    nodes = ctx.nodes
    assert [a(n) for n in nodes] == [b(n) for n in nodes] == [a(n) for n in nodes]
    assert [a(n) for n in nodes] != [c(n) for n in nodes]
    noise = np.array([a(n) - env.gdir_of(n) for n in nodes])
    assert 0.2 < noise.std() / (ctx.hi - ctx.lo) < 0.4


def test_the_true_guide_is_the_breadth_first_distance():
    from gdir.envs.base import shortest_path

    env, ctx = _ctx("walled-maze-10", "true")
    value = gd.guide("true")[0].build(ctx, {})
    path = shortest_path(env)
    far = -1 / value(path[-2])  # one step from the door: -1 / (the largest distance)
    assert value(path[-1]) == 0.0 and far == round(far) and max(-value(n) for n in ctx.nodes) == 1.0
    assert [value(n) * far for n in path] == pytest.approx([-(len(path) - 1 - i) for i in range(len(path))])
    # On an open maze corner to corner the BFS distance is the Manhattan one: the exact guide.
    env2, ctx2 = _ctx("unwalled-maze-10", "true")
    t = gd.guide("true")[0].build(ctx2, {})
    assert t(env2.start) <= env2.gdir_of(env2.start)  # bricks only lengthen the way
    # A hole of FrozenLake cannot reach the goal: -1.
    env3, ctx3 = _ctx("frozenlake-8x8", "true")
    t3 = gd.guide("true")[0].build(ctx3, {})
    holes = [n for n in ctx3.nodes if env3.terminal_of(n) and not env3.goal_of(n)]
    assert holes and all(t3(n) == -1.0 for n in holes)


def test_inverted_points_away():
    env, ctx = _ctx("hanoi-3", "inverted")
    value = gd.guide("inverted")[0].build(ctx, {})
    (goal,) = ctx.goals()
    assert value(goal) == ctx.lo and value(env.start) == ctx.hi


def test_each_guide_declares_the_envs_it_applies_to():
    from gdir.envs import build_env

    hanoi, maze, doorkey = build_env("hanoi-3"), build_env("walled-maze-10"), build_env("minigrid-doorkey-8x8")
    assert "positions" in gd.applies("offset-4", hanoi)
    assert gd.applies("offset-4", maze) is None and gd.applies("offset-4", doorkey) is None
    for g in ("noise-10", "true", "inverted", "exact", "none"):
        assert gd.applies(g, hanoi) is None
    assert "discrete" in gd.applies("true", build_env("cartpole-50"))
    assert gs.applicable("hanoi-3", gs.GUIDES) == ["noise-10", "noise-30", "noise-100", "true", "inverted"]
    with pytest.raises(gd.GuideError, match="does not apply to 'hanoi-3'"):
        _compute("hanoi-3/explore-count-gdir-guide-offset-2/replay/trial-0")


def test_an_unknown_guide_names_the_closest():
    with pytest.raises(gd.GuideError, match=r"unknown guide 'ofset-4'; closest: offset-4"):
        _compute("walled-maze-10/explore-count-gdir-guide-ofset-4/replay/trial-0")


# --- the study -------------------------------------------------------------------------------------------

ENVS = ["walled-maze-10", "hanoi-3"]
STUDY_GUIDES = ["offset-2", "offset-4", "offset-8", "noise-10", "noise-100", "true", "inverted"]


def _made_up(root: Path, score) -> None:
    """Results whose first solve run is ``score(env, agent, guide, cell)`` (None: unsolved)."""
    for env, agent, gid, _, cell in gs.grid(ENVS, STUDY_GUIDES, 4, 0):
        path = root / f"{cell.id}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        first = score(env, agent, gid, cell)
        path.write_text(json.dumps({"summary": {"first_solve_run": first, "runs": 100}}))


def _score(env, agent, gid, cell):
    if gid == "none":
        return 50
    if gid in ("exact", "offset-2", "offset-4", "noise-10", "true"):
        return 1
    return None if gid == "inverted" else 80


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("guides-results")
    _made_up(root, _score)
    out = root / "out"
    rep = gs.render(str(root), ENVS, STUDY_GUIDES, 4, 0, md=out / "guides.md", tex=out / "guides.tex")
    return rep, out


def test_the_grid_reads_the_paper_cells_for_its_references():
    ids = [c.id for c in gs.grid_cells(ENVS, STUDY_GUIDES, 1, 0)]
    assert (
        "walled-maze-10/explore-count-gdir/replay/trial-1" in ids
        and "walled-maze-10/explore-count/replay/trial-0" in ids
    )
    assert not any("guide-exact" in i or "guide-none" in i or "guide-offset-0" in i for i in ids)
    assert not any(i.startswith("hanoi-3/") and "offset" in i for i in ids)
    # 3 agents x 2 trials: (exact, none and 7 guides) on the maze, (exact, none and 4) on Hanoi.
    assert len(ids) == 3 * 2 * (9 + 6)
    assert (
        len(gs.grid_cells(["unwalled-maze-10"], ["true"], 2, 3, {"unwalled-maze-10": {"seeds": 1, "instances": 2}}))
        == 3 * 3 * 4
    )


def test_break_even_is_the_largest_error_that_still_beats_no_guide(study):
    rep, _ = study
    be = {(b["env"], b["agent"], b["kind"]): b for b in rep["break_even"]}
    for agent in GDIR_AGENTS:
        assert be[("walled-maze-10", agent, "offset")]["error"] == pytest.approx(4 / 18)
        assert be[("walled-maze-10", agent, "noise")]["error"] == pytest.approx(0.1)
        assert be[("hanoi-3", agent, "offset")]["tested"] == []
    cells = {(c["env"], c["agent"], c["guide"]): c for c in rep["cells"]}
    c = cells[("walled-maze-10", "go-explore-gdir", "offset-8")]
    assert c["poi"].value == 0.0 and c["iqm"].value == 80
    assert cells[("hanoi-3", "explore-count-gdir", "true")]["poi_exact"].value == 0.5


def test_the_opening_answer_is_computed_and_short(study, tmp_path):
    rep, out = study
    md = (out / "guides.md").read_text()
    opening = md.split("\n")[2]
    assert opening == " ".join(gs.answer(rep))
    assert 1 <= len(gs.answer(rep)) <= 5
    assert "Walled Maze 0.22" in opening and "Walled Maze 0.10" in opening and "Towers of Hanoi 0.10" in opening
    assert "inverted guide beats no guide in 0 of 6 pairs and loses to it in 6" in opening
    # Other numbers, another answer: none of it is typed.
    root = tmp_path / "r"
    _made_up(root, lambda e, a, g, c: 50 if g == "none" else 1 if g in ("exact", "offset-2") else 60)
    other = gs.answer(gs.report(str(root), ENVS, STUDY_GUIDES, 4, 0))
    assert "Walled Maze 0.11" in other[0] and "Walled Maze none" in other[1]


def test_a_missing_cell_is_named(tmp_path):
    with pytest.raises(gs.GuideStudyError, match="walled-maze-10/go-explore-gdir/replay/trial-0"):
        gs.report(str(tmp_path), ENVS, STUDY_GUIDES, 1, 0)


def test_the_table_compiles(study, tmp_path):
    from test_latex import pdflatex

    _, out = study
    proc, log = pdflatex(tmp_path, [out / "guides.tex"])
    errors = [ln for ln in log.splitlines() if ln.startswith("!")]
    assert proc.returncode == 0 and not errors, "\n".join(errors) or proc.stdout[-3000:]
    assert not [ln for ln in log.splitlines() if ln.startswith("Overfull \\hbox")]


def test_the_figure(study):
    from matplotlib.colors import to_hex

    rep, _ = study
    fig = gs.guides_figure(rep)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == len(ENVS) * 3
    maze = axes[0]  # Walled Maze, Go-Explore GDIR
    assert maze.get_title() == registry.agent_label("go-explore-gdir")
    band = [p for p in maze.patches]
    assert band and band[0].get_y() == 50 and band[0].get_height() == 0  # the twin's interval: all 50
    series = {c.get_label(): c.lines[0] for c in maze.containers}
    offset = series["offset"]
    assert list(offset.get_xdata()) == pytest.approx([0, 2 / 18, 4 / 18, 8 / 18])
    assert list(offset.get_ydata()) == [1, 1, 1, 80]
    assert to_hex(offset.get_color()) == to_hex(registry.agent("go-explore-gdir").colour)
    assert series["noise"].get_linestyle() == "--" and list(series["noise"].get_xdata()) == pytest.approx([0, 0.1, 1.0])
    assert [ln.get_label() for ln in maze.get_lines() if ln.get_linestyle() == ":"] == ["true (BFS)"]
    hanoi = axes[3]
    assert {c.get_label() for c in hanoi.containers} == {"noise"}


# --- done when 4: a user's guide through gdir.guides ---------------------------------------------------------

PLUGIN = '''"""A user's guide: the exact guide scaled by F/10 (a weaker or stronger pull)."""
from gdir.guides import Guide, register_guide


def build(ctx, params):
    f = int(params["F"]) / 10
    return lambda node: f * ctx.exact(node)


def register():
    register_guide(Guide("scaled", r"scaled-(?P<F>[0-9]+)", build, label="exact x {F}/10",
                         error=lambda ctx, p: 1 - int(p["F"]) / 10, kind="noise", examples=("scaled-5",)))
'''


@pytest.fixture(scope="module")
def plugin_site(tmp_path_factory) -> Path:
    """The package ``scaled_guide`` with a dist-info (entry point ``gdir.guides`` ``scaled``), and a
    ``gdir`` dist-info with pyproject.toml's entry points (as ``pip install -e .`` writes them)."""
    site = tmp_path_factory.mktemp("guide-site")
    (site / "scaled_guide").mkdir()
    (site / "scaled_guide" / "__init__.py").write_text(PLUGIN)
    info = site / "scaled_guide-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: scaled-guide\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[gdir.guides]\nscaled = scaled_guide:register\n")
    own = site / "gdir-0.1.0.dist-info"
    own.mkdir()
    (own / "METADATA").write_text("Metadata-Version: 2.1\nName: gdir\nVersion: 0.1.0\n")
    text = "".join(f"[{g}]\n" + "".join(f"{k} = {v}\n" for k, v in eps.items()) for g, eps in _pyproject().items())
    (own / "entry_points.txt").write_text(text)
    return site


def _gdir(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess:
    env = checkout_env()
    env["PYTHONPATH"] = env["PYTHONPATH"] + ":" + str(site)
    return subprocess.run(
        [sys.executable, "-m", "gdir.cli", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=900
    )


def test_a_plugin_guide_runs_through_cells_and_the_study(plugin_site, tmp_path):
    ids = _gdir(
        plugin_site,
        tmp_path,
        "guides",
        "--env",
        "walled-maze-10",
        "--guide",
        "scaled-5",
        "--seeds",
        "0",
        "--instances",
        "0",
        "--cells",
    )
    assert ids.returncode == 0, ids.stderr
    cells = ids.stdout.split()
    assert "walled-maze-10/explore-count-gdir-guide-scaled-5/replay/trial-0" in cells and len(cells) == 3 * 3
    run = _gdir(plugin_site, tmp_path, "run-many", *cells, "--results", str(tmp_path / "results"), "--runs", "3")
    assert run.returncode == 0, run.stdout + run.stderr
    doc = json.loads(
        (tmp_path / "results" / "walled-maze-10/explore-count-gdir-guide-scaled-5/replay/trial-0.json").read_text()
    )
    assert (
        "scaled_guide/__init__.py" in doc["provenance"]["key"]["modules"]
        and "gdir/guides.py" in doc["provenance"]["key"]["modules"]
    )
    out = _gdir(
        plugin_site,
        tmp_path,
        "guides",
        "--env",
        "walled-maze-10",
        "--guide",
        "scaled-5",
        "--seeds",
        "0",
        "--instances",
        "0",
        "--results",
        str(tmp_path / "results"),
        "--out-md",
        "g.md",
        "--out-tex",
        "g.tex",
        "--png",
        "g.png",
    )
    assert out.returncode == 0, out.stderr
    md = (tmp_path / "g.md").read_text()
    assert "| scaled-5 |" in md and "`scaled-5`: exact x 5/10" in md and (tmp_path / "g.png").stat().st_size > 0
    assert REPO not in plugin_site.parents  # the guide is the user's package, not a file of gdir/


def test_runs_replace_keeps_the_seed():
    cell = parse_cell("walled-maze-10/go-explore-gdir-guide-noise-30/replay/trial-2")
    assert replace(cell, runs=3).seed(1) == 201
