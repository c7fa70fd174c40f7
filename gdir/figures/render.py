"""Render the figures to files: the registry of figure names used by the Snakemake rules.

``python -m gdir.figures render NAME --png OUT.png --pdf OUT.pdf`` loads what figure NAME needs
from ``--results`` (default ``results/``; the workflow passes the configured fidelity's folder),
the path cache (``--paths``) and the published tables where it plots them as the paper's
reference and writes both files; ``python -m gdir.figures paths ENV --out FILE`` computes the
trajectories of a maze figure.
"""

from __future__ import annotations

import io
from pathlib import Path

from gdir import experiments as ex
from gdir.results import write_text_atomic

PATHS_DIR = "paper_figures/data/paths"
PUBLISHED = "paper_tables/published"

#: Replay tables behind the run-by-run figures (the rows of Tables 1-3).
RUN_TABLES = {
    "discrete": [t for t, (_, replay) in ex.AGENT_TABLES.items() if replay and t <= 29],
    "continuous": [t for t, (_, replay) in ex.AGENT_TABLES.items() if replay and t >= 30],
}


def run_cells(group: str) -> list[str]:
    """Cell ids of the replay tables of ``group`` (``discrete`` or ``continuous``)."""
    return [c.id for t in RUN_TABLES[group] for _, c in ex.table_rows(t)]


def run_envs(group: str) -> list[str]:
    return [ex.AGENT_TABLES[t][0] for t in RUN_TABLES[group]]


def _published():
    from gdir.check import load_published

    return load_published(PUBLISHED)


def _runs_figure(kind: str, group: str, results: str):
    from gdir.figures import plots
    from gdir.frame import load_runs

    runs = load_runs(results, run_cells(group))
    tables = {"discrete": "Tables 8-10, 14-16, 25-29", "continuous": "Tables 30-35, 37, 38"}[group]
    if kind == "steps":
        return plots.steps_per_run(runs, run_envs(group), f"Steps to solve, run by run ({tables}, with replay)")
    return plots.cumulative_solves(runs, run_envs(group), f"Cumulative solves against run ({tables}, with replay)")


def figure_names() -> list[str]:
    from gdir.figures.paths import PAPER_MAZES

    return [
        *(f"maze_{env}" for env in PAPER_MAZES),
        "steps_discrete",
        "steps_continuous",
        "solves_discrete",
        "solves_continuous",
        "ablation_random_range",
        "replay_paired",
        "ppo_sets",
        "robustness",
        "beyond_sizes",
    ]


def make_figure(name: str, results: str = "results", paths_dir: str = PATHS_DIR):
    """The :class:`~matplotlib.figure.Figure` of a figure name, from the files it reads."""
    import json

    from gdir.figures import plots
    from gdir.frame import load_frame

    if name.startswith("maze_"):
        from gdir.envs import build_env

        env = name.removeprefix("maze_")
        return plots.maze_paths(build_env(env), json.loads(Path(paths_dir, f"{env}.json").read_text()))
    for kind in ("steps", "solves"):
        for group in RUN_TABLES:
            if name == f"{kind}_{group}":
                return _runs_figure(kind, group, results)
    frame = load_frame(results)
    if name == "ablation_random_range":
        return plots.random_range_ablation(frame)
    if name == "replay_paired":
        return plots.replay_paired(frame)
    if name == "ppo_sets":
        return plots.ppo_sets(frame, _published())
    if name == "robustness":
        return plots.robustness(frame, _published())
    if name == "beyond_sizes":
        from gdir.envs import build_env
        from gdir.figures.grid import size_cells
        from gdir.figures.paths import shortest_path

        envs = sorted({c.env for c in size_cells()})
        return plots.beyond_sizes(frame, {e: len(shortest_path(build_env(e))) - 1 for e in envs})
    raise KeyError(f"unknown figure {name!r}; valid: {', '.join(figure_names())}")


def save(fig, png: str | None = None, pdf: str | None = None, dpi: int = 110) -> None:
    """Write a figure as PNG and/or PDF, reproducibly (no creation date, fixed software tag)."""
    for path, meta in (
        (png, {"Software": "gdir"}),
        (pdf, {"Creator": "gdir", "Producer": "gdir", "CreationDate": None}),
    ):
        if path:
            buf = io.BytesIO()
            fig.savefig(buf, format=Path(path).suffix.lstrip(".") or "png", dpi=dpi, metadata=meta)
            write_text_atomic(path, buf.getvalue())


def main(argv=None) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m gdir.figures", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("render", help="render one figure")
    p.add_argument("name", choices=figure_names())
    p.add_argument("--results", default="results")
    p.add_argument("--paths", default=PATHS_DIR)
    p.add_argument("--png")
    p.add_argument("--pdf")
    p = sub.add_parser("paths", help="compute the best paths of a maze (the maze figures' cache)")
    p.add_argument("env")
    p.add_argument("--out", required=True)
    p.add_argument("--fidelity", default="paper", help="paper (default), clean, or paper-without:QUIRK[,QUIRK]")
    p.add_argument("--runs", type=int, default=None, help="runs per cell (default 100)")
    p = sub.add_parser("table-html", help="a rendered Markdown table as an HTML page (for the report)")
    p.add_argument("md")
    p.add_argument("--out", required=True)
    sub.add_parser("list", help="print the figure names")
    args = parser.parse_args(argv)
    if args.command == "list":
        print("\n".join(figure_names()))
        return 0
    if args.command == "table-html":
        from gdir.figures.report import write_table_html

        write_table_html(args.md, args.out)
        return 0
    if args.command == "paths":
        from gdir.fidelity import Fidelity
        from gdir.figures.paths import write_paths

        runs = {} if args.runs is None else {"runs": args.runs}
        write_paths(args.env, args.out, Fidelity.parse(args.fidelity), **runs)
        return 0
    import matplotlib

    matplotlib.use("Agg")
    save(make_figure(args.name, args.results, args.paths), args.png, args.pdf)
    return 0
