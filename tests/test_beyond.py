"""The paper's agents on environments beyond it (gdir/beyond.py, gdir/figures/beyond.py,
workflow/rules/beyond.smk): the report's numbers are the robustness statistics of the grid's
cells, read from the frame; labels, twins and order are the registry's; a missing folder, a
missing cell or an unknown env id is one line; rendering is deterministic; the LaTeX compiles;
the figure draws what the report holds; the workflow plans the grid's cells in shards, only the
seeds of cells that draw random numbers once trial 0 is present, and nothing once all are."""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from conftest import require_file, run_gdir, shipped_limits_lifted
from synthetic import DRAWING, write_cells

matplotlib.use("Agg")

from gdir import beyond, registry  # noqa: E402
from gdir import experiments as ex  # noqa: E402
from gdir.envs import build_env, env_label  # noqa: E402
from gdir.envs.base import shortest_path  # noqa: E402
from gdir.frame import load_frame  # noqa: E402
from gdir.robustness import interval, probability_of_improvement  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
ENVS = ["walled-maze-30", "unwalled-maze-30"]  # beyond the paper's sizes: one instance, and drawn layouts
SEEDS, INSTANCES = 3, 3


def _grid(envs=ENVS, seeds=SEEDS, instances=INSTANCES):
    base = ex.beyond_base_cells(envs)
    return base + ex.beyond_cells(envs, lambda c: c.agent in DRAWING, seeds, instances)


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("beyond") / "results"
    write_cells(root, _grid(), current=False)
    return root


@pytest.fixture(scope="module")
def report(results):
    return beyond.beyond_report(load_frame(results), ENVS, SEEDS, INSTANCES)


def test_the_grid_is_every_agent_row_with_the_robustness_seeds_and_instances():
    base = ex.beyond_base_cells(ENVS)
    assert len(base) == 2 * 17  # 11 replay-table rows, 6 no-replay rows (the Go-Explore variants)
    grid = ex.beyond_cells(ENVS, lambda c: c.agent in DRAWING, SEEDS, INSTANCES)
    seeds = [c for c in grid if c.trial >= 1]
    assert {(c.env, c.agent, c.replay) for c in seeds} == {
        (c.env, c.agent, c.replay) for c in base if c.agent in DRAWING
    }
    assert len(seeds) == SEEDS * sum(c.agent in DRAWING for c in base)
    instances = [c for c in grid if c.trial == 0]
    assert {c.env for c in instances} == {f"unwalled-maze-30-l{s}" for s in ex.instance_numbers("unwalled-maze-30", 3)}
    assert len(instances) == INSTANCES * 17  # the walled maze has one instance


def test_the_report_holds_every_row_in_the_registrys_order_and_labels(report):
    assert [e["env"] for e in report["envs"]] == ENVS
    for info in report["envs"]:
        rows = [e for e in report["cells"] if e["env"] == info["env"]]
        assert [(e["agent"], e["replay"]) for e in rows] == [
            (c.agent, c.replay) for c in ex.beyond_base_cells([info["env"]])
        ]
        assert [e["row"] for e in rows] == [registry.agent_label(e["agent"]) for e in rows]
        assert info["label"] == env_label(info["env"])
        assert info["optimum"] == len(shortest_path(build_env(info["env"]))) - 1
    walled, unwalled = report["envs"]
    assert walled["instances"] == [] and unwalled["instances"] == list(ex.instance_numbers("unwalled-maze-30", 3))


