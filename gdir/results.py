"""The result schema of one cell, atomic JSON writing, and validating loading.

A result file explains itself: ``schema``, ``cell`` (every parameter), ``fidelity``,
``summary`` (the numbers the tables print), ``runs_detail`` (one record per run) and
``provenance`` (versions, commit, code hash, wall time).  Files are written to a temporary file
in the same directory and renamed, so an interrupted run never leaves a half file.

Loading proves a file: it must be UTF-8 JSON of this schema, hold the cell its path names,
have well-typed fields, and its ``summary`` must be exactly :func:`gdir.summary.summarise` of
its ``runs_detail`` (so an edited run cannot hide behind a kept summary).  Anything else raises
:class:`ResultError` with one line naming the file and the broken field.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from gdir.summary import SCHEMA, SUMMARY_KEYS, summarise  # noqa: F401  (re-exported)

#: Summary keys beyond :data:`SUMMARY_KEYS`: PPO sets record the run budget they stopped within.
EXTRA_SUMMARY_KEYS = {"runs_budget"}


class ResultError(ValueError):
    """A result file that is corrupt, of another schema, of another cell, or inconsistent."""


def write_text_atomic(path: str | os.PathLike, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` via a temporary file beside it, flushed to disk, then
    a rename: an interrupted write never leaves a half file under the final name.  The one atomic
    writer (results, tables, the frame, the reports, the figures, run-many's done lists)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb" if isinstance(text, bytes) else "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_json_atomic(path: str | os.PathLike, data: dict) -> None:
    """Write ``data`` as JSON to ``path`` atomically (:func:`write_text_atomic`)."""
    write_text_atomic(path, json.dumps(data, indent=1, sort_keys=False) + "\n")


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Remove the temporary files :func:`write_json_atomic` left for ``path`` when a process was
    killed while writing it (``.NAME.*.tmp`` beside it); returns what it removed.

    Called before a cell is computed again (``gdir run``): only a killed run leaves them, and
    the rerun of its cell is the one writer of that path.
    """
    path = Path(path)
    removed = []
    for tmp in path.parent.glob(f".{path.name}.*.tmp"):
        try:
            tmp.unlink()
            removed.append(tmp)
        except FileNotFoundError:
            pass
    return removed


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _kind(v) -> str:
    return "null" if v is None else type(v).__name__


class _Fail(Exception):
    def __init__(self, field: str, problem: str):
        super().__init__(f"field {field!r}: {problem}")


def _need(obj: dict, key: str, where: str, check, what: str):
    field = f"{where}.{key}" if where else key
    if key not in obj:
        raise _Fail(field, "missing")
    value = obj[key]
    if not check(value):
        raise _Fail(field, f"expected {what}, got {_kind(value)} {_short(value)}")
    return value


def _short(v) -> str:
    text = json.dumps(v) if not isinstance(v, str) else repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


def _same(a, b) -> bool:
    """Equal and of the same JSON type (``1`` is not ``true``, ``34`` is not ``34.0``)."""
    return type(a) is type(b) and a == b


