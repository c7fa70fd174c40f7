"""The registry (gdir.registry): one record per family and agent, lookups that name the closest
valid names and never default, lazy imports, code hashes that a registration cannot change, and
the environment contract checked for every registered family (gymnasium's env_checker style)."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from dataclasses import replace

import pytest
from conftest import REPO, checkout_env

from gdir import experiments as ex
from gdir import registry
from gdir.cell import Cell, CellError, cell_modules, code_hash, parse_cell
from gdir.envs import EnvIdError, build_env, env_label, env_title, parse_env_id, split_instance
from gdir.rng import LegacyRandom

PAPER_FAMILIES = ("unwalled-maze", "walled-maze", "hanoi", "nim", "cartpole", "mountaincar")


def _python(code: str, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    out = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, env=env or checkout_env(), timeout=300
    )
    assert out.returncode == 0, out.stderr
    return out


# --- the records ---------------------------------------------------------------------------------


def test_the_paper_families_and_agents_in_the_papers_order():
    # First, in the paper's order; a plugin that an earlier test of this process loaded (gdir's
    # own: acrobot, frozenlake, minigrid) comes after them (two xdist workers share the files).
    assert [f.name for f in registry.env_families()][: len(PAPER_FAMILIES)] == list(PAPER_FAMILIES)
    assert [f.name for f in registry.agent_families()] == ["tabular", "go-explore", "ppo"]
    rows = [a for _, a in ex.AGENT_ROWS]
    assert list(registry.agent_names())[: len(rows)] == rows  # Tables 8-19's rows come first
    assert registry.gdir_twins() == (
        ("go-explore-gdir", "go-explore"),
        ("go-explore-count-gdir", "go-explore-count"),
        ("explore-count-gdir", "explore-count"),
    )
    for a in registry.agents():
        assert a.colour and a.label and a.source == "builtin", a
        if a.gdir:  # a GDIR agent shares its twin's hue
            assert a.colour == registry.agent(a.base).colour


def test_the_builtin_index_names_exactly_what_each_module_registers():
    """BUILTIN_ENVS / BUILTIN_AGENTS say which module declares which name (a lookup imports only
    that module): importing each module alone registers exactly the names listed for it."""
    code = """
import importlib, json
from gdir import registry as r
out = {}
for mod in dict.fromkeys([*r.BUILTIN_ENVS.values(), *r.BUILTIN_AGENT_FAMILIES.values(), *r.BUILTIN_AGENTS]):
    before = (set(r._ENVS), set(r._AGENT_FAMILIES), set(r._AGENTS))
    importlib.import_module(mod)
    out[mod] = [sorted(set(r._ENVS) - before[0]), sorted(set(r._AGENT_FAMILIES) - before[1]),
                sorted(set(r._AGENTS) - before[2])]
print(json.dumps(out))
"""
    got = json.loads(_python(code).stdout)
    for mod, (envs, families, agents) in got.items():
        assert envs == sorted(n for n, m in registry.BUILTIN_ENVS.items() if m == mod)
        assert families == sorted(n for n, m in registry.BUILTIN_AGENT_FAMILIES.items() if m == mod)
        want = [
            n if not n.endswith("-") else registry.agent(n + "1").name for n in registry.BUILTIN_AGENTS.get(mod, ())
        ]
        assert agents == sorted(want)


def test_an_env_id_begins_with_its_familys_name():
    for fam in registry.env_families():
        for env in fam.examples:
            assert env.startswith(fam.name), (fam.name, env)
            assert registry.lookup_env(env)[0] is fam


# --- lookups ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("bad", "closest"),
    [
        ("walled-maze-1O", "walled-maze-10"),
        ("walld-maze-10", "walled-maze-10"),
        ("cartpol-50", "cartpole-50"),
        ("hanoi", "hanoi-N"),
    ],
)
def test_an_unknown_env_is_one_line_with_the_closest_names(bad, closest):
    with pytest.raises(EnvIdError) as info:
        parse_env_id(bad)
    msg = str(info.value)
    assert "\n" not in msg and repr(bad) in msg and "closest: " in msg
    assert closest in msg.split("closest: ")[1].split(";")[0]


def test_an_unknown_agent_or_family_never_defaults():
    with pytest.raises(CellError, match=r"unknown agent 'explore-cont-gdir'; closest: explore-count-gdir"):
        parse_cell("walled-maze-10/explore-cont-gdir/replay/trial-0")
    with pytest.raises(registry.RegistryError, match="unknown agent"):
        Cell("walled-maze-10", "go-explorer", True).family  # noqa: B018  (a default used to answer)
    with pytest.raises(registry.RegistryError, match="closest: walled-maze"):
        registry.env_family("walled-mazes")
    with pytest.raises(registry.RegistryError, match="closest: go-explore"):
        registry.agent_family("go-explor")


def test_duplicate_and_malformed_records_are_refused():
    fam = registry.env_family("hanoi")
    assert registry.register_env(fam) == fam  # the same record again: a no-op
    with pytest.raises(registry.RegistryError, match="already registered"):
        registry.register_env(replace(fam, label="Hanoi!"))
    with pytest.raises(registry.RegistryError, match="kind"):
        replace(fam, name="x", kind="graph")
    with pytest.raises(registry.RegistryError, match="applies_to"):
        registry.AgentSpec("x", "tabular", "X", "k", 99, applies_to=("grid",))


def test_labels_and_titles_come_from_the_records():
    assert env_label("walled-maze-100") == "Walled Maze 100x100"
    assert env_label("cartpole-50r-s3") == "Cart Pole 50R (instance 3)"
    assert env_title("hanoi-7") == "Towers of Hanoi with 7 disks"
    assert env_title("mountaincar-repeat") == "Mountain Car with 10 repeated actions (binary reward)"
    assert registry.agent_label("explore-count-random-5") == "Explore-Count random [-5,0]"
    assert registry.agent_label("ppo-discrete") == "PPO (Discretized State)"
    assert registry.agent_label("ppo-discrete", short=True) == "PPO (discrete)"


# --- imports: a lookup imports its own families only; listing the paper imports no plugin --------


def test_a_cell_lookup_imports_only_its_own_families_modules():
    code = """
