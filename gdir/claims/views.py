"""The frames the claims read and the views a claim is evaluated on.

A frame is :func:`gdir.frame.load_frame`'s (or :func:`published_frame`'s, the paper's printed
numbers in the same columns).  :func:`records` turns it once into plain records; a view is a
selection of them, one list per cell ``(env, agent, replay)``, each row keyed by its trial and
instance: two rows with the same key are an error, never averaged.  Only the paper's own
repetitions of a cell (PPO sets, random-range trials) hold several rows, told apart by trial.

Views: :func:`paper_view` (trial 0, instance 1), :func:`clean_view` (clean Go-Explore
variants), :func:`seed_view` (trial k) and :func:`instance_view` (instance S).
"""

from __future__ import annotations

import csv
import math
from functools import cache
from pathlib import Path

import numpy as np

from gdir.claims.names import (
    AGENT_ROWS,
    AGENT_TABLES,
    GO_EXPLORE_AGENTS,
    PPO_AGENTS,
    PPO_TABLES,
    RANDOM_TABLES,
    TABULAR_AGENTS,
    default_replay,
    env_family,
    is_ppo,
    is_random_range,
    ppo_env,
)

#: The run budget: an unsolved first solve counts as run 100; 100 runs solved is every run.
BUDGET = 100
ROOT = Path(__file__).resolve().parents[2]
PUBLISHED = ROOT / "paper_tables" / "published"
CLEAN_ROOT = "results-clean-r100"
#: PPO sets (Tables 36, 39) and random-range trials (Tables 20-24) per cell.
REPETITIONS = 10

FRAME_COLUMNS = (
    "cell_id",
    "root",
    "fidelity",
    "env",
    "env_base",
    "env_family",
    "instance",
    "agent",
    "replay",
    "trial",
    "runs",
    "solve_count",
    "solve_rate",
    "first_solve_run",
    "first_solve_run_budget",
    "first_solve_memory",
    "steps_avg",
    "steps_min",
    "steps_max",
    "seed_invariant",
)
#: The columns a record keeps.
_RECORD = (
    "cell_id",
    "env_base",
    "env_family",
    "instance",
    "agent",
    "replay",
    "trial",
    "runs",
    "solve_count",
    "first_solve_run",
    "first_solve_run_budget",
    "first_solve_memory",
    "steps_avg",
    "steps_min",
    "steps_max",
    "seed_invariant",
)


class Missing(LookupError):
    """A cell the claim reads is not in the view."""


class ResultsMissing(RuntimeError):
    """A results folder the claims read is missing or holds no result (one line, naming it)."""


class DuplicateRow(ValueError):
    """Two rows of one view share env, agent, replay, trial and instance."""


def _plain(x):
    """A frame value as a plain Python value (pandas NA and NaN -> None)."""
    if x is None or x is _pd_na() or (isinstance(x, float) and math.isnan(x)):
        return None
    if isinstance(x, np.generic):
        return x.item()
    return x


def _pd_na():
    import pandas as pd

    return pd.NA


def _true(x) -> bool:
    """A boolean-dtype cell that is True (not NA)."""
    return not (x is None or (isinstance(x, float) and math.isnan(x))) and x is not _pd_na() and bool(x)


def records(frame) -> list[dict]:
    """The frame's rows as plain dicts (strings, ints, floats, bools, None), read once."""
    if isinstance(frame, list):
        return frame
    n = len(frame)
    cols = {}
    for c in _RECORD:
        if c in frame:
            cols[c] = [_plain(x) for x in frame[c].astype(object).tolist()]
        else:
            cols[c] = [None] * n
    out = []
    for i in range(n):
        r = {c: cols[c][i] for c in _RECORD}
        r["env_base"] = str(r["env_base"])
        r["agent"] = str(r["agent"])
        r["replay"] = bool(r["replay"])
        r["trial"] = int(r["trial"])
        r["instance"] = 1 if r["instance"] is None else int(r["instance"])
        if r["env_family"] is not None:
            r["env_family"] = str(r["env_family"])
        out.append(r)
    return out


