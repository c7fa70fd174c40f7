"""The gate's rules pinned at their boundaries, each against an expectation written here.

Nothing below is derived from the code under test: the class order and the gate's verdict on
every (class, blessed class) pair are written out as literals; the Mann-Whitney p values are
computed by hand (U by counting pairs, the normal approximation with continuity and tie
corrections, ``math.erfc``) for rows built to sit just under and just over 0.05, in both
directions; the escapers are checked against a table of every special character.
"""

from __future__ import annotations

import string
from math import erfc, sqrt

import pytest

from gdir.check import ALPHA, CLASSES, RANK, gate, ppo_row_test
from gdir.tables import md_escape, tex_escape

ORDER = ["exact", "consistent", "known deviation", "missing", "mismatch"]


# --- the class order --------------------------------------------------------------------------


def test_class_order_is_pinned():
    assert list(CLASSES) == ORDER
    assert RANK == {"exact": 0, "consistent": 1, "known deviation": 2, "missing": 3, "mismatch": 4}
    assert ALPHA == 0.05


#: GATE[actual][blessed]: does the gate fail?  Rows: the class a cell falls in now; columns: its
#: blessed class (None: never blessed).  A mismatch always fails; otherwise a cell fails exactly
#: when it is worse than its blessed class.
GATE = {
    #                 exact  consistent  known dev.  missing  mismatch  None
    "exact": (False, False, False, False, False, False),
    "consistent": (True, False, False, False, False, False),
    "known deviation": (True, True, False, False, False, False),
    "missing": (True, True, True, False, False, False),
    "mismatch": (True, True, True, True, True, True),
}
BLESSED = [*ORDER, None]


def record(cls: str, table: int = 36, row: str = "50 (Discrete)", column: str = "3") -> dict:
    return {"table": table, "row": row, "column": column, "published": "7", "regenerated": "9", "class": cls}


@pytest.mark.parametrize("actual", ORDER)
@pytest.mark.parametrize("blessed", BLESSED, ids=str)
def test_gate_on_every_pair_of_classes(actual, blessed):
    expected = {} if blessed is None else {"36/50 (Discrete)/3": blessed}
    failures = gate([record(actual)], expected)
    should_fail = GATE[actual][BLESSED.index(blessed)]
    assert len(failures) == int(should_fail), (actual, blessed, failures)
    if not should_fail:
        return
    (msg,) = failures
    assert msg.startswith("36/50 (Discrete)/3: ")
    assert "published 7, regenerated 9" in msg
    if actual == "mismatch":
        assert msg.startswith("36/50 (Discrete)/3: mismatch (published 7, regenerated 9)")
    else:
        assert msg.startswith(f"36/50 (Discrete)/3: {actual} but blessed {blessed} (published 7, regenerated 9)")


def test_gate_blesses_by_cell_name_only():
    recs = [record("missing", 14, "Go-Explore", "Min"), record("missing", 14, "Go-Explore", "Max")]
    failures = gate(recs, {"14/Go-Explore/Min": "exact", "14/Go-Explore/Avg": "exact"})
    assert len(failures) == 1 and failures[0].startswith("14/Go-Explore/Min: missing but blessed exact")
    assert gate([], {"14/Go-Explore/Min": "exact"}) == []  # a blessed cell no longer published


def test_gate_keeps_record_order():
    recs = [record("mismatch", 36, "b", "1"), record("mismatch", 36, "a", "1"), record("exact", 36, "c", "1")]
    assert [f.split(":")[0] for f in gate(recs, {})] == ["36/b/1", "36/a/1"]


# --- the PPO row test -------------------------------------------------------------------------


def hand_p(u: float, n1: int, n2: int, ties: list[int] = ()) -> float:
    """Two-sided normal-approximation p of Mann-Whitney U, continuity and tie corrected."""
    n = n1 + n2
    mu = n1 * n2 / 2
    var = n1 * n2 / 12 * ((n + 1) - sum(t**3 - t for t in ties) / (n * (n - 1)))
    z = (abs(u - mu) - 0.5) / sqrt(var)
    return erfc(z / sqrt(2))


