"""The claims engine: the grading rule on small synthetic frames, one test per quantifier rule
(a tie, one exception in fifty, a majority, a minority), one per refinement of the rule (a strict
universal refuted by one counterexample, items the environment forces set apart, ties only
against counterexamples), stable ids, lenient readings that never become the headline, and the
views keyed by trial and instance."""

from __future__ import annotations

import pytest

from gdir import claims as cl
from gdir.claims.common import faster
from gdir.claims.engine import (
    ALL,
    EFFECT,
    EXCEPTIONS,
    FAILS,
    HOLDS,
    MOST,
    NA,
    SOME,
    TIES,
    TREND,
    Part,
    Registry,
    claim,
    grade,
)

X, Y = "explore-count-gdir", "explore-count"


def envs(n: int) -> list[str]:
    return [f"unwalled-maze-{10 + i}" for i in range(n)]


def frame(outcomes: list[str]):
    """One environment per outcome: X first solves before Y ('for'), in the same run ('tie') or after ('against')."""
    runs = {"for": (1, 5), "tie": (3, 3), "against": (5, 1)}
    rows = []
    for e, o in zip(envs(len(outcomes)), outcomes):
        x, y = runs[o]
        rows += [cl.make_row(e, X, True, first_solve_run=x), cl.make_row(e, Y, True, first_solve_run=y)]
    return cl.to_frame(rows)


def synthetic_claim(
    quantifier: str, registry: Registry | None = None, cid: str = "C900", section: str = "6 Discussion"
):
    reg = Registry() if registry is None else registry

    @claim(
        cid,
        section=section,
        quote="synthetic",
        reading=f"X first solves before Y ({quantifier})",
        registry=reg,
    )
    def synthetic(v):
        return Part("X faster than Y", quantifier, tuple(faster(v, e, X, Y) for e in v.envs()))

    return reg.get(cid)


@pytest.mark.parametrize(
    ("outcomes", "expected"),
    [
        pytest.param(
            ["tie"], {ALL: FAILS, EFFECT: FAILS, MOST: FAILS, TREND: FAILS, SOME: FAILS}, id="a tie is never a win"
        ),
        pytest.param(
            ["for"] * 49 + ["against"],
            {ALL: FAILS, EFFECT: EXCEPTIONS, MOST: HOLDS, TREND: HOLDS, SOME: HOLDS},
            id="one exception in fifty",
        ),
        pytest.param(
            ["for"] * 30 + ["against"] * 20,
            {ALL: FAILS, EFFECT: EXCEPTIONS, MOST: HOLDS, TREND: HOLDS, SOME: HOLDS},
            id="a majority",
        ),
        pytest.param(
            ["for"] * 20 + ["against"] * 30,
            {ALL: FAILS, EFFECT: FAILS, MOST: FAILS, TREND: FAILS, SOME: HOLDS},
            id="a minority",
        ),
        pytest.param(
            ["for"] * 3 + ["against"] + ["tie"] * 7,
            {ALL: FAILS, EFFECT: EXCEPTIONS, MOST: EXCEPTIONS, TREND: HOLDS, SOME: HOLDS},
            id="ties: set aside for a trend, not for most",
        ),
        pytest.param(
            ["for"] * 3 + ["tie"] * 7,
            {ALL: TIES, EFFECT: TIES, MOST: TIES, TREND: HOLDS, SOME: HOLDS},
            id="ties only",
        ),
        pytest.param(
            ["for"] * 5 + ["against"] * 5,
            {ALL: FAILS, EFFECT: FAILS, MOST: FAILS, TREND: FAILS, SOME: HOLDS},
            id="a balance fails",
        ),
        pytest.param(
            ["for"] * 10, {ALL: HOLDS, EFFECT: HOLDS, MOST: HOLDS, TREND: HOLDS, SOME: HOLDS}, id="every item"
        ),
    ],
)
@pytest.mark.parametrize("quantifier", [ALL, EFFECT, MOST, TREND, SOME])
def test_quantifier_rule_on_synthetic_frames(outcomes, expected, quantifier):
    c = synthetic_claim(quantifier)
    v = c.evaluate(frame(outcomes))
    assert v.status == expected[quantifier], v.brief()
    part = v.parts[0]
    assert part.counts == (outcomes.count("for"), outcomes.count("tie"), outcomes.count("against"))
    if v.status in (TIES, EXCEPTIONS):  # the exceptions are named, against first, then ties
        names = [i.label for i in part.exceptions()]
        assert len(names) == outcomes.count("against") + outcomes.count("tie")
        assert all(i.outcome == "against" for i in part.exceptions()[: outcomes.count("against")])


