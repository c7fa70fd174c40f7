"""The claims engine: the grading rule on small synthetic frames, one test per quantifier rule
(a tie, one exception in fifty, a majority, a minority), stable ids, lenient readings that never
become the headline, and the views keyed by trial and instance."""

from __future__ import annotations

import pytest

from gdir import claims as cl
from gdir.claims.common import faster
from gdir.claims.engine import ALL, EXCEPTIONS, FAILS, HOLDS, MOST, NA, SOME, TREND, Part, Registry, claim, grade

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
        pytest.param(["tie"], {ALL: FAILS, MOST: FAILS, TREND: FAILS, SOME: FAILS}, id="a tie is never a win"),
        pytest.param(
            ["for"] * 49 + ["against"],
            {ALL: EXCEPTIONS, MOST: HOLDS, TREND: HOLDS, SOME: HOLDS},
            id="one exception in fifty",
        ),
        pytest.param(
            ["for"] * 30 + ["against"] * 20, {ALL: EXCEPTIONS, MOST: HOLDS, TREND: HOLDS, SOME: HOLDS}, id="a majority"
        ),
        pytest.param(
            ["for"] * 20 + ["against"] * 30, {ALL: FAILS, MOST: FAILS, TREND: FAILS, SOME: HOLDS}, id="a minority"
        ),
        pytest.param(
            ["for"] * 3 + ["against"] + ["tie"] * 7,
            {ALL: EXCEPTIONS, MOST: EXCEPTIONS, TREND: HOLDS, SOME: HOLDS},
            id="ties: set aside for a trend, not for most",
        ),
        pytest.param(
            ["for"] * 5 + ["against"] * 5, {ALL: FAILS, MOST: FAILS, TREND: FAILS, SOME: HOLDS}, id="a balance fails"
        ),
        pytest.param(["for"] * 10, {ALL: HOLDS, MOST: HOLDS, TREND: HOLDS, SOME: HOLDS}, id="every item"),
    ],
)
@pytest.mark.parametrize("quantifier", [ALL, MOST, TREND, SOME])
def test_quantifier_rule_on_synthetic_frames(outcomes, expected, quantifier):
    c = synthetic_claim(quantifier)
    v = c.evaluate(frame(outcomes))
    assert v.status == expected[quantifier], v.brief()
    part = v.parts[0]
    assert part.counts == (outcomes.count("for"), outcomes.count("tie"), outcomes.count("against"))
    if v.status == EXCEPTIONS:  # the exceptions are named, against first, then ties
        names = [i.label for i in part.exceptions()]
        assert len(names) == outcomes.count("against") + outcomes.count("tie")
        assert all(i.outcome == "against" for i in part.exceptions()[: outcomes.count("against")])


def test_one_exception_in_fifty_is_named():
    c = synthetic_claim(ALL)
    v = c.evaluate(frame(["for"] * 49 + ["against"]))
    assert v.status == EXCEPTIONS
    assert [i.label for i in v.parts[0].exceptions()] == ["unwalled-maze-59: Explore-Count GDIR vs Explore-Count"]
    assert "unwalled-maze-59" in v.brief()


def test_grade_table():
    assert grade(ALL, 0, 0, 0) == FAILS  # nothing for: an empty universal does not hold
    assert grade(MOST, 6, 0, 5) == HOLDS and grade(MOST, 5, 1, 5) == FAILS and grade(MOST, 5, 2, 4) == EXCEPTIONS
    assert grade(TREND, 1, 9, 0) == HOLDS and grade(TREND, 1, 0, 1) == FAILS
    assert grade(SOME, 1, 0, 40) == HOLDS and grade(SOME, 0, 40, 0) == FAILS
    with pytest.raises(ValueError):
        grade("usually", 1, 0, 0)


