"""What Python actually compiled: the source bytes of every ``gdir`` module, recorded at import.

A result says which code computed it (``provenance.code_hash``).  That is only true if the hash
is taken from the code this process runs, not from the files on disk when the result is
written: a module edited while a cell computes (or in a long-lived process, between two cells)
would otherwise be recorded as the code that ran.  So :func:`install` (called first thing by
``gdir/__init__.py``) puts an import hook in front of ``sys.meta_path`` for the ``gdir.*``
modules: its loader reads each module's source bytes once, records them, and compiles exactly
those bytes (no ``.pyc`` is read or written, so neither a timestamp nor a stale cache can make
the code that runs differ from the bytes recorded).

- :func:`compiled_code_hash` is a cell's code hash over the recorded bytes of the cell's
  modules (:func:`gdir.cell.cell_modules`), importing any not yet imported first: the hash of
  the code this process computes the cell with.
- :func:`disk_code_hash` is the same hash over the files as they are on disk now (what the
  workflow plans with; ``gdir.cell.code_hash``).  For unchanged files both are equal, and equal
  to the definition results have always recorded: sha256 over ``path + NUL + bytes`` of each
  module in order, first 16 hex digits.
- :func:`check_unchanged` raises :class:`SourcesChanged` (one line naming the files) when a
  module's file on disk no longer holds the bytes this process compiled.

``gdir/__init__.py`` itself runs before the hook exists (it installs it), through Python's own
loader, which may have used a ``.pyc``.  :func:`install` reads its caller's code object (the
module code of ``gdir/__init__.py`` being executed) and compares it with the compilation of the
file's bytes read now: equal code objects (same bytecode, constants, names, line table, nested
code) mean these bytes are, as far as execution can tell, what ran, and they are recorded;
otherwise (the file changed after Python read it, or a stale ``.pyc``) the module is marked
unknown and every hash that covers it raises :class:`SourcesChanged`.  ``gdir/sources.py`` (this
file, imported by ``gdir/__init__.py`` before the hook) is recorded the same way from its own
module code object; it is plumbing, in no cell's module list.

:func:`import_closure` is the static counterpart for derived outputs (claims, robustness,
frame, figures): every ``gdir`` module reachable from some modules through ``import``
statements anywhere in their source (functions' lazy imports included) or named by a string
constant (the registry's ``importlib`` imports of ``"gdir.envs.maze"``), found with :mod:`ast`;
:func:`package_data` adds the data files of its packages (templates, the claims' sentences).
"""

from __future__ import annotations

import ast
import hashlib
import importlib
import importlib.abc
import importlib.machinery
import re
import sys
from collections.abc import Iterable
from pathlib import Path

PACKAGE = "gdir"
#: The repository root: module paths are relative to it (``gdir/envs/maze.py``).
ROOT = Path(__file__).resolve().parent.parent

_compiled: dict[str, bytes] = {}
"""Repository-relative path -> the source bytes this process compiled for it."""
_files: dict[str, Path] = {}
"""Module path -> its file, for the modules of watched packages outside the checkout."""
_packages: set[str] = {PACKAGE}
"""Top-level packages whose modules the hook records: gdir, and the packages of environment
plugins (:func:`watch`, called by :mod:`gdir.registry` before it loads a plugin)."""
_unknown: dict[str, str] = {}
"""Repository-relative path -> why the bytes that ran are not known."""


class SourcesChanged(RuntimeError):
    """A module's file on disk differs from the bytes this process compiled (or they are unknown)."""


def _rel(path: str | Path) -> str:
    p = Path(path).resolve()
    try:
        return p.relative_to(ROOT).as_posix()
    except ValueError:
        return p.as_posix()


def module_name(rel: str) -> str:
    """``gdir/envs/__init__.py`` -> ``gdir.envs``; ``gdir/envs/maze.py`` -> ``gdir.envs.maze``."""
    parts = rel.removesuffix(".py").split("/")
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def module_path(name: str) -> str:
    """The repository-relative source path of a ``gdir`` module name (package or module)."""
    rel = name.replace(".", "/")
    return f"{rel}/__init__.py" if (ROOT / rel).is_dir() else f"{rel}.py"


