"""The paper's agents on environments it never tried (``gdir beyond``, ``snakemake -j2 beyond``).

The grid (:func:`gdir.experiments.beyond_cells`): every agent row of the paper's per-agent
tables that applies to each extra env id (config ``extra_envs``: any registered family, a
plugin's included), trial 0, plus the robustness grid's variation of it: trials 1..S of every
cell whose trial 0 drew random numbers, and trial 0 on instances 2..I+1 of an environment that
has instances.  The cells travel in the workflow's shards like every other grid's.

This module summarises them with the robustness report's statistics
(:func:`gdir.robustness.robustness_report` with rows of no paper table: rliable's IQM with a
stratified-bootstrap 95 % interval, seeded per estimate from its name; the probability of
improvement of each GDIR agent over its registered twin, and of replay over none), adds the
breadth-first optimum of each environment that is a graph (:func:`gdir.envs.base.shortest_path`
on the plain instance; a continuous environment has none), and renders
``paper_tables/beyond.{md,tex}`` and the figure ``paper_figures/beyond.{png,pdf}``
(:func:`gdir.figures.beyond.beyond_figure`).  Everything is read from the results frame
(:func:`gdir.frame.load_frame`); labels, twins and the row order come from the registry.
"""

from __future__ import annotations

from gdir import experiments as ex
from gdir import registry
from gdir.robustness import Estimate, _est, _fmt, _poi, poi_seeds, robustness_report, tex_longtable

#: The valid-move rule, stated in the report: what a step is differs from the environments' own packages.
VALID_MOVES = (
    "Valid moves: in a discrete environment an action that leaves the state unchanged (walking into a wall, "
    "picking up or toggling nothing) is not a valid move, as in the paper's mazes: the agents are never offered "
    "it and it costs no step, whereas MiniGrid and FrozenLake themselves spend a time step on such a bump. In a "
    "continuous environment every action is valid."
)


class BeyondError(ValueError):
    """The beyond grid is incomplete under a results folder (the message names what is missing)."""


def rows(envs) -> list[tuple[None, str, object]]:
    """``(None, row label, cell)`` of the base cells (no paper table), the registry's labels."""
    return [(None, registry.agent_label(c.agent), c) for c in ex.beyond_base_cells(envs)]


def optimum(env: str) -> int | None:
    """Steps of a shortest path from the start to a goal of the plain instance (BFS), or None for
    an environment that is not a graph (classic control) or whose goal cannot be reached."""
    from gdir.envs import build_env
    from gdir.envs.base import Graph, shortest_path

    graph = build_env(env)
    if not isinstance(graph, Graph):
        return None
    path = shortest_path(graph)
    return None if path is None else len(path) - 1


def missing_cells(frame, envs, seeds: int, instances: int, limits=None) -> list[str]:
    """Cell ids of the grid without a row in ``frame``: base cells, the seeds of a base cell
    whose trial 0 drew random numbers (or records no draws), and the instance cells; each
    environment's sizes are :func:`gdir.experiments.beyond_sizes` (``limits``)."""
    import pandas as pd

    sizes = ex.beyond_sizes(envs, seeds, instances, limits)
    present = set(frame["cell_id"])
    out = []
    for cell in ex.beyond_base_cells(envs):
        if cell.id not in present:
            out.append(cell.id)
            continue
        flag = frame.loc[frame["cell_id"] == cell.id, "seed_invariant"].iloc[0]
        wanted = ex.instance_cells(cell, sizes[cell.env][1])
        if flag is pd.NA or not bool(flag):
            wanted = ex.seed_cells(cell, sizes[cell.env][0]) + wanted
        out += [c.id for c in wanted if c.id not in present]
    return out


def _merged_report(frame, envs, seeds: int, instances: int, sizes: dict) -> dict:
    """:func:`gdir.robustness.robustness_report` of each group of ``envs`` with the same sizes,
    merged in the order of ``envs`` (one group: the report itself); the global sizes on top."""
    groups = {}
    for env in envs:
        groups.setdefault(sizes[env], []).append(env)
    parts = [robustness_report(frame, {}, s, i, rows=rows(group)) for (s, i), group in groups.items()]
    if len(parts) == 1:
        return {**parts[0], "seeds": seeds, "instances": instances}
    order = {env: k for k, env in enumerate(envs)}
    skipped = {env: x for part in parts for env, x in part["skipped_instances"].items()}
    return {
        "seeds": seeds,
        "instances": instances,
        "reps": parts[0]["reps"],
        "cells": sorted((e for p in parts for e in p["cells"]), key=lambda e: order[e["env"]]),
        "skipped_instances": {env: skipped[env] for env in sorted(skipped, key=order.get)},
        "improvements": sorted((r for p in parts for r in p["improvements"]), key=lambda r: order[r["env"]]),
    }