def test_the_numbers_are_the_robustness_statistics_of_the_frame(results, report):
    frame = load_frame(results)
    entry = next(e for e in report["cells"] if e["env"] == "unwalled-maze-30" and e["agent"] == "go-explore-gdir")
    seeds = frame[(frame["env"] == "unwalled-maze-30") & (frame["agent"] == "go-explore-gdir") & frame["replay"]]
    seeds = seeds[seeds["trial"].between(1, SEEDS)].sort_values("trial")
    expected = interval(
        seeds["first_solve_run_budget"].to_numpy(float),
        "iqm",
        f"{ex.Cell('unwalled-maze-30', 'go-explore-gdir', True).id}/seeds/first",
    )
    assert entry["seeds"]["first_solve"] == expected and entry["seeds"]["n"] == SEEDS
    assert not entry["seed_invariant"]
    invariant = next(e for e in report["cells"] if e["env"] == "walled-maze-30" and e["agent"] == "explore-count")
    assert invariant["seed_invariant"] and invariant["instances"] == "one"
    # the GDIR twins, from the registry, with and without replay, and replay over none
    gdir = {(r["env"], r["x"], r["y"], r["replay"]) for r in report["improvements"] if r["kind"] == "GDIR"}
    assert gdir == {
        (env, g, n, replay)
        for env in ENVS
        for g, n in registry.gdir_twins()
        for replay in (True, False)
        if (registry.agent(g).replay or replay)
    }
    rec = next(
        r
        for r in report["improvements"]
        if r["kind"] == "GDIR" and r["env"] == "unwalled-maze-30" and r["x"] == "go-explore-gdir" and r["replay"]
    )
    twin = frame[(frame["env"] == "unwalled-maze-30") & (frame["agent"] == "go-explore") & frame["replay"]]
    twin = twin[twin["trial"].between(1, SEEDS)].sort_values("trial")
    x = -seeds["first_solve_run_budget"].to_numpy(float)[:, None]
    y = -twin["first_solve_run_budget"].to_numpy(float)[:, None]
    name = "GDIR/unwalled-maze-30/go-explore-gdir/go-explore/True/seeds"
    assert rec["seeds"] == probability_of_improvement(x, y, name)
    assert rec["instances"].n == INSTANCES


def test_markdown_and_latex_name_every_row_and_comparison(report):
    md, tex = beyond.render_md(report), beyond.render_tex(report)
    for info in report["envs"]:
        assert f"## {info['label']} (`{info['env']}`)" in md
        assert f"BFS optimum {info['optimum']} steps" in md
        assert rf"\textbf{{{info['label']}}}" in tex
    assert md.count("\n| Go-Explore-Count GDIR (no replay) |") == 2
    assert "| Go-Explore GDIR over Go-Explore (no replay) |" in md
    assert "| Explore-Count: replay over none |" in md
    assert tex.count(r"\begin{longtable}") == 2 and tex.count(r"\end{longtable}") == 2
    body = [ln for ln in tex.splitlines() if ln.endswith(r" \\") and "&" in ln]
    assert {ln.count("&") for ln in body[: 1 + 2 * 17]} == {8}  # 9 columns, header and every row


@pytest.mark.integration
def test_rendering_twice_gives_identical_bytes(results, tmp_path):
    outs = []
    for k in range(2):
        d = tmp_path / str(k)
        args = argparse.Namespace(
            env=ENVS,
            results=str(results),
            seeds=SEEDS,
            instances=INSTANCES,
            out_md=str(d / "b.md"),
            out_tex=str(d / "b.tex"),
            png=str(d / "b.png"),
            pdf=str(d / "b.pdf"),
        )
        d.mkdir()
        assert beyond.main(args) == 0
        outs.append({p.name: p.read_bytes() for p in d.iterdir()})
    assert outs[0] == outs[1] and sorted(outs[0]) == ["b.md", "b.pdf", "b.png", "b.tex"]


def test_the_report_states_the_valid_move_rule(report):
    md = beyond.render_md(report)
    assert beyond.VALID_MOVES in md and "is not a valid move" in beyond.VALID_MOVES
    assert md.index(beyond.VALID_MOVES) < md.index("## ")  # before the first environment


