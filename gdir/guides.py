"""Guides: what a GDIR agent is told about where the goal is (issue 24).

The paper's GDIR is one guide, the environment's own ``gdir_of`` (the normalised distance to the
true goal).  A *guide* replaces it, state by state, for the three GDIR agents of the paper
(Go-Explore GDIR, Go-Explore-Count GDIR, Explore-Count GDIR); everything else of the cell (the
environment's dynamics and rewards, the seeds, Algorithm 4, the fidelity) stays as it is.

Cell ids: the guide is a suffix of the agent, ``{gdir agent}-guide-{guide}``::

    walled-maze-10/explore-count-gdir-guide-offset-4/replay/trial-0
    minigrid-fourrooms-l3/go-explore-gdir-guide-noise-30/replay/trial-2

The shipped guides (:data:`BUILTIN`), each declaring the environments it applies to:

- ``exact``: the environment's own GDIR.  ``X-gdir-guide-exact`` is an alias of ``X-gdir``: the
  same runs, byte for byte (tests/test_guides.py); the study reads the paper's cell for it.
- ``offset-K`` (K >= 0 steps), ``offset-d4``, ``offset-d2`` (a quarter, a half of the diameter
  D, the guide's normaliser: ``2N-2`` on an N x N maze): the same formula, the distance measured
  to a *decoy* goal instead of the true one.  The decoy is a position the agent can occupy, at
  Manhattan distance K from the goal's (the nearest distance to K where none is at K), drawn
  from the cell's trial and instance, so a grid of trials and instances samples directions.
  Applies to graphs with positions (``position(node)``) and one goal position whose GDIR is
  ``-(Manhattan distance to it) / D``: the mazes, MiniGrid, FrozenLake (not Hanoi).
- ``noise-P`` (P percent): the exact guide plus Gaussian noise of standard deviation P/100 times
  the guide's range over the reachable states, drawn once per state for a cell (from its trial
  and instance): a consistent map.  Any graph.
- ``true``: minus the breadth-first distance to the goal over the environment's own graph
  (walls, doors, keys and holes included) over the largest such distance; a state that cannot
  reach the goal gets -1.  The perfect guide, an upper reference.  Any graph.
- ``inverted``: ``lo + hi - exact``, the guide pointing away (its range unchanged).  Any graph.
- ``none``: no guide at all, the non-GDIR twin (``X-gdir-guide-none`` is an alias of ``X``).

A guide's error, the x axis of the study: ``K / D`` for an offset, ``P / 100`` for noise, 0 for
``exact`` and ``true``.

A user's guide registers through the entry-point group ``gdir.guides``
(``[project.entry-points."gdir.guides"]``, ``name = "pkg.module:register"``): the function calls
:func:`register_guide` with a :class:`Guide` whose name the entry point's name begins, as
environment plugins are named (README, "Bring your own guide").  It is loaded the first time a
guide id that no registered guide knows is looked up.

The guided agents are gdir's own plugin: the entry points ``go-explore-gdir-guide``,
``go-explore-count-gdir-guide`` and ``explore-count-gdir-guide`` of the group ``gdir.agents`` in
pyproject.toml (:func:`register_go_explore`, ...), so that no module a paper cell loads changes.
The guided agent is the paper's :class:`~gdir.agents.go_explore.GoExploreAgent` that sees each
episode through a :class:`GuidedGraph`: the same states, moves, rewards and ends, the guide's
value as the fourth field of every lookahead outcome and as ``intrinsic()``.
"""

from __future__ import annotations

import difflib
import re
import zlib
from collections import deque
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any

from gdir.envs.base import Graph, GraphEpisode

#: Entry-point group of guide plugins.
GUIDE_ENTRY_POINT_GROUP = "gdir.guides"
#: The paper's GDIR agents that take a guide: (GDIR agent, its base variant = its twin).
GUIDED_AGENTS = (
    ("go-explore-gdir", "go-explore"),
    ("go-explore-count-gdir", "go-explore-count"),
    ("explore-count-gdir", "explore-count"),
)
#: Between a GDIR agent's id and its guide's.
SEPARATOR = "-guide-"
_ID = r"[a-z0-9]+(?:-[a-z0-9]+)*"