def beyond_report(frame, envs, seeds: int, instances: int, limits=None) -> dict:
    """The robustness report of the beyond grid, with each environment's label, kind, BFS optimum,
    instances and its own sizes (``seeds``, ``n_instances``: the global ones capped by ``limits``,
    :func:`gdir.experiments.beyond_sizes`).  :class:`BeyondError` when a cell of the grid has no
    result."""
    envs = list(dict.fromkeys(ex.extra_env(e) for e in envs))
    sizes = ex.beyond_sizes(envs, seeds, instances, limits)
    root = frame["root"].iloc[0] if len(frame) else "results"
    frame = frame[frame["env_base"].astype(str).isin(envs)]  # the grid's rows only (the paper's are many)
    missing = missing_cells(frame, envs, seeds, instances, limits)
    if missing:
        raise BeyondError(
            f"{root}: {len(missing)} cell(s) of the beyond grid have no result (first: {missing[0]});"
            " run `snakemake -j2 beyond` again (a cell planned seed-invariant may draw random numbers now)"
        )
    report = _merged_report(frame, envs, seeds, instances, sizes)
    steps = dict(zip(frame["cell_id"], frame["steps_min"], strict=True))
    for e in report["cells"]:
        x = steps[ex.Cell(e["env"], e["agent"], e["replay"]).id]
        e["steps_min"] = None if x != x else float(x)  # NaN: unsolved
    from gdir.envs import env_label

    report["envs"] = [
        {
            "env": e,
            "label": env_label(e),
            "kind": registry.lookup_env(e)[0].kind,
            "optimum": optimum(e),
            "instances": list(ex.instance_numbers(e, sizes[e][1])),
            "seeds": sizes[e][0],
            "n_instances": sizes[e][1],
        }
        for e in envs
    ]
    return report


# --- rendering ------------------------------------------------------------------------------


def _agent(entry) -> str:
    """The row label, marked ``(no replay)`` where the agent has replay (as the robustness report)."""
    return entry["row"] + ("" if entry["replay"] or not registry.agent(entry["agent"]).replay else " (no replay)")


def _stats(s, seed_invariant: bool = False) -> list[str]:
    """n, IQM first solve [CI], solve rate, IQM min steps of a seeds or instances entry."""
    if s == "one":
        return ["one instance", "", "", ""]
    if s is None:
        return ["0", "?", "", ""]
    n = "seed-invariant" if seed_invariant else str(s["n"])
    return [n, _est(s["first_solve"]), _est(s["solve_rate"], True), _est(s["min_steps"])]


def _min_steps(entry, opt: int | None) -> str:
    """Trial 0's min steps against the optimum: ``58 / 58``; ``-`` when unsolved."""
    steps = entry.get("steps_min")
    mine = "-" if steps is None else _fmt(steps)
    return mine if opt is None else f"{mine} / {opt}"


def _cells_of(report, env: str) -> list[dict]:
    return [e for e in report["cells"] if e["env"] == env]


HEADER = [
    "Agent",
    "Trial 0",
    "Min steps / optimum",
    "Seeds",
    "IQM first solve [95% CI]",
    "Solve rate",
    "IQM min steps",
    "Instances",
    "IQM first solve [95% CI]",
    "Solve rate",
    "IQM min steps",
]
POI_HEADER = ["Comparison", "P(first solve sooner), seeds", "instances"]


def _row(entry, opt) -> list[str]:
    return [
        _agent(entry),
        _fmt(entry["ours"]) if entry["ours_solved"] else "-",
        _min_steps(entry, opt),
        *_stats(entry["seeds"], entry["seed_invariant"]),
        *_stats(entry["instances"]),
    ]


