"""Experiment cells and their ids.

A cell id is ``{env}/{agent}/{replay}/trial-{k}``; :func:`cell_id` makes it and
:func:`parse_cell` reads it back (one function each way).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from gdir import registry
from gdir.envs import EnvIdError

#: ``TABULAR_AGENTS``, ``GO_EXPLORE_AGENTS``, ``PPO_AGENTS``: the registered agents of each
#: family in the paper's order, and ``AGENT_PATTERNS`` all of them (a parametrised agent as its
#: pattern), read from the registry when first asked for (:func:`__getattr__`): importing this
#: module imports no agent module, so that a cell imports only its own family's.
_AGENT_LISTS = {
    "TABULAR_AGENTS": lambda: registry.agent_names("tabular"),
    "GO_EXPLORE_AGENTS": lambda: registry.agent_names("go-explore"),
    "PPO_AGENTS": lambda: registry.agent_names("ppo"),
    "AGENT_PATTERNS": lambda: registry.agent_names(parametrised=True),
}


def __getattr__(name: str):
    if name in _AGENT_LISTS:
        return _AGENT_LISTS[name]()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


REPLAYS = ("replay", "no-replay")
RUNS = 100
RANDOM_RANGES = (1, 5, 10, 20, 50)
RANDOM_TRIALS = 10

_TRIAL = re.compile(r"trial-(\d+)")


class CellError(ValueError):
    """A malformed cell id or an impossible combination; the message names the part."""


@dataclass(frozen=True)
class Cell:
    """One experiment cell of Algorithm 4: an environment, an agent, replay on/off and a trial."""

    env: str
    """Environment id, e.g. ``walled-maze-100``."""
    agent: str
    """Agent id, e.g. ``explore-count-gdir`` or ``explore-count-random-5``."""
    replay: bool
    """Hippocampal replay on (Go-Explore variants only)."""
    trial: int = 0
    """Trial k: run i is seeded with ``k*100 + i`` (random-R: the coordinate of the draw)."""
    runs: int = RUNS
    """Runs (episodes) per cell."""

    @property
    def id(self) -> str:
        return cell_id(self)

    @property
    def family(self) -> str:
        """The agent family (:class:`gdir.registry.AgentFamily`): ``tabular``, ``go-explore``, ``ppo``."""
        return registry.agent(self.agent).family

    @property
    def random_range(self) -> int | None:
        """R of the random-range agent ``explore-count-random-R`` (Tables 20-24), else None."""
        r = registry.agent_params(self.agent).get("R")
        return int(r) if r is not None else None

    def seed(self, run: int) -> int:
        """The seed of run ``run`` (0-based)."""
        if self.random_range is not None:
            return run
        return self.trial * 100 + run


def cell_id(cell: Cell) -> str:
    return f"{cell.env}/{cell.agent}/{'replay' if cell.replay else 'no-replay'}/trial-{cell.trial}"


def agent_has_replay(agent: str) -> bool:
    """Whether hippocampal replay is available to the agent (:attr:`gdir.registry.AgentSpec.replay`)."""
    return registry.agent(agent).replay


def validate_agent(agent: str) -> registry.AgentSpec:
    """The registered spec of an agent id; :class:`CellError` with the closest names if unknown."""
    try:
        return registry.agent(agent)
    except registry.RegistryError as exc:
        raise CellError(str(exc)) from None


def parse_cell(text: str, runs: int = RUNS) -> Cell:
    """The cell of an id; :class:`CellError` names the offending part and the valid choices."""
    parts = text.strip("/").split("/")
    if len(parts) != 4:
        raise CellError(
            f"malformed cell id {text!r}: expected {{env}}/{{agent}}/{{replay}}/trial-{{k}} (4 parts, got {len(parts)})"
        )
    env, agent, replay, trial = parts
    try:
        family = registry.lookup_env(env)[0]
    except (EnvIdError, registry.RegistryError) as exc:
        raise CellError(str(exc)) from None
    spec = validate_agent(agent)
    if replay not in REPLAYS:
        raise CellError(f"unknown replay {replay!r}; valid: {', '.join(REPLAYS)}")
    if replay == "replay" and not spec.replay:
        raise CellError(
            f"replay 'replay' is not available for agent {agent!r} (it has no hippocampal replay); valid: no-replay"
        )
    m = _TRIAL.fullmatch(trial)
    if not m or (len(m.group(1)) > 1 and m.group(1).startswith("0")):
        raise CellError(f"malformed trial {trial!r}; valid: trial-K with K a non-negative integer")
    k = int(m.group(1))
    cell = Cell(env, agent, replay == "replay", k, runs)
    if spec.max_trials is not None and k >= spec.max_trials:
        raise CellError(
            f"trial {trial!r} out of range for {agent!r}: its trials are trial-0..trial-{spec.max_trials - 1}"
        )
    if not registry.applies(spec, family):
        kinds = " and ".join(spec.applies_to)
        on = ", ".join(f.full_pattern for f in registry.env_families() if registry.applies(spec, f))
        raise CellError(f"agent {agent!r} runs on {kinds} environments only ({on}), not {env!r} ({family.kind})")
    return cell


# --- code dependencies of a cell (what invalidates its cached result) ------------------------


def cell_modules(cell: Cell) -> tuple[str, ...]:
    """Source files (relative to their import root, e.g. ``gdir/envs/maze.py``) whose content a
    cell's result depends on: the shared code its agent family runs, its env family's modules
    (with the module declaring the family, where the agent family builds through the grammar),
    the instance modules of an instance S >= 2, the agent family's modules.

    Only the cell's own family records are read, never the list of registered families, so that
    registering an environment leaves every existing cell's code hash as it was.
    """
    family, _, instance = registry.lookup_env(cell.env)
    agents = registry.agent_family(cell.family)
    env = tuple(registry.module_path(m) for m in family.modules)
    if agents.grammar and family.grammar_module not in env:
        env += (family.grammar_module,)
    extra = tuple(registry.module_path(m) for m in family.instance_modules) if instance != 1 else ()
    mods = tuple(registry.module_path(m) for m in (*agents.common, *env, *extra, *agents.modules))
    return tuple(dict.fromkeys(mods))


def code_hash(cell: Cell, root=None) -> str:
    """SHA-256 (first 16 hex digits) of the modules a cell depends on."""
    import hashlib
    from pathlib import Path

    base = Path(root) if root is not None else Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for rel in cell_modules(cell):
        path = base / rel
        if not path.exists():  # a plugin's module, outside this checkout
            path = registry.source_file(rel)
        h.update(rel.encode())
        h.update(b"\0")
        h.update(path.read_bytes())
    return h.hexdigest()[:16]
