"""The claims audit: the paper's sentences, one predicate each, checked on every view.

The engine (``engine``: the registry of claims; ``views``: the frames and views a claim reads;
``stats``: rliable's probability of improvement; ``audit`` and ``render``) is apart from the
claims, which live in one module per part of the paper (``abstract``, ``results_discrete``,
``results_continuous``, ``ablation``, ``discussion``, ``conclusion``, ``appendix``).  Each claim
is declared with :func:`~gdir.claims.engine.claim` under a stable id (``C07``) with its quote,
section and reading as explicit arguments.  ``python -m gdir.claims`` renders
``paper_tables/claims.md``.

The evaluations (:func:`audit`):

1. ``published``: :func:`published_frame`, the paper's own numbers (``paper_tables/published``)
   mapped to frame columns: one row per agent of Tables 8-35, 37, 38, the trials of 20-24 and
   the PPO sets of 36 and 39.
2. ``paper``: our regenerated results, trial 0, instance 1 (PPO sets and random-range trials
   are the paper's own repetitions and are all kept).
3. ``clean``: ``results-clean-r100/`` for the Go-Explore variants (the quirks of
   :mod:`gdir.fidelity` switched off); tabular agents and PPO have no quirk, so their cells are
   the paper-fidelity ones.
4. ``seeds`` / ``instances``: one view per extra trial k and per environment instance S; the
   fraction of views in which the claim holds, counting only views in which at least one cell
   the claim reads differs from the paper view.  Claims that compare two agents also get the
   probability of improvement over the seeds (and instances) with a stratified-bootstrap 95 %
   interval (rliable).
"""

# The package is the claims' public face: it re-exports the engine and every claim.
# ruff: noqa: F401, F403

from __future__ import annotations

# The claims register themselves on import, one module per part of the paper.
from gdir.claims import (  # isort: skip
    abstract,
    introduction,
    methods,
    experiments,
    results_discrete,
    results_continuous,
    ablation,
    discussion,
    conclusion,
    appendix_discrete,
    appendix_continuous,
)
from gdir.claims import audit as audit_module
from gdir.claims import coverage, views
from gdir.claims import render as render_module
from gdir.claims.annotate import annotate
from gdir.claims.audit import Audit, across, audit, claim_cells, clean_cell_ids, needed_cells
from gdir.claims.engine import (
    AGAINST,
    ALL,
    EXCEPTIONS,
    FAILS,
    FOR,
    HOLDS,
    MOST,
    NA,
    REGISTRY,
    SOME,
    TIE,
    TREND,
    Claim,
    Comparison,
    Item,
    Missing,
    Part,
    Registry,
    Verdict,
    by_id,
    claim,
    claims,
    grade,
)
from gdir.claims.names import PPO_AGENTS, TABULAR_AGENTS, is_ppo, is_random_range
from gdir.claims.render import main, pages, render
from gdir.claims.stats import REPS, SEED, poi, probability_of_improvement_ci
from gdir.claims.views import (
    CLEAN_ROOT,
    ROOT,
    View,
    instance_view,
    instances,
    load,
    make_row,
    paper_view,
    published_frame,
    seed_trials,
    seed_view,
    to_frame,
)