def own_repetitions(agent: str) -> bool:
    """PPO sets and random-range trials are the paper's own repetitions of one cell."""
    return is_ppo(agent) or is_random_range(agent)


class View:
    """Read access to a selection of records by ``(env, agent, replay)``.

    Every row is keyed by ``(env, agent, replay, trial, instance)``: a second row with the same
    key raises :class:`DuplicateRow`; a cell that is not one of the paper's repetitions must
    have exactly one row.  ``accessed`` records the cell keys a claim asked for.
    """

    def __init__(self, frame, label: str = "", varied: frozenset = frozenset(), held: frozenset = frozenset()):
        self.rows: dict[tuple, list[dict]] = {}
        seen: set[tuple] = set()
        for rec in records(frame):
            key = (rec["env_base"], rec["agent"], bool(rec["replay"]))
            full = (*key, rec["trial"], rec["instance"])
            if full in seen:
                raise DuplicateRow(
                    f"two rows for {key[0]}/{key[1]}/{'replay' if key[2] else 'no-replay'} "
                    f"trial {rec['trial']} instance {rec['instance']} in one view"
                )
            seen.add(full)
            self.rows.setdefault(key, []).append(rec)
        for key, rows in self.rows.items():
            if len(rows) > 1 and not own_repetitions(key[1]):
                which = ", ".join(f"trial {r['trial']} instance {r['instance']}" for r in rows)
                raise DuplicateRow(f"{key[0]}/{key[1]}: one cell expected in a view, got {which}")
            rows.sort(key=lambda r: (r["trial"], r["instance"]))
        self.label = label
        self.varied = varied
        #: Cells kept at their paper instance in an instance view (PPO: no instance cells).
        self.held = held
        #: Score tables of every trial and instance of the view's cells
        #: (:func:`gdir.claims.stats.score_tables`), for rliable's probability of improvement in
        #: the items of the new-environments view; None elsewhere.
        self.scores: dict | None = None
        self.accessed: set[tuple] = set()
        self._cache: dict[tuple, object] = {}

    def has(self, env, agent, replay=None) -> bool:
        """Whether the view holds the cell (complete, for the paper's repetitions)."""
        k = self.key(env, agent, replay)
        rows = self.rows.get(k)
        return bool(rows) and (not own_repetitions(k[1]) or len(rows) >= REPETITIONS)

    def forced_steps(self, env: str) -> tuple[float, str] | None:
        """``(steps, why)``: the fewest steps any solver can take in the view's instance of
        ``env`` (its breadth-first optimum; in Nim the line the perfect-play opponent forces),
        for :func:`~gdir.claims.engine.compare`'s ``forced``; None where it is not a graph."""
        full = next((r["cell_id"].split("/")[0] for k, rows in self.rows.items() if k[0] == env for r in rows), env)
        steps = _optimum(full)
        if steps is None:
            return None
        if env_family(env) == "nim":
            return float(steps), "the perfect-play opponent forces it"
        return float(steps), "the breadth-first optimum"

    def envs(self) -> list[str]:
        """The base env ids of the view's cells."""
        return sorted({k[0] for k in self.rows})

    def key(self, env: str, agent: str, replay: bool | None = None) -> tuple:
        if is_ppo(agent):
            env = ppo_env(env)
        return (env, agent, default_replay(agent) if replay is None else replay)

    def get(self, env, agent, replay=None) -> list[dict]:
        k = self.key(env, agent, replay)
        self.accessed.add(k)
        name = f"{k[0]}/{k[1]}/{'replay' if k[2] else 'no-replay'}"
        if k not in self.rows:
            raise Missing(name)
        rows = self.rows[k]
        if own_repetitions(k[1]) and len(rows) < REPETITIONS:
            raise Missing(f"{name} ({len(rows)} of {REPETITIONS} {'sets' if is_ppo(k[1]) else 'trials'})")
        return rows

    @staticmethod
    def _num(rec, col):
        x = rec.get(col)
        return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)

    def _memo(self, what: str, env, agent, replay, col=None):
        k = self.key(env, agent, replay)
        self.accessed.add(k)
        hit = self._cache.get((what, k, col))
        if hit is not None:
            return hit
        rows = self.get(env, agent, replay)
        if what == "first":
            val = sum(self._budget(r) for r in rows) / len(rows)
        elif what == "solved":
            val = sum(self._num(r, "first_solve_run") is not None for r in rows), len(rows)
        elif what == "count":
            val = sum(self._num(r, "solve_count") for r in rows) / len(rows)
        else:
            vals = [x for x in (self._num(r, col) for r in rows) if x is not None]
            val = sum(vals) / len(vals) if vals else math.nan
        self._cache[(what, k, col)] = val
        return val

    def first(self, env, agent, replay=None) -> float:
        """First solve run, unsolved = the run budget; PPO sets and random trials: their mean."""
        return self._memo("first", env, agent, replay)

    def _budget(self, r) -> float:
        b = self._num(r, "first_solve_run_budget")
        if b is not None:
            return b
        x = self._num(r, "first_solve_run")
        return float(r.get("runs") or BUDGET) if x is None else x

    def solved(self, env, agent, replay=None) -> bool:
        """Solved at least once (PPO: in at least one set; random range: in at least one trial)."""
        return self._memo("solved", env, agent, replay)[0] > 0

    def sets_solved(self, env, agent, replay=None) -> tuple[int, int]:
        return self._memo("solved", env, agent, replay)

    def solve_count(self, env, agent, replay=None) -> float:
        """Runs solved of the 100 (PPO sets, random trials: their mean)."""
        return self._memo("count", env, agent, replay)

    def stat(self, env, agent, col, replay=None) -> float:
        """steps_min / steps_max / steps_avg / first_solve_memory; NaN when unsolved; several
        rows (random-range trials): the mean over the solved ones (the paper's Avg rows)."""
        return self._memo("stat", env, agent, replay, col)