def test_one_exception_in_fifty_is_named():
    c = synthetic_claim(EFFECT)
    v = c.evaluate(frame(["for"] * 49 + ["against"]))
    assert v.status == EXCEPTIONS
    assert [i.label for i in v.parts[0].exceptions()] == ["unwalled-maze-59: Explore-Count GDIR vs Explore-Count"]
    assert "unwalled-maze-59" in v.brief()


def test_grade_table():
    assert grade(ALL, 0, 0, 0) == FAILS  # nothing for: an empty universal does not hold
    assert grade(EFFECT, 0, 0, 0) == FAILS  # every item forced: nothing decides it
    assert grade(MOST, 6, 0, 5) == HOLDS and grade(MOST, 5, 1, 5) == FAILS and grade(MOST, 5, 2, 4) == EXCEPTIONS
    assert grade(MOST, 5, 6, 0) == TIES and grade(ALL, 5, 1, 0) == TIES and grade(ALL, 5, 0, 1) == FAILS
    assert grade(EFFECT, 5, 0, 1) == EXCEPTIONS and grade(EFFECT, 5, 1, 0) == TIES
    assert grade(TREND, 1, 9, 0) == HOLDS and grade(TREND, 1, 0, 1) == FAILS
    assert grade(SOME, 1, 0, 40) == HOLDS and grade(SOME, 0, 40, 0) == FAILS
    with pytest.raises(ValueError):
        grade("usually", 1, 0, 0)


def test_worst_part_decides():
    parts = [Part("a", ALL, (cl.engine.check("x", True),)), Part("b", ALL, (cl.engine.check("y", False),))]
    assert cl.Verdict.of(parts).status == FAILS
    items = (cl.engine.check("y", True), cl.engine.check("z", True), cl.engine.check("w", False))
    parts[1] = Part("b", ALL, items)
    assert cl.Verdict.of(parts).status == FAILS  # a strict universal with one item against
    parts[1] = Part("b", EFFECT, items)
    assert cl.Verdict.of(parts).status == EXCEPTIONS


def test_missing_cell_is_not_checkable_and_named():
    c = synthetic_claim(ALL)
    f = frame(["for", "for"])
    v = c.evaluate(f[~((f["agent"] == Y) & (f["env_base"] == "unwalled-maze-11"))])
    assert v.status == NA and "unwalled-maze-11/explore-count/replay" in v.missing


def test_lenient_reading_is_never_the_headline():
    reg = Registry()

    def lenient(v):
        return Part(
            "X no slower than Y", ALL, tuple(cl.engine.check(e, v.first(e, X) <= v.first(e, Y)) for e in v.envs())
        )

    @claim("C901", section="6 Discussion", quote="q", reading="X faster", lenient=("no slower", lenient), registry=reg)
    def strict(v):
        return Part("X faster than Y", ALL, tuple(faster(v, e, X, Y) for e in v.envs()))

    c = reg.get("C901")
    f = frame(["tie", "tie"])
    assert c.evaluate(f).status == FAILS
    assert c.evaluate_lenient(f).status == HOLDS
    audits = cl.audit(f, f, f, reps=10, claims=[c])
    assert audits[0].published.status == FAILS and audits[0].lenient["published"].status == HOLDS
    assert "**Lenient reading** (no slower): published holds" in "".join(cl.pages(audits).values())


def test_declaring_an_id_twice_or_a_bad_id_fails():
    reg = Registry()
    synthetic_claim(ALL, reg, "C902")
    with pytest.raises(cl.engine.ClaimError, match="declared twice"):
        synthetic_claim(ALL, reg, "C902")
    with pytest.raises(cl.engine.ClaimError, match="claim id"):
        synthetic_claim(ALL, reg, "7")
    with pytest.raises(cl.engine.ClaimError, match="section"):
        synthetic_claim(ALL, reg, "C903", section="2 Related work")


