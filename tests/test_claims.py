"""The claims: every quote verbatim in the paper (strict under CI=true), the coverage of every
sentence, each claim's verdict and counts on the paper's own numbers, predicates on small
synthetic frames (one that holds, one that does not), the views, rliable's probability of
improvement, rendering, and the renderer's errors and atomic write."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO, require_file

from gdir import claims as cl
from gdir.claims import coverage, paper
from gdir.claims.common import CONTINUOUS, COUNT_AGENTS, EC, ECG, GDIR_AGENTS, GEC, GECG, GEG, PPO
from gdir.claims.engine import EXCEPTIONS, FAILS, HOLDS
from gdir.claims.views import make_row, to_frame

PUB = cl.published_frame()
from gdir.claims.paper import PAPER  # noqa: E402  (GDIR_PAPER, else beside the checkout)


def paper_text() -> str:
    return require_file(PAPER, "the paper's text").read_text()


# --- quotes and coverage -----------------------------------------------------------------------


def test_quotes_are_verbatim_in_their_section():
    """Every quote occurs verbatim (up to line breaks) in the paper, in the section it names;
    under CI=true a missing paper fails this test instead of skipping it."""
    text = paper_text()
    whole = paper.normalise(text)
    sections = paper.section_text(text)
    for c in cl.claims():
        assert c.quote in whole, f"{c.id}: not in the paper: {c.quote[:70]}"
        assert c.quote in sections[c.section], f"{c.id}: not in {c.section}"


def test_quote_check_fails_on_a_planted_typo():
    sections = paper.section_text(paper_text())
    c = cl.by_id("C07")
    assert c.quote in sections[c.section] and c.quote.replace("Random", "Randm") not in sections[c.section]


def test_coverage_lists_every_sentence_of_the_paper():
    """sentences.tsv is the paper's segmentation, sentence for sentence, in order."""
    got = [(e.section, e.text) for e in coverage.entries()]
    want = [(s.section, s.text) for s in paper.sentences(paper_text())]
    assert got == want


def test_every_checkable_sentence_is_audited_and_every_claim_covered():
    claims = cl.claims()
    for e in coverage.entries():
        quoted = coverage.claims_of(e, claims)
        if e.status == coverage.CLAIM:
            assert quoted, f"checkable but no claim: {e.text[:70]}"
        else:
            assert e.status in coverage.REASONS, e.status
            assert not quoted, f"{[c.id for c in quoted]} quote a sentence marked {e.status}"
    for c in claims:
        hits = [e for e in coverage.entries() if c.section == e.section and c.quote in e.text]
        assert len(hits) == 1, f"{c.id} lies in {len(hits)} sentences"
    s = coverage.summary(claims)
    assert s["sentences"] == s["checkable"] + s["ledger"] + s["not_checkable"]
    assert s["checkable"] <= len(claims)


def test_sentence_splitting():
    assert paper.split_sentences("Ecoffet et al. (2019) did it. Then we did. See Fig. 1 here.") == [
        "Ecoffet et al. (2019) did it.",
        "Then we did.",
        "See Fig. 1 here.",
    ]


# --- every claim on the paper's own numbers -----------------------------------------------------

