"""The results frame: every cached cell as one row of a tidy pandas DataFrame.

One loader (:func:`load_frame`) builds the frame from the result JSONs under a results folder;
every consumer (robustness, claims audit, figures) starts from it.  Long format, one row per
cell, with ordered categoricals for ``env_base`` and ``agent`` so that sorting follows the
paper (Tables 8-39: the environment order of :data:`gdir.experiments.AGENT_TABLES`, the agent
order of :data:`gdir.experiments.AGENT_ROWS`), not the alphabet.

The column contract (:data:`COLUMNS` gives the dtypes, in this order):

- ``cell_id`` the cell id (its path under the folder); ``root`` the results folder it was read
  from; ``fidelity`` the result's fidelity (``paper``, ``clean``, ``paper-without:...``).
- ``env`` the env id as in the cell id (instance suffix included); ``env_base`` the env id
  without the instance suffix (ordered: paper order, then by registered family and size);
  ``env_family`` the registered family's name (the paper's: ``unwalled-maze``, ``walled-maze``,
  ``hanoi``, ``nim``, ``cartpole``, ``mountaincar``); ``size`` and ``repeated`` the family's
  fields (:attr:`gdir.registry.EnvFamily.fields`: N of a maze, Hanoi or Nim, G of Cart Pole, NA
  for Mountain Car; the repeated-state/-action variant); ``instance`` 1 for the paper's
  instance, else S of the instance suffix (``-lS``, ``-sS``).
- ``agent`` the agent id (ordered as the registry orders agents: paper rows, random-range by R,
  PPO); ``agent_base`` the agent its spec names as base (``explore-count`` for random-range,
  the agent without ``-gdir``); ``gdir`` whether it is a GDIR variant; ``random_range`` R of
  ``explore-count-random-R`` (NA otherwise); ``replay`` hippocampal replay on; ``trial`` k.
- ``runs`` runs in ``runs_detail`` (a PPO set stops at its first solve); ``solve_count``;
  ``solve_rate`` = solve_count / runs; ``first_solve_run`` (1-based, NA if unsolved);
  ``first_solve_run_budget`` the same with an unsolved cell counted as ``runs`` (the paper's
  rule for PPO averages); ``first_solve_memory`` memory size at the first solve (NA if
  unsolved or PPO); ``steps_avg``, ``steps_min``, ``steps_max`` over solved runs (NaN if none).
- ``random_draws`` generator words consumed by all runs (NA if the runs predate the count);
  ``seed_invariant`` ``random_draws == 0`` (NA likewise).
- ``cpu_seconds``, ``wall_seconds``, ``code_hash`` from the result's provenance.

Every row is keyed by :data:`KEY` (folder, environment and its instance, agent, replay,
trial): two results with one key are an error naming both, never averaged or silently picked.
A missing results folder, or one without a result file, is an error naming it
(:class:`MissingResults`, a :class:`~gdir.results.ResultError`: one line from the CLI).

:func:`load_runs` is the per-run companion (one row per run of each cell, from
``runs_detail``) that the run-by-run figures read.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

import pandas as pd

from gdir import experiments as ex
from gdir import registry
from gdir.envs import split_instance
from gdir.results import ResultError, load_result

#: Columns of the frame, in order, with their dtypes (the module docstring says what each holds).
COLUMNS: dict[str, str] = {
    "cell_id": "object",
    "root": "object",
    "fidelity": "category",
    "env": "object",
    "env_base": "category",  # ordered
    "env_family": "category",
    "size": "Int64",
    "repeated": "bool",
    "instance": "Int64",
    "agent": "category",  # ordered
    "agent_base": "category",
    "gdir": "bool",
    "random_range": "Int64",
    "replay": "bool",
    "trial": "int64",
    "runs": "int64",
    "solve_count": "int64",
    "solve_rate": "float64",
    "first_solve_run": "Int64",
    "first_solve_run_budget": "int64",
    "first_solve_memory": "Int64",
    "steps_avg": "float64",
    "steps_min": "float64",
    "steps_max": "float64",
    "random_draws": "Int64",
    "seed_invariant": "boolean",
    "cpu_seconds": "float64",
    "wall_seconds": "float64",
    "code_hash": "object",
}


def __getattr__(name: str):
    # Derived from the registry on each access (a plugin's families and agents included).
    if name == "ENV_FAMILIES":
        return tuple(f.name for f in registry.env_families())
    if name == "PAPER_AGENTS":
        return tuple(a for _, a in ex.AGENT_ROWS)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def env_fields(env: str) -> dict:
    """``env_base``, ``env_family``, ``size``, ``repeated``, ``instance`` of an env id.

    ``size`` and ``repeated`` are the family's (:attr:`gdir.registry.EnvFamily.fields`).
    """
    base, instance = split_instance(env)
    family, params, _ = registry.lookup_env(base)
    f = family.fields_of(params)
    size = pd.NA if f["size"] is None else f["size"]
    return dict(env_base=base, env_family=family.name, size=size, repeated=bool(f["repeated"]), instance=instance)


def agent_fields(agent: str) -> dict:
    """``agent_base``, ``gdir``, ``random_range`` of an agent id (its registered spec)."""
    spec = registry.agent(agent)
    r = registry.agent_params(agent).get("R")
    return dict(agent_base=spec.base or agent, gdir=spec.gdir, random_range=pd.NA if r is None else int(r))


def _env_sort_key(env_base: str) -> tuple:
    family, params, _ = registry.lookup_env(env_base)
    return (registry.env_families().index(family), family.sort_of(params))


def env_order(extra: Iterable[str] = ()) -> list[str]:
    """Base env ids in the paper's order (Tables 8-38), extra ones merged in by family and size."""
    paper = list(dict.fromkeys(env for env, _ in ex.AGENT_TABLES.values()))
    return sorted(set(paper) | set(extra), key=_env_sort_key)