@cache
def _optimum(env: str) -> int | None:
    from gdir.beyond import optimum

    try:
        return optimum(env)
    except (KeyError, ValueError):
        return None


# --- frames: synthetic rows, the published numbers, the results folders ------------------------


def make_row(
    env,
    agent,
    replay=None,
    trial=0,
    instance=1,
    solve_count=None,
    first_solve_run=None,
    memory=None,
    steps_avg=None,
    steps_min=None,
    steps_max=None,
    runs=BUDGET,
    root="synthetic",
    fidelity="paper",
    seed_invariant=None,
) -> dict:
    """One frame row (the columns the audit reads); unsolved = ``first_solve_run`` None."""
    replay = default_replay(agent) if replay is None else replay
    if solve_count is None:
        solve_count = 0 if first_solve_run is None else 1
    if instance == 1:
        env_full = env
    else:
        from gdir import registry

        env_full = f"{env}-{registry.env_family(env_family(env)).instance.letter}{instance}"
    return {
        "cell_id": f"{env_full}/{agent}/{'replay' if replay else 'no-replay'}/trial-{trial}",
        "root": root,
        "fidelity": fidelity,
        "env": env_full,
        "env_base": env,
        "env_family": env_family(env),
        "instance": instance,
        "agent": agent,
        "replay": replay,
        "trial": trial,
        "runs": runs,
        "solve_count": solve_count,
        "solve_rate": solve_count / runs,
        "first_solve_run": first_solve_run,
        "first_solve_run_budget": runs if first_solve_run is None else first_solve_run,
        "first_solve_memory": memory,
        "steps_avg": steps_avg,
        "steps_min": steps_min,
        "steps_max": steps_max,
        "seed_invariant": seed_invariant,
    }


