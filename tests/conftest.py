"""Shared test data and helpers.

- :func:`run_gdir` runs ``python -m gdir.cli`` (or any ``-m`` module, via :func:`run_python`) in
  a second process on *this* checkout: the repository root, resolved from this file, is put
  first on ``PYTHONPATH``, whatever ``gdir`` is installed in the interpreter's environment.
- :func:`require_file` guards a test on an oracle or a committed artifact: under ``CI=true`` a
  missing file fails the test with a message naming it; elsewhere the test is skipped, saying
  which file is missing.
- :data:`REFERENCE` is the folder of the authors' reference traces: ``GDIR_REFERENCE`` if set,
  else ``<repository root>/../shared/reference``.
- :func:`committed_frame` is ``gdir.frame.load_frame`` of the committed ``results/``, built once per
  test run (4 CPU-seconds) and shared by the pytest-xdist workers through the run's temporary folder.
"""

from __future__ import annotations

import fcntl
import os
import pickle
import signal
import subprocess
import sys
from pathlib import Path

import pytest

# pytest caches the assertion-rewritten test modules in tests/__pycache__; under an environment's
# PYTHONDONTWRITEBYTECODE (this machine's shells set it) every run and every xdist worker rewrites
# all 45 of them again: 9 s of collection against 3 s.  The test process writes bytecode whatever
# the environment says (subprocesses keep it); gdir's own modules never go through .pyc files
# (gdir/sources.py compiles their bytes), so the code hashes are unaffected.
sys.dont_write_bytecode = False

# A shell starts a background job (`cmd &` without job control) with SIGINT ignored, and an
# ignored signal is inherited through exec: every process a test starts would then ignore the
# SIGINT that the interrupt tests send.  Handling it here gives the children the default.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

#: The root of the checkout under test.
REPO = Path(__file__).resolve().parents[1]
#: The reference traces' folder (override: ``GDIR_REFERENCE``).
REFERENCE = Path(os.environ.get("GDIR_REFERENCE") or REPO.parent / "shared" / "reference")
TRACES = REFERENCE / "notebook-traces.json"


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def require(condition: bool, what: str) -> None:
    """Fail under ``CI=true`` (else skip) unless ``condition``; ``what`` says what is missing."""
    if condition:
        return
    if in_ci():
        pytest.fail(f"missing under CI=true: {what}", pytrace=False)
    pytest.skip(f"missing: {what} (under CI=true this fails)")


def require_file(path: str | os.PathLike, what: str) -> Path:
    """``path`` if it exists; else fail under ``CI=true`` or skip, naming ``what`` and the path."""
    path = Path(path)
    require(path.exists(), f"{what} ({path})")
    return path


def checkout_env(env: dict[str, str] | None = None) -> dict[str, str]:
    """``env`` (default: this process's environment) with the checkout first on ``PYTHONPATH``.

    ``PYTHONSAFEPATH`` keeps ``python -m`` from putting the working directory before it, so a
    ``gdir`` folder in ``cwd`` cannot shadow the checkout either.
    """
    env = dict(os.environ if env is None else env)
    rest = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p and Path(p).resolve() != REPO]
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *rest])
    env["PYTHONSAFEPATH"] = "1"
    return env


def run_python(*args: str, cwd, timeout: float = 120, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """``sys.executable *args`` in ``cwd`` on this checkout (see :func:`checkout_env`)."""
    return subprocess.run(
        [sys.executable, *args],
        cwd=cwd,
        env=checkout_env(env),
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def run_gdir(*args: str, cwd, timeout: float = 120, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """``python -m gdir.cli *args`` in ``cwd`` on this checkout."""
    return run_python("-m", "gdir.cli", *args, cwd=cwd, timeout=timeout, env=env)


@pytest.fixture
def walled_maze_10_picture() -> list[str]:
    """The 10x10 Walled Maze drawn by hand: walls on column 4, row 5 and column 8 from row 1
    down, openings (5,2), (5,6), (7,4), (5,9); X the agent, D the door."""
    return [
        "X...#.....",
        "....#...#.",
        "....#...#.",
        "....#...#.",
        "....#...#.",
        "##.###.##.",
        "....#...#.",
        "........#.",
        "....#...#.",
        "....#...#D",
    ]


def mann_whitney_two_sided(ours: list[float], paper: list[float]) -> tuple[float, float]:
    """(U of ``ours``, two-sided p) by hand: U counts pairs (ties 1/2); p from the normal
    approximation with continuity and tie corrections (``math.erfc``, no scipy)."""
    from collections import Counter
    from math import erfc, sqrt

    n1, n2 = len(ours), len(paper)
    u = sum((a > b) + 0.5 * (a == b) for a in ours for b in paper)
    n = n1 + n2
    ties = sum(t**3 - t for t in Counter([*ours, *paper]).values())
    var = n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1)))
    if var == 0:
        return u, 1.0
    z = (abs(u - n1 * n2 / 2) - 0.5) / sqrt(var)
    return u, min(1.0, erfc(z / sqrt(2)))


def shipped_limits_lifted() -> str:
    """``beyond_limits={acrobot: null}`` for ``snakemake --config``: the shipped config's caps on the
    beyond grid lifted, for a run with other extra_envs (a limited env id must be one of them, and
    ``--config`` merges into the shipped mapping rather than replacing it)."""
    import yaml

    shipped = yaml.safe_load((REPO / "workflow" / "config.yaml").read_text()).get("beyond_limits") or {}
    return "beyond_limits={" + ", ".join(f"{e}: null" for e in shipped) + "}"


@pytest.fixture(scope="session")
def committed_frame(tmp_path_factory):
    """``gdir.frame.load_frame(REPO / "results")``, read once per test run; callers must not modify it.

    Under pytest-xdist each worker is a process of its own: the first to ask loads the frame and
    pickles it into the folder the workers' temporary folders share, the others wait on a lock
    and read the pickle (an exact copy: dtypes, categories and index included).
    """
    from gdir.frame import load_frame

    results = require_file(REPO / "results", "the committed results")
    if os.environ.get("PYTEST_XDIST_WORKER") is None:
        return load_frame(results)
    shared = tmp_path_factory.getbasetemp().parent
    with open(shared / "committed-frame.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        cache = shared / "committed-frame.pickle"
        if cache.exists():
            return pickle.loads(cache.read_bytes())
        frame = load_frame(results)
        tmp = cache.with_suffix(".tmp")
        tmp.write_bytes(pickle.dumps(frame))
        tmp.rename(cache)
        return frame