def test_ids_are_declared_unique_and_stable_under_insertion():
    """Inserting a claim changes no other claim's id, anchor or section of claims.md."""
    pub = cl.published_frame()
    some = [cl.by_id(i) for i in ("C03", "C04", "C05", "C07")]
    before = cl.pages(cl.audit(pub, pub, pub, reps=10, claims=some))["results_discrete.md"]
    reg = Registry()
    for c in some:
        reg.add(c)
    new = synthetic_claim(ALL, reg, "C950", section="5.1 Discrete state environments")
    audits = cl.audit(pub, pub, pub, reps=10, claims=reg.ordered())
    after, table = "".join(cl.pages(audits).values()), cl.render(audits)
    assert new in reg.ordered() and "## C950" in after

    def section(text, cid):
        return text.split(f"## {cid}\n", 1)[1].split("\n## ", 1)[0].split("\n# ", 1)[0].rstrip("\n")

    for c in some:
        assert f"[{c.id}](claims/results_discrete.md#{c.id.lower()})" in table
        assert section(before, c.id) == section(after, c.id)
    ids = [c.id for c in cl.claims()]
    assert len(ids) == len(set(ids)) and all(cl.engine._ID.fullmatch(i) for i in ids)


def test_claims_are_in_the_papers_order():
    from gdir.claims.paper import SECTIONS

    order = [SECTIONS.index(c.section) for c in cl.claims()]
    assert order == sorted(order)


def test_seed_scores_of_seed_invariant_cells_are_not_a_sample():
    """Two seed-invariant cells give one comparison, not a sample over seeds: no seed scores (and
    so no interval); one side with seed runs is a sample; instances are untouched."""
    from gdir.claims.engine import Comparison
    from gdir.claims.stats import scores

    a, b, c = ("e", "x", True), ("e", "y", True), ("e", "z", True)
    seeds = {a: {0: 1.0}, b: {0: 2.0}, c: {0: 3.0, 1: 5.0, 2: 4.0}}
    tables = {"seeds": (seeds, {a: 1.0, b: 2.0}), "instances": ({a: {2: 1.0, 3: 2.0}, b: {2: 2.0, 3: 2.0}}, {})}
    assert scores(tables, Comparison("inv", ((a, b),)), "seeds") is None
    x, y, runs, tasks = scores(tables, Comparison("mixed", ((a, c),)), "seeds")
    assert (
        runs == ([0, 1, 2], [0, 1, 2])
        and tasks == 1
        and (-x[:, 0]).tolist() == [1.0] * 3
        and (-y[:, 0]).tolist() == [3, 5, 4]
    )
    # (gdir.robustness.improvements reports such a pair as its one comparison: tests/test_beyond.py)
    x, y, runs, _ = scores(tables, Comparison("inv", ((a, b),)), "instances")
    assert runs == ([2, 3], [2, 3]) and (-x[:, 0]).tolist() == [1.0, 2.0]


# --- pinned by the mutation run (tests/MUTATION.md, gdir/claims/engine.py) ----------------------


def test_verdicts_rank_not_checkable_below_fails():
    from gdir.claims.audit import worse

    ranked = [HOLDS, TIES, EXCEPTIONS, FAILS, NA]
    for i, a in enumerate(ranked):
        for j, b in enumerate(ranked):
            assert worse(a, b) == (i > j), (a, b)


def test_the_engines_records_are_frozen():
    import dataclasses

    from gdir.claims import engine

    for cls in (engine.Item, engine.Part, engine.Verdict, engine.Reading, engine.Comparison, engine.Claim):
        assert cls.__dataclass_params__.frozen, cls.__name__
    part = Part("a", ALL, (cl.engine.check("x", True),))
    with pytest.raises(dataclasses.FrozenInstanceError):
        part.what = "b"
    with pytest.raises(dataclasses.FrozenInstanceError):
        cl.Verdict.of(part).status = FAILS


def test_the_verdicts_words_as_printed_in_claims_md():
    assert (HOLDS, TIES, EXCEPTIONS, FAILS, NA) == (
        "holds", "holds, ties only", "holds with counterexamples", "fails", "not checkable",
    )  # fmt: skip
    assert cl.Verdict(NA, missing="walled-maze-10/x/replay").brief() == "not checkable here: walled-maze-10/x/replay"


def test_numbers_print_as_the_report_prints_them():
    from gdir.claims.engine import _fmt, fs

    assert [_fmt(v) for v in (7, "x", True, False, None, float("nan"), 3.0, 2.5, 1 / 3)] == [
        "7", "x", "yes", "no", "-", "-", "3", "2.5", "0.3333",
    ]  # fmt: skip
    assert [fs(v) for v in (100, 100.0, 14, 14.5)] == ["-", "-", "14", "14.5"]