#: (verdict, (for, tie, against, forced) of each part) on the published numbers, checked by hand
#: against the tables for C01, C45, C47, C48, C52-C56, C61, C62, C06 and C91 (see the note of
#: issue 17); the forced items (issue 25) by hand for C08, C09, C47 and C10.
PUBLISHED = {
    "C01": ("holds with counterexamples", ((20, 21, 4, 12), (2, 0, 0, 0))),
    "C02": ("holds with counterexamples", ((121, 17, 24, 0), (1, 0, 0, 0))),
    "C47": ("holds", ((23, 0, 0, 3),)),
    "C44": ("holds with counterexamples", ((20, 21, 4, 12), (2, 0, 0, 0), (1, 0, 0, 0))),
    "C45": ("holds with counterexamples", ((23, 0, 0, 3), (24, 0, 2, 0))),
    "C46": ("holds with counterexamples", ((67, 0, 21, 0),)),
    "C48": ("fails", ((142, 0, 10, 0),)),
    "C49": ("holds", ((48, 0, 0, 0),)),
    "C50": ("holds with counterexamples", ((12, 0, 5, 0),)),
    "C51": ("holds", ((5, 0, 0, 0), (5, 0, 0, 0))),
    "C52": ("fails", ((23, 0, 25, 0),)),
    "C53": ("holds", ((3, 0, 0, 0),)),
    "C54": ("fails", ((1, 0, 1, 0),)),
    "C55": ("fails", ((1, 0, 2, 0),)),
    "C56": ("fails", ((1, 0, 2, 0),)),
    "C57": ("holds", ((6, 0, 0, 0),)),
    "C58": ("holds", ((10, 0, 0, 0),)),
    "C04": ("holds", ((1, 2, 0, 8),)),
    "C03": ("holds", ((10, 0, 0, 0), (1, 0, 0, 0))),
    "C05": ("holds", ((10, 0, 0, 0), (1, 0, 0, 0))),
    "C06": ("holds", ((21, 0, 0, 0), (7, 3, 0, 12))),
    "C07": ("holds", ((6, 0, 0, 0),)),
    "C08": ("holds", ((3, 0, 0, 3),)),
    "C09": ("holds", ((2, 0, 0, 1),)),
    "C59": ("holds with counterexamples", ((6, 0, 2, 0),)),
    "C60": ("holds with counterexamples", ((7, 0, 1, 0),)),
    "C10": ("holds", ((14, 4, 0, 10),)),
    "C61": ("holds", ((14, 0, 8, 0),)),
    "C11": ("holds, ties only", ((20, 2, 0, 0),)),
    "C62": ("holds", ((9, 1, 2, 0),)),
    "C12": ("holds, ties only", ((6, 2, 0, 0),)),
    "C13": ("holds", ((8, 0, 0, 0),)),
    "C14": ("holds", ((14, 0, 0, 0),)),
    "C15": ("fails", ((7, 0, 1, 0),)),
    "C16": ("holds", ((10, 0, 0, 0),)),
    "C63": ("holds with counterexamples", ((5, 1, 2, 0),)),
    "C17": ("holds", ((6, 0, 0, 0), (4, 0, 0, 0))),
    "C18": ("holds", ((8, 0, 0, 0),)),
    "C64": ("holds", ((10, 5, 3, 0),)),
    "C19": ("holds", ((2, 0, 0, 0),)),
    "C65": ("holds", ((5, 0, 0, 0),)),
    "C20": ("holds with counterexamples", ((4, 0, 1, 0),)),
    "C21": ("holds with counterexamples", ((3, 0, 1, 0),)),
    "C22": ("holds with counterexamples", ((3, 0, 1, 0),)),
    "C23": ("holds with counterexamples", ((3, 0, 1, 0),)),
    "C24": ("holds", ((5, 0, 0, 0), (5, 0, 0, 0), (1, 0, 4, 0))),
    "C25": ("fails", ((0, 0, 0, 1),)),
    "C66": ("holds", ((5, 0, 0, 1),)),
    "C26": ("holds", ((4, 0, 0, 0),)),
    "C27": ("holds", ((2, 0, 0, 2), (4, 0, 0, 0))),
    "C67": ("holds", ((3, 0, 1, 0),)),
    "C68": ("holds", ((4, 0, 0, 0),)),
    "C69": ("holds", ((4, 0, 0, 0), (2, 0, 0, 2))),
    "C30": ("holds", ((20, 21, 4, 12), (1, 0, 0, 0))),
    "C70": ("holds with counterexamples", ((10, 10, 4, 0),)),
    "C71": ("holds", ((22, 19, 4, 12),)),
    "C31": ("holds", ((32, 5, 1, 0), (1, 0, 0, 0))),
    "C32": ("fails", ((19, 1, 12, 0), (0, 0, 1, 0))),
    "C72": ("holds", ((23, 0, 0, 3),)),
    "C73": ("holds", ((6, 0, 2, 0),)),
    "C43": ("holds", ((1, 0, 0, 0),)),
    "C74": ("holds", ((19, 0, 0, 0),)),
    "C33": ("fails", ((12, 2, 1, 0),)),
    "C75": ("holds", ((18, 0, 0, 0),)),
    "C76": ("holds", ((12, 0, 0, 1), (12, 1, 0, 0))),
    "C28": ("holds", ((11, 1, 1, 0),)),
    "C29": ("holds", ((3, 0, 0, 0),)),
    "C34": ("holds", ((12, 0, 0, 0),)),
    "C77": ("holds", ((18, 0, 0, 0),)),
    "C78": ("holds", ((11, 0, 0, 2), (12, 1, 0, 0))),
    "C79": ("holds", ((10, 2, 1, 0),)),
    "C80": ("holds with counterexamples", ((3, 0, 1, 0),)),
    "C81": ("holds with counterexamples", ((3, 0, 1, 0),)),
    "C82": ("holds with counterexamples", ((3, 0, 1, 0),)),
    "C83": ("holds", ((40, 0, 10, 0),)),
    "C84": ("holds", ((5, 0, 0, 0), (1, 0, 4, 0))),
    "C85": ("holds", ((2, 0, 0, 2),)),
    "C35": ("holds", ((11, 0, 0, 0),)),
    "C86": ("holds", ((12, 0, 0, 0),)),
    "C36": ("holds", ((4, 0, 0, 0),)),
    "C37": ("holds, ties only", ((3, 1, 0, 0),)),
    "C87": ("holds", ((28, 8, 0, 0),)),
    "C38": ("holds", ((6, 5, 1, 0), (3, 3, 0, 0))),
    "C39": ("holds", ((10, 4, 4, 0), (10, 5, 3, 0))),
    "C88": ("holds", ((11, 0, 3, 0),)),
    "C89": ("holds", ((6, 0, 0, 0),)),
    "C40": ("holds", ((4, 0, 0, 0),)),
    "C90": ("holds with counterexamples", ((2, 0, 1, 0),)),
    "C41": ("fails", ((11, 0, 2, 0),)),
    "C42": ("holds", ((3, 0, 0, 0),)),
    "C91": ("holds", ((10, 0, 0, 0),)),
    "C92": ("holds", ((4, 0, 0, 0),)),
    "C93": ("holds", ((2, 0, 0, 0),)),
}