def _poi_rows(report, env: str, short: bool = False) -> list[list[str]]:
    """The comparisons of ``env``: each GDIR agent over its twin (with, then without replay), then
    replay over none; P(first solve sooner) over seeds and over instances.  ``short``: ``X over
    twin`` instead of naming the twin (the LaTeX table's width)."""
    out = []
    for r in sorted((r for r in report["improvements"] if r["env"] == env), key=lambda r: r["kind"] != "GDIR"):
        if r["kind"] == "GDIR":
            twin = "its twin" if short else registry.agent_label(r["y"])
            what = f"{registry.agent_label(r['x'])} over {twin}"
            what += "" if r["replay"] else (", no rep." if short else " (no replay)")
        else:
            what = f"{registry.agent_label(r['x'])}: replay over none"
        out.append([what, poi_seeds(r), _poi(r["instances"])])
    return out


def _capped(info, report) -> str:
    """What an environment's own sizes are where they are below the grid's (config
    ``beyond_limits``): ``trials 1-3``, ``3 instances``; empty where they are the grid's."""
    parts = []
    if info["seeds"] != report["seeds"]:
        parts.append(f"trials 1-{info['seeds']}" if info["seeds"] else "no seeds")
    if info["n_instances"] != report["instances"] and ex.has_instances(info["env"]):
        parts.append(f"{info['n_instances']} instances")
    return ", ".join(parts)


def _capped_note(report) -> str:
    """`` Fewer under config beyond_limits: Acrobot, trials 1-3, 3 instances.`` or empty."""
    capped = [(info["label"], _capped(info, report)) for info in report["envs"]]
    capped = [f"{label}, {what}" for label, what in capped if what]
    return f" Fewer under config beyond_limits: {'; '.join(capped)}." if capped else ""


def _env_line(info) -> str:
    kind = info["kind"]
    if info["optimum"] is not None:
        opt = f"BFS optimum {info['optimum']} steps"
    else:
        opt = "no BFS optimum (not a graph)" if kind == "continuous" else "no path to a goal"
    inst = info["instances"]
    where = f"{len(inst)} other instances ({inst[0]}-{inst[-1]}" if inst else "one instance"
    if inst:
        skipped = [s for s in range(2, inst[-1] + 1) if s not in inst]
        where += (", skipping " + ", ".join(map(str, skipped)) if skipped else "") + ")"
    return f"{kind}; {opt}; {where}."


def _capped_line(info, report) -> str:
    """``Capped by config beyond_limits: trials 1-3, 3 instances.`` or empty."""
    capped = _capped(info, report)
    return f"Capped by config beyond_limits: {capped}." if capped else ""


def render_md(report) -> str:
    from gdir.tables import md_escape

    def table(header, rows):
        lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        return lines + ["| " + " | ".join(md_escape(c) for c in row) + " |" for row in rows]

    out = [
        "# Beyond the paper: its agents on environments it never tried",
        "",
        "Generated by `gdir beyond` (`snakemake -j2 beyond`, config `extra_envs`) from the cached results. "
        "Every agent row of the paper's per-agent tables that applies to each environment, at trial 0, over "
        f"agent seeds (trials 1-{report['seeds']}, run i of trial k seeded with 100k+i; a cell whose runs drew no "
        "random number is seed-invariant and stands for every seed) and over "
        f"{report['instances']} other instances where the environment has them (trial 0). Statistics as in rliable "
        "(Agarwal et al., 2021): interquartile mean (IQM) with a stratified-bootstrap 95% interval "
        f"({report['reps']} resamples, percentile method, fixed seeds). First solve run: an unsolved cell counts as "
        "the run budget; '-' at trial 0: unsolved. Solve rate: mean over seeds or instances. Min steps: trial 0's "
        "against the breadth-first optimum of the environment (none for an environment that is not a graph); IQM "
        "over the cells that solved." + _capped_note(report),
        "",
        VALID_MOVES,
        "",
    ]
    if not report["envs"]:
        out += ["No environments beyond the paper: config `extra_envs` is empty (workflow/config.yaml).", ""]
        return "\n".join(out)
    for info in report["envs"]:
        env = info["env"]
        capped = _capped_line(info, report)
        out += [f"## {info['label']} (`{env}`)", "", _env_line(info) + (f" {capped}" if capped else ""), ""]
        out += table(HEADER, [_row(e, info["optimum"]) for e in _cells_of(report, env)])
        poi = _poi_rows(report, env)
        if poi:
            out += [
                "",
                "Probability of improvement: P(X's first solve run is earlier than Y's), rliable's on -first solve "
                "run (0.5 = no difference); '(better)' / '(worse)': the 95% interval excludes 0.5.",
                "",
                *table(POI_HEADER, poi),
            ]
        out.append("")
    return "\n".join(out)


