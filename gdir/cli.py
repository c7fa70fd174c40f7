"""Command line: ``gdir run CELL``, ``gdir run-many CELL...``, ``gdir cells``, ``gdir table N``, ``gdir check``,
``gdir frame``, ``gdir robustness``, ``gdir beyond``, ``gdir envs`` and ``gdir agents`` (what the registry knows).

Bad input exits with code 2 and one line naming the offending part and the valid choices; a
result file that fails validation (:class:`gdir.results.ResultError`) exits with code 1 and one
line naming the file and the broken field, never a traceback; so does ``gdir run`` when a
module of the cell changed on disk while it computed (:class:`gdir.sources.SourcesChanged`:
nothing is written).
"""

from __future__ import annotations

import argparse
import json
import sys


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, no usage dump
        print(f"gdir: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _fail(message: str) -> int:
    print(f"gdir: error: {message}", file=sys.stderr)
    return 2


def cmd_run(args) -> int:
    from gdir.experiments import CellError, parse_cell
    from gdir.fidelity import Fidelity

    try:
        cell = parse_cell(args.cell)
        fidelity = Fidelity.parse(args.fidelity)
    except (CellError, ValueError) as exc:
        return _fail(str(exc))
    if args.runs is not None:
        if args.runs < 1:
            return _fail(f"--runs must be >= 1, got {args.runs}")
        from dataclasses import replace

        cell = replace(cell, runs=args.runs)
    import os
    from pathlib import Path

    from gdir.compute import timed_compute_cell
    from gdir.results import SUMMARY_KEYS, remove_stale_temporaries, result_path, write_json_atomic

    out = args.out or str(result_path("results", cell.id))
    if out != "-":  # fail before hours of work, not after
        parent = Path(out).parent
        try:
            parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            return _fail(f"--out {out!r}: cannot create directory {str(parent)!r} ({exc.strerror or exc})")
        if not os.access(parent, os.W_OK) or Path(out).is_dir():
            return _fail(f"--out {out!r}: not a writable file path")
        remove_stale_temporaries(out)  # left by a run of this cell that was killed mid-write
    doc = timed_compute_cell(cell, fidelity)
    if out != "-":
        try:
            write_json_atomic(out, doc)
        except OSError as exc:
            return _fail(f"--out {out!r}: cannot write ({exc.strerror or exc})")
    line = {k: doc["summary"][k] for k in SUMMARY_KEYS}
    print(json.dumps({"cell": cell.id, **line}))
    return 0


def cmd_run_many(args) -> int:
    from gdir.batch import run_many

    return run_many(args, args.argv)


def cmd_cells(args) -> int:
    from gdir import experiments as ex

    if args.env:  # environments beyond the paper: every agent row that applies to them
        try:
            cells = ex.beyond_base_cells(args.env)
        except ex.CellError as exc:
            return _fail(str(exc))
    else:
        cells = ex.CELL_GROUPS[args.group]()
    for cell in cells:
        print(cell.id)
    return 0


def cmd_envs(args) -> int:
    """List the registered environment families (the paper's, then the plugins' of ``gdir.envs``)."""
    from gdir import registry

    try:
        families = registry.env_families(plugins=True)
    except registry.RegistryError as exc:
        return _fail(str(exc))
    print("family\tids\tkind\tinstances\tsource")
    for f in families:
        inst = f"-{f.instance.letter}S: {f.instance.varies}" if f.instance else "one"
        print(f"{f.name}\t{f.full_pattern}\t{f.kind}\t{inst}\t{f.source}")
    return 0


def cmd_agents(args) -> int:
    """List the registered agents: family, label, kinds of environment, replay, GDIR twin."""
    from gdir import registry

    print("agent\tfamily\tlabel\tapplies to\treplay\tgdir twin")
    for a in registry.agents():
        twin = a.gdir_twin or ""
        print(f"{a.name}\t{a.family}\t{a.label}\t{','.join(a.applies_to)}\t{'yes' if a.replay else 'no'}\t{twin}")
    return 0


def cmd_table(args) -> int:
    if not 1 <= args.number <= 39:
        return _fail(f"table number must be in 1..39, got {args.number}")
    from gdir.tables import render, table_data, write_text_atomic

    data = table_data(args.number, results_root=args.results)
    outputs = [(fmt, path) for fmt, path in (("md", args.out_md), ("tex", args.out_tex)) if path]
    if not outputs:
        sys.stdout.write(render(data, args.format))
    for fmt, path in outputs:
        write_text_atomic(path, render(data, fmt))
    return 0


def cmd_check(args) -> int:
    from gdir.check import main as check_main

    return check_main(args)


def cmd_quirks(args) -> int:
    from gdir.quirks import main as quirks_main

    return quirks_main(args)


def cmd_frame(args) -> int:
    """Write the results frame (one row per cached cell) as CSV: ``paper_tables/cells.csv``."""
    from gdir.frame import write_cells_csv

    df = write_cells_csv(args.results, args.out)
    print(f"{len(df)} cells from {args.results} -> {args.out}")
    return 0


def cmd_verify(args) -> int:
    """Recompute cells from scratch and compare with their cached JSON (provenance aside)."""
    from gdir.cell import code_hash
    from gdir.compute import compute_cell
    from gdir.experiments import CellError, all_cells, parse_cell, verification_sample
    from gdir.results import ResultError, load_result, result_path

    try:
        cells = [parse_cell(c) for c in args.cells] if args.cells else verification_sample(args.results)
    except CellError as exc:
        return _fail(str(exc))
    bad = 0
    for cell in cells:
        path = result_path(args.results, cell.id)
        try:
            cached = load_result(path, cell.id)
        except ResultError as exc:
            print(f"FAIL {cell.id}: {exc}")
            bad += 1
            continue
        fresh = compute_cell(cell)
        same = all(fresh[k] == cached[k] for k in ("schema", "cell", "fidelity", "summary", "runs_detail"))
        print(f"{'ok  ' if same else 'FAIL'} {cell.id}")
        bad += not same
    stale = []
    for cell in all_cells():
        path = result_path(args.results, cell.id)
        if path.exists():
            recorded = load_result(path, cell.id).get("provenance", {}).get("code_hash")
            if recorded is not None and recorded != code_hash(cell):
                stale.append(cell.id)
    print(f"verified {len(cells)} cells, {bad} differ; {len(stale)} cached results record another code hash")
    for cid in stale[:20]:
        print(f"  stale code hash: {cid}")
    return 1 if bad else 0


def cmd_seed_dependence(args) -> int:
    """Which base cells of the robustness grid draw random numbers (from their trial-0 results)."""
    import csv
    import io
    import os

    from gdir import experiments as ex
    from gdir.frame import result_files
    from gdir.results import load_result, result_path, write_text_atomic

    result_files(args.results)  # a missing or empty folder: main()'s one line, nothing written
    planned = {}  # cell -> "true"/"false": the verdicts a workflow planned the grid from
    if args.planned and os.path.exists(args.planned):
        with open(args.planned, newline="") as fh:
            planned = {r["cell"]: r["seed_invariant"] for r in csv.DictReader(fh)}
    buf = io.StringIO()
    out = csv.writer(buf, lineterminator="\n")
    out.writerow(["cell", "runs", "draws", "seed_invariant"])
    unplanned = []
    for cell in ex.robustness_base_cells():
        path = result_path(args.results, cell.id)
        doc = load_result(path, cell.id)  # a broken file: main() prints its one line
        try:
            invariant = ex.seed_invariant(doc)
        except ValueError as exc:  # runs without draws (computed before they were recorded)
            return _fail(f"{path}: {exc}")
        draws = sum(r["draws"] for r in doc["runs_detail"])
        out.writerow([cell.id, len(doc["runs_detail"]), draws, "true" if invariant else "false"])
        if not invariant and planned.get(cell.id) == "true":
            unplanned.append(cell.id)
    write_text_atomic(args.out, buf.getvalue())
    if unplanned:
        return _fail(
            f"{len(unplanned)} cell(s) planned seed-invariant draw random numbers now ({', '.join(unplanned[:3])}):"
            " their seeds were not planned; run the command again"
        )
    return 0


def cmd_robustness(args) -> int:
    from gdir.robustness import main as robustness_main

    return robustness_main(args)


def _beyond_limit(text: str) -> tuple[str, dict]:
    """``acrobot=3x3`` -> ``("acrobot", {"seeds": 3, "instances": 3})`` (``gdir beyond --limit``)."""
    import re

    m = re.fullmatch(r"([a-z0-9][a-z0-9-]*)=(\d+)x(\d+)", text)
    if not m:
        raise argparse.ArgumentTypeError(f"{text!r}: give ENV=SxI, e.g. acrobot=3x3 (seeds x instances)")
    return m.group(1), {"seeds": int(m.group(2)), "instances": int(m.group(3))}


def cmd_beyond(args) -> int:
    """The paper's agents on the extra environments: beyond.md, .tex and the figure (gdir/beyond.py)."""
    from gdir.beyond import BeyondError
    from gdir.beyond import main as beyond_main
    from gdir.experiments import CellError

    try:
        return beyond_main(args)
    except (BeyondError, CellError) as exc:
        return _fail(str(exc))


def main(argv: list[str] | None = None) -> int:
    from gdir import sources

    sources.watch_plugins()  # a plugin environment's cells hash the bytes of its modules that ran
    parser = _Parser(prog="gdir", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("run", help="compute one cell and write its JSON")
    p.add_argument("cell", help="{env}/{agent}/{replay}/trial-{k}")
    p.add_argument("--out", help="output path (default results/CELL.json; '-' writes nothing)")
    p.add_argument("--fidelity", default="paper", help="paper (default), clean, or paper-without:QUIRK[,QUIRK]")
    p.add_argument("--runs", type=int, default=None, help="runs per cell (default 100)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("run-many", help="compute many cells in one process (gdir/batch.py), skipping current ones")
    p.add_argument("cells", nargs="*", help="cell ids")
    p.add_argument(
        "--from",
        dest="from_files",
        action="append",
        default=[],
        metavar="FILE",
        help="a file of cell ids, one per line (# comments); may repeat",
    )
    p.add_argument("--results", default="results", help="results folder (default results)")
    p.add_argument("--fidelity", default="paper", help="paper (default), clean, or paper-without:QUIRK[,QUIRK]")
    p.add_argument("--runs", type=int, default=None, help="runs per cell (default 100)")
    p.add_argument("--done", help="when every cell is present, write their ids here (atomically)")
    p.set_defaults(func=cmd_run_many)

    p = sub.add_parser("cells", help="print cell ids of the paper's grid")
    from gdir.experiments import CELL_GROUPS

    p.add_argument("group", nargs="?", default="discrete", choices=tuple(CELL_GROUPS))
    p.add_argument(
        "--env",
        action="append",
        default=[],
        help="instead: trial 0 of every agent row of the paper on this env id (repeat)",
    )
    p.set_defaults(func=cmd_cells)

    p = sub.add_parser("envs", help="list the environment families (the paper's and the gdir.envs plugins')")
    p.set_defaults(func=cmd_envs)

    p = sub.add_parser("agents", help="list the agents (family, label, kinds, replay, GDIR twin)")
    p.set_defaults(func=cmd_agents)

    p = sub.add_parser("table", help="render one table from results/")
    p.add_argument("number", type=int)
    p.add_argument("--format", choices=("md", "tex"), default="md", help="format printed to stdout")
    p.add_argument("--results", default="results")
    p.add_argument("--out-md", help="write the Markdown table here")
    p.add_argument("--out-tex", help="write the LaTeX table here")
    p.set_defaults(func=cmd_table)

    p = sub.add_parser("check", help="diff regenerated numbers against the published ones")
    p.add_argument("--results", default="results")
    p.add_argument("--published", default="paper_tables/published")
    p.add_argument("--expected", default="paper_tables/expected.json")
    p.add_argument("--ledger", default="paper_tables/deviations.csv")
    p.add_argument("--out-md", default="paper_tables/diff.md")
    p.add_argument("--out-json", default="paper_tables/diff.json")
    p.add_argument("--bless", action="store_true", help="record the current classes as blessed")
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("quirks", help="report which published cells each quirk changes")
    p.add_argument("--results", default="results")
    p.add_argument("--out", default="paper_tables/quirks.md")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--all-random", action="store_true", help="also recompute the 50 random-intrinsic cells per quirk")
    p.set_defaults(func=cmd_quirks)

    p = sub.add_parser("frame", help="write every cached result as one CSV row (the results frame)")
    p.add_argument("--results", default="results")
    p.add_argument("--out", default="paper_tables/cells.csv")
    p.set_defaults(func=cmd_frame)

    p = sub.add_parser("seed-dependence", help="which robustness base cells draw random numbers (CSV)")
    p.add_argument("--results", default="results")
    p.add_argument("--out", default="paper_tables/seed_dependence.csv")
    p.add_argument(
        "--planned", help="verdicts the grid was planned from (CSV cell,seed_invariant): fail if one was wrong"
    )
    p.set_defaults(func=cmd_seed_dependence)

    p = sub.add_parser("robustness", help="seed and instance robustness of the paper's cells (rliable)")
    p.add_argument("--results", default="results")
    p.add_argument("--published", default="paper_tables/published")
    p.add_argument("--seeds", type=int, default=20, help="trials 1..SEEDS")
    p.add_argument("--instances", type=int, default=20, help="instances 2..INSTANCES+1")
    p.add_argument("--out-md", default="paper_tables/robustness.md")
    p.add_argument("--out-tex", default="paper_tables/robustness.tex")
    p.add_argument("--out-json", default="paper_tables/robustness.json")
    p.set_defaults(func=cmd_robustness)

    p = sub.add_parser("beyond", help="the paper's agents on environments beyond it: tables and figure (rliable)")
    p.add_argument("--env", action="append", default=[], help="an extra env id (repeat); none: an empty report")
    p.add_argument("--results", default="results")
    p.add_argument("--seeds", type=int, default=20, help="trials 1..SEEDS")
    p.add_argument("--instances", type=int, default=20, help="instances 2..INSTANCES+1")
    p.add_argument(
        "--limit",
        action="append",
        default=[],
        type=_beyond_limit,
        metavar="ENV=SxI",
        help="cap ENV's seeds at S and instances at I (repeat; config beyond_limits)",
    )
    p.add_argument("--out-md", default="paper_tables/beyond.md")
    p.add_argument("--out-tex", default="paper_tables/beyond.tex")
    p.add_argument("--png", help="write the figure here (PNG)")
    p.add_argument("--pdf", help="write the figure here (PDF)")
    p.set_defaults(func=cmd_beyond)

    p = sub.add_parser("verify", help="recompute cells and compare with the cached results")
    p.add_argument("cells", nargs="*", help="cell ids (default: a fixed sample covering every env and agent)")
    p.add_argument("--results", default="results")
    p.set_defaults(func=cmd_verify)

    args = parser.parse_args(argv)
    args.argv = sys.argv[1:] if argv is None else list(argv)
    from gdir.results import ResultError
    from gdir.sources import SourcesChanged

    try:
        return args.func(args)
    except (ResultError, SourcesChanged) as exc:
        print(f"gdir: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