def test_every_claim_has_a_published_verdict():
    assert set(PUBLISHED) == {c.id for c in cl.claims()}


@pytest.mark.parametrize("cid", sorted(PUBLISHED))
def test_published_verdict(cid):
    v = cl.by_id(cid).evaluate(PUB)
    assert (v.status, tuple((*p.counts, p.count("forced")) for p in v.parts)) == PUBLISHED[cid], v.brief()


# --- predicates on synthetic frames ---------------------------------------------------------------


def S(first, n=100, mn=10.0, mx=20.0, mem=50):
    """Solved: first solve run, solve count, min/max steps, first-solve memory."""
    return {"first_solve_run": first, "solve_count": n, "steps_min": mn, "steps_max": mx, "memory": mem}


U = {"first_solve_run": None, "solve_count": 0}


def synth(cid, fill):
    """A frame of exactly the cells the claim reads; PPO and random-range cells 10 identical rows."""
    c = cl.by_id(cid)
    rows = []
    for env, agent, replay in sorted(cl.claim_cells(c, PUB)):
        reps = 10 if (cl.is_ppo(agent) or cl.is_random_range(agent)) else 1
        rows += [make_row(env, agent, replay, k, **fill(env, agent, replay)) for k in range(reps)]
    return to_frame(rows)


def gdir(a):
    return a.endswith("-gdir")


def rng(a):
    return int(a.rsplit("-", 1)[1])


