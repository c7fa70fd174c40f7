"""The audit: every claim evaluated on the published, paper and clean views, and across the
seed and instance views; rliable's probability of improvement for the comparisons it names."""

from __future__ import annotations

from dataclasses import dataclass, field

from gdir.claims.engine import EXCEPTIONS, HOLDS, NA, ORDER, TIES, Claim, Verdict
from gdir.claims.engine import claims as registered
from gdir.claims.stats import REPS, probability_of_improvement_ci, score_tables, scores
from gdir.claims.views import (
    CLEAN_ROOT,
    View,
    beyond_records,
    beyond_view,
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

EVALUATIONS = ("published", "paper", "clean")


@dataclass
class Across:
    """A claim over the seed (or instance) views that change a cell it reads."""

    counts: dict
    """``{verdict: number of views}``."""
    views: dict = field(default_factory=dict)
    """``{verdict: [view labels]}``."""
    first_failure: Verdict | None = None
    held: bool = False
    """Some cell it reads was held at its paper instance (PPO in an instance view)."""
    reference: str = HOLDS
    """The verdict on our paper-fidelity results (trial 0, instance 1)."""
    flips: dict = field(default_factory=dict)
    """``{item label: views}``: items for on our paper-fidelity results and a tie or against (not
    forced) in that many views."""

    def top_flips(self, n: int = 3) -> list[tuple[str, int]]:
        return sorted(self.flips.items(), key=lambda kv: (-kv[1], kv[0]))[:n]

    @property
    def varied(self) -> int:
        return sum(self.counts.values())

    def holding(self) -> int:
        return self.counts.get(HOLDS, 0)

    def keeping(self) -> int:
        """Views whose verdict is the paper view's or better."""
        return sum(n for k, n in self.counts.items() if ORDER.index(k) <= ORDER.index(self.reference))

    def fragile(self) -> bool:
        """It keeps its grade in at most half of the views that change a cell it reads (a claim
        that fails or cannot be checked on our paper-fidelity results is not counted)."""
        return self.reference in (HOLDS, TIES, EXCEPTIONS) and self.varied > 0 and 2 * self.keeping() <= self.varied


@dataclass
class Audit:
    claim: Claim
    published: Verdict
    paper: Verdict
    clean: Verdict
    lenient: dict
    """``{evaluation: Verdict}`` of the lenient reading, where the claim has one."""
    seeds: Across
    instances: Across
    rliable: list
    beyond: Verdict | None = None
    """Over the new environments (:func:`gdir.claims.views.beyond_view`), for a claim that is not
    about a specific environment of the paper."""

    def verdict(self, evaluation: str) -> Verdict:
        return getattr(self, evaluation)


def across(claim_: Claim, views: list[View], reference: Verdict | str = HOLDS) -> Across:
    """The claim's verdict in each view in which a cell it reads differs from the paper view;
    ``reference``: its verdict on the paper view."""
    ref = reference if isinstance(reference, Verdict) else Verdict(reference)
    for_in_paper = {(p.what, i.key) for p in ref.parts for i in p.items if i.outcome == "for"}
    counts = dict.fromkeys(ORDER, 0)
    labels: dict[str, list[str]] = {k: [] for k in counts}
    flips: dict[str, int] = {}
    first_failure, held = None, False
    for v in views:
        v.accessed = set()
        verdict = claim_.evaluate(v)
        if verdict.status != NA and not (v.accessed & v.varied):
            continue  # nothing the claim reads differs from the paper view
        held = held or bool(v.accessed & v.held)
        counts[verdict.status] += 1
        labels[verdict.status].append(v.label)
        if worse(verdict.status, ref.status) and verdict.status != NA and first_failure is None:
            first_failure = verdict
        turned_here = {
            i.key
            for p in verdict.parts
            for i in p.items
            if (p.what, i.key) in for_in_paper and i.outcome in ("tie", "against")
        }
        for key in turned_here:
            flips[key] = flips.get(key, 0) + 1
    return Across(counts, labels, first_failure, held, ref.status, flips)


def build_views(paper: list[dict]) -> tuple[list[View], list[View]]:
    seeds = []
    for k in seed_trials(paper):
        rows, varied = seed_view(paper, k)
        seeds.append(View(rows, f"trial {k}", frozenset(varied)))
    inst = []
    for j in instances(paper):
        rows, varied, held = instance_view(paper, j)
        inst.append(View(rows, f"draw {j}", frozenset(varied), frozenset(held)))
    return seeds, inst


def audit(paper_frame=None, clean_frame=None, pub=None, reps: int = REPS, claims=None) -> list[Audit]:
    paper = records(load("results") if paper_frame is None else paper_frame)
    clean = records(load(CLEAN_ROOT) if clean_frame is None else clean_frame)
    pub = records(published_frame() if pub is None else pub)
    base = {
        "published": View(pub, "published"),
        "paper": View(paper_view(paper), "paper"),
        "clean": View(clean_view(clean, paper), "clean"),
    }
    seed_views, inst_views = build_views(paper)
    beyond = View(beyond_view(paper), "new environments")
    beyond.scores = score_tables(beyond_records(paper), "first_solve_run_budget")
    tables: dict[str, dict] = {}
    cache: dict[tuple, tuple] = {}
    out = []
    for c in registered() if claims is None else claims:
        stats = []
        for comp in c.compare() if c.compare else []:
            if comp.metric not in tables:
                tables[comp.metric] = score_tables(paper, comp.metric)
            for axis in ("seeds", "instances"):
                key = (comp.tasks, comp.metric, comp.lower_is_better, axis)
                if key not in cache:
                    sc = scores(tables[comp.metric], comp, axis)
                    if sc is None:
                        cache[key] = None
                    else:
                        x, y, runs, ntasks = sc
                        p, lo, hi = probability_of_improvement_ci(x, y, reps=reps)
                        cache[key] = (p, lo, hi, (len(runs[0]), len(runs[1])), ntasks)
                stats.append((comp.label, axis, cache[key]))
        verdicts = {}
        lenient = {}
        for name, v in base.items():
            v.accessed = set()
            verdicts[name] = c.evaluate(v)
            if c.lenient is not None:
                lenient[name] = c.evaluate_lenient(v)
        out.append(
            Audit(
                c,
                verdicts["published"],
                verdicts["paper"],
                verdicts["clean"],
                lenient,
                across(c, seed_views, verdicts["paper"]),
                across(c, inst_views, verdicts["paper"]),
                stats,
                c.evaluate_beyond(beyond),
            )
        )
    return out


def turned(a: Verdict, b: Verdict) -> list[tuple[str, str, str]]:
    """Items for in ``a`` and a tie or against in ``b`` (forced in ``b``: uninformative, not turned):
    ``(key, a's numbers, b's numbers)``.  An item is
    matched within its own part (by the part's statement and the item's key): two parts of one
    claim may quantify over items with the same label (a solve count and a maximum step of the
    same pair), which must never be compared with each other."""
    if NA in (a.status, b.status):
        return []
    mine = {(p.what, i.key): i for p in b.parts for i in p.items}
    return [
        (i.key, i.detail, mine[p.what, i.key].detail)
        for p in a.parts
        for i in p.items
        if i.outcome == "for" and (p.what, i.key) in mine and mine[p.what, i.key].outcome in ("tie", "against")
    ]


def worse(a: str, b: str) -> bool:
    """Verdict ``a`` is worse than ``b`` (not checkable ranks below fails)."""
    return ORDER.index(a) > ORDER.index(b)


def claim_cells(c: Claim, pub=None) -> set[tuple]:
    """The (env, agent, replay) keys a claim reads (on the published view, where all exist),
    and those of its comparisons."""
    v = View(published_frame() if pub is None else pub)
    c.evaluate(v)
    if c.lenient is not None:
        c.evaluate_lenient(v)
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
