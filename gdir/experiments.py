"""The paper's grid: which cells exist and which table row each feeds.

The cell value and its id grammar live in :mod:`gdir.cell` (re-exported here); this module is
only the grid, so that editing it never invalidates a cached result.
"""

from __future__ import annotations

from functools import cache

from gdir import registry
from gdir.cell import (  # noqa: F401  (re-exported)
    RANDOM_RANGES,
    RANDOM_TRIALS,
    REPLAYS,
    RUNS,
    Cell,
    CellError,
    agent_has_replay,
    cell_id,
    cell_modules,
    code_hash,
    parse_cell,
    validate_agent,
)

# --- the paper's grid -----------------------------------------------------------------------

#: Tables 8-19 and 25-35, 37, 38: (table, env, with replay).  Replay tables list all 11 agents,
#: no-replay tables the 6 Go-Explore variants.
AGENT_TABLES: dict[int, tuple[str, bool]] = {
    8: ("unwalled-maze-10", True),
    9: ("unwalled-maze-20", True),
    10: ("unwalled-maze-100", True),
    11: ("unwalled-maze-10", False),
    12: ("unwalled-maze-20", False),
    13: ("unwalled-maze-100", False),
    14: ("walled-maze-10", True),
    15: ("walled-maze-20", True),
    16: ("walled-maze-100", True),
    17: ("walled-maze-10", False),
    18: ("walled-maze-20", False),
    19: ("walled-maze-100", False),
    25: ("hanoi-3", True),
    26: ("hanoi-7", True),
    27: ("nim-11", True),
    28: ("nim-21", True),
    29: ("nim-1001", True),
    30: ("cartpole-50", True),
    31: ("cartpole-50r", True),
    32: ("cartpole-100", True),
    33: ("cartpole-100r", True),
    34: ("cartpole-175", True),
    35: ("cartpole-175r", True),
    37: ("mountaincar", True),
    38: ("mountaincar-repeat", True),
}

#: Tables 20-24: the random-intrinsic range of each.
RANDOM_TABLES: dict[int, int] = {20: 1, 21: 5, 22: 10, 23: 20, 24: 50}

#: Tables 36 and 39: rows (label, env, agent) of 10 PPO sets each.
PPO_TABLES: dict[int, tuple[tuple[str, str, str], ...]] = {
    36: (
        ("50 (Discrete)", "cartpole-50", "ppo-discrete"),
        ("100 (Discrete)", "cartpole-100", "ppo-discrete"),
        ("175 (Discrete)", "cartpole-175", "ppo-discrete"),
        ("50 (Continuous)", "cartpole-50", "ppo-continuous"),
        ("100 (Continuous)", "cartpole-100", "ppo-continuous"),
        ("175 (Continuous)", "cartpole-175", "ppo-continuous"),
    ),
    39: (
        ("Discrete (Normal)", "mountaincar", "ppo-discrete"),
        ("Continuous (Normal)", "mountaincar", "ppo-continuous"),
        ("Discrete (Repeated)", "mountaincar-repeat", "ppo-discrete"),
        ("Continuous (Repeated)", "mountaincar-repeat", "ppo-continuous"),
    ),
}
PPO_SETS = 10
#: Tables 6 and 7: the environments whose specifications they list.
SPEC_TABLES: dict[int, tuple[str, ...]] = {
    6: ("unwalled-maze-10", "walled-maze-10", "hanoi-3", "nim-11"),
    7: ("cartpole-50", "mountaincar"),
}


def ppo_table_of(env: str) -> int:
    """The PPO table (36 or 39) whose rows hold the sets of ``env``."""
    for table, rows in PPO_TABLES.items():
        if any(e == env for _, e, _ in rows):
            return table
    raise KeyError(f"no PPO table has sets of {env!r}; PPO tables: {', '.join(map(str, PPO_TABLES))}")


def ppo_env(env: str) -> str:
    """The PPO environment of a Table 3 column: repeated states do not apply to PPO."""
    return env[:-1] if env.startswith("cartpole") and env.endswith("r") else env