import sys
from gdir.experiments import parse_cell, cell_modules
c = parse_cell("hanoi-3/q-test/no-replay/trial-0"); cell_modules(c)
print(" ".join(sorted(m for m in sys.modules if m.startswith("gdir."))))
"""
    mods = set(_python(code).stdout.split())
    assert {"gdir.envs.hanoi", "gdir.agents.tabular"} <= mods
    assert not mods & {
        "gdir.envs.maze",
        "gdir.envs.nim",
        "gdir.envs.classic_family",
        "gdir.agents.go_explore",
        "gdir.agents.ppo_family",
    }


def test_listing_the_papers_cells_reads_no_entry_point_and_imports_no_torch():
    code = """
import sys
from gdir import experiments as ex, registry
for c in ex.all_cells() + ex.robustness_cells(lambda c: True, 1, 2):
    ex.cell_modules(ex.parse_cell(c.id))
print(registry._entry_points.cache_info().currsize, registry._LOADED_PLUGINS,
      [m for m in ("torch", "gymnasium", "minigrid", "stable_baselines3") if m in sys.modules])
"""
    assert _python(code).stdout.split("\n")[0] == "0 set() []"


# --- code hashes -----------------------------------------------------------------------------------


def _paper_cells() -> list[Cell]:
    return ex.all_cells() + ex.robustness_cells(lambda c: True, 2, 2)


def test_registering_an_environment_changes_no_existing_cells_hash():
    cells = _paper_cells()
    before = {c.id: (cell_modules(c), code_hash(c)) for c in cells}
    corridor = registry.EnvFamily(
        name="zz-line",
        pattern="zz-line-N",
        parse=lambda e: (int(e.rsplit("-", 1)[1]),) if e.startswith("zz-line-") and e[8:].isdigit() else None,
        build=lambda p, s: None,
        kind="discrete",
        label="Line",
        gdir="none",
        modules=("tests/test_registry.py",),
    )
    registry.register_env(corridor)
    try:
        assert registry.lookup_env("zz-line-4")[0].name == "zz-line"
        after = {c.id: (cell_modules(c), code_hash(c)) for c in cells}
    finally:
        registry.unregister_env("zz-line")
    assert after == before
    assert not any("tests/test_registry.py" in mods for mods, _ in after.values())


def test_the_ppo_code_hash_is_unchanged():
    """PPO sets hash summary.py, classic.py, ppo.py (path, NUL, bytes; 16 hex digits), and that
    is the hash the committed sets record."""
    recorded = {}
    for c in ex.ppo_cells():
        path = REPO / "results" / f"{c.id}.json"
        if path.exists():
            h = json.loads(path.read_text())["provenance"].get("code_hash")
            if h is not None:
                recorded[c.id] = h
    want = hashlib.sha256()
    for rel in ("gdir/summary.py", "gdir/envs/classic.py", "gdir/agents/ppo.py"):
        want.update(rel.encode() + b"\0" + (REPO / rel).read_bytes())
    for c in ex.ppo_cells():
        assert cell_modules(c) == ("gdir/summary.py", "gdir/envs/classic.py", "gdir/agents/ppo.py")
        assert code_hash(c) == want.hexdigest()[:16]
    assert recorded and set(recorded.values()) == {want.hexdigest()[:16]}


def test_a_cells_modules_are_its_families_and_the_shared_code():
    c = parse_cell("cartpole-50-s2/explore-count/replay/trial-0")
    assert cell_modules(c) == (
        *registry.ALGORITHM4_MODULES,
        "gdir/envs/classic.py",
        "gdir/envs/classic_family.py",
        "gdir/envs/instances.py",
        "gdir/agents/go_explore.py",
        "gdir/agents/replay.py",
        "gdir/agents/trajectory.py",
    )
    assert cell_modules(parse_cell("unwalled-maze-10-l3/td-test/no-replay/trial-0")) == (
        *registry.ALGORITHM4_MODULES,
        "gdir/envs/maze.py",
        "gdir/agents/tabular.py",
        "gdir/agents/trajectory.py",
    )


# --- the grid reads the registry ---------------------------------------------------------------------


def test_agent_rows_and_beyond_cells():
    assert ex.agent_rows("walled-maze-100", True) == ex.table_rows(16)
    assert ex.agent_rows("walled-maze-100", False) == ex.table_rows(19)
    base = ex.beyond_base_cells(["hanoi-4"])
    n_replay = sum(registry.agent(a).replay for a in ex.TABLE_AGENTS)
    assert len(base) == len(ex.TABLE_AGENTS) + n_replay
    assert {c.env for c in base} == {"hanoi-4"}
    with pytest.raises(CellError, match="closest: hanoi-N"):
        ex.extra_env("hanoi")
    with pytest.raises(CellError, match="plain id"):
        ex.extra_env("cartpole-50-s2")
    # PPO applies to continuous environments only: no PPO row on a discrete one
    assert not any(registry.agent(c.agent).family == "ppo" for c in ex.beyond_base_cells(["cartpole-20"]))


def test_instances_follow_the_families_suffix():
    assert ex.has_instances("unwalled-maze-10") and not ex.has_instances("walled-maze-10")
    assert ex.instance_env("mountaincar-repeat", 4) == "mountaincar-repeat-s4"
    assert split_instance("unwalled-maze-20-l3") == ("unwalled-maze-20", 3)
    # drawn layouts whose door is walled in are skipped (the family asks for the check)
    assert registry.env_family("unwalled-maze").instance.check_reachable
    assert 10 not in ex.instance_numbers("unwalled-maze-10", 20)


# --- the environment contract, for every registered family ----------------------------------------


def _snapshot(ep):
    return (ep.key, ep.reward, ep.done, ep.steps, tuple(ep.valid_actions()))


@pytest.mark.parametrize("family", PAPER_FAMILIES)
def test_every_registered_family_honours_the_contract(family):
    """base.py's contract: reset, valid actions in canonical order, step, key, reward/done,
    steps, branch (independent and cheap), lookahead (= branch + step), GDIR, step limit, and
    Table-6-style metadata; stepping is deterministic."""
    fam = registry.env_family(family)
    env_id = fam.examples[0]
    env = build_env(env_id)
    assert env.env_id == env_id and isinstance(env.step_limit, int) and env.step_limit > 0
    info = registry.resolve(fam.info)(env) if fam.info else env.info()
    assert all(isinstance(getattr(info, f), str) and getattr(info, f) for f in info.__dataclass_fields__)

    def walk(seed):
        chooser, rng = LegacyRandom(seed), LegacyRandom(seed + 1)
        ep, trace = env.reset(), []
        for _ in range(min(env.step_limit, 60)):
            valid = ep.valid_actions()
            assert len(set(valid)) == len(valid)
            for a, key, reward, gdir, _nxt in ep.lookahead():
                b = ep.branch()
                b.step(a, rng)
                assert (key, reward) == (b.key, b.reward) and gdir == pytest.approx(b.intrinsic())
            before = _snapshot(ep)
            branch = ep.branch()
            a = valid[chooser.randint(len(valid))] if valid else 0
            ep.step(a, rng)
            assert _snapshot(branch) == before  # a branch is independent of the episode
            assert isinstance(ep.intrinsic(), float)
            trace.append(_snapshot(ep))
            if ep.done:
                break
        return trace

    assert walk(3) == walk(3)
    assert fam.fields_of(registry.lookup_env(env_id)[1]).keys() == {"size", "repeated"}
    assert fam.kind == ("discrete" if registry.resolve(fam.build) and hasattr(env, "successors") else "continuous")
