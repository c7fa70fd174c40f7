"""The audit: every claim evaluated on the published, paper, clean, seed and instance views."""

from __future__ import annotations

from dataclasses import dataclass

from gdir.claims.engine import FAILS, HOLDS, NA, Claim, Verdict
from gdir.claims.engine import claims as registered
from gdir.claims.stats import REPS, probability_of_improvement_ci, score_tables, scores
from gdir.claims.views import (
    CLEAN_ROOT,
    View,
    clean_view,
    instance_view,
    instances,
    load,
    paper_view,
    published_frame,
    records,
    seed_trials,
    seed_view,
)


@dataclass
class Audit:
    claim: Claim
    published: Verdict
    paper: Verdict
    clean: Verdict
    seeds: dict
    instances: dict
    rliable: list


def _across(claim_: Claim, views) -> dict:
    """Verdict counts over views, counting only views in which a cell the claim reads differs
    from the paper view (``views``: ``[(label, View)]``)."""
    counts = {HOLDS: 0, FAILS: 0, NA: 0}
    failing = []
    for label, v in views:
        v.accessed = set()
        verdict = claim_(v)
        if verdict.status != NA and not (v.accessed & v.varied):
            continue  # nothing the claim reads differs from the paper view
        counts[verdict.status] += 1
        if verdict.status == FAILS:
            failing.append(label)
    return {"counts": counts, "failing": failing}


def audit(paper_frame=None, clean_frame=None, pub=None, reps: int = REPS, claims=None) -> list[Audit]:
    paper = records(load("results") if paper_frame is None else paper_frame)
    clean = records(load(CLEAN_ROOT) if clean_frame is None else clean_frame)
    pub = records(published_frame() if pub is None else pub)
    pv, cv, pubv = View(paper_view(paper)), View(clean_view(clean, paper)), View(pub)
    seed_views = []
    for k in seed_trials(paper):
        rows, varied = seed_view(paper, k)
        seed_views.append((f"trial {k}", View(rows, f"trial {k}", frozenset(varied))))
    inst_views = []
    for s in instances(paper):
        rows, varied = instance_view(paper, s)
        inst_views.append((f"instance {s}", View(rows, f"instance {s}", frozenset(varied))))
    tables: dict[str, dict] = {}
    out = []
    for c in registered() if claims is None else claims:
        stats = []
        for comp in c.compare() if c.compare else []:
            if comp.metric not in tables:
                tables[comp.metric] = score_tables(paper, comp.metric)
            for axis in ("seeds", "instances"):
                sc = scores(tables[comp.metric], comp, axis)
                if sc is None:
                    stats.append((comp.label, axis, None))
                    continue
                x, y, runs, ntasks = sc
                p, lo, hi = probability_of_improvement_ci(x, y, reps=reps)
                stats.append((comp.label, axis, (p, lo, hi, runs, ntasks)))
        verdicts = []
        for v in (pubv, pv, cv):
            v.accessed = set()
            verdicts.append(c(v))
        out.append(Audit(c, *verdicts, _across(c, seed_views), _across(c, inst_views), stats))
    return out


def claim_cells(c: Claim, pub=None) -> set[tuple]:
    """The (env, agent, replay) keys a claim reads (on the published view, where all exist),
    and those of its comparisons."""
    v = View(published_frame() if pub is None else pub)
    c(v)
    keys = set(v.accessed)
    for comp in c.compare() if c.compare else []:
        keys |= {k for t in comp.tasks for k in t}
    return keys


def needed_cells() -> list[tuple]:
    """Every (env, agent, replay) some claim reads."""
    pub = records(published_frame())
    return sorted(set().union(*(claim_cells(c, pub) for c in registered())))


def clean_cell_ids() -> list[str]:
    """The ``results-clean-r100/`` cells the claims need: their Go-Explore-variant cells
    (tabular agents and PPO have no quirk), random-range trials 0-9."""
    from gdir.cell import RANDOM_TRIALS, Cell
    from gdir.claims.names import PPO_AGENTS, TABULAR_AGENTS, is_random_range

    ids = []
    for env, agent, replay in needed_cells():
        if agent in TABULAR_AGENTS or agent in PPO_AGENTS:
            continue
        trials = range(RANDOM_TRIALS) if is_random_range(agent) else (0,)
        ids += [Cell(env, agent, replay, k).id for k in trials]
    return sorted(ids)