class _RecordingLoader(importlib.machinery.SourceFileLoader):
    """Compiles the bytes it reads, once, and records them; never reads or writes a ``.pyc``."""

    def get_code(self, fullname):
        path = self.get_filename(fullname)
        data = self.get_data(path)
        code = self.source_to_code(data, path)
        rel = _rel(path)
        if fullname.split(".")[0] != PACKAGE:  # a plugin's module: keyed by its import path
            rel = fullname.replace(".", "/") + ("/__init__.py" if self.is_package(fullname) else ".py")
            _files[rel] = Path(path)
        _compiled[rel] = data
        _unknown.pop(rel, None)
        return code


def watch(package: str) -> None:
    """Record the modules of top-level ``package`` too (an environment plugin's), keyed by their
    import path (``byo_pkg/envs.py``), so that a cell of a plugin's environment hashes the bytes
    that ran.  Call before the package is imported; a module imported before is unknown."""
    package = package.split(".")[0]
    if package in _packages:
        return
    _packages.add(package)
    for name in list(sys.modules):
        if name == package or name.startswith(package + "."):
            mod = sys.modules[name]
            origin = getattr(getattr(mod, "__spec__", None), "origin", None)
            if origin and origin.endswith(".py"):
                rel = name.replace(".", "/") + ("/__init__.py" if origin.endswith("__init__.py") else ".py")
                _unknown[rel] = "imported before the recording hook watched its package"


def watch_plugins(group: str = "gdir.envs") -> None:
    """:func:`watch` the package of every entry point of ``group`` (the environment plugins), so
    that a plugin's modules are recorded when the registry first imports them.  Called by the
    command line before it parses a cell id; the registry itself stays out of it (it is part of
    every cell's code hash)."""
    from importlib.metadata import entry_points

    for ep in entry_points(group=group):
        watch(ep.value.partition(":")[0].strip())


class _Finder(importlib.abc.MetaPathFinder):
    """Finds ``gdir.*`` modules (and those of watched packages) as Python's path finder would,
    loaded by :class:`_RecordingLoader`."""

    def find_spec(self, fullname, path, target=None):
        top = fullname.split(".")[0]
        if not fullname.startswith(PACKAGE + ".") and (top == PACKAGE or top not in _packages):
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or type(spec.loader) is not importlib.machinery.SourceFileLoader:
            return spec
        spec.loader = _RecordingLoader(fullname, spec.origin)
        return spec


def _adopt(rel: str, running) -> None:
    """Record ``rel``'s bytes on disk if they compile to ``running`` (the code object that ran)."""
    try:
        data = (ROOT / rel).read_bytes()
        same = compile(data, str(ROOT / rel), "exec", dont_inherit=True) == running
    except (OSError, SyntaxError, ValueError) as exc:
        same, data = False, None
        _unknown[rel] = f"unreadable ({exc})"
    if same:
        _compiled[rel] = data
        _unknown.pop(rel, None)
    else:
        _unknown.setdefault(rel, "changed after Python read it (or a stale .pyc)")


def installed() -> bool:
    return any(isinstance(f, _Finder) for f in sys.meta_path)


def install() -> None:
    """Put the recording hook first on ``sys.meta_path`` (once); adopt ``gdir/__init__.py``.

    Called at module level by ``gdir/__init__.py``: the caller's frame holds the code object
    that Python's own loader produced for it (see the module docstring).
    """
    if installed():
        return
    sys.meta_path.insert(0, _Finder())
    caller = sys._getframe(1)
    if caller.f_globals.get("__name__") == PACKAGE and caller.f_code.co_name == "<module>":
        _adopt(module_path(PACKAGE), caller.f_code)
    else:
        _unknown[module_path(PACKAGE)] = "imported before the recording hook"
    for name in list(sys.modules):
        rel = module_path(name) if name.startswith(PACKAGE + ".") else None
        if rel and rel not in _compiled and rel != _SELF:
            _unknown[rel] = "imported before the recording hook"