def test_a_boolean_cell_is_true_only_when_true():
    import pandas as pd

    from gdir.claims.engine import _true

    flags = pd.array([True, False, None], dtype="boolean")
    assert [_true(x) for x in (*flags, True, False, None, float("nan"), pd.NA)] == [
        True, False, False, True, False, False, False, False,
    ]  # fmt: skip


def test_compare_ranks_nan_worst_and_two_nans_tie():
    from gdir.claims.engine import compare

    nan = float("nan")
    cases = [(nan, nan), (nan, 5.0), (5.0, nan), (3.0, 5.0), (5.0, 3.0), (4.0, 4.0)]
    got = [
        (compare("l", a, b, lower).outcome, compare("l", a, b, lower).detail)
        for lower in (True, False)
        for a, b in cases
    ]
    assert got == [
        ("tie", "- vs -"), ("against", "- vs 5"), ("for", "5 vs -"), ("for", "3 vs 5"), ("against", "5 vs 3"), ("tie", "4 vs 4"),
        ("tie", "- vs -"), ("against", "- vs 5"), ("for", "5 vs -"), ("against", "3 vs 5"), ("for", "5 vs 3"), ("tie", "4 vs 4"),
    ]  # fmt: skip
    assert compare("l", 1.0, 2.0, fmt=lambda v: f"<{v}>").detail == "<1.0> vs <2.0>"


def test_brief_lists_three_exceptions_then_counts_the_rest():
    from gdir.claims import engine as e

    def verdict(n):
        return cl.Verdict.of(e.Part("X beats Y", ALL, tuple(e.check(f"env-{i}", i < 2, f"{i} vs 1") for i in range(n))))

    head = "X beats Y: 2 for, 0 tie, {} against; exceptions: env-2: 2 vs 1, against; env-3: 3 vs 1, against; env-4: 4 vs 1, against"
    assert verdict(5).brief() == head.format(3)
    assert verdict(7).brief() == head.format(5) + " (+2 more)"
    assert verdict(7).brief(limit=4) == head.format(5) + "; env-5: 5 vs 1, against (+1 more)"
    assert verdict(7).brief(limit=5) == head.format(5) + "; env-5: 5 vs 1, against; env-6: 6 vs 1, against"


def test_bad_outcome_or_quantifier_is_refused():
    from gdir.claims import engine as e

    with pytest.raises(ValueError, match=r"^item outcome 'maybe'$"):
        e.Item("x", "maybe")
    with pytest.raises(ValueError, match=r"^quantifier 'usually'; valid: all, effect, most, trend, some$"):
        e.Part("x", "usually", ())


@pytest.mark.parametrize(
    "quote, reading, named", [("", "r", "quote"), ("q", " ", "reading"), ("", "", "quote"), (None, "r", "quote")]
)
def test_a_claim_needs_its_quote_and_reading(quote, reading, named):
    with pytest.raises(cl.engine.ClaimError, match=rf"^claim C904: {named} must be a non-empty string$"):
        claim("C904", section="6 Discussion", quote=quote, reading=reading, registry=Registry())


def test_tally_words():
    from gdir.claims import engine as e

    def tally(*outcomes):
        return e.Part("p", ALL, tuple(e.Item(str(i), o) for i, o in enumerate(outcomes))).tally()

    rule = "(all: every item for, and one item against refutes it)"
    assert tally("for", "for", "tie") == f"2 for, 1 tie, 0 against {rule}"
    assert tally("for", "against") == f"1 for, 0 ties, 1 against {rule}"
    assert tally("tie", "tie") == f"0 for, 2 ties, 0 against {rule}"


def test_an_id_declared_twice_names_both_predicates():
    reg = Registry()

    @claim("C905", section="6 Discussion", quote="q", reading="r", registry=reg)
    def first(v):
        return Part("p", ALL, ())

    with pytest.raises(cl.engine.ClaimError, match=r"^claim id C905 declared twice: first and second$"):

        @claim("C905", section="6 Discussion", quote="q", reading="r", registry=reg)
        def second(v):
            return Part("p", ALL, ())