CASES = [
    # (claim, fill, expected verdict)
    ("C01", lambda e, a, r: S(3) if gdir(a) else S(5), HOLDS),
    ("C01", lambda e, a, r: S(3), FAILS),  # every pair a tie: ties are never wins
    ("C01", lambda e, a, r: S(6) if (e, a) == ("cartpole-50", ECG) else (S(3) if gdir(a) else S(5)), EXCEPTIONS),
    ("C02", lambda e, a, r: S(2) if a in GDIR_AGENTS else S(10), HOLDS),
    ("C02", lambda e, a, r: S(10) if a in GDIR_AGENTS else S(2), FAILS),
    ("C04", lambda e, a, r: S(1) if a == ECG else S(3), HOLDS),
    ("C04", lambda e, a, r: S(5) if a == ECG else S(3), FAILS),
    ("C07", lambda e, a, r: U, HOLDS),
    ("C07", lambda e, a, r: S(5), FAILS),
    ("C08", lambda e, a, r: S(1, mn=10 if a == ECG else 20), HOLDS),
    ("C08", lambda e, a, r: S(1, mn=10), FAILS),  # all tied: 'the best' is not shared
    ("C10", lambda e, a, r: S(1, mn=30 if a.startswith("go-") else 20), HOLDS),
    ("C10", lambda e, a, r: S(1, mn=20), FAILS),
    ("C15", lambda e, a, r: S(7) if a == ECG else (S(40) if a in PPO else U), HOLDS),
    (
        "C15",
        lambda e, a, r: S(3) if a == ECG else (S(40) if a in PPO else U),
        FAILS,
    ),  # Table 37's 3: "the best" refuted
    ("C17", lambda e, a, r: S(50) if a in PPO else U, HOLDS),
    ("C17", lambda e, a, r: U, FAILS),
    ("C21", lambda e, a, r: S(1, n=100 - rng(a)), HOLDS),
    ("C21", lambda e, a, r: S(1, n=40 + rng(a)), FAILS),
    ("C25", lambda e, a, r: S(1) if a == ECG else S(2), HOLDS),
    ("C25", lambda e, a, r: S(1), FAILS),
    ("C26", lambda e, a, r: S(1, mem=50), HOLDS),
    ("C26", lambda e, a, r: S(1, mem=50 if r else 60), FAILS),
    ("C27", lambda e, a, r: S(1, n=100, mx=100) if r else S(1, n=50, mx=200), HOLDS),
    ("C27", lambda e, a, r: S(1, n=100, mx=100), FAILS),
    ("C29", lambda e, a, r: S(1, mn=2 * (int(e.rsplit("-", 1)[1]) - 1)), HOLDS),
    ("C29", lambda e, a, r: S(1, mn=2 * int(e.rsplit("-", 1)[1])), FAILS),
    ("C31", lambda e, a, r: S(1) if a in (GEC, EC) else U, HOLDS),
    ("C31", lambda e, a, r: S(1), FAILS),
    ("C32", lambda e, a, r: S(10) if a in PPO else S(2), HOLDS),
    ("C33", lambda e, a, r: S(1) if a in ("td-train",) + COUNT_AGENTS else S(5), HOLDS),
    ("C35", lambda e, a, r: S(5) if a in (EC, ECG) else U, HOLDS),
    ("C35", lambda e, a, r: S(5), FAILS),
    ("C41", lambda e, a, r: S(3) if a == ECG else U, HOLDS),
    ("C41", lambda e, a, r: S(3) if a == ECG or a in PPO else U, FAILS),  # PPO solves it too: "the only" refuted
    ("C43", lambda e, a, r: U if e in CONTINUOUS else S(1), HOLDS),
    ("C43", lambda e, a, r: S(1), FAILS),
    ("C46", lambda e, a, r: S(2, n=99), HOLDS),
    ("C46", lambda e, a, r: S(2, n=50), FAILS),
    ("C48", lambda e, a, r: S(1) if a != "random" else S(50), HOLDS),
    ("C48", lambda e, a, r: S(60) if a != "random" else S(50), FAILS),
    ("C53", lambda e, a, r: U if e.startswith("walled") else S(1), HOLDS),
    ("C53", lambda e, a, r: S(1), FAILS),
    ("C55", lambda e, a, r: U if e.startswith("nim") else S(1), HOLDS),
    ("C55", lambda e, a, r: S(1), FAILS),
    ("C62", lambda e, a, r: S(2) if e.endswith("r") else S(3), HOLDS),
    ("C62", lambda e, a, r: S(3), FAILS),
    ("C73", lambda e, a, r: S(1, mn=1.0), HOLDS),
    ("C73", lambda e, a, r: S(1, mn=10000.0), FAILS),
    ("C74", lambda e, a, r: S(4), HOLDS),
    ("C74", lambda e, a, r: S(4 if a == "td-train" else 5), FAILS),
    ("C83", lambda e, a, r: S(1, mn=500.0) if a.startswith("explore-count-random") else S(1, mn=1424.0), HOLDS),
    ("C83", lambda e, a, r: S(1, mn=2000.0) if a.startswith("explore-count-random") else S(1, mn=1424.0), FAILS),
    ("C87", lambda e, a, r: S({"50": 3, "100": 6, "175": 9}[e.split("-")[1].rstrip("r")]), HOLDS),
    ("C87", lambda e, a, r: S(3), FAILS),
    ("C91", lambda e, a, r: S(1) if a == GEG else S(5), HOLDS),
    ("C91", lambda e, a, r: S(5) if a == GEG else S(1), FAILS),
]


@pytest.mark.parametrize(("cid", "fill", "expected"), CASES, ids=[f"{c}-{x}" for c, _, x in CASES])
def test_claim_on_synthetic_frames(cid, fill, expected):
    v = cl.by_id(cid).evaluate(synth(cid, fill))
    assert v.status == expected, v.brief()


def test_missing_cell_is_not_checkable():
    f = synth("C35", lambda e, a, r: U)
    v = cl.by_id("C35").evaluate(f[f["agent"] != "random"])
    assert v.status == cl.NA and "random" in v.missing


def test_published_frame_maps_the_appendix_tables():
    v = cl.View(PUB)
    assert v.first("walled-maze-100", ECG) == 1 and v.stat("walled-maze-100", ECG, "steps_min") == 1424
    assert v.solve_count("walled-maze-100", EC, False) == 32  # Table 19 (Table 5: Explore-Count*)
    assert v.first("mountaincar", ECG) == 3  # Table 37 (Table 3 prints 7: a ledgered contradiction)
    assert v.first("cartpole-100", "ppo-discrete") == pytest.approx(39.7)  # Table 36 average
    assert v.first("cartpole-100r", "ppo-discrete") == pytest.approx(39.7)  # Table 3's R column: the plain sets
    assert v.first("walled-maze-100", "explore-count-random-50") == pytest.approx(96.2)  # Table 24 Avg
    assert v.stat("walled-maze-100", "explore-count-random-5", "steps_min") == pytest.approx(557.2)  # Table 21


