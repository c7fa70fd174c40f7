"""The key of a result: what ran for its cell, observed (architecture.md, "The key of a result").

A result is current exactly when the code, the third-party versions and the cell record that
would compute it now are the ones that computed it.  The key is observed, the way a compiler's
dependency file (``gcc -MD``) is: :func:`compute` runs the cell in a process of its own (a fork
that first forgets every module of ours, :func:`gdir.sources.purge`, and imports afresh what the
cell needs), and records

- ``modules``: every module of ours that process loaded (gdir's, a plugin's, its package
  ``__init__`` and helpers, whatever their layout; :mod:`gdir.sources`), each with the hash of
  its source without comments and docstrings (:func:`source_hash`), except the modules of
  :data:`EXEMPT`, which only route or describe;
- ``distributions``: the version of every third-party distribution those modules import (their
  ``import`` statements, anywhere in the module), with the distributions these require;
- ``cell``: the cell record and fidelity.

``provenance.code_hash`` is the digest of the key (:func:`digest`).  :func:`stale_reason` is the
one staleness rule, for ``gdir run``, ``gdir run-many``, the workflow and the library alike: a
result is stale when it is missing or broken, records another cell or fidelity, or when a module
it records now hashes otherwise (or is gone), or a distribution it records has another version.
A new module can only start to run for a cell through an edit of a module it records.

Running each cell in a fork of a process that holds only routing code makes the key the same
whatever else that process did before: a result computed by ``gdir run-many`` after other cells
records what a fresh ``gdir run`` would.  A cell whose process fails (an exception, a breach of
the environment contract, a crash) is reported alone: :class:`ComputeFailed`.
"""

from __future__ import annotations

import ast
import hashlib
import io
import json
import os
import sys
import time
import tokenize
import traceback
from pathlib import Path

from gdir import sources
from gdir.sources import SourcesChanged

__all__ = ["EXEMPT", "ComputeFailed", "SourcesChanged", "compute", "digest", "source_hash", "stale_reason"]

#: The modules of ours that a compute process loads but that cannot change a cell's result:
#: they route the computation or describe it.  Nothing a cell computes with imports them
#: (tests/test_key.py checks both: every entry is loaded by a compute, none is imported by a
#: module a key records, gdir/__init__.py aside, which installs the recording hook).
EXEMPT = {
    "gdir/sources.py": "the recording import hook: it loads the modules, it is not one the cell runs",
    "gdir/key.py": "forks the compute process, observes it and writes the key",
    "gdir/provenance.py": "describes the machine, the versions and the times",
}

#: Bumped when the key's definition changes (every result becomes stale).
KEY_VERSION = 1


class ComputeFailed(RuntimeError):
    """A cell's compute process failed; ``str()`` is the one line that says why."""

    def __init__(self, message: str, detail: str = "", kind: str = ""):
        super().__init__(message)
        self.detail = detail
        """The child's traceback (empty for a failure that is its own explanation)."""
        self.kind = kind
        """The class name of the exception the child raised."""


# --- the hash of a module: its code without comments and docstrings ---------------------------------

_FSTRING_START = getattr(tokenize, "FSTRING_START", None)
_FSTRING_END = getattr(tokenize, "FSTRING_END", None)
_SKIP = {tokenize.COMMENT, tokenize.NL, tokenize.ENCODING, tokenize.ENDMARKER}


def _string_statements(tree: ast.AST) -> set[tuple[int, int]]:
    """(line, column) of every statement that is a bare string (docstrings included): it runs as
    a no-op, or only sets a ``__doc__`` no computation reads."""
    spans = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
            spans.add((node.lineno, node.col_offset))
    return spans