def test_declaring_returns_the_predicate_and_the_registry_counts_it():
    reg = Registry()

    def pred(v):
        return Part("p", ALL, (cl.engine.check("x", True),))

    assert claim("C906", section="Abstract", quote="q", reading="r", registry=reg)(pred) is pred
    assert len(reg) == 1 and "C906" in reg and reg.get("C906") is pred.claim
    assert reg.add(cl.engine.Claim(**{**pred.claim.__dict__, "id": "C907"})).id == "C907" and len(reg) == 2
    assert pred.claim(frame(["for"])).status == HOLDS  # calling a claim evaluates it
    with pytest.raises(cl.engine.ClaimError, match=r"^claim id '7': expected C and two or three digits$"):
        claim("7", section="Abstract", quote="q", reading="r", registry=reg)


@pytest.mark.parametrize(
    "section, paragraph, tables, where",
    [
        ("6 Discussion", "para 2", (8, 3, 4, 5, 10), "Section 6 Discussion, para 2 (Tables 3-5, 8, 10)"),
        ("Appendix B", "", (7,), "Appendix B (Table 7)"),
        ("Abstract", "", (), "Abstract"),
    ],
)
def test_where_a_claim_sits(section, paragraph, tables, where):
    reg = Registry()

    @claim("C908", section=section, paragraph=paragraph, tables=tables, quote="q", reading="r", registry=reg)
    def pred(v):
        return Part("p", ALL, ())

    assert pred.claim.where == where


def test_items_verdicts_and_grades_in_words():
    from gdir.claims import engine as e

    assert e.check("x", True).detail == "" and e.check("x", False, "3 vs 4").outcome == e.AGAINST
    assert e.Item("a", e.FOR, "3 vs 4").text() == "a (3 vs 4)" and e.Item("a", e.FOR).text() == "a"
    with pytest.raises(ValueError, match=r"^a verdict needs at least one part$"):
        cl.Verdict.of([])
    with pytest.raises(ValueError, match=r"^quantifier 'usually'; valid: all, effect, most, trend, some$"):
        grade("usually", 1, 0, 0)


# --- the refined rule: strict universals, forced items, ties only (issue 25) -----------------------


def test_a_strict_universal_fails_on_one_real_counterexample_and_an_effect_does_not():
    outcomes = ["for"] * 11 + ["against"] * 2  # C41: "the only algorithm which solves", 11 for, 2 against
    assert synthetic_claim(ALL).evaluate(frame(outcomes)).status == FAILS
    assert synthetic_claim(EFFECT).evaluate(frame(outcomes)).status == EXCEPTIONS


def _steps_frame(env: str, x: float, y: float):
    rows = [
        cl.make_row(env, X, True, first_solve_run=5, steps_min=x),
        cl.make_row(env, Y, True, first_solve_run=5, steps_min=y),
    ]
    return cl.to_frame(rows)


@pytest.mark.parametrize(
    "env, steps, why",
    [
        ("unwalled-maze-10", 18, "the breadth-first optimum"),  # C09: TD-Learning's 18 steps, shared
        ("nim-11", 3, "the perfect-play opponent forces it"),  # C08: every solver of Nim 11 takes 3 moves
    ],
)
def test_a_tie_at_the_optimum_is_forced_not_an_exception(env, steps, why):
    from gdir.claims.common import lower, strict_best
    from gdir.claims.engine import FORCED

    v = cl.View(_steps_frame(env, steps, steps))
    item = lower(v, env, X, Y, "steps_min")
    assert (item.outcome, item.why) == (FORCED, why)
    part = Part("X has the lowest minimum steps", ALL, (strict_best(v, env, X, [Y], "steps_min"),))
    assert part.status == FAILS and part.exceptions() == [] and len(part.forced()) == 1  # nothing decides it
    part = Part("X lowest", ALL, (strict_best(v, env, X, [Y], "steps_min"), cl.engine.check("elsewhere", True)))
    assert part.status == HOLDS  # a shared best at the forced value is not a failure of "the best"
    assert part.tally().startswith("1 for, 0 ties, 0 against, 1 forced")
    # one step above the optimum is a tie the agents could have broken: ties only
    v = cl.View(_steps_frame(env, steps + 1, steps + 1))
    tied = Part("X lowest", ALL, (strict_best(v, env, X, [Y], "steps_min"), cl.engine.check("y", True)))
    assert tied.status == TIES and [i.outcome for i in tied.exceptions()] == ["tie"]
    assert tied.exceptions()[0].said().endswith(f": tie at {steps + 1}")