def _agent_sort_key(agent: str) -> tuple:
    spec = registry.agent(agent)
    params = registry.agent_params(agent)
    return (spec.order, spec.name, tuple(int(v) if v.isdigit() else v for _, v in sorted(params.items())))


def agent_order(extra: Iterable[str] = ()) -> list[str]:
    """Agent ids in the paper's row order, ``explore-count-random-R`` by R, then PPO (the
    registry's order, :attr:`gdir.registry.AgentSpec.order`)."""
    known = [*(a for _, a in ex.AGENT_ROWS), *ex.random_range_agents(), *ex.PPO_AGENTS]
    return sorted(set(known) | set(extra), key=_agent_sort_key)


def cell_row(doc: dict, root: str) -> dict:
    """The frame row of one loaded result document."""
    cell, s, prov = doc["cell"], doc["summary"], doc.get("provenance", {})
    runs = int(s["runs"])
    first = s["first_solve_run"]
    detail = doc["runs_detail"]
    draws = pd.NA
    if detail and all("draws" in r for r in detail):
        draws = int(sum(r["draws"] for r in detail))
    row = dict(
        cell_id=cell["id"],
        root=root,
        fidelity=doc["fidelity"],
        env=cell["env"],
        **env_fields(cell["env"]),
        agent=cell["agent"],
        **agent_fields(cell["agent"]),
        replay=bool(cell["replay"]),
        trial=int(cell["trial"]),
        runs=runs,
        solve_count=int(s["solve_count"]),
        solve_rate=s["solve_count"] / runs,
        first_solve_run=pd.NA if first is None else int(first),
        first_solve_run_budget=runs if first is None else int(first),
        first_solve_memory=pd.NA if s["first_solve_memory"] is None else int(s["first_solve_memory"]),
        steps_avg=_float(s["steps_avg"]),
        steps_min=_float(s["steps_min"]),
        steps_max=_float(s["steps_max"]),
        random_draws=draws,
        seed_invariant=pd.NA if draws is pd.NA else draws == 0,
        cpu_seconds=_float(prov.get("cpu_seconds")),
        wall_seconds=_float(prov.get("wall_seconds")),
        code_hash=prov.get("code_hash"),
    )
    return row


def _float(x) -> float:
    return float("nan") if x is None else float(x)


#: The columns that identify a row: no two rows of a frame share them.
KEY = ("root", "env_base", "instance", "agent", "replay", "trial")


class MissingResults(ResultError):
    """A results folder that is missing or holds no result file (the message names it)."""


def result_files(root: str | os.PathLike) -> list[tuple[Path, str]]:
    """``(path, cell id)`` of every result JSON under ``root``, sorted by cell id.

    :class:`MissingResults` when ``root`` is not a folder or holds no ``*.json``.
    """
    root = Path(root)
    if not root.is_dir():
        raise MissingResults(f"results folder {root} is missing")
    files = [(p, p.relative_to(root).with_suffix("").as_posix()) for p in root.glob("**/*.json")]
    if not files:
        raise MissingResults(f"results folder {root} holds no result (*.json)")
    return sorted(files, key=lambda pc: pc[1])