#: The agents of the per-agent tables (Tables 8-19, 25-35, 37, 38), in the paper's row order;
#: replay tables list all 11, no-replay tables the Go-Explore variants (those with replay).
TABLE_AGENTS = (
    "random",
    "td-train",
    "td-test",
    "q-train",
    "q-test",
    "go-explore",
    "go-explore-gdir",
    "go-explore-count",
    "go-explore-count-gdir",
    "explore-count",
    "explore-count-gdir",
)
#: ``AGENT_ROWS``: ``(row label, agent)`` of the per-agent tables, the labels the registry's;
#: ``TABLE3_PPO_ROWS``: Table 3's PPO rows ``(row label, agent)``, averaged over the sets of
#: Tables 36 and 39; ``TABULAR_AGENTS``, ``GO_EXPLORE_AGENTS``, ``PPO_AGENTS``: the agents of
#: each family, ``AGENT_PATTERNS`` all (a parametrised one as its pattern).  Read from the
#: registry when first asked for (:func:`__getattr__`), so that importing the grid imports no
#: agent module.
_FROM_REGISTRY = {
    "AGENT_ROWS": lambda: tuple((registry.agent_label(a), a) for a in TABLE_AGENTS),
    "TABLE3_PPO_ROWS": lambda: tuple((registry.agent_label(a), a) for a in registry.agent_names("ppo")),
    "TABULAR_AGENTS": lambda: registry.agent_names("tabular"),
    "GO_EXPLORE_AGENTS": lambda: registry.agent_names("go-explore"),
    "PPO_AGENTS": lambda: registry.agent_names("ppo"),
    "AGENT_PATTERNS": lambda: registry.agent_names(parametrised=True),
}


def __getattr__(name: str):
    if name in _FROM_REGISTRY:
        return _FROM_REGISTRY[name]()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: The random-range agent of Tables 20-24 (``explore-count-random-R``).
RANDOM_AGENT = "explore-count-random-{}"
#: The environment of the random-range ablation (Tables 4, 20-24) and of Table 5.
ABLATION_ENV = "walled-maze-100"


#: The maze figures (Tables 6-7 drawn, with paths): the paper's mazes, and the agents whose best
#: solving path each draws (Tables 8-10, 14-16, with replay).
PAPER_MAZES = tuple(f"{kind}-maze-{n}" for kind in ("unwalled", "walled") for n in (10, 20, 100))
PATH_AGENTS = ("explore-count", "explore-count-gdir", "go-explore-count-gdir")
#: The beyond-the-paper sizes figure: Unwalled and Walled Maze N = 10, 20, ..., 100 for the four
#: count-based agents with replay (N = 10, 20, 100 are the paper's own cells).
SIZE_FAMILIES = ("unwalled-maze", "walled-maze")
SIZES = tuple(range(10, 101, 10))
SIZE_AGENTS = ("go-explore-count", "go-explore-count-gdir", "explore-count", "explore-count-gdir")


def size_env(family: str, n: int) -> str:
    """The env id of the maze of ``family`` with size ``n`` (the sizes figure)."""
    return f"{family}-{n}"


def random_range_agents(ranges=RANDOM_RANGES) -> list[str]:
    """The agent ids of the random-range ablation: ``explore-count-random-R`` for each R."""
    return [RANDOM_AGENT.format(r) for r in ranges]


def agent_rows(env: str, replay: bool) -> list[tuple[str, Cell]]:
    """``(row label, cell)`` of a per-agent table of ``env``: with ``replay``, every agent of
    :data:`TABLE_AGENTS` that applies to the environment (replay where the agent has it), else
    the agents that have replay, without it.  Tables 8-38 for the paper's environments."""
    family = registry.lookup_env(env)[0]
    rows = []
    for agent in TABLE_AGENTS:
        spec = registry.agent(agent)
        label = registry.agent_label(agent)
        if not registry.applies(spec, family):
            continue
        if spec.replay:
            rows.append((label, Cell(env, agent, replay)))
        elif replay:
            rows.append((label, Cell(env, agent, False)))
    return rows


