"""Many cells in one process: ``gdir run-many``, the workflow's unit of work (locally and on SLURM).

A fresh ``gdir run`` spends about 0.2 s of CPU before its first step (the interpreter, gdir's
modules, numpy), more than most cells take, and a Snakemake job on a cluster adds a Snakemake
start of seconds.  ``gdir run-many`` pays that once for many cells::

    gdir run-many CELL [CELL ...] [--from FILE] [--results DIR] [--fidelity F] [--runs N] [--done PATH]

- Every id is checked before anything is computed: a bad id is one line naming it and what is
  wrong (exit 2, nothing computed).
- A cell whose result is present under ``--results`` and current (:func:`gdir.key.stale_reason`,
  the one staleness rule) is skipped; a missing, broken or stale one is computed.  The default
  folder follows the options: ``results`` for the paper's fidelity and 100 runs, else
  ``results-TAG`` (:func:`gdir.results.results_root`), never the canonical results.
- Each cell computes in a process of its own, forked from this one (:func:`gdir.key.compute`):
  it imports afresh what its cell runs, so its key is what ran for it, whatever cells came
  before, and an edit of the sources between two cells is simply read by the next one.
- Each result is written atomically (:func:`gdir.results.write_json_atomic`) as soon as its cell
  finishes, so a kill (SIGKILL, ``scancel``, Ctrl-C) loses only the cell that was running; SIGTERM
  unwinds, so the write in progress removes its temporary file.
- A cell that fails (an exception, a breach of the environment contract, a crash of its process,
  sources that keep changing) is reported with its one line (and traceback where there is one)
  and the others still run; the exit code is then 1, and ``--done`` is not written.  ``--done
  PATH`` is written (atomically, the ids one per line) only when every cell is present: the
  Snakemake rule ``shard`` uses it as its output.

One JSON line per cell on stdout (``{"cell": ..., "status": "computed" | "present", ...}``), one
summary line on stderr.
"""

from __future__ import annotations

import json
import signal
import sys
import time
from pathlib import Path


def read_ids(cells: list[str], files: list[str]) -> list[str]:
    """Cell ids from the command line, then from each file (one per line; blank lines and
    ``#`` comments ignored), in order, duplicates dropped."""
    ids = list(cells)
    for name in files:
        text = Path(name).read_text()
        ids += [line.split("#", 1)[0].strip() for line in text.splitlines()]
    seen, out = set(), []
    for cid in ids:
        if cid and cid not in seen:
            seen.add(cid)
            out.append(cid)
    return out


def parse_ids(ids: list[str], runs: int | None):
    """(cells, errors): every id parsed; one message per bad id."""
    from dataclasses import replace

    from gdir.experiments import CellError, parse_cell

    cells, errors = [], []
    for cid in ids:
        try:
            cell = parse_cell(cid)
        except CellError as exc:
            errors.append(f"cell {cid!r}: {exc}")
            continue
        cells.append(replace(cell, runs=runs) if runs is not None else cell)
    return cells, errors


def stale_reason(path: Path, cell, fidelity) -> str | None:
    """Why the result at ``path`` must be computed (None: present and current): :func:`gdir.key.stale_reason`."""
    from gdir.key import stale_reason as reason

    return reason(path, cell, fidelity)


def _stop(signum, _frame) -> None:
    raise SystemExit(128 + signum)


def run_many(args, argv: list[str] | None = None) -> int:
    from gdir import key
    from gdir.fidelity import Fidelity
    from gdir.results import remove_stale_temporaries, result_path, results_root, write_json_atomic

    try:
        ids = read_ids(args.cells, args.from_files)
    except OSError as exc:
        print(f"gdir: error: --from {exc.filename!r}: cannot read ({exc.strerror or exc})", file=sys.stderr)
        return 2
    if args.runs is not None and args.runs < 1:
        print(f"gdir: error: --runs must be >= 1, got {args.runs}", file=sys.stderr)
        return 2
    try:
        fidelity = Fidelity.parse(args.fidelity)
    except ValueError as exc:
        print(f"gdir: error: {exc}", file=sys.stderr)
        return 2
    cells, errors = parse_ids(ids, args.runs)
    for message in errors:
        print(f"gdir: error: {message}", file=sys.stderr)
    if errors:
        print(f"gdir: error: run-many: {len(errors)} bad cell id(s); nothing computed", file=sys.stderr)
        return 2
    from gdir.cell import RUNS

    root = Path(args.results or results_root(fidelity.name, args.runs or RUNS))
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"gdir: error: --results {args.results!r}: cannot create ({exc.strerror or exc})", file=sys.stderr)
        return 2

    key.prepare(every_module=True)  # compiled and hashed once here, run afresh in each cell's process
    previous = signal.signal(signal.SIGTERM, _stop)  # unwind, so a write in progress cleans up
    t0 = time.perf_counter()
    computed = present = 0
    failed: list[str] = []
    try:
        for cell in cells:
            path = result_path(root, cell.id)
            why = stale_reason(path, cell, fidelity)
            if why is None:
                present += 1
                print(json.dumps({"cell": cell.id, "status": "present"}), flush=True)
                continue
            remove_stale_temporaries(path)  # left by a run of this cell that was killed mid-write
            c0 = time.perf_counter()
            try:
                doc = key.compute(cell, fidelity)
                write_json_atomic(path, doc)
            except KeyboardInterrupt:
                print(f"run-many: interrupted while computing {cell.id}", file=sys.stderr)
                return 130
            except (key.ComputeFailed, key.SourcesChanged, OSError) as exc:  # this cell only
                failed.append(cell.id)
                detail = getattr(exc, "detail", "")
                if detail:
                    print(detail, file=sys.stderr, end="")
                message = str(exc) if isinstance(exc, key.ComputeFailed) else f"{cell.id}: {exc}"
                print(f"gdir: error: {message} ({why})", file=sys.stderr)
                print(json.dumps({"cell": cell.id, "status": "failed", "reason": why, "error": str(exc)}), flush=True)
                continue
            computed += 1
            line = {"cell": cell.id, "status": "computed", "reason": why, "seconds": round(time.perf_counter() - c0, 3)}
            print(json.dumps({**line, **doc["summary"]}), flush=True)
    finally:
        signal.signal(signal.SIGTERM, previous)
    print(
        f"run-many: {computed} computed, {present} present, {len(failed)} failed, {len(cells)} cells"
        f" in {time.perf_counter() - t0:.1f} s",
        file=sys.stderr,
    )
    if failed:
        print(f"gdir: error: run-many: {len(failed)} cell(s) failed: {', '.join(failed[:5])}", file=sys.stderr)
        return 1
    if args.done:
        from gdir.results import write_text_atomic

        write_text_atomic(Path(args.done), "".join(f"{c.id}\n" for c in cells))
    return 0