def test_conftest_mann_whitney_is_the_same_hand_computation():
    from conftest import mann_whitney_two_sided

    assert mann_whitney_two_sided(OURS_77, PAPER_77) == (77, pytest.approx(P77, rel=1e-12))
    ours, paper = [100.0] * 5 + [1.0, 2.0, 3.0, 4.0, 5.0], [100.0] * 10
    assert mann_whitney_two_sided(ours, paper) == (25, pytest.approx(hand_p(25, 10, 10, [15]), rel=1e-12))


def test_hand_p_matches_the_textbook_value():
    # z = 1.96 gives the familiar two-sided 0.05
    assert hand_p(50 + 0.5 + 1.96 * sqrt(175), 10, 10) == pytest.approx(0.04999579, abs=1e-8)


#: Ranks 1..20, no ties.  OURS_HI is ranks {1, 2, 10, 14..20}: U(ours > paper) counts
#: 0 + 0 + 7 + 7*10 = 77 pairs.  OURS_76 swaps 10 for 9: 0 + 0 + 6 + 70 = 76.
OURS_77 = [1, 2, 10, 14, 15, 16, 17, 18, 19, 20]
PAPER_77 = [3, 4, 5, 6, 7, 8, 9, 11, 12, 13]
OURS_76 = [1, 2, 9, 14, 15, 16, 17, 18, 19, 20]
PAPER_76 = [3, 4, 5, 6, 7, 8, 10, 11, 12, 13]
P77 = 0.045154569624279  # hand_p(77, 10, 10): just under 0.05
P76 = 0.053902557169387  # hand_p(76, 10, 10): just over 0.05


def s(values) -> list[str]:
    return [str(v) for v in values]


def test_boundary_rows_are_what_they_claim():
    assert sum(a > b for a in OURS_77 for b in PAPER_77) == 77
    assert sum(a > b for a in OURS_76 for b in PAPER_76) == 76
    assert sorted(OURS_77 + PAPER_77) == sorted(OURS_76 + PAPER_76) == list(range(1, 21))
    assert hand_p(77, 10, 10) == pytest.approx(P77, rel=1e-12)
    assert hand_p(76, 10, 10) == pytest.approx(P76, rel=1e-12)
    assert P77 < 0.05 < P76


@pytest.mark.parametrize(
    ("ours", "paper", "u", "p"),
    [
        (OURS_77, PAPER_77, 77, P77),  # ours higher (later first solves), p just under
        (PAPER_77, OURS_77, 23, P77),  # ours lower, p just under
        (OURS_76, PAPER_76, 76, P76),  # ours higher, p just over
        (PAPER_76, OURS_76, 24, P76),  # ours lower, p just over
    ],
    ids=["higher-under", "lower-under", "higher-over", "lower-over"],
)
def test_ppo_row_test_two_sided_p_at_the_threshold(ours, paper, u, p):
    t = ppo_row_test(s(paper), s(ours))
    assert t["test"] == "two-sided Mann-Whitney U"
    assert t["U"] == u
    assert t["p"] == pytest.approx(p, rel=1e-9)
    assert t["mean_ours"] == sum(ours) / 10 and t["mean_paper"] == sum(paper) / 10


def test_ppo_row_test_with_ties_and_unsolved_sets():
    """'-' (unsolved) counts as 100: paper 10 x '-', ours 5 x '-' and 1..5.

    U(ours > paper) = 5 * 10 ties * 1/2 = 25; 15 values tie at 100."""
    t = ppo_row_test(["-"] * 10, ["-"] * 5 + s(range(1, 6)))
    assert t["U"] == 25
    assert t["p"] == pytest.approx(hand_p(25, 10, 10, [15]), rel=1e-9)
    assert t["p"] == pytest.approx(0.0149314, abs=1e-7)
    assert t["mean_paper"] == 100.0 and t["mean_ours"] == (500 + 15) / 10


def test_ppo_row_test_identical_rows():
    t = ppo_row_test(s(OURS_77), s(OURS_77))
    assert t["U"] == 50 and t["p"] == 1.0
    assert t["mean_diff_ci95"][0] < 0 < t["mean_diff_ci95"][1]


