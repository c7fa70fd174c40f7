"""The result schema of one cell, atomic JSON writing, and safe loading.

A result file explains itself: ``schema``, ``cell`` (every parameter), ``fidelity``,
``summary`` (the numbers the tables print), ``runs_detail`` (one record per run) and
``provenance`` (versions, commit, wall time).  Files are written to a temporary file in the
same directory and renamed, so an interrupted run never leaves a half file.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from gdir.summary import SCHEMA, SUMMARY_KEYS, summarise  # noqa: F401  (re-exported)


class ResultError(ValueError):
    """A result file that is corrupt, of another schema, or of another cell."""


def write_json_atomic(path: str | os.PathLike, data: dict) -> None:
    """Write ``data`` as JSON to ``path`` via a temporary file and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh, indent=1, sort_keys=False)
            fh.write("\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def load_result(path: str | os.PathLike, expect_cell: str | None = None) -> dict:
    """Load a result file, checking its schema and (if given) its cell id."""
    path = Path(path)
    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise ResultError(f"{path}: not a readable result JSON ({exc})") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        raise ResultError(
            f"{path}: schema {data.get('schema') if isinstance(data, dict) else None!r}, expected {SCHEMA}"
        )
    for field, kind in (("cell", dict), ("summary", dict), ("runs_detail", list)):
        if field not in data:
            raise ResultError(f"{path}: missing field {field!r}")
        if not isinstance(data[field], kind):
            raise ResultError(f"{path}: field {field!r} is not a {kind.__name__}")
    if expect_cell is not None and data["cell"].get("id") != expect_cell:
        raise ResultError(f"{path}: holds cell {data['cell'].get('id')!r}, expected {expect_cell!r}")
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