def _with_envs(report, n: int) -> dict:
    """``report`` with ``n`` environments: its own, then copies of its first under other Walled Maze sizes."""
    import dataclasses

    envs = [*report["envs"], *({**report["envs"][0], "env": f"walled-maze-{31 + k}"} for k in range(n))][:n]
    cells = []
    for info in envs:
        source = info["env"] if info in report["envs"] else report["envs"][0]["env"]
        cells += [{**c, "env": info["env"]} for c in report["cells"] if c["env"] == source]
    first = next(c for c in cells if isinstance(c["seeds"], dict))  # an interval above the run budget
    stats = first["seeds"]
    first["seeds"] = {**stats, "first_solve": dataclasses.replace(stats["first_solve"], hi=170.0)}
    return {**report, "envs": envs, "cells": cells}


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_the_figure_fits_any_number_of_environments(report, n):
    """Title, panel titles and legend inside the figure; every interval inside its panel's range."""
    from gdir.figures.beyond import beyond_figure

    variant = _with_envs(report, n)
    fig = beyond_figure(variant)
    fig.draw_without_rendering()
    width, height = fig.bbox.width, fig.bbox.height

    def inside(artist, what):
        box = artist.get_window_extent()
        assert box.x0 >= 0 and box.x1 <= width and box.y0 >= 0 and box.y1 <= height, (what, box, width)

    inside(fig._suptitle, "title")
    assert len(fig.legends) == 1
    inside(fig.legends[0], "legend")
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == n
    for ax, info in zip(axes, variant["envs"], strict=True):
        inside(ax.title, f"title of {info['env']}")
        lo, hi = ax.get_ylim()
        for e in variant["cells"]:
            for key in ("seeds", "instances"):
                if e["env"] == info["env"] and isinstance(e[key], dict):
                    est = e[key]["first_solve"]
                    assert lo <= est.lo and est.hi <= hi, (info["env"], e["agent"], key, est, (lo, hi))


def test_the_figure_draws_the_reports_intervals(report):
    from gdir.figures.beyond import beyond_figure
    from gdir.figures.plots import agent_colour, agent_label

    fig = beyond_figure(report)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == [env_label(e) for e in ENVS]
    twins = {n for _, n in registry.gdir_twins()}
    for ax, info in zip(axes, report["envs"], strict=True):
        rows = [e for e in report["cells"] if e["env"] == info["env"]]
        labels = [t.get_text() for t in ax.get_xticklabels()]
        assert labels == [
            agent_label(e["agent"]) + ("" if e["replay"] or not registry.agent(e["agent"]).replay else " (no replay)")
            for e in rows
        ]
        lines = {ln.get_gid(): ln for ln in ax.get_lines() if ln.get_gid()}
        expected = {
            f"{info['env']}:{e['agent']}:{'replay' if e['replay'] else 'no-replay'}:{key}": (i, e, key)
            for i, e in enumerate(rows)
            for key in ("seeds", "instances")
            if isinstance(e[key], dict)
        }
        assert set(lines) == set(expected)
        assert sum(k.endswith(":instances") for k in lines) == (17 if info["instances"] else 0)
        for gid, (i, e, key) in expected.items():
            ln = lines[gid]
            assert ln.get_ydata()[0] == e[key]["first_solve"].value
            assert abs(ln.get_xdata()[0] - i) < 0.5
            assert matplotlib.colors.same_color(ln.get_color(), agent_colour(e["agent"]))
            assert (ln.get_markerfacecolor() == "white") == (e["agent"] in twins)


def test_no_extra_envs_renders_an_empty_report_without_reading_results(tmp_path):
    out = run_gdir(
        "beyond", "--results", "nothing", "--out-md", "b.md", "--out-tex", "b.tex", "--png", "b.png", cwd=tmp_path
    )
    assert out.returncode == 0, out.stderr
    assert "config `extra_envs` is empty" in (tmp_path / "b.md").read_text()
    assert "extra\\_envs is empty" in (tmp_path / "b.tex").read_text()
    assert (tmp_path / "b.png").stat().st_size > 0