class GuideError(ValueError):
    """An unknown guide id, or a guide that does not apply to an environment: one line."""

    one_line = True


class GuideContext:
    """What a guide is built from: the environment, the cell's trial and instance, the guide id,
    and (computed on first use, once per context) the states reachable from the start.

    ``exact(node)``: the environment's own GDIR.  ``nodes``: the reachable states in breadth-first
    order (canonical action order); ``edges``: node -> successors; ``lo``/``hi``: the range of
    the exact guide over them.  ``rng(tag)``: a numpy generator seeded from the guide id, the
    trial, the instance and ``tag`` (the one source of a guide's randomness).
    """

    def __init__(self, env: Graph, guide_id: str, trial: int, instance: int) -> None:
        self.env, self.guide_id, self.trial, self.instance = env, guide_id, trial, instance
        self._space = None

    def exact(self, node) -> float:
        return self.env.gdir_of(node)

    def _explore(self):
        if self._space is None:
            env = self.env
            order, edges, seen = [env.start], {}, {env.start}
            queue = deque([env.start])
            while queue:
                node = queue.popleft()
                succ = () if env.terminal_of(node) else tuple(n for _, n in env.successors(node))
                edges[node] = succ
                for n in succ:
                    if n not in seen:
                        seen.add(n)
                        order.append(n)
                        queue.append(n)
            values = [env.gdir_of(n) for n in order]
            self._space = (tuple(order), edges, min(values), max(values))
        return self._space

    @property
    def nodes(self) -> tuple:
        return self._explore()[0]

    @property
    def edges(self) -> dict:
        return self._explore()[1]

    @property
    def lo(self) -> float:
        return self._explore()[2]

    @property
    def hi(self) -> float:
        return self._explore()[3]

    def goals(self) -> list:
        """The reachable goal states (extrinsic reward 1), in breadth-first order."""
        return [n for n in self.nodes if self.env.goal_of(n) == 1]

    def rng(self, tag: str = ""):
        import numpy as np

        words = [zlib.crc32(self.guide_id.encode()), zlib.crc32(tag.encode()), self.trial, self.instance]
        return np.random.default_rng(words)


@dataclass(frozen=True)
class Guide:
    """A guide of the cell grammar (the ``{guide}`` of ``{gdir agent}-guide-{guide}``).

    ``pattern``: a regular expression over the guide id, with named groups for its parameters
    (``offset-(?P<K>[0-9]+)``); it must begin with the guide's ``name``.  ``build(ctx, params)``
    returns the guide as a function ``node -> float`` (finite), or None for no guide at all (the
    twin).  ``applies(env)`` returns None when the guide applies to environment ``env``, else
    the reason in words.  ``error(ctx, params)``: the guide's error on the study's x axis (a
    fraction of the guide's range or diameter), or None where it has none.
    """

    name: str
    pattern: str
    build: Callable[[GuideContext, dict], Callable[[Hashable], float] | None]
    label: str = ""
    """In words, a format string over the parameters: ``decoy {K} steps off``."""
    applies: Callable[[Any], str | None] | None = None
    """``env -> None | why not``; None: every discrete environment."""
    error: Callable[[GuideContext, dict], float | None] | None = None
    kind: str = ""
    """The study's series: ``offset``, ``noise``, or the guide's own name (default)."""
    examples: tuple[str, ...] = ()
    grammar: str = ""
    """The id grammar in words (``offset-K``); default: the name."""
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        if not re.fullmatch(_ID, self.name):
            raise GuideError(f"guide name {self.name!r}: lowercase letters, digits and hyphens")
        if not self.pattern.startswith(self.name):
            raise GuideError(f"guide {self.name!r}: its pattern {self.pattern!r} must begin with its name")


