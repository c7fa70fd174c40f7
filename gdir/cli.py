"""Command line: ``gdir run CELL``, ``gdir cells``, ``gdir table N``, ``gdir check``.

Bad input exits with code 2 and one line naming the offending part and the valid choices.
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
    from gdir.evaluate import timed_run_cell
    from gdir.results import SUMMARY_KEYS, result_path, write_json_atomic

    doc = timed_run_cell(cell, fidelity)
    out = args.out or result_path("results", cell.id)
    if out != "-":
        write_json_atomic(out, doc)
    line = {k: doc["summary"][k] for k in SUMMARY_KEYS}
    print(json.dumps({"cell": cell.id, **line}))
    return 0


def cmd_cells(args) -> int:
    from gdir import experiments as ex

    groups = {
        "discrete": ex.discrete_cells,
        "continuous": ex.continuous_cells,
        "ppo": ex.ppo_cells,
        "all": ex.all_cells,
    }
    for cell in groups[args.group]():
        print(cell.id)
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


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog="gdir", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("run", help="compute one cell and write its JSON")
    p.add_argument("cell", help="{env}/{agent}/{replay}/trial-{k}")
    p.add_argument("--out", help="output path (default results/CELL.json; '-' writes nothing)")
    p.add_argument("--fidelity", default="paper", help="paper (default), clean, or paper-without:QUIRK[,QUIRK]")
    p.add_argument("--runs", type=int, default=None, help="runs per cell (default 100)")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("cells", help="print cell ids of the paper's grid")
    p.add_argument("group", nargs="?", default="discrete", choices=("discrete", "continuous", "ppo", "all"))
    p.set_defaults(func=cmd_cells)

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

    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