def test_a_missing_folder_a_missing_cell_or_an_unknown_env_is_one_line(results, tmp_path):
    args = ["--out-md", "b.md", "--out-tex", "b.tex", "--seeds", str(SEEDS), "--instances", str(INSTANCES)]
    out = run_gdir("beyond", "--results", "absent", "--env", ENVS[0], *args, cwd=tmp_path)
    assert out.returncode == 1 and out.stderr.splitlines() == ["gdir: error: results folder absent is missing"]
    out = run_gdir("beyond", "--results", str(results), "--env", "walled-mase-30", *args, cwd=tmp_path)
    assert out.returncode == 2 and len(out.stderr.splitlines()) == 1 and "walled-maze" in out.stderr
    partial = tmp_path / "partial"
    shutil.copytree(results, partial)
    gone = ex.Cell("walled-maze-30", "random", False, 2).id
    (partial / f"{gone}.json").unlink()
    out = run_gdir("beyond", "--results", str(partial), "--env", ENVS[0], *args, cwd=tmp_path)
    assert out.returncode == 2 and len(out.stderr.splitlines()) == 1, out.stderr
    assert f"1 cell(s) of the beyond grid have no result (first: {gone})" in out.stderr
    assert not list(tmp_path.glob("b.*"))


@pytest.mark.parametrize("limits", [None, "limited"])
def test_the_latex_compiles(report, limited, tmp_path, limits):
    from test_latex import pdflatex

    tex = tmp_path / "beyond.tex"
    tex.write_text(beyond.render_tex(report if limits is None else limited))
    proc, log = pdflatex(tmp_path, [tex])
    errors = [ln for ln in log.splitlines() if ln.startswith("!")]
    assert proc.returncode == 0 and not errors, "\n".join(errors) or proc.stdout[-3000:]
    assert not [ln for ln in log.splitlines() if ln.startswith("Overfull \\hbox")]


# --- per-environment caps (config beyond_limits, gdir beyond --limit) --------------------------

LIMITS = {"unwalled-maze-30": {"seeds": 2, "instances": 1}}  # within the fixture's grid


@pytest.fixture(scope="module")
def limited(results):
    return beyond.beyond_report(load_frame(results), ENVS, SEEDS, INSTANCES, LIMITS)


def test_a_limit_shrinks_the_grid_of_its_env_only():
    def by_env(cells):
        return {env: {c.id for c in cells if c.env.startswith(env)} for env in ENVS}

    def dependent(c):
        return c.agent in DRAWING

    full = by_env(ex.beyond_cells(ENVS, dependent, SEEDS, INSTANCES))
    capped = by_env(ex.beyond_cells(ENVS, dependent, SEEDS, INSTANCES, LIMITS))
    assert capped["walled-maze-30"] == full["walled-maze-30"]
    base = [c for c in ex.beyond_base_cells(["unwalled-maze-30"])]
    assert capped["unwalled-maze-30"] == {
        c.id for b in base for c in (ex.seed_cells(b, 2) if dependent(b) else []) + ex.instance_cells(b, 1)
    }
    assert capped["unwalled-maze-30"] < full["unwalled-maze-30"]
    # min(global, limit): a limit above the grid's sizes changes nothing; null lifts it
    generous = {"unwalled-maze-30": {"seeds": 99, "instances": 99}, "walled-maze-30": None}
    assert ex.beyond_cells(ENVS, dependent, SEEDS, INSTANCES, generous) == ex.beyond_cells(
        ENVS, dependent, SEEDS, INSTANCES
    )
    assert ex.beyond_sizes(ENVS, SEEDS, INSTANCES, LIMITS) == {"walled-maze-30": (3, 3), "unwalled-maze-30": (2, 1)}