def test_worst_part_decides():
    parts = [Part("a", ALL, (cl.engine.check("x", True),)), Part("b", ALL, (cl.engine.check("y", False),))]
    assert cl.Verdict.of(parts).status == FAILS
    parts[1] = Part("b", ALL, (cl.engine.check("y", True), cl.engine.check("z", True), cl.engine.check("w", False)))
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
    assert "**Lenient reading** (no slower): published holds" in cl.render(audits)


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
    before = cl.render(cl.audit(pub, pub, pub, reps=10, claims=some))
    reg = Registry()
    for c in some:
        reg.add(c)
    new = synthetic_claim(ALL, reg, "C950", section="5.1 Discrete state environments")
    after = cl.render(cl.audit(pub, pub, pub, reps=10, claims=reg.ordered()))
    assert new in reg.ordered() and "## C950" in after

    def section(text, cid):
        return text.split(f"## {cid}\n", 1)[1].split("\n## ", 1)[0]

    for c in some:
        assert f"[{c.id}](#{c.id.lower()})" in after and section(before, c.id) == section(after, c.id)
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
    assert runs == (3, 3) and tasks == 1 and (-x[:, 0]).tolist() == [1.0] * 3 and (-y[:, 0]).tolist() == [3, 5, 4]
    # (gdir.robustness.improvements reports such a pair as its one comparison: tests/test_beyond.py)
    x, y, runs, _ = scores(tables, Comparison("inv", ((a, b),)), "instances")
    assert runs == (2, 2) and (-x[:, 0]).tolist() == [1.0, 2.0]


# --- pinned by the mutation run (tests/MUTATION.md, gdir/claims/engine.py) ----------------------


def test_verdicts_rank_not_checkable_below_fails():
    from gdir.claims.audit import worse

    ranked = [HOLDS, EXCEPTIONS, FAILS, NA]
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
    assert (HOLDS, EXCEPTIONS, FAILS, NA) == ("holds", "holds with exceptions", "fails", "not checkable")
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
    got = [(compare("l", a, b, lower).outcome, compare("l", a, b, lower).detail) for lower in (True, False) for a, b in cases]
    assert got == [
        ("tie", "- vs -"), ("against", "- vs 5"), ("for", "5 vs -"), ("for", "3 vs 5"), ("against", "5 vs 3"), ("tie", "4 vs 4"),
        ("tie", "- vs -"), ("against", "- vs 5"), ("for", "5 vs -"), ("against", "3 vs 5"), ("for", "5 vs 3"), ("tie", "4 vs 4"),
    ]  # fmt: skip
    assert compare("l", 1.0, 2.0, fmt=lambda v: f"<{v}>").detail == "<1.0> vs <2.0>"


def test_brief_lists_three_exceptions_then_counts_the_rest():
    from gdir.claims import engine as e

    def verdict(n):
        return cl.Verdict.of(e.Part("X beats Y", ALL, tuple(e.check(f"env-{i}", i < 2, f"{i} vs 1") for i in range(n))))

    head = "X beats Y: 2 for, 0 tie, {} against; exceptions: env-2 (2 vs 1); env-3 (3 vs 1); env-4 (4 vs 1)"
    assert verdict(5).brief() == head.format(3)
    assert verdict(7).brief() == head.format(5) + " (+2 more)"
    assert verdict(7).brief(limit=4) == head.format(5) + "; env-5 (5 vs 1) (+1 more)"
    assert verdict(7).brief(limit=5) == head.format(5) + "; env-5 (5 vs 1); env-6 (6 vs 1)"


def test_bad_outcome_or_quantifier_is_refused():
    from gdir.claims import engine as e

    with pytest.raises(ValueError, match=r"^item outcome 'maybe'$"):
        e.Item("x", "maybe")
    with pytest.raises(ValueError, match=r"^quantifier 'usually'; valid: all, most, trend, some$"):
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

    assert tally("for", "for", "tie") == "2 for, 1 tie, 0 against (all: every item for)"
    assert tally("for", "against") == "1 for, 0 ties, 1 against (all: every item for)"
    assert tally("tie", "tie") == "0 for, 2 ties, 0 against (all: every item for)"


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
    with pytest.raises(ValueError, match=r"^quantifier 'usually'; valid: all, most, trend, some$"):
        grade("usually", 1, 0, 0)