def test_a_tie_in_run_1_and_at_every_run_solved_is_forced():
    from gdir.claims.common import faster, replay_rate_items
    from gdir.claims.engine import FORCED

    e = "unwalled-maze-10"
    rows = [cl.make_row(e, X, True, first_solve_run=1), cl.make_row(e, Y, True, first_solve_run=1)]
    item = faster(cl.View(cl.to_frame(rows)), e, X, Y)
    assert (item.outcome, item.why) == (FORCED, "run 1 is the floor")
    assert item.said() == f"{e}: Explore-Count GDIR vs Explore-Count: tie at 1, run 1 is the floor"
    rows = [cl.make_row(e, "go-explore", r, first_solve_run=1, solve_count=100) for r in (True, False)]
    (item,) = replay_rate_items(cl.View(cl.to_frame(rows)), [e], agents=["go-explore"])
    assert (item.outcome, item.why) == (FORCED, "every run solved is the ceiling")
    rows = [cl.make_row(e, "go-explore", r, first_solve_run=1, solve_count=99) for r in (True, False)]
    assert replay_rate_items(cl.View(cl.to_frame(rows)), [e], agents=["go-explore"])[0].outcome == "tie"


def test_forced_items_leave_the_grade_to_the_informative_ones():
    from gdir.claims.engine import FORCED, Item

    forced = [Item(f"f{i}", FORCED, "1 vs 1", "run 1 is the floor") for i in range(30)]
    part = Part("p", EFFECT, (*forced, Item("a", "for"), Item("b", "for"), Item("c", "against")))
    assert part.counts == (2, 0, 1) and part.status == EXCEPTIONS
    assert [i.label for i in part.exceptions()] == ["c"]
    assert Part("p", EFFECT, tuple(forced)).status == FAILS  # nothing decides it
    with pytest.raises(ValueError, match="names what forces it"):
        Item("x", FORCED, "1 vs 1")
    with pytest.raises(ValueError, match="names what forces it"):
        Item("x", "tie", "1 vs 1", "run 1 is the floor")


def test_ties_only_and_counterexamples_are_two_grades():
    from gdir.claims.engine import Item

    ties = Part("p", EFFECT, (Item("a", "for"), Item("b", "for"), Item("c", "tie")))
    counter = Part("p", EFFECT, (Item("a", "for"), Item("b", "for"), Item("c", "against")))
    assert (ties.status, counter.status) == (TIES, EXCEPTIONS)
    assert cl.Verdict.of([ties, counter]).status == EXCEPTIONS  # the worse of the two


def test_turned_matches_an_item_within_its_own_part():
    """Two parts of one claim over the same pairs (C76: solve rate and maximum steps): an item
    that turns in one part is paired with the same part's item, never with its namesake in the
    other part (the old matching by label printed '5 vs 38 -> 102 vs 102')."""
    from gdir.claims.audit import turned
    from gdir.claims.engine import Item

    def verdict(rate, steps):
        return cl.Verdict.of(
            [
                Part("lower solve rate", EFFECT, (Item("w10: GE", *rate),)),
                Part("higher max steps", EFFECT, (Item("w10: GE", *steps),)),
            ]
        )

    paper = verdict(("for", "5 vs 38"), ("for", "120 vs 90"))
    clean = verdict(("against", "40 vs 38"), ("for", "102 vs 101"))
    assert turned(paper, clean) == [("w10: GE", "5 vs 38", "40 vs 38")]
    clean = verdict(("for", "4 vs 38"), ("tie", "102 vs 102"))
    assert turned(paper, clean) == [("w10: GE", "120 vs 90", "102 vs 102")]
    clean = verdict(("forced", "100 vs 100", "every run solved is the ceiling"), ("for", "102 vs 101"))
    assert turned(paper, clean) == []  # forced in the other view: uninformative, not against


def test_the_views_do_not_import_the_engine():
    """The engine reads the views; the views (frames, cells, the budget) know nothing of grading:
    no import cycle between engine.py and views.py (issue 25 item 5)."""
    import ast
    from pathlib import Path

    import gdir.claims.views as views

    tree = ast.parse(Path(views.__file__).read_text())
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)} | {
        a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
    }
    assert not {m for m in imported if m and m.startswith("gdir.claims") and m not in ("gdir.claims.names",)}
