"""What Python actually compiled: the source bytes of every module of ours, recorded at import.

A result's key (:mod:`gdir.key`) is the code that computed it, observed: the modules that were
loaded while its cell computed, each with the bytes that were compiled.  That is only true if
the bytes are the ones this process ran, not the files on disk when the result is written, so
:func:`install` (called first thing by ``gdir/__init__.py``) puts an import hook in front of
``sys.meta_path``: its loader reads each module's source bytes once, records them, and compiles
exactly those bytes (no ``.pyc`` is read or written, so neither a timestamp nor a stale cache can
make the code that runs differ from the bytes recorded).

Which modules are recorded ("ours"):

- always ``gdir`` and its submodules, and the top-level packages :func:`watch` names (the
  packages of the entry points of gdir's plugin groups);
- while :func:`observe` is on (a compute process, :mod:`gdir.key`), also every module whose
  source file lies outside the standard library and the site-packages folders: a plugin's second
  top-level package, a helper module on ``PYTHONPATH``, a package installed editable (setuptools'
  editable finders are asked like Python's own path finder: the hook asks every finder after it
  and swaps in its loader when the module is a source file).

A module is keyed by its import path (``gdir/envs/maze.py``, ``byo_pkg/envs.py``), never by where
it lies, so a key is the same in every checkout.  :func:`loaded` lists the recorded modules now
in ``sys.modules`` with their bytes; :func:`purge` removes them (a compute process re-imports
what its cell needs, so that what it loads is exactly what the cell ran); :func:`changed`
names those whose file no longer holds the bytes compiled.

``gdir/__init__.py`` itself is first imported before the hook exists (it installs it), through
Python's own loader, which may have used a ``.pyc``.  :func:`install` reads its caller's code
object (the module code of ``gdir/__init__.py`` being executed) and compares it with the
compilation of the file's bytes read now: equal code objects mean these bytes are, as far as
execution can tell, what ran, and they are recorded; otherwise (the file changed after Python
read it, or a stale ``.pyc``) the module is marked unknown and a key that covers it raises
:class:`SourcesChanged`.  After :func:`purge` it is re-imported through the hook like any module.
"""

from __future__ import annotations

import ast
import hashlib
import importlib
import importlib.abc
import importlib.machinery
import os
import re
import sys
import sysconfig
from collections.abc import Iterable
from pathlib import Path

PACKAGE = "gdir"
#: The repository root: module paths are relative to it (``gdir/envs/maze.py``).
ROOT = Path(__file__).resolve().parent.parent

_compiled: dict[str, bytes] = {}
"""Module path (import path form) -> the source bytes this process compiled for it."""
_files: dict[str, Path] = {}
"""Module path -> the file its bytes were read from."""
_packages: set[str] = {PACKAGE}
"""Top-level packages whose modules the hook always records: gdir and the plugins' (:func:`watch`)."""
_unknown: dict[str, str] = {}
"""Module path -> why the bytes that ran are not known."""
_code_cache: dict[str, tuple[bytes, object]] = {}
"""Module path -> (bytes, code object): compiled once per process, reused when the bytes match
(a compute process forked from this one re-imports its modules without compiling them again)."""
_observing = False
"""Whether every module outside the standard library and site-packages is recorded too."""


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


def import_path(name: str, is_package: bool) -> str:
    """A module's key: ``gdir.envs`` -> ``gdir/envs/__init__.py``, ``byo_pkg.envs`` -> ``byo_pkg/envs.py``."""
    return name.replace(".", "/") + ("/__init__.py" if is_package else ".py")


def _third_party_roots() -> tuple[str, ...]:
    """Folders whose modules are not ours: the standard library and every site-packages folder."""
    paths = sysconfig.get_paths()
    roots = {paths.get(k) for k in ("stdlib", "platstdlib", "purelib", "platlib")}
    roots |= {p for p in sys.path if p.rstrip("/").endswith(("site-packages", "dist-packages"))}
    return tuple(sorted(os.path.realpath(r) + os.sep for r in roots if r))


_THIRD_PARTY = _third_party_roots()