_SELF = _rel(__file__)
_adopt(_SELF, sys._getframe(0).f_code)


def compiled_bytes(rel: str) -> bytes:
    """The bytes this process compiled for module ``rel``, importing it first if need be."""
    if rel not in _compiled and rel not in _unknown:
        if not installed():
            raise SourcesChanged(f"{rel}: the recording import hook is not installed (gdir.sources.install)")
        importlib.import_module(module_name(rel))
        if rel not in _compiled and rel not in _unknown:
            _unknown[rel] = "loaded by another loader than the recording hook"
    if rel in _unknown:
        raise SourcesChanged(f"the code that ran is unknown: {rel} ({_unknown[rel]})")
    return _compiled[rel]


def _digest(items: Iterable[tuple[str, bytes]]) -> str:
    h = hashlib.sha256()
    for rel, data in items:
        h.update(rel.encode())
        h.update(b"\0")
        h.update(data)
    return h.hexdigest()[:16]


def hash_compiled(modules: Iterable[str]) -> str:
    """The code hash of ``modules`` (repository-relative paths) over the bytes this process compiled."""
    return _digest((rel, compiled_bytes(rel)) for rel in modules)


def _file(rel: str, base: Path) -> Path:
    """The file of module path ``rel``: under ``base``, else a watched plugin's (where it was
    imported from, or where it would be)."""
    path = base / rel
    if path.exists() or rel.split("/")[0] == PACKAGE:
        return path
    if rel in _files:
        return _files[rel]
    from importlib.util import find_spec

    spec = find_spec(module_name(rel))
    return Path(spec.origin) if spec is not None and spec.origin else path


def hash_files(modules: Iterable[str], root: str | Path | None = None) -> str:
    """The code hash of ``modules`` over the files under ``root`` (default: this checkout) now;
    a plugin's modules (outside the checkout) where Python finds them."""
    base = Path(root) if root is not None else ROOT
    return _digest((rel, _file(rel, base).read_bytes()) for rel in modules)


def compiled_code_hash(cell) -> str:
    """A cell's code hash over the bytes this process compiled (imports its modules first)."""
    from gdir.cell import cell_modules

    return hash_compiled(cell_modules(cell))


def disk_code_hash(cell, root: str | Path | None = None) -> str:
    """A cell's code hash over its modules' files on disk now (the workflow plans with it)."""
    from gdir.cell import cell_modules

    return hash_files(cell_modules(cell), root)


def changed(modules: Iterable[str]) -> list[str]:
    """Those of ``modules`` whose file on disk differs from the bytes compiled (or is unreadable)."""
    out = []
    for rel in modules:
        try:
            same = _file(rel, ROOT).read_bytes() == compiled_bytes(rel)
        except (OSError, SourcesChanged):
            same = False
        if not same:
            out.append(rel)
    return out


def check_unchanged(modules: Iterable[str]) -> None:
    """Raise :class:`SourcesChanged` naming every module of ``modules`` whose file changed."""
    bad = changed(modules)
    if bad:
        raise SourcesChanged(
            f"sources changed since this process imported them: {', '.join(bad)}"
            " (the result of the code that ran would be stale; not written)"
        )


# --- the static import graph (derived outputs' code inputs) -----------------------------------


#: A string that names a gdir module, as dynamic imports do (``"gdir.envs.maze"``,
#: ``"gdir.envs.classic_family:FAMILIES"``, the registry's lazy records).
_MODULE_STRING = re.compile(r"(gdir(?:\.[A-Za-z_][A-Za-z0-9_]*)+)(?::[A-Za-z_][A-Za-z0-9_.]*)?")


def _import_names(nodes, package: str) -> set[str]:
    found: set[str] = set()
    for top in nodes:
        for node in ast.walk(top):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                m = _MODULE_STRING.fullmatch(node.value)
                if m:
                    found.add(m.group(1))  # importlib.import_module of a named module
            elif isinstance(node, ast.Import):
                found.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - node.level + 1]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                found.add(mod)
                found.update(f"{mod}.{a.name}" for a in node.names)  # `from gdir import experiments`
    return {m for m in found if m == PACKAGE or m.startswith(PACKAGE + ".")}