# --- views ------------------------------------------------------------------------------------------


def test_seed_view_uses_trial_k_and_seed_invariant_cells():
    rows = [
        make_row("hanoi-7", EC, True, 0, first_solve_run=17),
        make_row("hanoi-7", EC, True, 1, first_solve_run=30),
        make_row("hanoi-7", ECG, True, 0, first_solve_run=10, seed_invariant=True),
        make_row("hanoi-7", GEC, True, 0, first_solve_run=None),  # draws, no trial 1: missing
    ]
    recs, varied = cl.seed_view(to_frame(rows), 1)
    v = cl.View(recs)
    assert v.first("hanoi-7", EC) == 30 and v.first("hanoi-7", ECG) == 10
    assert varied == {("hanoi-7", EC, True)}
    with pytest.raises(cl.Missing):
        v.get("hanoi-7", GEC)


def test_instance_view_takes_the_jth_instance_and_holds_ppo():
    rows = [
        make_row("unwalled-maze-10", ECG, True, 0, 1, first_solve_run=1),
        make_row("unwalled-maze-10", ECG, True, 0, 3, first_solve_run=4),  # instance 2 skipped: draw 1 is 3
        make_row("walled-maze-10", ECG, True, 0, 1, first_solve_run=1),
        make_row("cartpole-50", GECG, True, 0, 1, first_solve_run=3),
        make_row("cartpole-50", GECG, True, 0, 2, first_solve_run=14),
    ] + [make_row("cartpole-50", "ppo-discrete", False, k, 1, first_solve_run=6) for k in range(10)]
    f = to_frame(rows)
    assert cl.instances(f) == [1]
    recs, varied, held = cl.instance_view(f, 1)
    v = cl.View(recs, "draw 1", frozenset(varied), frozenset(held))
    assert v.first("unwalled-maze-10", ECG) == 4 and v.first("walled-maze-10", ECG) == 1
    assert v.first("cartpole-50", GECG) == 14 and v.first("cartpole-50", "ppo-discrete") == 6
    assert varied == {("unwalled-maze-10", ECG, True), ("cartpole-50", GECG, True)}
    assert held == {("cartpole-50", "ppo-discrete", False)}


def test_table3_claims_get_an_instance_verdict_with_ppo_held(committed_frame):
    """The instance view evaluates the sides that have instances (issue 17 item 4)."""
    assert cl.views.results_folder("results").resolve() == REPO / "results"  # what cl.load("results") loads
    frame = committed_frame.copy()
    a = cl.audit(frame, frame, PUB, reps=10, claims=[cl.by_id("C16")])[0]
    assert a.instances.varied >= 20 and a.instances.held
    assert sum(a.instances.counts.values()) == a.instances.varied


def test_across_counts_only_views_that_change_a_cell_read():
    fill = lambda e, a, r: S(5) if a in (EC, ECG) else U  # noqa: E731
    base = synth("C35", fill)
    extra = to_frame([make_row("hanoi-7", "random", False, 1, first_solve_run=40)])
    frame = __import__("pandas").concat([base, extra], ignore_index=True)
    frame.loc[frame["trial"] == 0, "seed_invariant"] = True
    seeds, _ = cl.audit_module.build_views(cl.views.records(frame))
    out = cl.across(cl.by_id("C35"), seeds, HOLDS)
    # "the only agents which can solve": one other solver in trial 1 refutes the strict universal
    assert out.counts[FAILS] == 1 and out.views[FAILS] == ["trial 1"] and out.varied == 1
    assert out.keeping() == 0 and out.fragile()


# --- statistics ----------------------------------------------------------------------------------------


def test_poi_matches_rliable_and_a_hand_value():
    from rliable import metrics

    x = np.array([[3.0, 1.0], [2.0, 1.0], [5.0, 0.0]])
    y = np.array([[1.0, 1.0], [2.0, 2.0], [4.0, 1.0]])
    # task 0: x>y in 6 of 9 pairs, 1 tie -> 6.5/9; task 1: x>y in none, 4 ties -> 2/9
    assert cl.poi(x, y) == pytest.approx((6.5 / 9 + 2 / 9) / 2)
    assert cl.poi(x, y) == pytest.approx(metrics.probability_of_improvement(x, y))
    p, lo, hi = cl.probability_of_improvement_ci(x, y, reps=200)
    assert lo <= p <= hi and p == pytest.approx(cl.poi(x, y))


# --- rendering ------------------------------------------------------------------------------------------