def normalized(data: bytes) -> bytes:
    """The source ``data`` as a token stream without comments, blank lines and string statements,
    one token per line (``type name<TAB>text``).  The same under every supported Python: 3.12's
    f-string tokens are joined back into the one string token of 3.11."""
    tree = ast.parse(data)
    drop = _string_statements(tree)
    lines = data.decode("utf-8").splitlines(keepends=True)
    out: list[str] = []
    tokens = list(tokenize.tokenize(io.BytesIO(data).readline))
    i, skipping = 0, None
    while i < len(tokens):
        tok = tokens[i]
        i += 1
        if tok.type in _SKIP:
            continue
        if tok.type == _FSTRING_START:  # 3.12+: the whole f-string, as 3.11 sees it
            depth, j = 1, i
            while depth and j < len(tokens):
                depth += (tokens[j].type == _FSTRING_START) - (tokens[j].type == _FSTRING_END)
                j += 1
            end = tokens[j - 1].end
            text = _slice(lines, tok.start, end)
            tok = tokenize.TokenInfo(tokenize.STRING, text, tok.start, end, tok.line)
            i = j
        if skipping is not None:  # inside a string statement: up to its NEWLINE (or a `;`)
            if tok.type == tokenize.NEWLINE or (tok.type == tokenize.OP and tok.string == ";"):
                skipping = None
            continue
        if tok.type == tokenize.STRING and tok.start in drop:
            skipping = tok.start
            continue
        out.append(f"{tokenize.tok_name[tok.type]}\t{tok.string}")
    return "\n".join(out).encode()


def _slice(lines: list[str], start: tuple[int, int], end: tuple[int, int]) -> str:
    (r0, c0), (r1, c1) = start, end
    if r0 == r1:
        return lines[r0 - 1][c0:c1]
    return lines[r0 - 1][c0:] + "".join(lines[r0 : r1 - 1]) + lines[r1 - 1][:c1]


_HASHES: dict[bytes, str] = {}


def source_hash(data: bytes) -> str:
    """SHA-256 (16 hex digits) of :func:`normalized` ``data``: a comment or docstring edit keeps it."""
    key = hashlib.sha256(data).digest()
    if key not in _HASHES:
        _HASHES[key] = hashlib.sha256(normalized(data)).hexdigest()[:16]
    return _HASHES[key]


# --- third-party versions ------------------------------------------------------------------------------

_TOPS: dict[bytes, frozenset[str]] = {}


def imported_tops(data: bytes) -> frozenset[str]:
    """Top-level names a module's ``import`` statements name (absolute imports, anywhere)."""
    key = hashlib.sha256(data).digest()
    if key not in _TOPS:
        names = set()
        for node in ast.walk(ast.parse(data)):
            if isinstance(node, ast.Import):
                names.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
                names.add(node.module.split(".")[0])
        _TOPS[key] = frozenset(names)
    return _TOPS[key]


_DISTS: dict = {}


def _metadata_index():
    """(top-level name -> distributions, distribution -> (version, required distributions)),
    read once per process (a compute process inherits it from the process it was forked from)."""
    if "index" not in _DISTS:
        from importlib import metadata

        tops = metadata.packages_distributions()
        info = {}
        for dist in metadata.distributions():
            name = _canonical(dist.metadata["Name"] or "")
            if not name or name in info:
                continue
            requires = []
            for req in dist.requires or ():
                spec, _, marker = req.partition(";")
                if "extra" in marker:
                    continue
                if marker.strip() and not _marker_holds(marker):
                    continue
                requires.append(_canonical(_requirement_name(spec)))
            info[name] = (dist.version, tuple(requires))
        _DISTS["index"] = ({t: tuple(_canonical(d) for d in ds) for t, ds in tops.items()}, info)
    return _DISTS["index"]


def _marker_holds(marker: str) -> bool:
    try:
        from packaging.markers import Marker
    except ImportError:  # without packaging: keep the requirement (a superset is safe)
        return True
    try:
        return Marker(marker.strip()).evaluate()
    except Exception:  # noqa: BLE001 - an unreadable marker: keep it
        return True


def _requirement_name(spec: str) -> str:
    name = spec.strip()
    for stop in "[(<>=!~ ;@":
        name = name.split(stop, 1)[0]
    return name


def _canonical(name: str) -> str:
    import re

    return re.sub(r"[-_.]+", "-", name).lower()


def distributions(modules: dict[str, bytes]) -> dict[str, str]:
    """Distribution -> version of every third-party distribution ``modules`` import, and of the
    distributions those require (installed ones), sorted by name."""
    tops_index, info = _metadata_index()
    ours = {rel.split("/")[0] for rel in modules}
    names = set()
    for data in modules.values():
        names |= imported_tops(data)
    names -= ours | set(sys.stdlib_module_names) | {"__future__"}
    todo = [d for n in sorted(names) for d in tops_index.get(n, ())]
    found: dict[str, str] = {}
    while todo:
        dist = todo.pop()
        if dist in found or dist not in info:
            continue
        version, requires = info[dist]
        found[dist] = version
        todo.extend(requires)
    return dict(sorted(found.items()))