def _imports(rel: str, root: Path, functions: tuple[str, ...] | None = None) -> set[str]:
    """``gdir`` module names imported anywhere in ``rel`` (function bodies included); with
    ``functions``, only at module level and in those top-level functions' bodies."""
    tree = ast.parse((root / rel).read_bytes(), filename=rel)
    package = module_name(rel) if rel.endswith("__init__.py") else module_name(rel).rpartition(".")[0]
    if functions is None:
        return _import_names([tree], package)
    defs = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)
    nodes = [n for n in tree.body if not isinstance(n, defs)]
    named = {n.name: n for n in tree.body if isinstance(n, defs)}
    missing = [f for f in functions if f not in named]
    if missing:
        raise ValueError(f"{rel}: no top-level function {', '.join(missing)}")
    return _import_names(nodes + [named[f] for f in functions], package)


def _existing(name: str, root: Path) -> str | None:
    rel = name.replace(".", "/")
    for cand in (f"{rel}/__init__.py", f"{rel}.py"):
        if (root / cand).is_file():
            return cand
    return None


def import_closure(modules: Iterable[str], root: str | Path | None = None) -> tuple[str, ...]:
    """Every ``gdir`` module (repository-relative path, sorted) that importing ``modules``
    (dotted names) can execute: their imports, transitively, and each one's parent packages.

    An entry ``module:f,g`` stands for running functions ``f`` and ``g`` of ``module``: its
    module-level imports and those in the two functions' bodies are followed, not the ones in
    its other functions (``gdir.cli:main,cmd_frame`` is ``gdir frame``).
    """
    base = Path(root) if root is not None else ROOT
    modules = list(modules)
    todo, seen = [], set()
    for entry in modules:
        name, _, functions = entry.partition(":")
        if not functions:
            todo.append(name)
            continue
        rel = _existing(name, base)
        if rel is None:
            raise ValueError(f"no module {name!r} under {base}")
        parts = name.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)))  # its parent packages
        seen.add(rel)
        todo.extend(_imports(rel, base, tuple(functions.split(","))))
    while todo:
        name = todo.pop()
        parts = name.split(".")
        for i in range(1, len(parts) + 1):  # importing a.b.c runs a/__init__ and a/b/__init__
            rel = _existing(".".join(parts[:i]), base)
            if rel is None:
                if i == len(parts) and name in modules:
                    raise ValueError(f"no module {name!r} under {base}")
                continue
            if rel not in seen:
                seen.add(rel)
                todo.extend(_imports(rel, base))
    return tuple(sorted(seen))


def package_data(closure: Iterable[str], root: str | Path | None = None) -> tuple[str, ...]:
    """The data files of the packages in ``closure`` (repository-relative, sorted): every file
    in a package's folder, or a plain folder below it, that is not Python source or bytecode
    (``gdir/claims/sentences.tsv``, ``gdir/tables/templates/*.j2``): a module may read them."""
    base = Path(root) if root is not None else ROOT
    out: set[str] = set()
    for rel in closure:
        if not rel.endswith("/__init__.py"):
            continue
        todo = [base / rel.removesuffix("/__init__.py")]
        while todo:
            folder = todo.pop()
            for p in folder.iterdir():
                if p.is_dir():
                    if p.name != "__pycache__" and not (p / "__init__.py").exists():
                        todo.append(p)  # a subpackage's files are its own
                elif p.suffix not in (".py", ".pyc") and not p.name.startswith("."):
                    out.add(p.relative_to(base).as_posix())
    return tuple(sorted(out))


def closure_hash(modules: Iterable[str], root: str | Path | None = None) -> str:
    """The content hash of :func:`import_closure` of ``modules`` and its packages' data files
    (path + NUL + bytes, 16 hex)."""
    closure = import_closure(modules, root)
    return hash_files(sorted({*closure, *package_data(closure, root)}), root)