def test_render_states_the_rule_counts_and_findings_and_lists_every_claim():
    audits = cl.audit(PUB, PUB, PUB, reps=10)
    text = cl.render(audits)
    head = text.split("## Every claim", 1)[0]
    assert "sentences of the abstract" in head and "checkable, all" in head
    assert text.index("## Verdict") < text.index("## Every claim") < text.index("## How a claim is graded")
    pages = cl.pages(audits)
    evidence = "".join(pages.values())
    for c in cl.claims():
        part = cl.render_module.part_of(c)
        assert f"[{c.id}](claims/{part}.md#{c.id.lower()})" in text  # a row of the table, linked
        assert f"\n## {c.id}\n" in pages[f"{part}.md"] and c.quote in evidence
    assert "# Claims audit: sentences not audited as claims" in pages["not-checkable.md"]


def test_the_verdict_is_ten_sentences_or_fewer_one_per_contribution():
    from gdir.claims.render import HEADLINE_SECTIONS, verdict_prose

    audits = cl.audit(PUB, PUB, PUB, reps=10)
    prose = verdict_prose(audits)
    heads = [a for a in audits if a.claim.section in HEADLINE_SECTIONS]
    assert len(prose) <= 10 and len(heads) == len(prose) - 3
    for a, sentence in zip(heads, prose[1:]):
        assert sentence.startswith(f"[{a.claim.id}](") and f"**{a.published.status}**" in sentence
        assert "seed" in sentence and "instance" in sentence and "clean fidelity" in sentence
    text = cl.render(audits)
    assert text.split("\n## ", 2)[1].startswith("Verdict\n\n" + " ".join(prose))


def test_views_that_agree_are_written_once():
    from gdir.claims.render import _views_lines, grades

    (a,) = cl.audit(PUB, PUB, PUB, reps=10, claims=[cl.by_id("C41")])
    assert grades(a) == "fails"
    lines = _views_lines(a)
    assert (
        lines[0] == "- **Published, Paper fidelity and Clean fidelity**: fails."
        and len([x for x in lines if x.startswith("- **")]) == 1
    )


def test_the_committed_report_is_three_layers_and_loses_nothing():
    """claims.md under 60 KB, opening with the verdict; every claim's evidence on its part's page
    with its reading, its three views, its seeds and instances; every sentence that is not a claim on
    the not-checkable page."""
    md = (REPO / "paper_tables" / "claims.md").read_text()
    assert len(md.encode()) <= 60_000
    assert md.split("\n## ", 1)[1].startswith("Verdict\n")
    folder = REPO / "paper_tables" / "claims"
    pages = {p.name: p.read_text() for p in folder.glob("*.md")}
    assert set(pages) == {f"{cl.render_module.part_of(c)}.md" for c in cl.claims()} | {"not-checkable.md"}
    evidence = "".join(pages.values())
    assert evidence.count("- **Reading**: ") == len(cl.claims())
    assert evidence.count("- **Across seeds**: ") == evidence.count("- **Across instances**: ") == len(cl.claims())
    for e in cl.coverage.entries():
        if e.status != cl.coverage.CLAIM:
            assert e.text.replace("|", "\\|") in pages["not-checkable.md"], e.text


def test_render_is_deterministic():
    some = [cl.by_id(i) for i in ("C20", "C21")]
    t1 = cl.render(cl.audit(PUB, PUB, PUB, reps=100, claims=some))
    t2 = cl.render(cl.audit(PUB, PUB, PUB, reps=100, claims=some))
    assert t1 == t2


def test_clean_cells_are_the_go_explore_variants_committed():
    ids = cl.clean_cell_ids()
    assert ids == sorted(ids) and len(ids) == len(set(ids))
    assert all(i.split("/")[1] not in cl.TABULAR_AGENTS + cl.PPO_AGENTS for i in ids)
    assert "walled-maze-100/explore-count-random-50/replay/trial-9" in ids
    committed = sorted(
        p.relative_to(REPO / "results-clean-r100").with_suffix("").as_posix()
        for p in (REPO / "results-clean-r100").glob("**/*.json")
    )
    assert ids == committed  # `snakemake claims` from a fresh clone plans no clean cell


# --- missing data, duplicates, the atomic write (issue 16 item 5) ------------------------------


@pytest.mark.parametrize("which", ["--results", "--clean"])
def test_missing_results_folder_is_a_one_line_error(tmp_path, capsys, which):
    out = tmp_path / "claims.md"
    args = ["--results", "results", "--clean", "results-clean-r100", "--out", str(out)]
    args[args.index(which) + 1] = str(tmp_path / "nowhere")
    assert cl.main(args) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"results folder {tmp_path / 'nowhere'} is missing" in err
    assert not out.exists()