def test_bootstrap_ci_of_a_constant_difference():
    t = ppo_row_test(["7"] * 10, ["9"] * 10)
    assert t["mean_diff_ci95"] == [2.0, 2.0]  # ours minus paper, whatever is resampled


def test_bootstrap_ci_of_a_binomial_difference():
    """Ours half 0, half 10; paper all 0: each bootstrap difference is 10 draws of {0, 10}
    averaged, i.e. Binomial(10, 1/2).  P(X <= 1) = 11/1024 < 2.5% < P(X <= 2) = 56/1024, and
    symmetrically at the top, so the 95% percentile interval is [2, 8]."""
    t = ppo_row_test(["0"] * 10, ["0"] * 5 + ["10"] * 5)
    assert t["mean_diff_ci95"] == [2.0, 8.0]
    assert t["mean_ours"] == 5.0 and t["mean_paper"] == 0.0


def test_bootstrap_ci_is_rounded_to_two_decimals_and_seeded():
    a = ppo_row_test(s(PAPER_77), s(OURS_77))
    assert a == ppo_row_test(s(PAPER_77), s(OURS_77))
    lo, hi = a["mean_diff_ci95"]
    assert lo < 13.2 - 7.8 < hi
    assert round(lo, 2) == lo and round(hi, 2) == hi
    assert ppo_row_test(s(PAPER_77), s(OURS_77), seed=1)["mean_diff_ci95"] != [lo, hi]


# --- escapers ---------------------------------------------------------------------------------

TEX = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "#": r"\#",
    "_": r"\_",
    "^": r"\^{}",
    "$": r"\$",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "|": r"\textbar{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
}
#: In a Markdown table cell ``|`` ends the cell.
MD = {"|": r"\|"}
PRINTABLE = [c for c in string.printable if c not in "\t\n\r\x0b\x0c"] + ["θ", "é", "×"]


@pytest.mark.parametrize("ch", PRINTABLE, ids=lambda c: f"U+{ord(c):04X}")
def test_tex_escape_every_character(ch):
    assert tex_escape(ch) == TEX.get(ch, ch)
    assert tex_escape(f"a{ch}b") == f"a{TEX.get(ch, ch)}b"


@pytest.mark.parametrize("ch", [c for c in PRINTABLE if c != "\\"], ids=lambda c: f"U+{ord(c):04X}")
def test_md_escape_every_character(ch):
    assert md_escape(ch) == MD.get(ch, ch)
    assert md_escape(f"a{ch}b") == f"a{MD.get(ch, ch)}b"


def test_escapers_work_in_one_pass():
    assert tex_escape("\\{}") == r"\textbackslash{}\{\}"
    assert tex_escape("a\\_b") == r"a\textbackslash{}\_b"
    assert tex_escape(12) == "12" and md_escape(3.5) == "3.5"
    assert tex_escape("") == md_escape("") == ""


# --- loading the published tables and the ledger --------------------------------------------


def test_load_published_needs_tables(tmp_path):
    from gdir.check import load_published

    with pytest.raises(FileNotFoundError, match=str(tmp_path)):
        load_published(tmp_path)
    (tmp_path / "table_99.csv").write_text("table,row,column,value\n99,r,c,-\n99,r,d,4/100\n")
    (tmp_path / "notes.csv").write_text("table,row,column,value\n98,x,y,1\n")  # not table_*.csv
    assert load_published(tmp_path) == {(99, "r", "c"): "-", (99, "r", "d"): "4/100"}


def test_load_ledger(tmp_path):
    from gdir.check import load_ledger

    assert load_ledger(tmp_path / "absent.csv") == {}
    path = tmp_path / "deviations.csv"
    path.write_text("table,row,column,cause,evidence\n3,A,*,why,where\n4,B,C,because,\n")
    ledger = load_ledger(path)
    assert set(ledger) == {(3, "A", "*"), (4, "B", "C")}
    assert ledger[(3, "A", "*")]["cause"] == "why" and ledger[(4, "B", "C")]["evidence"] == ""