_GUIDES: dict[str, Guide] = {}
_LOADED: set[str] = set()
_BROKEN: dict[str, str] = {}
_STATE = {"loading": None, "all": False}


def register_guide(guide: Guide) -> Guide:
    """Register a guide (a plugin's name must begin with its entry point's name)."""
    if not isinstance(guide, Guide):
        raise GuideError(f"register_guide takes a Guide, not {type(guide).__name__}")
    source = _STATE["loading"] or "builtin"
    if source.startswith("plugin "):
        ep_name = source.split()[1]
        if not (guide.name == ep_name or guide.name.startswith(ep_name + "-")):
            raise GuideError(f"guide {guide.name!r} does not begin with its entry point's name {ep_name!r}")
    old = _GUIDES.get(guide.name)
    if old is not None and old != guide:
        raise GuideError(f"guide {guide.name!r} is already registered (by {old.source})")
    object.__setattr__(guide, "source", source)
    _GUIDES[guide.name] = guide
    return guide


def unregister_guide(name: str) -> None:
    _GUIDES.pop(name, None)


def _entry_points():
    from importlib.metadata import entry_points

    return sorted(entry_points(group=GUIDE_ENTRY_POINT_GROUP), key=lambda ep: ep.name)


def _load(ep) -> None:
    if ep.name in _LOADED:
        return
    _LOADED.add(ep.name)
    had = set(_GUIDES)
    before, _STATE["loading"] = _STATE["loading"], f"plugin {ep.name} ({ep.value})"
    try:
        obj = ep.load()
        if callable(obj):
            obj()
    except Exception as exc:  # noqa: BLE001 - a broken plugin registers nothing
        for name in set(_GUIDES) - had:
            del _GUIDES[name]
        text = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        _BROKEN[ep.name] = f"guide plugin {ep.name!r} = {ep.value!r} failed to load: {text}"
    finally:
        _STATE["loading"] = before


def load_plugins(prefix: str | None = None) -> None:
    """Load the ``gdir.guides`` entry points (whose name begins ``prefix``, or all)."""
    for ep in _entry_points():
        if prefix is None or prefix == ep.name or prefix.startswith(ep.name + "-"):
            _load(ep)
    if prefix is None:
        _STATE["all"] = True


def reload_plugins() -> None:
    """Forget the entry points read so far (a test that installs a guide plugin at run time)."""
    _LOADED.clear()
    _BROKEN.clear()
    _STATE["all"] = False


def _find(guide_id: str):
    for g in list(_GUIDES.values()):
        m = re.fullmatch(g.pattern, guide_id)
        if m:
            return g, {k: v for k, v in m.groupdict().items() if v is not None}
    return None


def guide(guide_id: str) -> tuple[Guide, dict]:
    """``(guide, its parameters)`` of a guide id; :class:`GuideError` with the closest names."""
    found = _find(guide_id)
    if found is None:
        load_plugins(guide_id)
        found = _find(guide_id)
    if found is None:
        load_plugins()
        found = _find(guide_id)
    if found is None:
        names = [e for g in guides() for e in (g.examples or (g.name,))]
        close = difflib.get_close_matches(guide_id, names, n=3, cutoff=0.5)
        broken = "".join(f" (note: {why})" for why in _BROKEN.values())
        raise GuideError(
            f"unknown guide {guide_id!r}; "
            + (f"closest: {', '.join(close)}; " if close else "")
            + f"valid: {', '.join(g.grammar or g.name for g in guides())}{broken}"
        )
    return found


def guides(plugins: bool = True) -> list[Guide]:
    """The registered guides (the builtin ones first, in their order; plugins loaded first)."""
    if plugins and not _STATE["all"]:
        load_plugins()
    return list(_GUIDES.values())


def broken_plugins() -> dict[str, str]:
    return dict(_BROKEN)


# --- the agent id -----------------------------------------------------------------------------