def test_empty_results_folder_is_a_one_line_error(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    out = tmp_path / "claims.md"
    assert cl.main(["--results", str(tmp_path / "empty"), "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(tmp_path / "empty") in err and "no result" in err
    assert not out.exists()


def test_view_keys_every_row_by_trial_and_instance():
    row = make_row("hanoi-7", EC, True, 0, first_solve_run=17)
    with pytest.raises(cl.views.DuplicateRow, match="trial 0 instance 1"):
        cl.View(to_frame([row, dict(row)]))
    other = make_row("hanoi-7", EC, True, 1, first_solve_run=30)
    with pytest.raises(cl.views.DuplicateRow, match="one cell expected"):
        cl.View(to_frame([row, other]))  # two trials of a cell that is not a repetition: never averaged
    sets = [make_row("cartpole-50", "ppo-discrete", False, k, first_solve_run=k + 1) for k in range(10)]
    assert cl.View(to_frame(sets)).first("cartpole-50", "ppo-discrete") == 5.5  # the paper's own repetitions


def test_claims_md_is_written_atomically(tmp_path, monkeypatch):
    """A failing rename (a crash at the last moment) leaves the previous file and no temporary."""
    import os

    from gdir.results import write_text_atomic

    out = tmp_path / "claims.md"
    out.write_text("previous\n")

    def fail(src, dst):
        raise OSError("planted")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="planted"):
        write_text_atomic(out, "new\n")
    assert out.read_text() == "previous\n" and [p.name for p in tmp_path.iterdir()] == ["claims.md"]


def test_claims_pages_are_report_pages_with_their_anchors():
    from gdir.figures.report import markdown_table_html

    md = (REPO / "paper_tables" / "claims.md").read_text()
    for c in cl.claims():
        part = cl.render_module.part_of(c)
        page = markdown_table_html((REPO / "paper_tables" / "claims" / f"{part}.md").read_text(), "Claims")
        assert f'<h2 id="{c.id.lower()}">' in page and f"(claims/{part}.md#{c.id.lower()})" in md
    assert "<blockquote>" in page


def test_new_environments_view_reads_whatever_non_paper_results_are_present():
    rows = [
        make_row("unwalled-maze-37", GECG, True, first_solve_run=1, solve_count=100),
        make_row("unwalled-maze-37", GEC, True, first_solve_run=3, solve_count=98),
        make_row("walled-maze-10", GECG, True, first_solve_run=9),  # a paper environment: not in the view
        make_row("walled-maze-10", GEC, True, first_solve_run=1),
    ]
    recs = cl.views.beyond_view(cl.views.records(to_frame(rows)))
    assert {r["env_base"] for r in recs} == {"unwalled-maze-37"}
    v = cl.by_id("C30").evaluate_beyond(cl.View(recs))
    assert v.status == HOLDS and v.parts[0].counts == (1, 0, 0)
    none = cl.by_id("C43").evaluate_beyond(cl.View(recs))  # needs both kinds
    assert none.status == cl.NA and none.missing == "no cell it reads exists in the new environments"
    assert cl.by_id("C07").beyond is None  # about named paper environments
    text = cl.render(cl.audit(to_frame(rows), to_frame(rows), PUB, reps=10, claims=[cl.by_id("C30")]))
    assert "## New environments" in text and "unwalled-maze-37" in text


def test_new_environments_gdir_twin_items_carry_rliables_probability_of_improvement():
    """Over the seeds and instances present (trial k at instance 1; trial 0 at instance S), each
    GDIR-twin item of the new-environments view adds rliable's PoI with its interval, and the part
    its aggregate over the pairs; without varied runs (trial 0 only) the detail stays as it was."""
    from gdir.claims.stats import probability_of_improvement_ci

    env = "unwalled-maze-37"
    firsts = {GECG: [2, 4, 1, 3], GEC: [5, 3, 8, 9]}  # trials 0-3
    inst = {GECG: [6, 2, 7], GEC: [4, 9, 9]}  # instances 2-4, trial 0
    rows = [
        make_row(env, a, True, trial=k, first_solve_run=f, seed_invariant=False)
        for a, fs_ in firsts.items()
        for k, f in enumerate(fs_)
    ]
    rows += [
        make_row(env, a, True, instance=s, first_solve_run=f) for a, v in inst.items() for s, f in zip((2, 3, 4), v)
    ]
    recs = cl.views.records(to_frame(rows))
    audits = cl.audit(to_frame(rows), to_frame(rows), PUB, reps=10, claims=[cl.by_id("C30")])
    part = audits[0].beyond.parts[0]
    (item,) = part.items
    p_s = probability_of_improvement_ci(-np.array(firsts[GECG], float)[:, None], -np.array(firsts[GEC], float)[:, None])
    p_i = probability_of_improvement_ci(-np.array(inst[GECG], float)[:, None], -np.array(inst[GEC], float)[:, None])
    expected = (
        f"PoI {p_s[0]:.2f} [{p_s[1]:.2f}, {p_s[2]:.2f}] over 4 seeds (trials 0-3), "
        f"{p_i[0]:.2f} [{p_i[1]:.2f}, {p_i[2]:.2f}] over 3 instances (draws 1-3)"
    )
    assert item.detail == f"2 vs 5; {expected}"
    assert part.note == f"rliable over the 1 pairs, pooled where the runs are the same: {expected}"
    assert expected in "".join(cl.pages(audits).values())
    # trial 0 alone: no probability of improvement
    v = cl.View(cl.views.beyond_view(recs))
    v.scores = cl.stats.score_tables(cl.views.paper_view(recs), "first_solve_run_budget")
    assert cl.by_id("C30").evaluate_beyond(v).parts[0].items[0].detail == "2 vs 5"


def test_new_environments_pool_only_pairs_with_the_same_seeds():
    """Issue 26 item 4: an environment with 4 seeds (Acrobot: 3 and trial 0) beside one with 21
    gives two pooled estimates, each naming its seeds and environments; the 21-seed environment's
    estimate uses all its 21 seeds (it equals the PoI over its own 21 runs), not the 4 both share."""
    from gdir.claims.common import poi_detail
    from gdir.claims.stats import probability_of_improvement_ci

    rng = np.random.default_rng(3)
    seeds = {"unwalled-maze-37": 21, "unwalled-maze-41": 4}
    firsts = {(e, a): rng.integers(1, 60, n).tolist() for e, n in seeds.items() for a in (GECG, GEC)}
    firsts["unwalled-maze-41", GECG][0] = firsts["unwalled-maze-41", GEC][0] = 1  # trial 0: a forced item
    rows = [
        make_row(e, a, True, trial=k, first_solve_run=f, seed_invariant=False)
        for (e, a), fs_ in firsts.items()
        for k, f in enumerate(fs_)
    ]
    recs = cl.views.records(to_frame(rows))
    v = cl.View(cl.views.beyond_view(recs))
    v.scores = cl.stats.score_tables(recs, "first_solve_run_budget")
    pairs = [(v.key(e, GECG), v.key(e, GEC)) for e in seeds]
    text = poi_detail(v, pairs)

    def poi(e):
        x, y = (-np.array(firsts[e, a], float)[:, None] for a in (GECG, GEC))
        return "{:.2f} [{:.2f}, {:.2f}]".format(*probability_of_improvement_ci(x, y))

    assert text == (
        f"PoI {poi('unwalled-maze-37')} over 21 seeds (trials 0-20) in unwalled-maze-37 (1 pair), "
        f"{poi('unwalled-maze-41')} over 4 seeds (trials 0-3) in unwalled-maze-41 (1 pair)"
    )
    forced = cl.common.present_twin_items(v, ["unwalled-maze-41"], ((GECG, GEC),))[0]
    assert (forced.outcome, forced.why) == (
        "forced",
        "run 1 is the floor",
    ) and "over 4 seeds (trials 0-3)" in forced.detail


# --- the paper annotated (claims.html) -------------------------------------------------------------


def test_the_annotated_paper_grades_every_audited_sentence_once():
    """One span per sentence of sentences.tsv, in order; the audited ones carry their claims'
    ids and the worst of their grades, the others their reason; nothing is fetched."""
    import html
    import re

    audits = cl.audit(PUB, PUB, PUB, reps=10)
    page = cl.annotate(audits)
    spans = re.findall(r'<span class="sentence (graded|ungraded)[^"]*"([^>]*)>(.*?)</span> ', page)
    entries = cl.coverage.entries()
    assert len(spans) == len(entries)
    by_id = {a.claim.id: a for a in audits}
    for (kind, attrs, text), e in zip(spans, entries):
        assert html.unescape(re.sub(r"</?cite>", "", text)) == e.text
        if e.status == cl.coverage.CLAIM:
            ids = re.search(r'data-claim="([^"]+)"', attrs).group(1).split()
            assert kind == "graded" and ids == [c.id for c in cl.coverage.claims_of(e, cl.claims())]
            worst = max((by_id[i].published.status for i in ids), key=cl.engine.ORDER.index)
            assert f'data-grade="{html.escape(worst)}"' in attrs
        else:
            assert kind == "ungraded" and f'data-reason="{e.status}"' in attrs
    assert sum(k == "graded" for k, _, _ in spans) == sum(e.status == cl.coverage.CLAIM for e in entries)
    assert not re.search(r'(src|href)=["\']?(https?:)?//', page)  # self-contained
    assert "Table 37" in page and "<cite>Table" in page


def test_the_committed_annotated_paper_is_the_rendered_one():
    page = (REPO / "paper_tables" / "claims.html").read_text()
    assert page.count('class="sentence graded') == sum(e.status == cl.coverage.CLAIM for e in cl.coverage.entries())