def table_rows(table: int) -> list[tuple[str, Cell]]:
    """``(row label, cell)`` of a per-agent or per-trial table, in the paper's order."""
    if table in AGENT_TABLES:
        return agent_rows(*AGENT_TABLES[table])
    if table in RANDOM_TABLES:
        agent = RANDOM_AGENT.format(RANDOM_TABLES[table])
        return [(str(k + 1), Cell(ABLATION_ENV, agent, True, k)) for k in range(RANDOM_TRIALS)]
    if table in PPO_TABLES:
        return [(label, Cell(env, agent, False, k)) for label, env, agent in PPO_TABLES[table] for k in range(PPO_SETS)]
    raise KeyError(table)


def discrete_cells() -> list[Cell]:
    """Every cell of Tables 8-29 (the paper's discrete grid), each once."""
    return _unique(c for t in sorted(AGENT_TABLES) if t <= 29 for _, c in table_rows(t)) + _unique(
        c for t in sorted(RANDOM_TABLES) for _, c in table_rows(t)
    )


def continuous_cells() -> list[Cell]:
    """Every non-PPO cell of Tables 30-35, 37 and 38."""
    return _unique(c for t in sorted(AGENT_TABLES) if t >= 30 for _, c in table_rows(t))


def ppo_cells() -> list[Cell]:
    return _unique(c for t in sorted(PPO_TABLES) for _, c in table_rows(t))


def all_cells() -> list[Cell]:
    return _unique(discrete_cells() + continuous_cells() + ppo_cells())


#: The groups of ``gdir cells GROUP`` (the workflow's rules split the same way).
CELL_GROUPS = {"discrete": discrete_cells, "continuous": continuous_cells, "ppo": ppo_cells, "all": all_cells}


def table_cells(table: int) -> list[Cell]:
    """The cells a rendered table reads (Tables 1-5 derive from appendix tables)."""
    derived = {
        1: [t for t in AGENT_TABLES if t <= 29 and AGENT_TABLES[t][1]],
        2: [t for t in AGENT_TABLES if t <= 29 and AGENT_TABLES[t][1]],
        3: [t for t in AGENT_TABLES if t >= 30] + list(PPO_TABLES),
        4: [16] + list(RANDOM_TABLES),
        5: [16, 19],
    }
    if table in derived:
        return _unique(c for t in derived[table] for _, c in table_rows(t))
    if table in (6, 7):
        return []
    return [c for _, c in table_rows(table)]


def _unique(cells) -> list[Cell]:
    seen = {}
    for c in cells:
        seen.setdefault(c, None)
    return list(seen)


def verification_sample(results_root="results") -> list[Cell]:
    """Cells that CI recomputes from scratch: every environment and every agent, cheaply.

    Fast discrete and continuous cells cover all agents and environments; for each PPO agent
    the committed set with the fewest runs is taken (a few seconds each).
    """
    from pathlib import Path

    ids = [
        "unwalled-maze-10/random/no-replay/trial-0",
        "unwalled-maze-10/td-test/no-replay/trial-0",
        "unwalled-maze-20/go-explore-count-gdir/replay/trial-0",
        "walled-maze-10/q-test/no-replay/trial-0",
        "walled-maze-10/go-explore/no-replay/trial-0",
        "walled-maze-20/explore-count-gdir/no-replay/trial-0",
        "walled-maze-100/explore-count-gdir/replay/trial-0",
        "walled-maze-100/explore-count-random-1/replay/trial-0",
        "hanoi-3/go-explore-gdir/replay/trial-0",
        "hanoi-3/q-train/no-replay/trial-0",
        "nim-11/td-train/no-replay/trial-0",
        "nim-21/go-explore-count/replay/trial-0",
        "nim-21/explore-count/replay/trial-0",
        "cartpole-50/explore-count/replay/trial-0",
        "cartpole-50r/go-explore-count/replay/trial-0",
        "mountaincar-repeat/go-explore-gdir/replay/trial-0",
        "mountaincar/random/no-replay/trial-0",
        # the robustness grid: another seed, another maze layout, another start state
        "walled-maze-10/go-explore/replay/trial-3",
        "unwalled-maze-20-l3/go-explore-count-gdir/replay/trial-0",
        "cartpole-50-s2/explore-count-gdir/replay/trial-0",
    ]
    cells = [parse_cell(i) for i in ids]
    for agent in registry.agent_names("ppo"):
        best = None
        for c in ppo_cells():
            p = Path(results_root) / f"{c.id}.json"
            if c.agent != agent or not p.exists():
                continue
            import json

            n = json.loads(p.read_text())["summary"]["runs"]
            if best is None or n < best[0]:
                best = (n, c)
        if best is not None:
            cells.append(best[1])
    return cells