def split_agent(agent: str) -> tuple[str, str] | None:
    """``(gdir agent, guide id)`` of a guided agent id, or None for any other agent."""
    for name, _ in GUIDED_AGENTS:
        if agent.startswith(name + SEPARATOR):
            return name, agent[len(name) + len(SEPARATOR) :]
    return None


def guided_agent(agent: str, guide_id: str) -> str:
    """The id of GDIR agent ``agent`` under guide ``guide_id``."""
    if agent not in dict(GUIDED_AGENTS):
        raise GuideError(f"agent {agent!r} takes no guide; valid: {', '.join(a for a, _ in GUIDED_AGENTS)}")
    return f"{agent}{SEPARATOR}{guide_id}"


def alias(agent: str) -> str:
    """The paper's agent a guided agent id is an alias of (``exact``, and ``offset-0`` where it
    applies, whose decoy is the goal: the GDIR agent; ``none``: its twin), else the id itself."""
    parts = split_agent(agent)
    if parts is None:
        return agent
    base, gid = parts
    if gid in ("exact", "offset-0"):
        return base
    if gid == "none":
        return dict(GUIDED_AGENTS)[base]
    return agent


def applies(guide_id: str, env) -> str | None:
    """None when guide ``guide_id`` applies to environment ``env`` (an instance), else why not."""
    g, _ = guide(guide_id)
    if not isinstance(env, Graph):
        return "it needs a discrete environment (a graph)"
    return g.applies(env) if g.applies is not None else None


def error_of(guide_id: str, env, trial: int = 0, instance: int = 1) -> float | None:
    g, params = guide(guide_id)
    if g.error is None:
        return None
    return g.error(GuideContext(env, guide_id, trial, instance), params)


# --- the guided graph and agent -----------------------------------------------------------------


class GuidedGraph(Graph):
    """Environment ``inner`` with its GDIR replaced by ``value`` (``node -> float``): the same
    nodes, successors, keys, rewards and ends (asked of ``inner``), caches of its own."""

    def __init__(self, inner: Graph, value: Callable[[Hashable], float]) -> None:
        super().__init__()
        self.inner = inner
        self.value = value
        self.start = inner.start
        self.step_limit = inner.step_limit
        self.sticky = inner.sticky
        self.env_id = inner.env_id
        self.repeated = getattr(inner, "repeated", False)

    def _successors(self, node):
        return self.inner.successors(node)

    def key_of(self, node):
        return self.inner.key_of(node)

    def goal_of(self, node) -> int:
        return self.inner.goal_of(node)

    def terminal_of(self, node) -> bool:
        return self.inner.terminal_of(node)

    def gdir_of(self, node) -> float:
        return self.value(node)

    def info(self):
        return self.inner.info()


_CLASSES: dict = {}


def guided_agent_class():
    """:class:`GuidedAgent`, a GDIR Go-Explore variant that sees every episode through a
    :class:`GuidedGraph` (made on first use: importing this module, as the registry does when it
    loads the entry point, registers nothing but the guided agents)."""
    if "agent" not in _CLASSES:
        from gdir import registry

        registry.agent_family("go-explore")  # the paper's agents, registered as builtin
        from gdir.agents.go_explore import GoExploreAgent
        from gdir.intrinsic import GDIR

        class GuidedAgent(GoExploreAgent):
            def __init__(self, variant: str, guided: GuidedGraph, fidelity) -> None:
                super().__init__(variant, GDIR, fidelity)
                self.guided = guided

            def act(self, ep, actions, counts, replay, rng):
                g = self.guided
                outs = None if ep.outs is None else g.outcomes(ep.node)
                view = GraphEpisode(g, ep.node, ep.key, ep.steps, ep.reward, ep.done, outs)
                return GoExploreAgent.act(self, view, actions, counts, replay, rng)

        _CLASSES["agent"] = GuidedAgent
    return _CLASSES["agent"]