def to_frame(rows):
    import pandas as pd

    f = pd.DataFrame(list(rows), columns=list(FRAME_COLUMNS))
    for c in ("first_solve_run", "first_solve_memory", "instance"):
        f[c] = f[c].astype("Int64")
    for c in ("steps_avg", "steps_min", "steps_max"):
        f[c] = f[c].astype(float)
    return f


def _num(text: str):
    return None if text.strip() == "-" else float(text)


def published_frame(root: Path = PUBLISHED):
    """The paper's printed numbers as frame rows (fidelity ``published``): one row per agent of
    Tables 8-35, 37, 38, the trials of Tables 20-24 and the PPO sets of Tables 36 and 39."""
    cells: dict[tuple, dict] = {}

    def read(n):
        with open(root / f"table_{n:02d}.csv", newline="") as fh:
            return list(csv.DictReader(fh))

    label_agent = dict(AGENT_ROWS)
    for n, (env, replay) in sorted(AGENT_TABLES.items()):
        for r in read(n):
            agent = label_agent[r["row"]]
            rp = replay if agent in GO_EXPLORE_AGENTS else False
            cells.setdefault((env, agent, rp, 0), {})[r["column"]] = r["value"]
    for n, rr in sorted(RANDOM_TABLES.items()):
        for r in read(n):
            if r["row"].isdigit():
                key = ("walled-maze-100", f"explore-count-random-{rr}", True, int(r["row"]) - 1)
                cells.setdefault(key, {})[r["column"]] = r["value"]
    rows = []
    for (env, agent, replay, trial), c in sorted(cells.items()):
        fs = _num(c["First Solve Run"])
        rows.append(
            make_row(
                env,
                agent,
                replay,
                trial,
                solve_count=int(c["Solve Rate"].split("/")[0]),
                first_solve_run=None if fs is None else int(fs),
                memory=None if _num(c["Memory Size"]) is None else int(_num(c["Memory Size"])),
                steps_avg=_num(c["Avg"]),
                steps_min=_num(c["Min"]),
                steps_max=_num(c["Max"]),
                root=str(root),
                fidelity="published",
            )
        )
    for n, spec in sorted(PPO_TABLES.items()):
        by_label = {label: (env, agent) for label, env, agent in spec}
        for r in read(n):
            if r["column"].isdigit():
                env, agent = by_label[r["row"]]
                fs = _num(r["value"])
                rows.append(
                    make_row(
                        env,
                        agent,
                        False,
                        int(r["column"]) - 1,
                        first_solve_run=None if fs is None else int(fs),
                        root=str(root),
                        fidelity="published",
                    )
                )
    return to_frame(rows)


def results_folder(root: str) -> Path:
    """The folder ``root`` (relative to the working directory, else to the checkout); a missing
    folder, or one without a result, raises :class:`ResultsMissing` naming it."""
    path = Path(root)
    if not path.is_absolute() and not path.exists() and (ROOT / root).exists():
        path = ROOT / root
    if not path.is_dir():
        raise ResultsMissing(f"results folder {root} is missing: the claims read every result in it")
    if next(path.glob("**/*.json"), None) is None:
        raise ResultsMissing(f"results folder {root} holds no result (*.json): the claims read every result in it")
    return path


def load(root: str):
    """``gdir.frame.load_frame`` of :func:`results_folder` ``(root)``."""
    from gdir.frame import load_frame

    return load_frame(results_folder(root))


# --- views ----------------------------------------------------------------------------------


def _recs(frame) -> list[dict]:
    return frame if isinstance(frame, list) else records(frame)


def paper_view(frame) -> list[dict]:
    """Trial 0 of instance 1 (all PPO sets and random-range trials)."""
    return [r for r in _recs(frame) if r["instance"] == 1 and (r["trial"] == 0 or own_repetitions(r["agent"]))]


