"""One place for what an environment family, an agent and an agent family are.

Every module that needs to know which environments exist, what they are called, in which order
the paper lists them, which agents apply to them or which agent is whose GDIR twin asks this
registry; nothing else keeps a list.  The records are data (frozen dataclasses), declared once,
next to the code they describe:

- an :class:`EnvFamily` in its environment module (``gdir/envs/maze.py``, ``hanoi.py``,
  ``nim.py``; the classic-control families in ``gdir/envs/classic_family.py``);
- an :class:`AgentSpec` and its :class:`AgentFamily` in the agent modules
  (``gdir/agents/tabular.py``, ``go_explore.py``; PPO in ``gdir/agents/ppo_family.py``).

A user's package registers more environments through the entry-point group ``gdir.envs``
(``[project.entry-points."gdir.envs"]`` in its ``pyproject.toml``, value ``"pkg.module:func"``
or ``"pkg.module"``): the entry point is loaded the first time a lookup meets a name that no
registered record knows, so listing or running the paper's environments never imports a
plugin.  Callables in a record (``parse``, ``build``, ...) may be given as ``"module:attr"``
strings, imported on first use, the way gymnasium's ``EnvSpec.entry_point`` works.

A lookup of an unknown name fails with :class:`RegistryError` (an unknown env id with
:class:`EnvIdError`): one line, the closest valid names, never a default.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

#: Entry-point group of environment plugins.
ENTRY_POINT_GROUP = "gdir.envs"
#: Environment kinds: the cell grammar and the agents' ``applies_to`` use them.
KINDS = ("discrete", "continuous")
#: Where the paper's records are declared.  A lookup imports only the module that declares the
#: name it looks up, so that a cell's computation imports the modules of its own families and no
#: other (``tests/test_sources.py``).  An env id begins with its family's name (``walled-maze``
#: for ``walled-maze-10``); an agent key ending in ``-`` is the prefix of a parametrised agent.
BUILTIN_ENVS = {
    "unwalled-maze": "gdir.envs.maze",
    "walled-maze": "gdir.envs.maze",
    "hanoi": "gdir.envs.hanoi",
    "nim": "gdir.envs.nim",
    "cartpole": "gdir.envs.classic_family",
    "mountaincar": "gdir.envs.classic_family",
}
BUILTIN_AGENT_FAMILIES = {
    "tabular": "gdir.agents.tabular",
    "go-explore": "gdir.agents.go_explore",
    "ppo": "gdir.agents.ppo_family",
}
BUILTIN_AGENTS = {
    "gdir.agents.tabular": ("random", "td-train", "td-test", "q-train", "q-test"),
    "gdir.agents.go_explore": (
        "go-explore",
        "go-explore-gdir",
        "go-explore-count",
        "go-explore-count-gdir",
        "explore-count",
        "explore-count-gdir",
        "explore-count-random-",
    ),
    "gdir.agents.ppo_family": ("ppo-discrete", "ppo-continuous"),
}
#: The shared code of Algorithm 4 (the evaluation protocol and the cell grammar): part of the
#: code hash of every cell whose agent family runs it (tabular and Go-Explore; not PPO).
ALGORITHM4_MODULES = (
    "gdir/__init__.py",
    "gdir/rng.py",
    "gdir/fidelity.py",
    "gdir/intrinsic.py",
    "gdir/evaluate.py",
    "gdir/summary.py",
    "gdir/cell.py",
    "gdir/registry.py",
    "gdir/envs/__init__.py",
    "gdir/envs/base.py",
)
#: An env id is a path component of ``results/``: lowercase letters, digits, hyphens.
ENV_ID = re.compile(r"[a-z0-9]+(?:-[a-z0-9]+)*")


class RegistryError(ValueError):
    """An unknown or duplicate name; the message is one line with the closest valid names."""


class EnvIdError(ValueError):
    """An env id that no registered family knows, or one that a family rejects (a size out of range)."""


def resolve(ref):
    """A callable given as itself or as a ``"module:attr"`` string (imported now)."""
    if ref is None or callable(ref):
        return ref
    if not isinstance(ref, str) or ":" not in ref:
        raise RegistryError(f"not a callable or 'module:attr' string: {ref!r}")
    module, _, attr = ref.partition(":")
    obj = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


def _call(ref, *args):
    return resolve(ref)(*args)


def module_path(module: str) -> str:
    """The path of a module below its import root: ``gdir.envs.maze`` -> ``gdir/envs/maze.py``.

    The form of :func:`gdir.cell.cell_modules` (a package module gives ``.../__init__.py``); a
    string that already ends in ``.py`` is returned as it is.
    """
    if module.endswith(".py"):
        return module
    spec = importlib.util.find_spec(module)
    if spec is not None and spec.submodule_search_locations is not None:
        return module.replace(".", "/") + "/__init__.py"
    return module.replace(".", "/") + ".py"


def source_file(path: str):
    """The file of a module path (``byo_pkg/envs.py``) on ``sys.path``, without importing it."""
    from pathlib import Path

    module = path.removesuffix(".py").removesuffix("/__init__").replace("/", ".")
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        raise RegistryError(f"module {module!r} (of {path!r}) is not importable")
    return Path(spec.origin)


# --- records ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class InstanceSuffix:
    """What an env id's instance suffix ``-{letter}S`` varies (the robustness study).

    Instance 1 is the plain id (the paper's own); ``S >= 2`` names another.
    """

    letter: str
    """One lowercase letter: ``l`` (layout), ``s`` (start state), ..."""
    varies: str
    """What instance S changes, in words (rendered in documentation and listings)."""
    check_reachable: bool = False
    """Skip instances whose goal cannot be reached from the start (breadth first search over the
    environment's graph): for drawn layouts that can wall the goal in."""


@dataclass(frozen=True)
class EnvFamily:
    """An environment family of the cell grammar: its ids, how to build one, how to name it.

    ``parse(env_id)`` returns the id's parameters (a tuple) when the id is of this family, None
    when it is not, and raises :class:`EnvIdError` (naming the id) when it is of this family but
    invalid.  ``build(params, instance)`` returns a new environment (the contract of
    :mod:`gdir.envs.base`).  Either may be a ``"module:attr"`` string.
    """

    name: str
    """Family name, e.g. ``walled-maze``: the frame's ``env_family``."""
    pattern: str
    """The id grammar in words, e.g. ``walled-maze-N`` or ``cartpole-G[r]`` (without the suffix)."""
    parse: Callable[[str], tuple | None] | str
    """``env_id -> params | None``; raises :class:`EnvIdError` for an invalid id of the family."""
    build: Callable[[tuple, int], Any] | str
    """``(params, instance) -> environment``; instance 1 is the plain id."""
    kind: str
    """``discrete`` (a :class:`gdir.envs.base.Graph`) or ``continuous``."""
    label: str
    """The family's name in the paper's words: ``Walled Maze``, ``Towers of Hanoi``."""
    gdir: str
    """The goal-directed intrinsic reward (GDIR) of the family, in words (Tables 6 and 7)."""
    modules: tuple[str, ...]
    """The modules (``gdir/envs/maze.py`` or ``gdir.envs.maze``) an environment of the family runs:
    with the agent's and the shared evaluation code they make a cell's code hash."""
    order: int | None = None
    """Position in the paper's environment order (Tables 8-38); None: after the paper's, by name."""
    instance: InstanceSuffix | None = None
    """The instance suffix, or None: one instance (fixed structure and start)."""
    instance_modules: tuple[str, ...] = ()
    """Modules that only instances S >= 2 run (added to those cells' code hash)."""
    env_label: Callable[[tuple], str] | str | None = None
    """``params -> str``: an environment's name in figures (``Walled Maze 100x100``); default:
    the label and the id's parameters."""
    env_title: Callable[[tuple], str] | str | None = None
    """``params -> str``: an environment's name in a table caption (``Towers of Hanoi with 3
    disks``); default: :attr:`env_label`."""
    fields: Callable[[tuple], dict] | str | None = None
    """``params -> {"size": int | None, "repeated": bool}``: the frame's columns; default none."""
    sort_key: Callable[[tuple], tuple] | str | None = None
    """``params -> tuple``: order within the family (default: the params)."""
    info: Callable[[Any], Any] | str | None = None
    """``environment -> EnvInfo`` (Table-6-style metadata); default: the environment's ``info()``."""
    examples: tuple[str, ...] = ()
    """Env ids of the family (the paper's), offered as close matches and used in listings."""
    source: str = ""
    """Where the record was registered (``builtin`` or the entry point); filled in by register."""

    def __post_init__(self) -> None:
        if not re.fullmatch(r"[a-z0-9]+(?:-[a-z0-9]+)*", self.name):
            raise RegistryError(f"env family name {self.name!r}: lowercase letters, digits and hyphens")
        if self.kind not in KINDS:
            raise RegistryError(f"env family {self.name!r}: kind {self.kind!r}; valid: {', '.join(KINDS)}")
        if self.instance is not None and not re.fullmatch(r"[a-z]", self.instance.letter):
            raise RegistryError(f"env family {self.name!r}: instance letter must be one lowercase letter")

    @property
    def full_pattern(self) -> str:
        """The id grammar with the instance suffix: ``unwalled-maze-N[-lS]``."""
        return self.pattern + (f"[-{self.instance.letter}S]" if self.instance else "")

    @property
    def grammar_module(self) -> str:
        """The module that declares the family's grammar (where :attr:`parse` lives), as a path."""
        if isinstance(self.parse, str):
            return module_path(self.parse.partition(":")[0])
        return module_path(self.parse.__module__)

    def parse_id(self, env_id: str) -> tuple | None:
        return _call(self.parse, env_id)

    def make(self, params: tuple, instance: int = 1):
        return _call(self.build, params, instance)

    def label_of(self, params: tuple) -> str:
        if self.env_label is None:
            return " ".join([self.label, *(str(p) for p in params)])
        return _call(self.env_label, params)

    def title_of(self, params: tuple) -> str:
        if self.env_title is None:
            return self.label_of(params)
        return _call(self.env_title, params)

    def fields_of(self, params: tuple) -> dict:
        out = {"size": None, "repeated": False}
        if self.fields is not None:
            out.update(_call(self.fields, params))
        return out

    def sort_of(self, params: tuple) -> tuple:
        return tuple(params) if self.sort_key is None else tuple(_call(self.sort_key, params))


@dataclass(frozen=True)
class AgentFamily:
    """An agent family: the protocol and the code its cells run (the code hash)."""

    name: str
    """``tabular``, ``go-explore`` or ``ppo``."""
    label: str
    """In words: ``Tabular``, ``Go-Explore``, ``PPO``."""
    modules: tuple[str, ...]
    """The family's own modules (module paths or dotted names)."""
    common: tuple[str, ...]
    """The shared evaluation code its cells run (Algorithm 4, the summary, ...)."""
    grammar: bool = True
    """Whether the cells' code hash covers the module that declares the env family (its parse and
    build).  False for PPO: those sets hash only the PPO protocol, the environment and the
    summary, so that hours of CPU are not thrown away for an edit that cannot change them."""
    order: int = 0
    source: str = ""


@dataclass(frozen=True)
class AgentSpec:
    """An agent of the cell grammar: its family, its names, its colour and its twins."""

    name: str
    """Agent id (``explore-count-gdir``), or for a parametrised agent the id pattern in words
    (``explore-count-random-R``)."""
    family: str
    """The :class:`AgentFamily` name."""
    label: str
    """The paper's row label (``Go-Explore-Count GDIR``, ``PPO (Discretized State)``); for a
    parametrised agent a format string over its parameters (``Explore-Count random [-{R},0]``)."""
    colour: str
    """Matplotlib colour of the agent in every figure; a GDIR agent shares its twin's hue."""
    order: int
    """Position in the paper's agent order (the rows of Tables 8-19, then the rest)."""
    applies_to: tuple[str, ...] = KINDS
    """The environment kinds the agent runs on."""
    replay: bool = False
    """Whether hippocampal replay is available (the cell may be ``replay`` or ``no-replay``)."""
    gdir: bool = False
    """Whether the agent uses the goal-directed intrinsic reward."""
    base: str | None = None
    """The agent this one varies: a GDIR agent's twin without GDIR, the random-range agent's
    Explore-Count; None: the agent itself."""
    short_label: str | None = None
    """The legend label in figures where it differs from :attr:`label`."""
    accent: str | None = None
    """A colour of its own where the agent is drawn beside its twin (the maze paths)."""
    make: Callable[[Any, Any], Any] | str | None = None
    """``(cell, fidelity) -> agent`` for Algorithm 4 (:func:`gdir.evaluate.run_episodes`); None
    for an agent with a protocol of its own (PPO, :func:`gdir.compute.compute_cell`)."""
    train_first: bool = False
    """Test runs: the cell first runs its Train runs (epsilon 1), then the counted runs (epsilon 0)."""
    pattern: str | None = None
    """A regular expression with named groups for a parametrised agent (``R``), else None."""
    max_trials: int | None = None
    """Trials 0..max_trials-1 only (the random-range ablation), or None."""
    source: str = ""

    def __post_init__(self) -> None:
        bad = [k for k in self.applies_to if k not in KINDS]
        if bad:
            raise RegistryError(f"agent {self.name!r}: applies_to {bad}; valid: {', '.join(KINDS)}")

    @property
    def gdir_twin(self) -> str | None:
        """For a GDIR agent: the same agent without GDIR."""
        return self.base if self.gdir else None


# --- the registry ------------------------------------------------------------------------------

_ENVS: dict[str, EnvFamily] = {}
_AGENT_FAMILIES: dict[str, AgentFamily] = {}
_AGENTS: dict[str, AgentSpec] = {}
_STATE: dict = {"builtin": False, "plugins": False, "loading": None}
_IMPORTED: set[str] = set()
_LOADED_PLUGINS: set[str] = set()


def _import(module: str) -> None:
    """Import a builtin module that declares records (once), its records marked ``builtin``."""
    if module in _IMPORTED:
        return
    _IMPORTED.add(module)
    before, _STATE["loading"] = _STATE["loading"], "builtin"
    try:
        importlib.import_module(module)
    finally:
        _STATE["loading"] = before


def _load_builtin() -> None:
    """Import every builtin module that declares records (listings; never on a cell's path)."""
    if _STATE["builtin"]:
        return
    _STATE["builtin"] = True
    for module in dict.fromkeys([*BUILTIN_ENVS.values(), *BUILTIN_AGENT_FAMILIES.values(), *BUILTIN_AGENTS]):
        _import(module)


def _prefixes(name: str, key: str) -> bool:
    """Whether family (or entry point) name ``key`` begins the id ``name`` at a hyphen."""
    return name == key or name.startswith(key + "-")


def _import_env_modules(env_id: str) -> None:
    for name, module in BUILTIN_ENVS.items():
        if _prefixes(env_id, name):
            _import(module)


def _import_agent_module(name: str) -> None:
    for module, names in BUILTIN_AGENTS.items():
        if any(name == n or (n.endswith("-") and name.startswith(n)) for n in names):
            _import(module)


@lru_cache(maxsize=1)
def _entry_points() -> tuple:
    from importlib.metadata import entry_points

    return tuple(sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda ep: ep.name))


def _load_plugin(ep) -> None:
    if ep.name in _LOADED_PLUGINS:
        return
    _LOADED_PLUGINS.add(ep.name)
    before, _STATE["loading"] = _STATE["loading"], f"plugin {ep.name} ({ep.value})"
    try:
        obj = ep.load()
        if callable(obj):
            obj()
    except RegistryError:
        raise
    except Exception as exc:
        raise RegistryError(
            f"entry point {ep.name!r} = {ep.value!r} of group {ENTRY_POINT_GROUP!r} failed to load: "
            f"{type(exc).__name__}: {exc}"
        ) from exc
    finally:
        _STATE["loading"] = before


def _load_plugins_for(env_id: str) -> None:
    """Load the entry points whose name begins ``env_id`` (a plugin names its entry point after
    its family, or after the prefix its families share)."""
    for ep in _entry_points():
        if _prefixes(env_id, ep.name):
            _load_plugin(ep)


def load_plugins() -> list[str]:
    """Load every entry point of ``gdir.envs`` once (idempotent); their names.

    An entry point's value is a callable (called with no arguments) or a module (imported);
    either registers its records through :func:`register_env` and the like.
    """
    _STATE["plugins"] = True
    for ep in _entry_points():
        _load_plugin(ep)
    return [ep.name for ep in _entry_points()]


def _source() -> str:
    return _STATE["loading"] or "runtime"


def _add(table: dict, record, what: str):
    from dataclasses import replace

    record = replace(record, source=record.source or _source())
    old = table.get(record.name)
    if old is not None and old != record:
        raise RegistryError(f"{what} {record.name!r} is already registered (by {old.source})")
    table[record.name] = record
    _clear_caches()
    return record


def register_env(family: EnvFamily) -> EnvFamily:
    """Register an environment family (its name must be new; registering it again is a no-op)."""
    if not isinstance(family, EnvFamily):
        raise RegistryError(f"register_env takes an EnvFamily, not {type(family).__name__}")
    return _add(_ENVS, family, "env family")


def register_agent_family(family: AgentFamily) -> AgentFamily:
    return _add(_AGENT_FAMILIES, family, "agent family")


def register_agent(spec: AgentSpec) -> AgentSpec:
    """Register an agent (its family must be registered first)."""
    if spec.family not in _AGENT_FAMILIES:
        raise RegistryError(
            f"agent {spec.name!r}: unknown agent family {spec.family!r}; " + _valid(spec.family, _AGENT_FAMILIES)
        )
    return _add(_AGENTS, spec, "agent")


def unregister_env(name: str) -> None:
    """Remove an env family (for tests that register one of their own)."""
    _ENVS.pop(name, None)
    _clear_caches()


def unregister_agent(name: str) -> None:
    _AGENTS.pop(name, None)
    _clear_caches()


def _clear_caches() -> None:
    _resolve_env.cache_clear()
    _resolve_agent.cache_clear()


def reload_plugins() -> None:
    """Forget the entry points read so far (a test that installs a plugin at run time)."""
    _entry_points.cache_clear()
    _STATE["plugins"] = False


def _valid(name: str, names: Iterable[str], what: str = "valid") -> str:
    names = list(names)
    close = difflib.get_close_matches(name, names, n=3, cutoff=0.5)
    out = f"closest: {', '.join(close)}; " if close else ""
    return out + f"{what}: {', '.join(names)}"


# --- lookups -------------------------------------------------------------------------------------


def env_families(plugins: bool = False) -> list[EnvFamily]:
    """Registered env families in the paper's order (then others by name).

    ``plugins``: load the ``gdir.envs`` entry points first (the paper's families never need it).
    """
    _load_builtin()
    if plugins:
        load_plugins()
    return sorted(_ENVS.values(), key=lambda f: (f.order is None, f.order or 0, f.name))


def env_family(name: str) -> EnvFamily:
    """The family called ``name`` (loading the plugins if it is not registered yet)."""
    if name in BUILTIN_ENVS:
        _import(BUILTIN_ENVS[name])
    if name not in _ENVS:
        _load_plugins_for(name)
    if name not in _ENVS:
        load_plugins()
    if name not in _ENVS:
        raise RegistryError(f"unknown env family {name!r}; " + _valid(name, [f.name for f in env_families()]))
    return _ENVS[name]


def _match(env_id: str) -> list[tuple[EnvFamily, tuple]]:
    """The registered families (whose name begins the id) that parse ``env_id``."""
    out = []
    for fam in list(_ENVS.values()):
        if not _prefixes(env_id, fam.name):
            continue
        params = fam.parse_id(env_id)
        if params is not None:
            out.append((fam, tuple(params)))
    return out


_SUFFIX = re.compile(r"(.+)-([a-z])([^-]*(?:-.*)?)")


def _split(env_id: str):
    """``(family, params, instance)`` of a known id, or None if no registered family knows it."""
    found = _match(env_id)
    if len(found) > 1:
        raise EnvIdError(f"env {env_id!r} is claimed by several families: {', '.join(f.name for f, _ in found)}")
    if found:
        return found[0][0], found[0][1], 1
    m = _SUFFIX.fullmatch(env_id)
    if m is None:
        return None
    base, letter, value = m.groups()
    try:
        inner = _split(base)
    except EnvIdError as exc:
        raise EnvIdError(str(exc).replace(repr(base), repr(env_id), 1)) from None
    if inner is None or inner[2] != 1:
        return None
    fam, params, _ = inner
    if fam.instance is None:
        _load_builtin()
        with_instances = ", ".join(f"{f.pattern}-{f.instance.letter}S" for f in env_families() if f.instance)
        raise EnvIdError(
            f"env {env_id!r}: {base!r} has one instance (fixed structure and start) and takes no "
            f"suffix; instances exist for {with_instances}"
        )
    want = fam.instance.letter
    if letter != want:
        raise EnvIdError(f"env {env_id!r}: the instance suffix of {base!r} is -{want}S, not -{letter}")
    if not re.fullmatch(r"[1-9][0-9]*", value):
        raise EnvIdError(f"env {env_id!r}: instance seed must be an integer >= 2 without leading zeros, got {value!r}")
    s = int(value)
    if s < 2:
        raise EnvIdError(f"env {env_id!r}: instance 1 is the paper's own, write it as {base!r}; S must be >= 2")
    return fam, params, s


@lru_cache(maxsize=4096)
def _resolve_env(env_id: str) -> tuple[EnvFamily, tuple, int]:
    """Builtin modules of the families named at the start of the id first, then the plugins
    named so, then every plugin; the first of these that knows the id wins."""
    _import_env_modules(env_id)
    found = _split(env_id)
    if found is None:
        _load_plugins_for(env_id)
        found = _split(env_id)
    if found is None:
        load_plugins()
        found = _split(env_id)
    if found is None:
        raise EnvIdError(_unknown_env(env_id))
    return found


def _unknown_env(env_id: str) -> str:
    fams = env_families(plugins=True)
    candidates = [e for f in fams for e in f.examples] + [f.full_pattern for f in fams]
    close = difflib.get_close_matches(env_id, candidates, n=3, cutoff=0.5)
    hint = f"closest: {', '.join(close)}; " if close else ""
    suffixes = ", ".join(f"-{f.instance.letter}S ({f.name})" for f in fams if f.instance)
    return (
        f"unknown env {env_id!r}; {hint}valid: {', '.join(f.full_pattern for f in fams)} "
        f"(N, G, K integers without leading zeros; instance suffixes {suffixes}, S >= 2)"
    )


def lookup_env(env_id: str) -> tuple[EnvFamily, tuple, int]:
    """``(family, params, instance)`` of an env id; :class:`EnvIdError` names what is wrong."""
    if not isinstance(env_id, str):
        raise EnvIdError(f"env id must be a string, got {env_id!r}")
    return _resolve_env(env_id)


def agent_families() -> list[AgentFamily]:
    _load_builtin()
    return sorted(_AGENT_FAMILIES.values(), key=lambda f: (f.order, f.name))


def agent_family(name: str) -> AgentFamily:
    if name in BUILTIN_AGENT_FAMILIES:
        _import(BUILTIN_AGENT_FAMILIES[name])
    if name not in _AGENT_FAMILIES:
        load_plugins()
    if name not in _AGENT_FAMILIES:
        raise RegistryError(f"unknown agent family {name!r}; " + _valid(name, [f.name for f in agent_families()]))
    return _AGENT_FAMILIES[name]


def agents(family: str | None = None) -> list[AgentSpec]:
    """Registered agents in the paper's order (a parametrised agent once, as its pattern)."""
    _load_builtin()
    out = sorted(_AGENTS.values(), key=lambda a: (a.order, a.name))
    return [a for a in out if family is None or a.family == family]


def agent_names(family: str | None = None, parametrised: bool = False) -> tuple[str, ...]:
    """Agent ids in the paper's order; ``parametrised``: include patterns such as ``explore-count-random-R``."""
    return tuple(a.name for a in agents(family) if parametrised or a.pattern is None)


def _find_agent(name: str):
    spec = _AGENTS.get(name)
    if spec is not None and spec.pattern is None:
        return spec, ()
    for spec in list(_AGENTS.values()):
        if spec.pattern is not None:
            m = re.fullmatch(spec.pattern, name)
            if m:
                return spec, tuple(sorted(m.groupdict().items()))
    return None


@lru_cache(maxsize=1024)
def _resolve_agent(name: str) -> tuple[AgentSpec, tuple]:
    """The builtin module that declares the name first, then every plugin."""
    _import_agent_module(name)
    found = _find_agent(name)
    if found is None:
        load_plugins()
        found = _find_agent(name)
    if found is not None:
        return found
    _load_builtin()
    raise RegistryError(
        f"unknown agent {name!r}; "
        + _valid(name, [a.name for a in agents()])
        + " (R a positive integer without leading zeros)" * any(a.pattern for a in agents())
    )


def agent(name: str) -> AgentSpec:
    """The spec of an agent id (a parametrised agent's id matches its pattern)."""
    return _resolve_agent(name)[0]


def agent_params(name: str) -> dict[str, str]:
    """The named parameters of a parametrised agent id (``{"R": "5"}``), else ``{}``."""
    return dict(_resolve_agent(name)[1])


def agent_label(name: str, short: bool = False) -> str:
    """The agent's label (``short``: the figures' legend label)."""
    spec = agent(name)
    text = (spec.short_label or spec.label) if short else spec.label
    return text.format(**agent_params(name))


def gdir_twins() -> tuple[tuple[str, str], ...]:
    """``(agent with GDIR, the same without)`` of every GDIR agent, in the paper's order."""
    return tuple((a.name, a.base) for a in agents() if a.gdir and a.base is not None)


def applies(spec: AgentSpec, family: EnvFamily) -> bool:
    return family.kind in spec.applies_to


def sources() -> dict[str, str]:
    """``{record name: where it was registered}`` of every env family and agent."""
    return {**{f.name: f.source for f in _ENVS.values()}, **{a.name: a.source for a in _AGENTS.values()}}
