"""Shards: which missing cells travel together in one ``gdir run-many`` (the Snakemake rule ``shard``).

A Snakemake job per cell pays an interpreter start (about 0.2 s of CPU, more than most cells
take) and, on a cluster, a Snakemake start inside the job (seconds).  So the workflow sends the
cells its big targets need (the tables, the robustness grid, the claims) in shards: one job,
one process, many cells, each result written as soon as its cell finishes.  A shard's output is
a marker (``logs/shards/<name>/done``), never the result files themselves, so a failed or
cancelled shard costs only the cells it had not finished, and the next run plans a new shard
of exactly the cells still missing.

Which cells share a shard must not depend on who asks, or two targets of one run would compute
the same cell twice; and a target must never wait for a cell it does not read.  Both hold when
cells are grouped by their *signature*: the set of readers (each table, the robustness grid)
that read them.  Every reader reads whole groups, so a shard holds only cells that every target
depending on it reads, and a cell is in exactly one shard.  Within a signature cells are split
by status (``missing`` / ``stale``: a target that reads only the results present, like the
claims, never waits for missing ones) and by environment, then cut into shards of about
``target`` estimated CPU seconds (``provenance.cpu_seconds`` of a result of the same cell or of
its trial-0 sibling), balanced longest first.  A cell no reader names (a figure's beyond-the-
paper sizes, a trial of a larger seed grid) has no shard: its target asks for its result file,
which the per-cell rule makes.

This module is pure: the workflow (``workflow/rules/common.smk``) supplies the readers, the
status of each cell (from the result files and code hashes) and the estimates.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from functools import cached_property

#: Status of a cell that must be computed: no result, or a result of other code (or broken).
MISSING, STALE = "missing", "stale"


@dataclass(frozen=True)
class Shard:
    """Cells computed by one ``gdir run-many``: a readable, content-derived name."""

    name: str
    cells: tuple[str, ...]
    seconds: float

    def header(self, **fields) -> str:
        """The first line of its cells file (a ``#`` comment, which ``gdir run-many`` skips)."""
        items = {"cells": len(self.cells), "seconds": round(self.seconds, 1), **fields}
        return "# gdir shard " + " ".join(f"{k}={v}" for k, v in items.items())

    def cells_file(self, **fields) -> str:
        return self.header(**fields) + "\n" + "".join(f"{c}\n" for c in self.cells)


def read_header(text: str) -> dict[str, str]:
    """The ``key=value`` fields of a cells file's header line ({} without one)."""
    first = text.split("\n", 1)[0]
    if not first.startswith("# gdir shard "):
        return {}
    return dict(item.split("=", 1) for item in first[len("# gdir shard ") :].split() if "=" in item)


def chunk(cells: list[tuple[str, float]], target: float, split_above: float) -> list[list[tuple[str, float]]]:
    """Cut ``(cell, seconds)`` into balanced chunks of about ``target`` seconds each.

    ``ceil(total / target)`` chunks, at least two when the total reaches ``split_above`` (so
    that two cores share a small group), never more than the cells; filled longest first into
    the lightest chunk (ties by id), each chunk then in id order.  Deterministic.
    """
    if not cells:
        return []
    total = sum(s for _, s in cells)
    k = max(1, math.ceil(total / target)) if target > 0 else len(cells)
    if k == 1 and total >= split_above:
        k = 2
    k = min(k, len(cells))
    bins: list[list[tuple[str, float]]] = [[] for _ in range(k)]
    sums = [0.0] * k
    for cid, sec in sorted(cells, key=lambda x: (-x[1], x[0])):
        i = min(range(k), key=lambda j: (sums[j], j))
        bins[i].append((cid, sec))
        sums[i] += sec
    return sorted((sorted(b) for b in bins), key=lambda b: b[0][0])


def shard_name(label: str, status: str, cells: Iterable[str], salt: str) -> str:
    """``<label>.<status>.<n>.<digest>``: readable, and different for every set of cells."""
    ids = sorted(cells)
    digest = hashlib.sha256("\n".join([salt, *ids]).encode()).hexdigest()[:10]
    return f"{label}.{status}.{len(ids)}.{digest}"


class Planner:
    """Routes each cell a target reads to its shard (or to its result file).

    ``readers`` maps a reader's name to the cell ids it reads.  ``lazy`` readers are given as
    ``name -> (thunk, quick)``: ``quick`` is the part of the reader's set that may meet the
    eager readers' cells (the robustness grid meets the tables in its trial-0 base cells
    only), so that planning a table never computes the lazy set.  ``status(cid)`` is None for a
    current result, else :data:`MISSING` or :data:`STALE`; ``estimate(cid)`` its CPU seconds;
    ``group(cid)`` the label that splits a signature (the plain environment).
    """

    def __init__(
        self,
        readers: Mapping[str, Iterable[str]],
        status: Callable[[str], str | None],
        estimate: Callable[[str], float],
        group: Callable[[str], str],
        *,
        lazy: Mapping[str, tuple[Callable[[], Iterable[str]], Iterable[str]]] | None = None,
        target: float = 120.0,
        split_above: float = 4.0,
        salt: str = "",
    ):
        self.readers = {name: frozenset(ids) for name, ids in readers.items()}
        self._lazy = dict(lazy or {})
        self._lazy_sets: dict[str, frozenset[str]] = {}
        self._quick = {name: frozenset(q) for name, (_, q) in self._lazy.items()}
        self.status, self.estimate, self.group = status, estimate, group
        self.target, self.split_above, self.salt = target, split_above, salt
        self._status: dict[str, str | None] = {}
        self._group: dict[str, str] = {}
        self._members_of: dict[frozenset[str], list[str]] = {}
        self._shard_of: dict[str, Shard | None] = {}

    @cached_property
    def _index(self) -> dict[str, frozenset[str]]:
        """Cell id -> the eager readers that read it."""
        index: dict[str, set[str]] = {}
        for name, ids in self.readers.items():
            for cid in ids:
                index.setdefault(cid, set()).add(name)
        return {cid: frozenset(names) for cid, names in index.items()}

    def lazy_set(self, name: str) -> frozenset[str]:
        if name not in self._lazy_sets:
            self._lazy_sets[name] = frozenset(self._lazy[name][0]()) | self._quick[name]
        return self._lazy_sets[name]

    def signature(self, cid: str) -> frozenset[str]:
        eager = self._index.get(cid, frozenset())
        if eager:  # a cell of the eager readers meets a lazy one only in its quick part
            return eager | frozenset(n for n, q in self._quick.items() if cid in q)
        return frozenset(n for n in self._lazy if cid in self._quick[n] or cid in self.lazy_set(n))

    def _members(self, sig: frozenset[str]) -> list[str]:
        if sig not in self._members_of:
            eager = sorted(n for n in sig if n in self.readers)
            if eager:
                candidates: Iterable[str] = min((self.readers[n] for n in eager), key=len)
            else:
                candidates = min((self.lazy_set(n) for n in sig), key=len)
            self._members_of[sig] = sorted(c for c in candidates if self.signature(c) == sig)
        return self._members_of[sig]

    def cell_group(self, cid: str) -> str:
        if cid not in self._group:
            self._group[cid] = self.group(cid)
        return self._group[cid]

    def cell_status(self, cid: str) -> str | None:
        if cid not in self._status:
            self._status[cid] = self.status(cid)
        return self._status[cid]

    def route(self, cid: str) -> Shard | None:
        """The shard that computes ``cid``; None when its result file is the input (current,
        or read by no reader)."""
        if cid in self._shard_of:
            return self._shard_of[cid]
        status = self.cell_status(cid)
        sig = self.signature(cid) if status is not None else frozenset()
        if not sig:
            self._shard_of[cid] = None
            return None
        label = self.cell_group(cid)
        todo = [c for c in self._members(sig) if self.cell_group(c) == label and self.cell_status(c) == status]
        for part in chunk([(c, float(self.estimate(c))) for c in todo], self.target, self.split_above):
            ids = tuple(c for c, _ in part)
            shard = Shard(shard_name(label, status, ids, self.salt), ids, sum(s for _, s in part))
            for c in ids:
                self._shard_of[c] = shard
        return self._shard_of[cid]

    def shards(self) -> list[Shard]:
        """Every shard routed so far, by name."""
        return sorted({s.name: s for s in self._shard_of.values() if s is not None}.values(), key=lambda s: s.name)