# --- environments beyond the paper (config `extra_envs`, `snakemake beyond`) -----------------------


def extra_env(env: str) -> str:
    """A plain env id of a registered family (a plugin's included), validated: :class:`CellError`
    with the closest valid names if no family knows it, or if it names an instance (the grid
    adds instances itself)."""
    try:
        family, _, instance = registry.lookup_env(env)
    except (registry.EnvIdError, registry.RegistryError) as exc:
        raise CellError(str(exc)) from None
    if instance != 1:
        raise CellError(f"env {env!r} names instance {instance}; list the plain id, the grid adds instances")
    return env


def beyond_base_cells(envs) -> list[Cell]:
    """Trial 0 of every agent row of the paper (Tables 8-38) that applies to each of ``envs``:
    the replay table's rows (every agent, replay where it has it), then the no-replay rows (the
    agents with replay, without it).  The robustness grid's seeds and instances vary them
    (:func:`seed_cells`, :func:`instance_cells`)."""
    return _unique(c for env in envs for replay in (True, False) for _, c in agent_rows(extra_env(env), replay))


# --- the robustness study (beyond the paper) -------------------------------------------------

#: Default size of the robustness grid (workflow/config.yaml overrides): seeds are trials
#: 1..SEEDS, instances are 2..INSTANCES+1 (instance 1 is the paper's own).
ROBUSTNESS_SEEDS = 20
ROBUSTNESS_INSTANCES = 20


def robustness_base_cells() -> list[Cell]:
    """The paper cells the robustness study varies: Tables 8-19, 25-35, 37 and 38.

    Not the random-range ablation (Tables 20-24, ten trials already) nor PPO (ten sets).
    """
    return [c for c in discrete_cells() if c.random_range is None] + continuous_cells()


def has_instances(env: str) -> bool:
    """Whether the environment has other instances (its family has an instance suffix)."""
    return registry.lookup_env(env)[0].instance is not None


def instance_env(env: str, instance: int) -> str:
    """The env id of ``instance`` (1: the plain id) of a plain ``env`` id."""
    if instance == 1:
        return env
    family = registry.lookup_env(env)[0]
    if family.instance is None:
        raise registry.EnvIdError(f"env {env!r} has one instance; instance {instance} does not exist")
    env_id = f"{env}-{family.instance.letter}{instance}"
    registry.lookup_env(env_id)  # validates
    return env_id


def door_reachable(env_id: str) -> bool:
    """Whether a goal can be reached from the start (:func:`gdir.envs.base.shortest_path`).

    Drawn maze layouts can wall in the start or the door: seeds 10 (N = 10), 15 (N = 20), 2 and
    9 (N = 100) among 2-21.  Such an instance tests no exploration; the robustness grid skips it.
    An environment that is not a graph (classic control) counts as reachable.
    """
    from gdir.envs import make_env
    from gdir.envs.base import Graph, shortest_path

    env = make_env(env_id)
    return not isinstance(env, Graph) or shortest_path(env) is not None


@cache
def instance_numbers(env: str, instances: int = ROBUSTNESS_INSTANCES) -> tuple[int, ...]:
    """The robustness instances of a plain env id: the first ``instances`` numbers from 2 on
    (skipping those whose goal is unreachable, :func:`door_reachable`, where the family's
    instances are drawn layouts); none for an environment with one instance."""
    family = registry.lookup_env(env)[0]
    if family.instance is None:
        return ()
    check = family.instance.check_reachable
    out, s = [], 2
    while len(out) < instances:
        if not check or door_reachable(instance_env(env, s)):
            out.append(s)
        s += 1
    return tuple(out)


def skipped_instances(env: str, instances: int = ROBUSTNESS_INSTANCES) -> list[int]:
    """Instance numbers passed over by :func:`instance_numbers` (goal unreachable)."""
    taken = instance_numbers(env, instances)
    return [s for s in range(2, (taken[-1] if taken else 1) + 1) if s not in taken]