def _check_keys(df: pd.DataFrame) -> None:
    """:class:`ResultError` naming the first two rows that share :data:`KEY`."""
    dup = df[df.duplicated(list(KEY), keep=False)]
    if len(dup):
        first = dup.iloc[0]
        same = dup[(dup[list(KEY)] == first[list(KEY)]).all(axis=1)]
        a, b = (f"{r['root']}/{r['cell_id']}.json" for _, r in same.iloc[:2].iterrows())
        key = ", ".join(f"{k}={first[k]}" for k in KEY[1:])
        raise ResultError(f"{b}: the same row as {a} ({key}); a frame holds one row per cell")


def _typed(rows: list[dict]) -> pd.DataFrame:
    df = pd.DataFrame(rows, columns=list(COLUMNS))
    envs = env_order(df["env_base"].unique())
    agents = agent_order(df["agent"].unique())
    for col, dtype in COLUMNS.items():
        if col == "env_base":
            df[col] = pd.Categorical(df[col], categories=envs, ordered=True)
        elif col == "agent":
            df[col] = pd.Categorical(df[col], categories=agents, ordered=True)
        elif col == "env_family":
            df[col] = pd.Categorical(df[col], categories=[f.name for f in registry.env_families()])
        elif col == "agent_base":
            base = list(dict.fromkeys(agent_fields(a)["agent_base"] for a in agents))
            df[col] = pd.Categorical(df[col], categories=base)
        elif col == "fidelity":
            df[col] = pd.Categorical(df[col], categories=sorted(df[col].unique()))
        elif col == "seed_invariant":
            df[col] = pd.array(df[col].tolist(), dtype="boolean")
        elif col == "random_range" or dtype == "Int64":
            df[col] = pd.array([pd.NA if v is pd.NA or v is None else int(v) for v in df[col]], dtype="Int64")
        else:
            df[col] = df[col].astype(dtype)
    _check_keys(df)
    return df


def load_frame(root: str | os.PathLike = "results") -> pd.DataFrame:
    """One row per result JSON under ``root`` (recursive), validated against its path's cell id.

    Columns and dtypes: :data:`COLUMNS`.  Rows are sorted by ``cell_id``.
    """
    rows = [cell_row(load_result(path, cid), str(root)) for path, cid in result_files(root)]
    return _typed(rows)


def load_frames(roots: Iterable[str | os.PathLike]) -> pd.DataFrame:
    """:func:`load_frame` of several results folders, concatenated (``root`` tells them apart)."""
    rows = [cell_row(load_result(p, cid), str(root)) for root in roots for p, cid in result_files(root)]
    return _typed(rows)


def load_runs(root: str | os.PathLike = "results", cells: Iterable[str] | None = None) -> pd.DataFrame:
    """One row per run: ``cell_id``, ``env``, ``agent``, ``replay``, ``trial``, ``run`` (1-based),
    ``solved``, ``steps``, ``memory`` (Int64) and ``cumulative_solves``, from ``runs_detail``.

    ``cells``: restrict to these cell ids (missing ones are skipped).
    """
    root = Path(root)
    pairs = result_files(root) if cells is None else [(root / f"{c}.json", c) for c in cells]
    if cells is not None and not root.is_dir():
        raise MissingResults(f"results folder {root} is missing")
    rows = []
    for path, cid in pairs:
        if not path.exists():
            continue
        doc = load_result(path, cid)
        c = doc["cell"]
        solves = 0
        for i, r in enumerate(doc["runs_detail"]):
            solves += bool(r["solved"])
            rows.append(
                dict(
                    cell_id=cid,
                    env=c["env"],
                    agent=c["agent"],
                    replay=bool(c["replay"]),
                    trial=int(c["trial"]),
                    run=i + 1,
                    solved=bool(r["solved"]),
                    steps=int(r["steps"]),
                    memory=r.get("memory"),
                    cumulative_solves=solves,
                )
            )
    df = pd.DataFrame(
        rows,
        columns=["cell_id", "env", "agent", "replay", "trial", "run", "solved", "steps", "memory", "cumulative_solves"],
    )
    df["memory"] = pd.array([pd.NA if v is None or pd.isna(v) else int(v) for v in df["memory"]], dtype="Int64")
    return df


def write_cells_csv(root: str | os.PathLike, out: str | os.PathLike) -> pd.DataFrame:
    """``paper_tables/cells.csv``: :func:`load_frame` sorted by cell id, repr-exact floats, no index."""
    from gdir.results import write_text_atomic

    df = load_frame(root).sort_values("cell_id", kind="stable")
    write_text_atomic(out, df.to_csv(index=False, lineterminator="\n"))
    return df