def is_ours(name: str, origin: str | None) -> bool:
    """Whether module ``name`` (source file ``origin``) is recorded: a watched package's, or, while
    observing, any source file outside the standard library and site-packages."""
    top = name.split(".")[0]
    if top in _packages:
        return True
    if not _observing or not origin or not origin.endswith(".py") or not os.path.isabs(origin):
        return False  # a module object some package made up (torch.ops: "_ops.py"), not a file of ours
    if origin not in _OURS:
        _OURS[origin] = not os.path.realpath(origin).startswith(_THIRD_PARTY)
    return _OURS[origin]


_OURS: dict[str, bool] = {}
"""Source file -> whether it lies outside the standard library and site-packages (cached)."""


class _RecordingLoader(importlib.machinery.SourceFileLoader):
    """Compiles the bytes it reads, once, and records them; never reads or writes a ``.pyc``."""

    def get_code(self, fullname):
        path = self.get_filename(fullname)
        data = self.get_data(path)
        rel = import_path(fullname, self.is_package(fullname))
        cached = _code_cache.get(rel)
        if cached is not None and cached[0] == data:
            code = cached[1]
        else:
            code = self.source_to_code(data, path)
            _code_cache[rel] = (data, code)
        _files[rel] = Path(path)
        _compiled[rel] = data
        _unknown.pop(rel, None)
        return code


def watch(package: str) -> None:
    """Always record the modules of top-level ``package`` too (an environment plugin's).  Call
    before the package is imported; a module imported before is unknown until :func:`purge`."""
    package = package.split(".")[0]
    if package in _packages:
        return
    _packages.add(package)
    for name in list(sys.modules):
        if name == package or name.startswith(package + "."):
            mod = sys.modules[name]
            origin = getattr(getattr(mod, "__spec__", None), "origin", None)
            if origin and origin.endswith(".py"):
                rel = import_path(name, origin.endswith("__init__.py"))
                _unknown[rel] = "imported before the recording hook watched its package"


#: The entry-point groups through which plugins extend gdir.
PLUGIN_GROUPS = ("gdir.envs", "gdir.agents", "gdir.guides")


def watch_plugins(groups: Iterable[str] = PLUGIN_GROUPS) -> None:
    """:func:`watch` the top-level package of every entry point of gdir's plugin groups."""
    from importlib.metadata import entry_points

    for group in groups:
        for ep in entry_points(group=group):
            watch(ep.value.partition(":")[0].strip())


class _Finder(importlib.abc.MetaPathFinder):
    """Finds a module as the finders after it would, and records it when it is ours (:func:`is_ours`)."""

    def find_spec(self, fullname, path, target=None):
        top = fullname.split(".")[0]
        if top not in _packages and not _observing:
            return None
        spec = None
        for finder in sys.meta_path:
            if finder is self or isinstance(finder, _Finder) or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(fullname, path, target)
            if spec is not None:
                break
        if spec is None or not isinstance(spec.loader, importlib.machinery.SourceFileLoader):
            return spec
        if isinstance(spec.loader, _RecordingLoader) or not is_ours(fullname, spec.origin):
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
        _files[rel] = ROOT / rel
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


def observe(on: bool = True) -> None:
    """Record every module of ours while ``on`` (a compute process; :mod:`gdir.key`)."""
    global _observing
    _observing = on


def _origin(module) -> str | None:
    spec = getattr(module, "__spec__", None)
    origin = getattr(spec, "origin", None) or getattr(module, "__file__", None)
    return origin if isinstance(origin, str) else None


def _is_package(module) -> bool:
    return hasattr(module, "__path__")


def ours_loaded() -> dict[str, str]:
    """Module name -> import path of every module of ours now in ``sys.modules``."""
    out = {}
    main = sys.modules.get("__main__")
    for name, module in list(sys.modules.items()):
        if name.startswith("__") or module is None or module is main:
            continue  # the script itself, under its aliases (__main__, multiprocessing's __mp_main__)
        if is_ours(name, _origin(module)) or name.split(".")[0] in _packages:
            out[name] = import_path(name, _is_package(module))
    return out