def render_tex(report) -> str:
    """Two longtables (booktabs, longtable): first solve run per environment and agent over seeds
    and instances, and the probabilities of improvement."""
    import re

    from gdir.tables import tex_escape

    def row(cells):
        return " & ".join(tex_escape(c) for c in cells) + r" \\"

    def longtable(spec, caption, header, body):
        return tex_longtable(spec, caption, row(header), body)

    out = ["% The paper's agents on environments beyond it (gdir beyond); needs booktabs and longtable.", ""]
    if not report["envs"]:
        return "\n".join(out + ["No environments beyond the paper: config extra\\_envs is empty.", ""])
    short = {"seed-invariant": "inv.", "one instance": "one"}

    def rate(s) -> str:  # the mean only: the intervals are in the Markdown
        return f"{100 * s['solve_rate'].value:.0f}%" if isinstance(s, dict) else ""

    def heading(info, columns: int) -> list[str]:  # a second row for an env's own sizes (the page's width)
        text = rf"\textbf{{{tex_escape(info['label'])}}}: {tex_escape(_env_line(info))}"
        capped = _capped_line(info, report)
        lines = [text] + ([tex_escape(capped)] if capped else [])
        return [rf"\multicolumn{{{columns}}}{{l}}{{{line}}} \\" for line in lines]

    body, poi = [], []
    for k, info in enumerate(report["envs"]):
        body += ([r"\midrule"] if k else []) + heading(info, 9)
        for e in _cells_of(report, info["env"]):
            r = _row(e, info["optimum"])
            cells = [r[0].replace(" (no replay)", ", no rep."), r[1], r[2]]
            cells += [short.get(r[3], r[3]), r[4], rate(e["seeds"]), short.get(r[7], r[7]), r[8], rate(e["instances"])]
            body.append(row(cells))
        pairs = _poi_rows(report, info["env"], short=True)
        if pairs:
            poi += ([r"\midrule"] if poi else []) + heading(info, 3)
            poi += [row([p[0], *(re.sub(r" n=\d+$", "", x) for x in p[1:])]) for p in pairs]
    header = ["Agent", "Trial 0", "Steps/opt.", "Seeds", "IQM [95% CI]", "Solved", "Inst.", "IQM [95% CI]", "Solved"]
    out += longtable(
        "lrrrrrrrr",
        f"The paper's agents beyond it: first solve run over seeds (trials 1-{report['seeds']}) and over "
        f"{report['instances']} instances, IQM with a stratified-bootstrap 95\\% interval; Solved = mean solve "
        "rate; unsolved = the run budget; inv. = seed-invariant; Steps/opt. = trial 0's min steps / BFS optimum."
        + tex_escape(_capped_note(report)),
        header,
        body,
    )
    if poi:
        out += longtable(
            "lll",
            r"Probability of solving first sooner (rliable), 95\% interval: each GDIR agent over its twin "
            r"without GDIR, and replay over none.",
            ["Comparison", "Seeds", "Instances"],
            poi,
        )
    return "\n".join(out)


def main(args) -> int:
    """``gdir beyond``: write beyond.md, .tex (and the figure) from the results frame."""
    from gdir.frame import load_frame
    from gdir.results import write_text_atomic

    envs = list(dict.fromkeys(ex.extra_env(e) for e in args.env))  # CellError: cli's one line
    limits = dict(getattr(args, "limit", None) or [])  # --limit ENV=SxI: {env: {seeds, instances}}
    if envs:
        frame = load_frame(args.results)  # a missing or empty folder: cli's one line, nothing written
        report = beyond_report(frame, envs, args.seeds, args.instances, limits)
    else:
        ex.beyond_sizes(envs, args.seeds, args.instances, limits)  # a limit without its env: one line
        from gdir.robustness import REPS

        report = {
            "seeds": args.seeds,
            "instances": args.instances,
            "reps": REPS,
            "cells": [],
            "envs": [],
            "improvements": [],
        }
    texts = [(args.out_md, render_md(report)), (args.out_tex, render_tex(report))]
    if args.png or args.pdf:
        import matplotlib

        matplotlib.use("Agg")
        from gdir.figures.beyond import beyond_figure
        from gdir.figures.render import save

        save(beyond_figure(report), args.png, args.pdf)
    for path, text in texts:
        if path:
            write_text_atomic(path, text)
    return 0


__all__ = ["BeyondError", "Estimate", "beyond_report", "main", "render_md", "render_tex", "rows"]