def clean_view(clean_frame, paper_frame) -> list[dict]:
    """Clean Go-Explore-variant cells; tabular and PPO cells (no quirk applies) from paper."""
    plain = TABULAR_AGENTS + PPO_AGENTS
    c = [r for r in paper_view(clean_frame) if r["agent"] not in plain]
    p = [r for r in paper_view(paper_frame) if r["agent"] in plain]
    return c + p


def paper_envs() -> frozenset[str]:
    """The environments of the paper's tables (Tables 8-35, 37, 38)."""
    return frozenset(env for env, _ in AGENT_TABLES.values())


def beyond_view(frame) -> list[dict]:
    """The new environments: trial 0 and instance 1 of every cell whose environment is not one
    of the paper's (the registry's other families, other sizes), whatever results are present."""
    paper = paper_envs()
    return [r for r in paper_view(frame) if r["env_base"] not in paper]


def beyond_records(frame) -> list[dict]:
    """Every row (all trials, all instances) whose environment is not one of the paper's: the
    seeds and instances behind the new-environments view's probabilities of improvement."""
    paper = paper_envs()
    return [r for r in _recs(frame) if r["env_base"] not in paper]


def seed_trials(frame) -> list[int]:
    recs = _recs(frame)
    return sorted(
        {r["trial"] for r in recs if r["instance"] == 1 and r["trial"] >= 1 and not own_repetitions(r["agent"])}
    )


def instance_numbers(frame) -> dict[str, list[int]]:
    """Per base env id, its instance numbers other than the paper's (``S >= 2``, trial 0),
    in order: instance draw j of a view is the j-th of them."""
    out: dict[str, set[int]] = {}
    for r in _recs(frame):
        if r["instance"] >= 2 and r["trial"] == 0:
            out.setdefault(r["env_base"], set()).add(r["instance"])
    return {e: sorted(v) for e, v in sorted(out.items())}


def instances(frame) -> list[int]:
    """Instance draws 1..n (n: the most instances any environment has)."""
    counts = [len(v) for v in instance_numbers(frame).values()]
    return list(range(1, max(counts) + 1)) if counts else []


def _key(r) -> tuple:
    return (r["env_base"], r["agent"], bool(r["replay"]))


def seed_view(frame, k: int):
    """Trial k for every cell that has it; seed-invariant cells stand for themselves.

    Returns ``(records, varied)``: ``varied`` the keys whose row is a trial-k row.
    """
    recs = _recs(frame)
    tk = [r for r in recs if r["instance"] == 1 and r["trial"] == k and not own_repetitions(r["agent"])]
    varied = {_key(r) for r in tk}
    rows = list(tk)
    for r in paper_view(recs):
        if _key(r) in varied:
            continue
        if own_repetitions(r["agent"]) or _true(r.get("seed_invariant")):
            rows.append(r)
    return rows, varied


def instance_view(frame, j: int):
    """Instance draw j: in each environment that has instances, its j-th instance (trial 0) in
    place of the paper's; the other environments keep their one instance.  A cell without
    instance cells in an instanced environment (PPO: the sets are computed on the paper's
    instance only) is held at its paper instance.

    Returns ``(records, varied, held)``: the keys whose row is an instance row, and the keys
    held at the paper instance.
    """
    recs = _recs(frame)
    numbers = instance_numbers(recs)
    wanted = {e: v[j - 1] for e, v in numbers.items() if len(v) >= j}
    inst = [r for r in recs if r["trial"] == 0 and wanted.get(r["env_base"]) == r["instance"]]
    varied = {_key(r) for r in inst}
    rows, held = list(inst), set()
    with_instances = {(x["env_base"], x["agent"]) for x in recs if x["instance"] >= 2}
    for r in paper_view(recs):
        k = _key(r)
        if k in varied:
            continue
        if r["env_base"] not in numbers:
            rows.append(r)  # one instance (walled maze, Hanoi, Nim)
        elif own_repetitions(r["agent"]) and (r["env_base"], r["agent"]) not in with_instances:
            rows.append(r)
            held.add(k)
    return rows, varied, held
