"""Plugins fail one at a time (issue 23), and a plugin may bring agents as well as environments.

The plugins are the small packages of ``tests/contract_pkg``, installed for a second process by
:func:`conftest.plugin_env` (one distribution record each, as pip writes it): a healthy
key-and-door corridor (``keydoor``), a module that fails to import (``broken``), a family whose
``modules`` names a file that does not exist (``wrongpath``) and an agent (``greedy``, entry-point
group ``gdir.agents``).
"""

from __future__ import annotations

import importlib
import sys
from importlib.metadata import EntryPoint

import pytest
from conftest import CONTRACT_PKG, plugin_env, readme_example, run_gdir

from gdir import registry

BROKEN = "plugin 'broken' = 'broken_env:register' (group gdir.envs) failed to load: ModuleNotFoundError: No module named 'a_module_that_is_not_installed'"
WRONG_PATH = "env family 'wrongpath': module 'wrongpath_env/envs.py' is not importable (no such module on sys.path)"


@pytest.fixture(scope="module")
def env(tmp_path_factory):
    return plugin_env(tmp_path_factory.mktemp("site"), "keydoor", "broken", "wrongpath", "greedy")


def test_gdir_envs_lists_every_healthy_family_and_names_the_broken_plugins(env, tmp_path):
    out = run_gdir("envs", cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr
    listed = [line.split("\t")[0] for line in out.stdout.splitlines()[1:]]
    assert listed[: len(registry.BUILTIN_ENVS)] == list(registry.BUILTIN_ENVS)  # the paper's, in its order
    assert {"keydoor", "acrobot", "frozenlake", "minigrid-doorkey"} <= set(listed)
    assert "broken" not in listed and "wrongpath" not in listed
    assert out.stderr.splitlines() == [
        f"gdir: warning: {BROKEN}",
        f"gdir: warning: plugin 'wrongpath' = 'wrongpath_env:register' (group gdir.envs) failed to load: {WRONG_PATH}",
    ]


def test_an_id_typo_gets_the_closest_names_with_the_broken_plugins_as_a_note(env, tmp_path):
    out = run_gdir("run", "keydor-12/random/no-replay/trial-0", "--out", "-", cwd=tmp_path, env=env)
    assert out.returncode == 2
    (line,) = out.stderr.splitlines()
    assert line.startswith("gdir: error: unknown env 'keydor-12'; closest: keydoor-12")
    assert line.endswith(
        f"(note: {BROKEN}; plugin 'wrongpath' = 'wrongpath_env:register' (group gdir.envs) failed to load: {WRONG_PATH})"
    )


def test_an_agent_typo_gets_the_closest_names_with_the_broken_plugins_as_a_note(env, tmp_path):
    out = run_gdir("run", "keydoor-12/greedy-gdri/no-replay/trial-0", "--out", "-", cwd=tmp_path, env=env)
    assert out.returncode == 2
    (line,) = out.stderr.splitlines()
    assert "unknown agent 'greedy-gdri'; closest: greedy-gdir" in line and f"(note: {BROKEN}" in line


@pytest.mark.parametrize(
    ("cell", "why"),
    [
        ("broken-5/random/no-replay/trial-0", BROKEN),
        ("wrongpath-5/random/no-replay/trial-0", WRONG_PATH),
    ],
)
def test_an_id_of_a_broken_plugin_gets_that_plugins_error_in_one_line(env, tmp_path, cell, why):
    out = run_gdir("run", cell, "--out", "-", cwd=tmp_path, env=env)
    assert out.returncode == 2
    (line,) = out.stderr.splitlines()
    assert line.startswith(f"gdir: error: env '{cell.split('/')[0]}': plugin ") and line.endswith(why)


def test_the_paper_and_the_healthy_plugin_run_beside_a_broken_one(env, tmp_path):
    for cell in ("walled-maze-10/random/no-replay/trial-0", "keydoor-12/explore-count-gdir/replay/trial-0"):
        out = run_gdir("run", cell, "--out", "-", cwd=tmp_path, env=env)
        assert out.returncode == 0, out.stderr
        assert out.stderr == ""


def test_gdir_agents_lists_a_plugin_agent(env, tmp_path):
    out = run_gdir("agents", cwd=tmp_path, env=env)
    assert out.returncode == 0
    rows = {line.split("\t")[0]: line.split("\t") for line in out.stdout.splitlines()[1:]}
    assert rows["greedy-gdir"][1:4] == ["greedy", "Greedy GDIR", "discrete"]
    assert rows["greedy-gdir"][-1] == "plugin greedy (greedy_agent:register)"
    assert rows["random"][-1] == "builtin"


def test_a_plugin_agent_runs_a_cell_through_gdir_run(env, tmp_path):
    out = run_gdir("run", "keydoor-12/greedy-gdir/no-replay/trial-0", cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "results" / "keydoor-12" / "greedy-gdir" / "no-replay" / "trial-0.json").exists()


# --- in this process ----------------------------------------------------------------------------------


@pytest.fixture
def contract_pkg():
    """``tests/contract_pkg`` importable; every record and failure of a test's plugins forgotten after it."""
    sys.path.insert(0, str(CONTRACT_PKG))
    tables = (registry._ENVS, registry._AGENT_FAMILIES, registry._AGENTS)
    had = [dict(t) for t in tables]
    loaded, broken = set(registry._LOADED_PLUGINS), dict(registry._BROKEN)
    yield
    sys.path.remove(str(CONTRACT_PKG))
    for table, old in zip(tables, had):
        table.clear()
        table.update(old)
    registry._LOADED_PLUGINS.clear()
    registry._LOADED_PLUGINS.update(loaded)
    registry._BROKEN.clear()
    registry._BROKEN.update(broken)
    registry._clear_caches()


def test_a_plugin_agent_computes_a_cell_by_algorithm_4(contract_pkg):
    from gdir.compute import compute_cell
    from gdir.experiments import parse_cell

    assert registry._load_plugin(EntryPoint("greedy", "greedy_agent:register", registry.AGENT_ENTRY_POINT_GROUP))
    doc = compute_cell(parse_cell("walled-maze-10/greedy-gdir/no-replay/trial-0"))
    assert doc["summary"]["runs"] == 100
    assert [r["memory"] for r in doc["runs_detail"]] == [None] * 100


def test_a_plugin_that_fails_midway_registers_nothing(contract_pkg, tmp_path):
    (tmp_path / "halfway_env.py").write_text(
        "import keydoor_env\n"
        "def register():\n"
        "    keydoor_env.register()\n"
        "    raise RuntimeError('second family failed')\n"
    )
    sys.path.insert(0, str(tmp_path))
    try:
        ep = EntryPoint("keydoor", "halfway_env:register", registry.ENTRY_POINT_GROUP)
        assert registry._load_plugin(ep) is False
        assert "keydoor" not in registry._ENVS
        assert registry.broken_plugins()["keydoor"].endswith("failed to load: RuntimeError: second family failed")
        with pytest.raises(registry.EnvIdError, match="^env 'keydoor-12': plugin 'keydoor' = 'halfway_env:register'"):
            registry.lookup_env("keydoor-12")
    finally:
        sys.path.remove(str(tmp_path))


def test_an_entry_point_named_otherwise_than_its_family_is_broken(contract_pkg):
    ep = EntryPoint("kd", "keydoor_env:register", registry.ENTRY_POINT_GROUP)
    assert registry._load_plugin(ep) is False
    assert "keydoor" not in registry._ENVS
    assert registry.broken_plugins()["kd"].endswith(
        "failed to load: it registers env family 'keydoor', whose name does not begin with the entry point's name"
        " 'kd': name the entry point after the env family (or the prefix its names share)"
    )


def test_reload_plugins_tries_a_broken_plugin_again(contract_pkg):
    ep = EntryPoint("keydoor", "keydoor_env_not_yet:register", registry.ENTRY_POINT_GROUP)
    assert registry._load_plugin(ep) is False
    assert registry._load_plugin(ep) is False  # remembered, not tried again
    registry.reload_plugins()
    assert "keydoor" not in registry.broken_plugins()
    importlib.import_module("keydoor_env")
    assert registry._load_plugin(EntryPoint("keydoor", "keydoor_env:register", registry.ENTRY_POINT_GROUP))
    assert registry.lookup_env("keydoor-12")[0].name == "keydoor"


def test_the_readme_agent_computes_a_cell(contract_pkg, tmp_path):
    from gdir.compute import compute_cell
    from gdir.experiments import parse_cell

    module = readme_example(tmp_path, "# my_agents/greedy.py")
    sys.path.insert(0, str(tmp_path))
    try:
        module.register()
        readme = compute_cell(parse_cell("walled-maze-10/greedy-gdir/no-replay/trial-0"))
    finally:
        sys.path.remove(str(tmp_path))
        for name in [m for m in sys.modules if m == "my_agents" or m.startswith("my_agents.")]:
            del sys.modules[name]
    registry.unregister_agent("greedy-gdir")
    registry._AGENT_FAMILIES.pop("greedy")
    assert registry._load_plugin(EntryPoint("greedy", "greedy_agent:register", registry.AGENT_ENTRY_POINT_GROUP))
    tested = compute_cell(parse_cell("walled-maze-10/greedy-gdir/no-replay/trial-0"))
    assert readme["runs_detail"] == tested["runs_detail"]  # the README's agent is the tested one