def test_a_limit_on_an_unknown_env_or_a_bad_size_is_one_line_and_on_an_unlisted_env_no_effect():
    # The shipped cap on Acrobot does not stop a run of other extra envs (README: corridor-10).
    assert ex.beyond_sizes(ENVS, SEEDS, INSTANCES, {"acrobot": {"seeds": 3, "instances": 3}}) == dict.fromkeys(
        ENVS, (SEEDS, INSTANCES)
    )
    with pytest.raises(ex.CellError, match=r"^unknown env 'acrobat'; closest: acrobot"):
        ex.beyond_sizes(ENVS, SEEDS, INSTANCES, {"acrobat": {"seeds": 3, "instances": 3}})
    with pytest.raises(ex.CellError, match=r"^beyond_limits\['acrobot'\] = .*integers >= 0$"):
        ex.beyond_sizes(ENVS, SEEDS, INSTANCES, {"acrobot": {"seeds": -3, "instances": 3}})
    for bad in ({"seeds": -1, "instances": 1}, {"seeds": 1}, {"seeds": 1, "instances": 1, "runs": 2}, 3):
        with pytest.raises(ex.CellError, match=r"^beyond_limits\['walled-maze-30'\] = .*integers >= 0$"):
            ex.beyond_sizes(ENVS, SEEDS, INSTANCES, {"walled-maze-30": bad})


def test_the_report_states_each_capped_envs_own_sizes(limited):
    walled, unwalled = limited["envs"]
    assert (walled["seeds"], walled["n_instances"]) == (SEEDS, INSTANCES)
    assert (unwalled["seeds"], unwalled["n_instances"]) == (2, 1)
    assert unwalled["instances"] == list(ex.instance_numbers("unwalled-maze-30", 1))
    rows = {(e["env"], e["agent"], e["replay"]): e for e in limited["cells"]}
    assert rows[("unwalled-maze-30", "go-explore-gdir", True)]["seeds"]["n"] == 2
    assert rows[("unwalled-maze-30", "go-explore-gdir", True)]["instances"]["n"] == 1
    assert rows[("walled-maze-30", "go-explore-gdir", True)]["seeds"]["n"] == SEEDS
    assert [(e["env"], e["agent"], e["replay"]) for e in limited["cells"]] == [
        (c.env, c.agent, c.replay) for c in ex.beyond_base_cells(ENVS)
    ]
    assert {r["env"] for r in limited["improvements"]} == set(ENVS)
    pair = next(r for r in limited["improvements"] if r["env"] == "unwalled-maze-30" and r["kind"] == "GDIR")
    assert pair["seeds"].n == 2 and pair["instances"].n == 1
    md, tex = beyond.render_md(limited), beyond.render_tex(limited)
    unwalled_md = md.split("## " + unwalled["label"])[1]
    assert "Capped by config beyond_limits: trials 1-2, 1 instances." in unwalled_md
    assert "Capped" not in md.split("## " + unwalled["label"])[0].split("## " + walled["label"])[1]
    assert f"Fewer under config beyond_limits: {unwalled['label']}, trials 1-2, 1 instances." in md
    assert tex.count("Capped by config beyond\\_limits: trials 1-2, 1 instances.") == 2  # both tables' headings
    assert "Fewer under config beyond\\_limits" in tex
    from gdir.figures.beyond import beyond_figure

    titles = [ax.get_title() for ax in beyond_figure(limited).axes if ax.get_visible()]
    assert titles == [walled["label"], f"{unwalled['label']} (trials 1-2, 1 instances)"]


def test_without_limits_the_output_is_unchanged(results, report):
    frame = load_frame(results)
    same = [
        report,
        beyond.beyond_report(frame, ENVS, SEEDS, INSTANCES, {}),
        beyond.beyond_report(frame, ENVS, SEEDS, INSTANCES, {"walled-maze-30": {"seeds": 5, "instances": 9}}),
    ]
    for r in same:
        assert beyond.render_md(r) == beyond.render_md(report) and beyond.render_tex(r) == beyond.render_tex(report)
    assert "beyond_limits" not in beyond.render_md(report) and "beyond\\_limits" not in beyond.render_tex(report)