def validate_result(data, expect_cell: str | None = None) -> None:
    """Raise ``_Fail(field, problem)`` for the first broken field of a result document."""
    if not isinstance(data, dict):
        raise _Fail("schema", f"the document is a JSON {_kind(data)}, not an object")
    if "schema" not in data:
        raise _Fail("schema", f"missing (schema None, expected {SCHEMA})")
    if not _same(data["schema"], SCHEMA):
        raise _Fail("schema", f"schema {data['schema']!r}, expected {SCHEMA}")

    cell = _need(data, "cell", "", lambda v: isinstance(v, dict), "an object")
    cid = _need(cell, "id", "cell", lambda v: isinstance(v, str), "a string")
    env = _need(cell, "env", "cell", lambda v: isinstance(v, str) and v != "", "a string")
    agent = _need(cell, "agent", "cell", lambda v: isinstance(v, str) and v != "", "a string")
    replay = _need(cell, "replay", "cell", lambda v: isinstance(v, bool), "true or false")
    trial = _need(cell, "trial", "cell", lambda v: _is_int(v) and v >= 0, "an integer >= 0")
    runs = _need(cell, "runs", "cell", lambda v: _is_int(v) and v >= 1, "an integer >= 1")
    if expect_cell is not None and cid != expect_cell:
        raise _Fail("cell.id", f"holds cell {cid!r}, expected {expect_cell!r} (from its path)")
    derived = f"{env}/{agent}/{'replay' if replay else 'no-replay'}/trial-{trial}"
    if cid != derived:
        raise _Fail("cell.id", f"{cid!r} disagrees with cell.env/agent/replay/trial ({derived!r})")

    fidelity = _need(data, "fidelity", "", lambda v: isinstance(v, str) and v != "", "a fidelity name")
    from gdir.fidelity import Fidelity

    try:
        Fidelity.parse(fidelity)
    except ValueError as exc:
        raise _Fail("fidelity", str(exc).splitlines()[0]) from None

    summary = _need(data, "summary", "", lambda v: isinstance(v, dict), "an object")
    records = _need(data, "runs_detail", "", lambda v: isinstance(v, list), "a list")
    for i, rec in enumerate(records):
        where = f"runs_detail[{i}]"
        if not isinstance(rec, dict):
            raise _Fail(where, f"expected an object, got {_kind(rec)}")
        _need(rec, "solved", where, lambda v: isinstance(v, bool), "true or false")
        _need(rec, "steps", where, lambda v: _is_int(v) and v >= 0, "an integer >= 0")
        _need(rec, "memory", where, lambda v: v is None or (_is_int(v) and v >= 0), "an integer >= 0 or null")
        if "draws" in rec:
            _need(rec, "draws", where, lambda v: _is_int(v) and v >= 0, "an integer >= 0")

    if "runs" in summary and not _same(summary["runs"], len(records)):
        raise _Fail("summary.runs", f"{_short(summary['runs'])} but runs_detail has {len(records)} runs")
    expected = summarise(records)
    for key in SUMMARY_KEYS:
        if key not in summary:
            raise _Fail(f"summary.{key}", "missing")
        if not _same(summary[key], expected[key]):
            raise _Fail(
                f"summary.{key}",
                f"{_short(summary[key])} but runs_detail gives {_short(expected[key])}",
            )
    extra = sorted(set(summary) - set(SUMMARY_KEYS) - EXTRA_SUMMARY_KEYS)
    if extra:
        raise _Fail(f"summary.{extra[0]}", "not a summary key")
    if "runs_budget" in summary:
        budget = _need(summary, "runs_budget", "summary", lambda v: _is_int(v) and v >= 1, "an integer >= 1")
        if not len(records) <= budget <= runs:
            raise _Fail("summary.runs_budget", f"{budget}, but {len(records)} runs of a cell of {runs}")
    elif runs != len(records):
        raise _Fail("cell.runs", f"{runs} but runs_detail has {len(records)} runs")

    prov = _need(data, "provenance", "", lambda v: isinstance(v, dict), "an object")
    _need(
        prov,
        "code_hash",
        "provenance",
        lambda v: isinstance(v, str) and len(v) == 16 and all(c in "0123456789abcdef" for c in v),
        "16 hex digits",
    )


def load_result(path: str | os.PathLike, expect_cell: str | None = None) -> dict:
    """Load and validate a result file; ``expect_cell`` is the cell id its path names.

    Raises :class:`ResultError` (one line: the file, the broken field, what is wrong).
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ResultError(f"{path}: cannot read ({exc.strerror or exc})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ResultError(f"{path}: not a readable result JSON (not UTF-8 at byte {exc.start})") from None
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise ResultError(f"{path}: not a readable result JSON ({exc})") from None
    try:
        validate_result(data, expect_cell)
    except _Fail as exc:
        raise ResultError(f"{path}: {exc}") from None
    return data


def result_path(root: str | os.PathLike, cell_id: str) -> Path:
    return Path(root) / f"{cell_id}.json"


def load_results(root: str | os.PathLike, cell_ids) -> dict[str, dict]:
    """Results of the given cells that exist under ``root`` (missing ones are left out)."""
    out = {}
    for cid in cell_ids:
        p = result_path(root, cid)
        if p.exists():
            out[cid] = load_result(p, cid)
    return out