def make_guided(cell, fidelity):
    """The agent of a guided cell (``AgentSpec.make``): the GDIR variant under the cell's guide,
    the twin without GDIR for ``none``."""
    from gdir import registry
    from gdir.envs import make_env

    agent_class = guided_agent_class()
    from gdir.agents.go_explore import GoExploreAgent
    from gdir.intrinsic import NONE

    parts = split_agent(cell.agent)
    if parts is None:
        raise GuideError(f"{cell.agent!r} is not a guided agent id ({{gdir agent}}{SEPARATOR}{{guide}})")
    base, gid = parts
    variant = dict(GUIDED_AGENTS)[base]
    env = make_env(cell.env)
    g, params = guide(gid)
    why = applies(gid, env)
    if why is not None:
        raise GuideError(f"guide {gid!r} does not apply to {cell.env!r}: {why}")
    instance = registry.lookup_env(cell.env)[2]
    value = g.build(GuideContext(env, gid, cell.trial, instance), params)
    if value is None:
        return GoExploreAgent(variant, NONE, fidelity)
    return agent_class(variant, GuidedGraph(env, value), fidelity)


#: The agent family of the guided agents: Algorithm 4 with the fidelity asked for (registered
#: by each of the three entry points, the same record).
FAMILY = "guided"


def _register(name: str) -> None:
    from gdir.registry import AgentFamily, AgentSpec, register_agent, register_agent_family

    register_agent_family(AgentFamily(name=FAMILY, source="gdir.guides"))
    register_agent(
        AgentSpec(
            f"{name}{SEPARATOR}G",
            FAMILY,
            applies_to=("discrete",),
            replay=True,
            gdir=True,
            base=None,  # not a twin of the paper's tables (gdir.registry.gdir_twins): its twin is `base`
            make=make_guided,
            pattern=rf"{re.escape(name + SEPARATOR)}(?P<guide>{_ID})",
        )
    )


def register_go_explore() -> None:
    """Entry point ``go-explore-gdir-guide`` (group ``gdir.agents``)."""
    _register("go-explore-gdir")


def register_go_explore_count() -> None:
    """Entry point ``go-explore-count-gdir-guide`` (group ``gdir.agents``)."""
    _register("go-explore-count-gdir")


def register_explore_count() -> None:
    """Entry point ``explore-count-gdir-guide`` (group ``gdir.agents``)."""
    _register("explore-count-gdir")


# --- the shipped guides ---------------------------------------------------------------------------


def _exact(ctx: GuideContext, params: dict):
    return ctx.env.gdir_of


def _none(ctx: GuideContext, params: dict):
    return None


def _manhattan(a, b) -> int:
    return abs(a[0] - b[0]) + abs(a[1] - b[1])


def _goal_geometry(env):
    """``(goal position, diameter D)`` of an environment whose GDIR is ``-Manhattan/D``, or the
    reason it is not one."""
    position = getattr(env, "position", None)
    if position is None:
        return "it has no positions (position(node))"
    ctx = GuideContext(env, "geometry", 0, 1)
    goals = {tuple(position(n)) for n in ctx.goals()}
    if len(goals) != 1:
        return f"it has {len(goals)} goal positions, not one"
    (goal,) = goals
    far = max(ctx.nodes, key=lambda n: _manhattan(position(n), goal))
    dist, value = _manhattan(position(far), goal), env.gdir_of(far)
    if dist == 0 or value >= 0:
        return "its GDIR is not a distance to the goal"
    scale = dist / -value
    if abs(scale - round(scale)) < 1e-9:
        scale = float(round(scale))
    for n in ctx.nodes:
        if env.gdir_of(n) != -_manhattan(position(n), goal) / scale:
            return "its GDIR is not -(Manhattan distance to the goal) / D"
    return goal, scale


_GEOMETRY: dict[int, Any] = {}


def geometry(env):
    key = id(env)
    if key not in _GEOMETRY:
        _GEOMETRY[key] = (env, _goal_geometry(env))
    return _GEOMETRY[key][1]