@pytest.mark.integration
def test_gdir_beyond_limit_option(results, limited, tmp_path):
    args = ["--results", str(results), "--seeds", str(SEEDS), "--instances", str(INSTANCES), "--out-md", "b.md"]
    envs = [x for e in ENVS for x in ("--env", e)]
    out = run_gdir("beyond", *envs, *args, "--limit", "unwalled-maze-30=2x1", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "b.md").read_text() == beyond.render_md(limited)
    out = run_gdir("beyond", *envs, *args, "--limit", "acrobot=3x3", cwd=tmp_path)  # not listed: no effect
    assert out.returncode == 0, out.stderr
    out = run_gdir("beyond", *envs, *args, "--limit", "acrobat=3x3", cwd=tmp_path)
    assert out.returncode == 2 and len(out.stderr.splitlines()) == 1 and "unknown env 'acrobat'" in out.stderr
    out = run_gdir("beyond", *envs, *args, "--limit", "acrobot=3", cwd=tmp_path)
    assert out.returncode == 2 and "give ENV=SxI" in out.stderr


# --- the workflow ---------------------------------------------------------------------------

SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


CONFIG = [
    "--config",
    f"extra_envs=[{', '.join(ENVS)}]",
    f"robustness_seeds={SEEDS}",
    f"robustness_instances={INSTANCES}",
    shipped_limits_lifted(),
]