# --- the key and its digest ------------------------------------------------------------------------------


def cell_part(cell, fidelity_name: str) -> dict:
    from gdir.evaluate import cell_record

    return {"record": cell_record(cell), "fidelity": fidelity_name}


def make_key(modules: dict[str, bytes], cell_doc: dict) -> dict:
    """The key of a computation that ran ``modules`` (import path -> bytes) for ``cell_doc``."""
    return {
        "version": KEY_VERSION,
        "modules": {rel: source_hash(data) for rel, data in sorted(modules.items())},
        "distributions": distributions(modules),
        "cell": cell_doc,
    }


def digest(key: dict) -> str:
    """``provenance.code_hash``: SHA-256 (16 hex digits) of the key as canonical JSON."""
    text = json.dumps(key, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# --- staleness: the one rule -------------------------------------------------------------------------------

_NOW: dict[tuple[str, str], str | None] = {}


def current_hash(rel: str, root: str | Path | None = None) -> str | None:
    """The hash of module ``rel`` (import path) as it is on disk now (None: it is gone); gdir's
    under ``root`` (default: this checkout).  Cached per process: a planner reads each module once."""
    memo = (str(root or ""), rel)
    if memo not in _NOW:
        if root is not None and rel.split("/")[0] == sources.PACKAGE:
            path = Path(root) / rel
        else:
            path = sources.source_file(rel)
        try:
            _NOW[memo] = source_hash(path.read_bytes()) if path is not None else None
        except (OSError, SyntaxError, ValueError):
            _NOW[memo] = None
    return _NOW[memo]


def forget_current() -> None:
    """Forget the cached hashes of the files (after an edit, in a long-lived process)."""
    _NOW.clear()


def _installed_version(dist: str) -> str | None:
    info = _metadata_index()[1]
    return info[dist][0] if dist in info else None


#: The one module every compute loads: a key without it was not observed.
DISPATCH = "gdir/compute.py"


def key_reason(key, cell_doc: dict, root: str | Path | None = None) -> str | None:
    """Why a recorded ``key`` is not the key of ``cell_doc`` with the code now (None: it is);
    gdir's modules read under ``root`` (default: this checkout)."""
    if not isinstance(key, dict) or key.get("version") != KEY_VERSION:
        return "no observed key of this version (computed by older code)"
    if key.get("cell") != cell_doc:
        return f"another cell record ({key.get('cell')})"
    modules = key.get("modules")
    if not isinstance(modules, dict) or DISPATCH not in modules:
        return f"its key records no compute ({DISPATCH})"
    for rel, recorded in modules.items():
        now = current_hash(rel, root)
        if now != recorded:
            return f"module {rel} {'is gone' if now is None else 'changed'}"
    for dist, version in key.get("distributions", {}).items():
        now = _installed_version(dist)
        if now != version:
            return f"{dist} {version} recorded, {now or 'not installed'} now"
    return None


def stale_reason(path: str | Path, cell, fidelity, root: str | Path | None = None) -> str | None:
    """Why the result at ``path`` must be computed for ``cell`` under ``fidelity`` (None: it is
    present and current), gdir's modules read under ``root`` (default: this checkout).  The one
    staleness rule (module docstring)."""
    from gdir.results import ResultError, load_result

    path = Path(path)
    if not path.exists():
        return "missing"
    try:
        doc = load_result(path, cell.id)
    except ResultError as exc:
        return f"unreadable: {exc}"
    return doc_reason(doc, cell, fidelity, root)


def doc_reason(doc: dict, cell, fidelity, root: str | Path | None = None) -> str | None:
    """:func:`stale_reason` of a loaded result document."""
    want = cell_part(cell, recorded_fidelity(cell, fidelity))
    prov = doc.get("provenance") or {}
    key = prov.get("key")
    why = key_reason(key, want, root)
    if why is None and prov.get("code_hash") != digest(key):
        return "its code_hash is not the digest of its key"
    return why


def recorded_fidelity(cell, fidelity) -> str:
    """The fidelity a result of ``cell`` records: the one asked for, or ``paper`` for an agent
    family without quirks (PPO)."""
    from gdir import registry

    return fidelity.name if registry.agent_family(cell.family).quirks else "paper"


# --- computing a cell in a process of its own -----------------------------------------------------------

#: Attempts when the sources change while a cell computes (each attempt reads them afresh).
ATTEMPTS = 3


def compute(cell, fidelity) -> dict:
    """The result document of ``cell`` (with provenance and its observed key), computed in a
    forked process that imports afresh what the cell runs.  :class:`ComputeFailed` with one line
    when the computation fails; the sources changing meanwhile is retried (:data:`ATTEMPTS`)."""
    last = None
    for _ in range(ATTEMPTS):
        try:
            return _fork_compute(cell.id, cell.runs, fidelity.name)
        except SourcesChanged as exc:
            last = exc
            forget_current()
    raise SourcesChanged(f"{last}; gave up after {ATTEMPTS} attempts")


_PREPARED: set[str] = set()
_REPOSITORY: dict = {}
"""The checkout's commit and state, read once by :func:`prepare` (gdir.provenance.repository)."""


def prepare(every_module: bool = False) -> None:
    """Work done once in this process and inherited by every compute process forked from it:
    the distributions' metadata, the plugins' packages watched, and with ``every_module`` (a
    process that computes many cells) every gdir module compiled, hashed and its imports read."""
    if "base" not in _PREPARED:
        _metadata_index()
        sources.watch_plugins()
        from gdir.provenance import repository

        _REPOSITORY.update(repository())
        _PREPARED.add("base")
    if every_module and "modules" not in _PREPARED:
        sources.prewarm()
        for data, _code in list(sources._code_cache.values()):
            try:
                source_hash(data)
                imported_tops(data)
            except (SyntaxError, ValueError):
                continue
        _PREPARED.add("modules")


def _fork_compute(cell_id: str, runs: int, fidelity_name: str) -> dict:
    prepare()
    sys.stdout.flush()
    sys.stderr.flush()
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the compute process
        os.close(read)
        status = 0
        try:
            payload = {"doc": _child(cell_id, runs, fidelity_name)}
        except BaseException as exc:  # noqa: BLE001 - everything goes back to the parent
            status = 1
            payload = {
                "error": str(exc) or type(exc).__name__,
                "kind": type(exc).__name__,
                "one_line": bool(getattr(exc, "one_line", False)) or isinstance(exc, SourcesChanged),
                "traceback": traceback.format_exc(),
            }
        try:
            data = json.dumps(payload).encode()
            with os.fdopen(write, "wb") as fh:
                fh.write(data)
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(status)
    os.close(write)
    try:
        with os.fdopen(read, "rb") as fh:
            data = fh.read()
        _, status = os.waitpid(pid, 0)
    except BaseException:
        try:
            os.kill(pid, 9)
            os.waitpid(pid, 0)
        except OSError:
            pass
        raise
    if not data:
        why = f"signal {os.WTERMSIG(status)}" if os.WIFSIGNALED(status) else f"exit {os.waitstatus_to_exitcode(status)}"
        raise ComputeFailed(f"{cell_id}: the compute process ended without a result ({why})")
    payload = json.loads(data)
    if "doc" in payload:
        return payload["doc"]
    if payload["kind"] == "SourcesChanged":
        raise SourcesChanged(payload["error"])
    if payload["kind"] == "KeyboardInterrupt":
        raise KeyboardInterrupt
    detail = "" if payload["one_line"] else payload["traceback"]
    raise ComputeFailed(f"{cell_id}: {payload['error']}", detail, payload["kind"])


def _child(cell_id: str, runs: int, fidelity_name: str) -> dict:
    """In the compute process: forget our modules, compute, observe what ran, key it."""
    sources.observe(True)
    sources.purge(keep=("gdir.key", "gdir.sources"))
    from gdir.cell import parse_cell
    from gdir.fidelity import Fidelity

    cell = parse_cell(cell_id, runs=runs)
    fidelity = Fidelity.parse(fidelity_name)
    from gdir.compute import compute_cell

    t0 = time.perf_counter()
    c0 = time.process_time()
    doc = compute_cell(cell, fidelity)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    ran = sources.loaded(exclude=EXEMPT)
    sources.check_unchanged(ran)
    key = make_key(ran, cell_part(cell, doc["fidelity"]))
    from gdir.provenance import provenance

    prov = provenance(wall, cpu, key, _REPOSITORY or None)
    prov.update(doc.pop("_timing", {}))
    prov["key"] = key
    prov["code_hash"] = digest(key)
    doc["provenance"] = prov
    return doc