def _offset_applies(env) -> str | None:
    geo = geometry(env)
    return geo if isinstance(geo, str) else None


def offset_steps(params: dict, diameter: float) -> int:
    """K of an offset guide's parameters: ``K`` steps, or ``D/4`` (``d4``), ``D/2`` (``d2``), rounded."""
    k = params["K"]
    if k.startswith("d"):
        return int(round(diameter / int(k[1:])))
    return int(k)


def decoy(ctx: GuideContext, k: int):
    """The decoy goal position of an offset guide: drawn from the positions the agent can occupy
    at Manhattan distance ``k`` from the goal (nearest to ``k`` where none is at ``k``)."""
    goal, _ = geometry(ctx.env)
    position = ctx.env.position
    places = sorted({tuple(position(n)) for n in ctx.nodes})
    gap = min(abs(_manhattan(p, goal) - k) for p in places)
    candidates = [p for p in places if abs(_manhattan(p, goal) - k) == gap]
    return candidates[int(ctx.rng("decoy").integers(len(candidates)))]


def _offset(ctx: GuideContext, params: dict):
    _, scale = geometry(ctx.env)
    target = decoy(ctx, offset_steps(params, scale))
    position = ctx.env.position
    return lambda node: -_manhattan(position(node), target) / scale


def _offset_error(ctx: GuideContext, params: dict) -> float:
    _, scale = geometry(ctx.env)
    return offset_steps(params, scale) / scale


def _noise(ctx: GuideContext, params: dict):
    sigma = int(params["P"]) / 100 * (ctx.hi - ctx.lo)
    nodes = ctx.nodes
    draws = ctx.rng("noise").standard_normal(len(nodes))
    table = {n: ctx.exact(n) + sigma * float(z) for n, z in zip(nodes, draws)}
    exact = ctx.exact
    return lambda node: table[node] if node in table else exact(node)


def _true(ctx: GuideContext, params: dict):
    edges = ctx.edges
    back: dict = {}
    for node, succ in edges.items():
        for n in succ:
            back.setdefault(n, []).append(node)
    dist = {g: 0 for g in ctx.goals()}
    queue = deque(dist)
    while queue:
        node = queue.popleft()
        for p in back.get(node, ()):
            if p not in dist:
                dist[p] = dist[node] + 1
                queue.append(p)
    far = max(dist.values()) or 1
    return lambda node: -dist[node] / far if node in dist else -1.0


def _inverted(ctx: GuideContext, params: dict):
    lo, hi, exact = ctx.lo, ctx.hi, ctx.exact
    return lambda node: lo + hi - exact(node)


def _zero(ctx, params) -> float:
    return 0.0


def _noise_error(ctx, params) -> float:
    return int(params["P"]) / 100


BUILTIN = (
    Guide("exact", r"exact", _exact, label="exact (the paper's)", error=_zero, examples=("exact",)),
    Guide(
        "offset",
        r"offset-(?P<K>0|[1-9][0-9]*|d[24])",
        _offset,
        label="decoy {K} steps off",
        applies=_offset_applies,
        error=_offset_error,
        kind="offset",
        grammar="offset-K|offset-d4|offset-d2",
        examples=("offset-0", "offset-1", "offset-2", "offset-4", "offset-8", "offset-d4", "offset-d2"),
    ),
    Guide(
        "noise",
        r"noise-(?P<P>0|[1-9][0-9]*)",
        _noise,
        label="noise {P} % of its range",
        error=_noise_error,
        kind="noise",
        grammar="noise-P",
        examples=("noise-10", "noise-30", "noise-100"),
    ),
    Guide("true", r"true", _true, label="true distance (BFS)", error=_zero, examples=("true",)),
    Guide("inverted", r"inverted", _inverted, label="inverted", examples=("inverted",)),
    Guide("none", r"none", _none, label="no guide (the twin)", examples=("none",)),
)

for _g in BUILTIN:
    register_guide(_g)