def _snakemake(cwd: Path, *args: str, ok: bool = True) -> str:
    env = {"PYTHONPATH": str(cwd), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin", "HOME": str(cwd)}
    proc = subprocess.run(
        [SNAKEMAKE, "-c1", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600, check=False
    )
    assert (proc.returncode == 0) == ok, proc.stdout + proc.stderr
    return proc.stdout if ok else proc.stdout + proc.stderr


def _jobs(text: str) -> dict[str, int]:
    counts = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", text, re.M)}
    counts.pop("total", None)
    return counts


def _shard_cells(cwd: Path, text: str) -> set[str]:
    cells = set()
    for name in set(re.findall(r"wildcards: shard=(\S+)", text)):
        lines = (cwd / "logs" / "shards" / name / "cells").read_text().splitlines()
        cells |= {line for line in lines if not line.startswith("#")}
    return cells


@pytest.mark.integration
def test_the_workflow_plans_the_grid_in_shards_then_seeds_from_trial_0_then_nothing(tmp_path):
    require_file(SNAKEMAKE, "the snakemake executable")
    for name in ("Snakefile", "workflow", "profiles", "gdir"):
        src = ROOT / name
        (
            shutil.copytree(src, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__"))
            if src.is_dir()
            else shutil.copy2(src, tmp_path / name)
        )
    base = ex.beyond_base_cells(ENVS)
    # No result: every base cell counts as seed-dependent (its seeds are planned with it).
    text = _snakemake(tmp_path, "-n", "beyond", *CONFIG)
    every = ex.beyond_cells(ENVS, lambda c: True, SEEDS, INSTANCES)
    assert _shard_cells(tmp_path, text) == {c.id for c in base + every}
    jobs = _jobs(text)
    assert "cell" not in jobs and jobs["beyond_outputs"] == 1 and jobs["beyond"] == 1 and jobs["shard"] >= 2
    # A limit on one env (config beyond_limits): its seeds and instances shrink, the other's don't;
    # the render gets it as --limit.  A limit on an unknown env id stops planning in one line.
    limit = "beyond_limits={unwalled-maze-30: {seeds: 1, instances: 2}}"
    text = _snakemake(tmp_path, "-n", "-p", "beyond", *CONFIG, limit)
    capped = ex.beyond_cells(ENVS, lambda c: True, SEEDS, INSTANCES, {"unwalled-maze-30": {"seeds": 1, "instances": 2}})
    assert _shard_cells(tmp_path, text) == {c.id for c in base + capped}
    third = f"unwalled-maze-30-l{ex.instance_numbers('unwalled-maze-30', INSTANCES)[2]}"
    assert {c.id for c in every} - {c.id for c in capped} == {
        c.id for c in every if c.env.startswith("unwalled-maze-30") and (c.trial > 1 or c.env == third)
    }
    assert " --limit unwalled-maze-30=1x2 " in text
    bogus = "beyond_limits={unwalled-maze-3o: {seeds: 1, instances: 2}}"
    text = _snakemake(tmp_path, "-n", "beyond", "--config", f"extra_envs=[{ENVS[0]}]", bogus, ok=False)
    assert "unknown env 'unwalled-maze-3o'; closest: unwalled-maze-" in text
    # Trial 0 present: the seeds of the cells that drew random numbers, and the instances.
    write_cells(tmp_path / "results", base)
    text = _snakemake(tmp_path, "-n", "beyond", *CONFIG)
    grid = ex.beyond_cells(ENVS, lambda c: c.agent in DRAWING, SEEDS, INSTANCES)
    assert _shard_cells(tmp_path, text) == {c.id for c in grid}
    # Every cell present: the rule renders (no cell), then nothing is left to do.
    write_cells(tmp_path / "results", grid)
    text = _snakemake(tmp_path, "-n", "beyond", *CONFIG)
    assert _jobs(text) == {"beyond_outputs": 1, "beyond": 1}
    _snakemake(tmp_path, "beyond", *CONFIG)
    rendered = (tmp_path / "paper_tables" / "beyond.md").read_bytes()
    assert b"## Walled Maze 30x30 (`walled-maze-30`)" in rendered
    assert (tmp_path / "paper_tables" / "code-hash" / "beyond").read_text().strip()
    assert _jobs(_snakemake(tmp_path, "-n", "beyond", *CONFIG)) == {}
    # Without extra envs: no cell, an empty report.
    text = _snakemake(tmp_path, "-n", "beyond", "--forcerun", "beyond_outputs", "--config", "extra_envs=[]", CONFIG[-1])
    assert _jobs(text) == {"beyond_outputs": 1, "beyond": 1}
    # The same results rendered again give the same bytes.
    (tmp_path / "paper_tables" / "beyond.md").unlink()
    _snakemake(tmp_path, "beyond", *CONFIG)
    assert (tmp_path / "paper_tables" / "beyond.md").read_bytes() == rendered


def test_a_twin_pair_has_a_probability_of_improvement_in_both_axes(report):
    both = [r for r in report["improvements"] if r["env"] == "unwalled-maze-30" and r["kind"] == "GDIR"]
    invariant = {(e["agent"], e["replay"]): e for e in report["cells"] if e["env"] == "unwalled-maze-30"}
    assert both and all(r["instances"] is not None for r in both)
    assert np.isfinite([r["instances"].value for r in both]).all()
    sampled = [
        r
        for r in both
        if not (invariant[r["x"], r["replay"]]["seed_invariant"] and invariant[r["y"], r["replay"]]["seed_invariant"])
    ]
    assert sampled and all(0.0 <= r["seeds"].lo <= r["seeds"].value <= r["seeds"].hi <= 1.0 for r in sampled)
    # Two seed-invariant cells: their seeds are one comparison, reported as such, never as an interval.
    one = [r for r in both if r not in sampled]
    assert one, "the fixture has a seed-invariant twin pair"
    for r in one:
        x, y = invariant[r["x"], r["replay"]]["ours"], invariant[r["y"], r["replay"]]["ours"]
        assert r["seeds"] is None and r["seeds_invariant"] == [x, y]
        assert beyond.poi_seeds(r) == f"seed-invariant: {x} vs {y}"
