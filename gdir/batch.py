"""Many cells in one process: ``gdir run-many``, the workflow's unit of work (locally and on SLURM).

A fresh ``gdir run`` spends about 0.2 s of CPU before its first step (the interpreter, gdir's
modules, numpy), more than most cells take, and a Snakemake job on a cluster adds a Snakemake
start of seconds.  ``gdir run-many`` pays that once for many cells::

    gdir run-many CELL [CELL ...] [--from FILE] [--results DIR] [--fidelity F] [--runs N] [--done PATH]

- Every id is checked before anything is computed: a bad id is one line naming it and what is
  wrong (exit 2, nothing computed).
- A cell whose result is present under ``--results`` with the current code hash (and the same
  cell record and fidelity) is skipped; a missing, broken or stale one is computed.
- Each result is written atomically (:func:`gdir.results.write_json_atomic`) as soon as its cell
  finishes, so a kill (SIGKILL, ``scancel``, Ctrl-C) loses only the cell that was running; SIGTERM
  unwinds, so the write in progress removes its temporary file.
- A cell that raises is reported (its traceback on stderr) and the others still run; the exit
  code is then 1, and ``--done`` is not written.  ``--done PATH`` is written (atomically, the ids
  one per line) only when every cell is present: the Snakemake rule ``shard`` uses it as its output.
- When the sources of a cell's modules change on disk while this process runs, it replaces
  itself with a fresh one (:func:`gdir.compute.compute_or_restart`: ``os.execv``, the same
  command line, fresh imports), which skips the cells already written and continues; sources
  that keep changing stop it (exit 1).  :func:`_compute` is the one place that computes a cell.

One JSON line per cell on stdout (``{"cell": ..., "status": "computed" | "present", ...}``), one
summary line on stderr.
"""

from __future__ import annotations

import json
import signal
import sys
import time
import traceback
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
    """Why the result at ``path`` must be computed (None: present and current)."""
    from gdir.cell import code_hash
    from gdir.evaluate import cell_record
    from gdir.results import ResultError, load_result

    if not path.exists():
        return "missing"
    try:
        doc = load_result(path, cell.id)
    except ResultError as exc:
        return f"unreadable: {exc}"
    if doc["cell"] != cell_record(cell):
        return f"another cell record ({doc['cell']})"
    # PPO has no quirks: its sets record fidelity "paper" whatever was asked.
    from gdir import protocols

    if protocols.has_quirks(cell.family) and doc["fidelity"] != fidelity.name:
        return f"fidelity {doc['fidelity']!r}, not {fidelity.name!r}"
    recorded, current = doc["provenance"].get("code_hash"), code_hash(cell)
    if recorded != current:
        return f"code hash {recorded}, the code's is {current}"
    return None


def _compute(cell, fidelity, as_command: bool) -> dict:
    """The one call that computes a cell: the document with provenance.

    As a command, :func:`gdir.compute.compute_or_restart`: when the sources changed since they
    were imported, the process replaces itself by a fresh one (same command line, fresh
    imports), which skips the cells already written.  Called as a function (a test, another
    program), there is no process of its own to replace: ``SourcesChanged`` reaches the caller.
    """
    from gdir import compute

    if as_command:
        return compute.compute_or_restart(cell, fidelity)
    return compute.timed_compute_cell(cell, fidelity)


def _stop(signum, _frame) -> None:
    raise SystemExit(128 + signum)


def run_many(args, argv: list[str]) -> int:
    from gdir.compute import SourcesChanged
    from gdir.fidelity import Fidelity
    from gdir.results import remove_stale_temporaries, result_path, write_json_atomic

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
    root = Path(args.results)
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        print(f"gdir: error: --results {args.results!r}: cannot create ({exc.strerror or exc})", file=sys.stderr)
        return 2

    as_command = sys.argv[1:] == list(argv)  # run as `gdir run-many ...`, not called by a program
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
                doc = _compute(cell, fidelity, as_command)
                write_json_atomic(path, doc)
            except SourcesChanged as exc:  # sources that keep changing: no cell can be computed now
                print(f"gdir: error: run-many: {cell.id}: {exc}", file=sys.stderr)
                return 1
            except KeyboardInterrupt:
                print(f"run-many: interrupted while computing {cell.id}", file=sys.stderr)
                return 130
            except Exception:  # noqa: BLE001 - one broken cell must not stop the others
                failed.append(cell.id)
                print(f"gdir: error: {cell.id}: failed ({why})", file=sys.stderr)
                traceback.print_exc(file=sys.stderr)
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