def purge(keep: Iterable[str] = ()) -> None:
    """Remove every module of ours from ``sys.modules`` but ``keep`` (module names) and this one,
    so that what is imported next is read, recorded and run afresh."""
    keep = {*keep, __name__}
    for name in ours_loaded():
        if name not in keep:
            del sys.modules[name]


def loaded(exclude: Iterable[str] = ()) -> dict[str, bytes]:
    """Import path -> the bytes compiled, for every module of ours in ``sys.modules`` but
    ``exclude`` (import paths); :class:`SourcesChanged` naming any whose bytes are unknown."""
    exclude = set(exclude)
    out, unknown = {}, []
    for name, rel in sorted(ours_loaded().items(), key=lambda kv: kv[1]):
        if rel in exclude or rel == _SELF:
            continue
        if rel in _compiled and rel not in _unknown:
            out[rel] = _compiled[rel]
        elif _origin(sys.modules.get(name)) and str(_origin(sys.modules.get(name))).endswith(".py"):
            unknown.append(f"{rel} ({_unknown.get(rel, 'loaded by another loader than the recording hook')})")
    if unknown:
        raise SourcesChanged(f"the code that ran is unknown: {', '.join(unknown)}")
    return out


def source_file(rel: str) -> Path | None:
    """Where module ``rel`` (import path) lies now, found as an import would find it, without
    running it: gdir's under this checkout, another's through ``sys.meta_path``'s finders."""
    if rel.split("/")[0] == PACKAGE:
        return ROOT / rel
    parts = module_name(rel).split(".")
    search = None
    spec = None
    for i in range(len(parts)):
        fullname = ".".join(parts[: i + 1])
        spec = None
        for finder in sys.meta_path:
            if isinstance(finder, _Finder) or not hasattr(finder, "find_spec"):
                continue
            try:
                spec = finder.find_spec(fullname, search)
            except (ImportError, ValueError):
                spec = None
            if spec is not None:
                break
        if spec is None:
            return None
        search = spec.submodule_search_locations
    return Path(spec.origin) if spec is not None and spec.origin else None


def changed(modules: dict[str, bytes]) -> list[str]:
    """Those of ``modules`` (import path -> bytes compiled) whose file on disk holds other bytes."""
    out = []
    for rel, data in modules.items():
        path = _files.get(rel) or source_file(rel)
        try:
            same = path is not None and path.read_bytes() == data
        except OSError:
            same = False
        if not same:
            out.append(rel)
    return out


def check_unchanged(modules: dict[str, bytes]) -> None:
    """Raise :class:`SourcesChanged` naming every module of ``modules`` whose file changed."""
    bad = changed(modules)
    if bad:
        raise SourcesChanged(
            f"sources changed while the cell computed: {', '.join(bad)}"
            " (the result of the code that ran would be stale; not written)"
        )


def prewarm(root: str | Path | None = None) -> None:
    """Compile every ``gdir`` module under ``root`` once (not run), so that the compute
    processes forked from this one re-import them without compiling (:data:`_code_cache`)."""
    base = Path(root) if root is not None else ROOT
    for path in sorted((base / PACKAGE).rglob("*.py")):
        rel = path.relative_to(base).as_posix()
        if rel in _code_cache:
            continue
        try:
            data = path.read_bytes()
            _code_cache[rel] = (data, compile(data, str(path), "exec", dont_inherit=True))
        except (OSError, SyntaxError, ValueError):
            continue


def _digest(items: Iterable[tuple[str, bytes]]) -> str:
    h = hashlib.sha256()
    for rel, data in items:
        h.update(rel.encode())
        h.update(b"\0")
        h.update(data)
    return h.hexdigest()[:16]


def hash_files(modules: Iterable[str], root: str | Path | None = None) -> str:
    """The content hash of files ``modules`` (paths under ``root``, default this checkout), for
    the derived outputs' code records (path + NUL + bytes, 16 hex)."""
    base = Path(root) if root is not None else ROOT
    return _digest((rel, (base / rel).read_bytes()) for rel in modules)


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