def seed_cells(cell: Cell, seeds: int = ROBUSTNESS_SEEDS) -> list[Cell]:
    """Trials 1..seeds of a cell (run i of trial k seeded with ``k*100 + i``)."""
    from dataclasses import replace

    return [replace(cell, trial=k) for k in range(1, seeds + 1)]


def instance_cells(cell: Cell, instances: int = ROBUSTNESS_INSTANCES) -> list[Cell]:
    """Trial 0 of a cell on ``instances`` other instances of its environment (none if it has one).

    The instances are :func:`instance_numbers`: 2, 3, ... skipping layouts whose goal is unreachable.
    """
    from dataclasses import replace

    return [replace(cell, env=instance_env(cell.env, s)) for s in instance_numbers(cell.env, instances)]


def seed_invariant(result: dict) -> bool:
    """A result whose runs consumed no random draw cannot depend on its seed.

    ``result`` is a cell's result document; every run must record its ``draws``.
    """
    runs = result["runs_detail"]
    if any("draws" not in r for r in runs):
        raise ValueError(f"{result['cell']['id']}: runs do not record their random draws")
    return all(r["draws"] == 0 for r in runs)


def robustness_cells(
    seed_dependent, seeds: int = ROBUSTNESS_SEEDS, instances: int = ROBUSTNESS_INSTANCES
) -> list[Cell]:
    """The robustness grid: seeds of the seed-dependent base cells, then the instance cells.

    ``seed_dependent(cell) -> bool`` says whether a base cell draws random numbers (from its
    trial-0 result, :func:`seed_invariant`).
    """
    base = robustness_base_cells()
    cells = [c for b in base if seed_dependent(b) for c in seed_cells(b, seeds)]
    cells += [c for b in base for c in instance_cells(b, instances)]
    return _unique(cells)


def beyond_sizes(envs, seeds: int, instances: int, limits=None) -> dict[str, tuple[int, int]]:
    """``{env: (seeds, instances)}`` of the beyond grid: the global sizes, capped per environment by
    ``limits`` (config ``beyond_limits``: ``{env: {"seeds": S, "instances": I}}``; each size is
    min(global, limit); a limit of None lifts the cap; a limit on a registered env that is not one of
    ``envs`` is checked and has no effect).  :class:`CellError` naming an unknown limited env id
    (with the closest valid names) or a size that is not an integer >= 0."""
    envs = [extra_env(e) for e in envs]
    sizes = dict.fromkeys(envs, (seeds, instances))
    for env, limit in (limits or {}).items():
        extra_env(env)  # an unknown or suffixed id: one line with the closest valid names
        if limit is None:
            continue
        got = [limit.get(k) if isinstance(limit, dict) else None for k in ("seeds", "instances")]
        if (
            not isinstance(limit, dict)
            or set(limit) - {"seeds", "instances"}
            or not all(isinstance(x, int) and not isinstance(x, bool) and x >= 0 for x in got)
        ):
            raise CellError(f"beyond_limits[{env!r}] = {limit!r}: give {{seeds: S, instances: I}}, integers >= 0")
        if env not in sizes:
            continue  # a cap on an env this run does not list (the shipped Acrobot cap under other extra_envs)
        sizes[env] = (min(seeds, got[0]), min(instances, got[1]))
    return sizes


def beyond_cells(
    envs, seed_dependent, seeds: int = ROBUSTNESS_SEEDS, instances: int = ROBUSTNESS_INSTANCES, limits=None
) -> list[Cell]:
    """The beyond grid's variation of :func:`beyond_base_cells` (not the base cells): the seeds of
    the base cells for which ``seed_dependent(cell)`` holds, then the instance cells, as
    :func:`robustness_cells` varies the paper's; each environment's sizes are
    :func:`beyond_sizes` (``limits``: config ``beyond_limits``)."""
    sizes = beyond_sizes(envs, seeds, instances, limits)
    base = beyond_base_cells(envs)
    cells = [c for b in base if seed_dependent(b) for c in seed_cells(b, sizes[b.env][0])]
    cells += [c for b in base for c in instance_cells(b, sizes[b.env][1])]
    return _unique(cells)
