"""The test helpers themselves: second processes run this checkout, oracles are required in CI.

A decoy ``gdir`` package (whose ``cli`` prints ``DECOY``) is put where another working copy
would be found: on ``PYTHONPATH`` and in the working directory.  :func:`conftest.run_gdir`
must still run the checkout whose ``tests/`` holds this file.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from conftest import REFERENCE, REPO, checkout_env, in_ci, require_file, run_gdir, run_python


@pytest.fixture
def decoy(tmp_path) -> Path:
    pkg = tmp_path / "gdir"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "cli.py").write_text("print('DECOY')\n")
    return tmp_path


def test_repo_is_the_checkout_holding_this_file():
    assert REPO == Path(__file__).resolve().parent.parent
    assert (REPO / "gdir" / "cli.py").is_file()
    assert (REPO / "tests" / "conftest.py").is_file()


def test_subprocess_imports_gdir_from_this_checkout(decoy):
    env = {**os.environ, "PYTHONPATH": str(decoy)}
    proc = run_python("-c", "import gdir, json; print(json.dumps(gdir.__file__))", cwd=decoy, env=env)
    assert proc.returncode == 0, proc.stderr
    where = Path(json.loads(proc.stdout)).resolve()
    assert where == REPO / "gdir" / "__init__.py"


def test_run_gdir_runs_this_checkout_not_a_decoy(decoy):
    env = {**os.environ, "PYTHONPATH": str(decoy)}
    proc = run_gdir("cells", "ppo", cwd=decoy, env=env)
    assert proc.returncode == 0, proc.stderr
    assert "DECOY" not in proc.stdout
    assert proc.stdout.splitlines()[0].startswith("cartpole-")


def test_checkout_env_puts_the_repo_first_once():
    env = checkout_env({"PYTHONPATH": os.pathsep.join(["/elsewhere", str(REPO)]), "X": "1"})
    assert env["PYTHONPATH"].split(os.pathsep) == [str(REPO), "/elsewhere"]
    assert env["X"] == "1" and env["PYTHONSAFEPATH"] == "1"
    assert checkout_env({})["PYTHONPATH"] == str(REPO)


def test_reference_default_is_beside_the_repository(monkeypatch):
    if os.environ.get("GDIR_REFERENCE"):
        assert str(REFERENCE) == os.environ["GDIR_REFERENCE"]
    else:
        assert REFERENCE == REPO.parent / "shared" / "reference"


CHILD = """
import pytest
from conftest import require_file

def test_needs_it():
    require_file({path!r}, "the reference traces")
"""


@pytest.mark.parametrize("ci", [True, False])
def test_require_file_fails_in_ci_and_skips_elsewhere(tmp_path, ci):
    """Run a one-test pytest session against a missing file with and without ``CI=true``."""
    missing = tmp_path / "nowhere" / "notebook-traces.json"
    (tmp_path / "test_child.py").write_text(CHILD.format(path=str(missing)))
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    if ci:
        env["CI"] = "true"
    proc = run_python(
        "-m",
        "pytest",
        "-q",
        "-rs",
        "-p",
        "no:cacheprovider",
        "--rootdir",
        str(tmp_path),
        "-o",
        "addopts=",
        "--confcutdir",
        str(REPO / "tests"),
        "-c",
        os.devnull,
        str(tmp_path / "test_child.py"),
        cwd=tmp_path,
        env={**env, "PYTHONPATH": str(REPO / "tests")},
    )
    out = proc.stdout + proc.stderr
    assert str(missing) in out and "the reference traces" in out, out
    if ci:
        assert proc.returncode == 1, out
        assert "1 failed" in out and "missing under CI=true" in out
    else:
        assert proc.returncode == 0, out
        assert "1 skipped" in out


def test_require_file_returns_an_existing_path(tmp_path):
    f = tmp_path / "x"
    f.write_text("")
    assert require_file(f, "x") == f


def test_in_ci_reads_the_variable(monkeypatch):
    monkeypatch.setenv("CI", "true")
    assert in_ci()
    monkeypatch.setenv("CI", "false")
    assert not in_ci()
    monkeypatch.delenv("CI")
    assert not in_ci()
