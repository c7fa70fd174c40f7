"""The gate's rules pinned at their boundaries, each against an expectation written here.

Nothing below is derived from the code under test: the class order and the gate's verdict on
every (class, blessed class) pair are written out as literals; the Mann-Whitney p values are
computed by hand (U by counting pairs, the normal approximation with continuity and tie
corrections, ``math.erfc``) for rows built to sit just under and just over 0.05, in both
directions; the escapers are checked against a table of every special character.
"""

from __future__ import annotations

import os
import string
from math import erfc, sqrt
from pathlib import Path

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


# --- the report, to the character -------------------------------------------------------------


def _rec(table, row, column, pub, regen, cls, files=(), **extra) -> dict:
    r = {"table": table, "row": row, "column": column, "published": pub, "regenerated": regen, "class": cls}
    return {**r, **extra, "files": list(files)}


REPORT_RECORDS = [
    _rec(
        36,
        "50 (Discrete)",
        "3",
        "7",
        "9",
        "consistent",
        test={"p": 0.51249, "mean_ours": 9.04, "mean_paper": 7.0, "mean_diff_ci95": [1.5, 2.5]},
    ),
    _rec(
        36,
        "50 (Discrete)",
        "4",
        "7",
        "12",
        "known deviation",
        cause="seeded",
        test={"p": 0.01, "mean_ours": 12.0, "mean_paper": 7.0, "mean_diff_ci95": [3.0, 7.0]},
    ),
    _rec(14, "A", "Min", "3", "3.0", "exact", files=["results/a/trial-0.json"]),
    _rec(14, "B", "Max", "5", "6", "known deviation", cause="ledger reason"),
    _rec(14, "C", "Avg", "5", "6", "mismatch", files=["results/c/trial-0.json"]),
]
REPORT_FAILURES = ["14/C/Avg: mismatch (published 5, regenerated 6) in results/c/trial-0.json"]
REPORT_MD = """\
# Regenerated vs published

Generated by `gdir check` from `results/` and `paper_tables/published/`; classes are explained in README.md.

All cells: exact 1, consistent 1, known deviation 2, missing 0, mismatch 1

Gate: FAIL (1 failures)

| Table | exact | consistent | known deviation | missing | mismatch |
|---|---:|---:|---:|---:|---:|
| 14 | 1 | 0 | 1 | 0 | 1 |
| 36 | 0 | 1 | 1 | 0 | 0 |

## Table 14

| Row | Column | Published | Regenerated | Class | Note |
|---|---|---|---|---|---|
| B | Max | 5 | 6 | known deviation | ledger reason |
| C | Avg | 5 | 6 | mismatch |  |

## Table 36

| Row | Column | Published | Regenerated | Class | Note |
|---|---|---|---|---|---|
| 50 (Discrete) | 3 | 7 | 9 | consistent | MWU p=0.512, mean ours 9.0 vs paper 7.0, 95% CI of difference [1.5, 2.5] |
| 50 (Discrete) | 4 | 7 | 12 | known deviation | seeded MWU p=0.010, mean ours 12.0 vs paper 7.0, 95% CI of difference [3.0, 7.0] |

## Gate failures

- 14/C/Avg: mismatch (published 5, regenerated 6) in results/c/trial-0.json
"""


def test_gate_message_names_the_files():
    assert gate(REPORT_RECORDS, {}) == REPORT_FAILURES
    assert gate(REPORT_RECORDS, {"14/A/Min": "exact", "14/B/Max": "exact"}) == [
        "14/B/Max: known deviation but blessed exact (published 5, regenerated 6)",
        *REPORT_FAILURES,
    ]


def test_diff_md_to_the_character():
    from gdir.check import render_diff_md

    assert render_diff_md(REPORT_RECORDS, REPORT_FAILURES) == REPORT_MD
    passing = render_diff_md(REPORT_RECORDS[2:3], [])
    assert passing.endswith(
        "All cells: exact 1, consistent 0, known deviation 0, missing 0, mismatch 0\n\nGate: pass\n\n"
        "| Table | exact | consistent | known deviation | missing | mismatch |\n"
        "|---|---:|---:|---:|---:|---:|\n| 14 | 1 | 0 | 0 | 0 | 0 |\n"
    )


def test_report_records_list_files_only_for_cells_not_exact():
    from gdir.check import _report_records

    recs = [*REPORT_RECORDS, _rec(14, "D", "Min", "1", "?", "missing")]
    out = _report_records(recs)
    assert ["files" in r for r in out] == [False, False, False, False, True, False]
    assert out[4]["files"] == ["results/c/trial-0.json"]
    assert recs[2]["files"] == ["results/a/trial-0.json"]  # the input is not changed
    assert {k: v for k, v in out[2].items()} == {k: v for k, v in REPORT_RECORDS[2].items() if k != "files"}


# --- the printing rules (gdir/tables/format.py), against literals --------------------------------


def test_number_formats():
    from gdir.tables import DASH, MISSING, fmt_int, fmt_steps

    assert (DASH, MISSING) == ("-", "?")
    assert [fmt_steps(x) for x in (None, 34, 34.25, 34.35, 0.04, 1450.15)] == [
        "-",
        "34.0",
        "34.2",
        "34.4",
        "0.0",
        "1450.2",
    ]
    assert [fmt_int(x) for x in (None, 0, 7, 62.0, 3.9)] == ["-", "0", "7", "62", "3"]


def test_round_half_up():
    from decimal import Decimal

    from gdir.tables import round_half_up

    assert str(round_half_up(Decimal("814.15"))) == "814.2"
    assert str(round_half_up(Decimal("2.25"))) == "2.3"
    assert str(round_half_up(Decimal("2.24"))) == "2.2"
    assert str(round_half_up(Decimal("-2.25"))) == "-2.3"  # half away from zero
    assert str(round_half_up(Decimal("2.125"), 2)) == "2.13"
    assert str(round_half_up(Decimal("7"), 0)) == "7"
    assert str(round_half_up(Decimal("7.5"), 0)) == "8"


def test_bold_best_rule():
    """Best of each column in its direction, ties all bold, '-' and '?' never; 'k/100' by k."""
    from gdir.tables import bold_best

    rows = [
        ("a", ["9/100", "-", "?", "5.0", "12"]),
        ("b", ["10/100", "-", "?", "5", "3"]),
        ("c", ["10/100", "-", "?", "7.5", "?"]),
        ("d", ["?", "-", "?", "-", "3"]),
    ]
    assert bold_best(rows, (True, True, False, False, False)) == {(1, 0), (2, 0), (0, 3), (1, 3), (1, 4), (3, 4)}
    assert bold_best(rows, (False, False, True, True, True)) == {(0, 0), (2, 3), (0, 4)}
    assert bold_best(rows, ()) == set()
    assert bold_best([], (True,)) == set()


# --- the renderer (gdir/tables/render.py), against literal text -------------------------------------


def _small_table(**kw):
    from gdir.tables import TableData

    base = dict(
        number=99,
        caption="a_b & c",
        row_header="Head",
        columns=["c1", "#"],
        rows=[("r1", ["1", "2"]), ("x%", ["3", "-"])],
        bold={(0, 1)},
    )
    return TableData(**{**base, **kw})


SMALL_MD = """\
**Table 99:** a_b & c

| Head | c1 | # |
|---|---:|---:|
| r1 | 1 | **2** |
| x% | 3 | - |
"""
SMALL_TEX = r"""% Table 99, generated by gdir from results/ -- do not edit.
% Needs \usepackage{booktabs,graphicx}; shrunk to the line width when wider.
\begin{table}[ht]
\centering
\caption{a\_b \& c}
\label{tab:table99}
\resizebox{\ifdim\width>\linewidth\linewidth\else\width\fi}{!}{%
\begin{tabular}{lrr}
\toprule
Head & c1 & \# \\
\midrule
r1 & 1 & \textbf{2} \\
x\% & 3 & - \\
\bottomrule
\end{tabular}}
\end{table}
"""


def test_render_small_table_to_the_character():
    from gdir.tables import render

    assert render(_small_table(), "md") == SMALL_MD
    assert render(_small_table(), "tex") == SMALL_TEX
    sub = render(_small_table(subhead=["S1", "S_2"]), "tex")
    assert "\nHead & S1 & S\\_2 \\\\\n" in sub


def test_render_rejects_bad_format_and_bad_groups():
    from gdir.tables import render

    with pytest.raises(ValueError) as info:
        render(_small_table(), "html")
    assert str(info.value) == "unknown format 'html'; valid: md, tex"
    with pytest.raises(ValueError) as info:
        render(_small_table(groups=[("A", 1), ("B", 2)]), "md")
    assert str(info.value) == "table 99: column groups span 3 columns, the table has 2"
    assert "\\multicolumn{2}{c}{B}" not in render(_small_table(groups=[("", 1), ("B", 1)]), "tex")


def test_templates_refuse_undefined_names():
    import jinja2

    from gdir.tables.render import _jinja

    with pytest.raises(jinja2.UndefinedError):
        _jinja().from_string("{{ t.nope }}").render(t=_small_table())


def test_write_text_atomic(tmp_path, monkeypatch):
    import importlib

    render_mod = importlib.import_module("gdir.results")  # the one atomic writer (gdir.tables re-exports it)

    path = tmp_path / "deep" / "er" / "table_99.md"
    render_mod.write_text_atomic(path, "one\n")
    assert path.read_text() == "one\n" and os.listdir(path.parent) == ["table_99.md"]
    with pytest.raises(TypeError):
        render_mod.write_text_atomic(path, 12345)  # fails while writing
    assert path.read_text() == "one\n" and os.listdir(path.parent) == ["table_99.md"]
    render_mod.write_text_atomic(path.with_suffix(".png"), b"\x89PNG\r\n")  # bytes: the figures
    assert path.with_suffix(".png").read_bytes() == b"\x89PNG\r\n"
    path.with_suffix(".png").unlink()
    seen = []
    real = os.replace
    monkeypatch.setattr(render_mod.os, "replace", lambda s, d: (seen.append(Path(s)), real(s, d)))
    render_mod.write_text_atomic(path, "two\n")
    assert path.read_text() == "two\n"
    ((tmp,),) = [seen]
    assert tmp.parent == path.parent and tmp.name.startswith(".table_99.md.") and tmp.name.endswith(".tmp")


def test_a_figure_is_written_whole_or_not_at_all(tmp_path):
    """gdir.figures.render.save draws into memory and writes through the one atomic writer: a
    failure while drawing leaves the previous file, and no temporary beside it."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from gdir.figures.render import save

    fig = Figure()
    fig.add_subplot().plot([0, 1], [1, 0])
    png, pdf = tmp_path / "f.png", tmp_path / "f.pdf"
    save(fig, png=str(png), pdf=str(pdf))
    before = png.read_bytes(), pdf.read_bytes()
    assert before[0][:8] == b"\x89PNG\r\n\x1a\n" and before[1][:5] == b"%PDF-"
    real = fig.savefig

    def half_then_fail(target, **kw):
        real(target, **kw)
        target.truncate(10)
        raise RuntimeError("interrupted")

    fig.savefig = half_then_fail
    with pytest.raises(RuntimeError):
        save(fig, png=str(png))
    assert png.read_bytes() == before[0] and sorted(os.listdir(tmp_path)) == ["f.pdf", "f.png"]


# --- gdir check in-process: classes of odd published cells, exit codes, printed lines ------------


def _check_args(tmp_path, **kw):
    import argparse

    base = dict(
        results=str(tmp_path / "results"),
        published=str(tmp_path / "published"),
        expected=str(tmp_path / "expected.json"),
        ledger=str(tmp_path / "deviations.csv"),
        out_md=str(tmp_path / "diff.md"),
        out_json=str(tmp_path / "diff.json"),
        bless=False,
    )
    return argparse.Namespace(**{**base, **kw})


def _published_27(tmp_path):
    pub = tmp_path / "published"
    pub.mkdir()
    (pub / "table_27.csv").write_text(
        "table,row,column,value\n27,Random,Avg,12345.0\n27,No Such Agent,Avg,1\n27,Random,No Such Column,2\n"
    )


def test_check_main_exit_codes_and_lines(tmp_path, capsys):
    import json

    from synthetic import write_result

    from gdir import experiments as ex
    from gdir.check import main

    _published_27(tmp_path)
    # nothing computed: all three missing (an unknown row and an unknown column too), never blessed
    assert main(_check_args(tmp_path)) == 0
    assert capsys.readouterr().out == "table 27: missing 3\ngate: pass\n"
    assert main(_check_args(tmp_path, bless=True)) == 0
    expected = tmp_path / "expected.json"
    assert capsys.readouterr().out == f"blessed 3 cells into {expected}\n"
    assert expected.read_text() == (
        '{\n "27/No Such Agent/Avg": "missing",\n "27/Random/Avg": "missing",\n'
        ' "27/Random/No Such Column": "missing"\n}\n'
    )
    # Random computed: its Avg differs from 12345.0 with no ledger entry
    cell = dict(ex.table_rows(27))["Random"]
    write_result(tmp_path / "results", cell, 100, 1, 5, 10.0, 10, 10)
    assert main(_check_args(tmp_path)) == 1
    out = capsys.readouterr().out.splitlines()
    file = tmp_path / "results" / "nim-11" / "random" / "no-replay" / "trial-0.json"
    assert out[0] == "table 27: missing 2, mismatch 1"
    assert out[1].startswith("FAIL 27/Random/Avg: mismatch (published 12345.0, regenerated ")
    assert out[1].endswith(f") in {file}")
    assert out[2:] == ["gate: FAIL"]
    report = json.loads((tmp_path / "diff.json").read_text())
    assert [(r["row"], r["column"], r["class"], r["regenerated"] == "?") for r in report["records"]] == [
        ("Random", "Avg", "mismatch", False),
        ("No Such Agent", "Avg", "missing", True),
        ("Random", "No Such Column", "missing", True),
    ]
    before = expected.read_text()
    assert main(_check_args(tmp_path, bless=True)) == 1
    assert capsys.readouterr().out == "cannot bless 27/Random/Avg: mismatch\n"
    assert expected.read_text() == before


def test_ppo_row_far_from_the_paper_is_a_mismatch_or_a_known_deviation():
    """Published sets of 1000 (no PPO set can need more than its 100 runs): every regenerated
    set is smaller, U = 0, p far below 0.05."""
    from conftest import REPO

    from gdir.check import classify, load_published

    published = {k: v for k, v in load_published(REPO / "paper_tables" / "published").items() if k[0] == 36}
    far = {(36, "50 (Discrete)", str(k)) for k in range(1, 11)}
    published.update({k: "1000" for k in far})

    def row(recs):
        return [r for r in recs if (r["table"], r["row"], r["column"]) in far]

    recs = row(classify(published, REPO / "results", {}))
    assert [r["class"] for r in recs] == ["mismatch"] * 10
    assert all(r["test"]["U"] == 0.0 and r["test"]["p"] < 0.001 for r in recs)
    ledger = {(36, "50 (Discrete)", "*"): {"cause": "why"}}
    recs = row(classify(published, REPO / "results", ledger))
    assert [(r["class"], r["cause"]) for r in recs] == [("known deviation", "why")] * 10


def test_compact_files_only_folds_trial_files():
    from gdir.check import compact_files

    assert compact_files(["d/trial-0.json", "d/trial_1.json"]) == "d/trial-0.json, d/trial_1.json"
    assert compact_files(["d/trial-0.json", "d/trial-3xjson"]) == "d/trial-0.json, d/trial-3xjson"
    assert compact_files(["d/trial-0.json", "d/trial-x.json"]) == "d/trial-0.json, d/trial-x.json"
    assert compact_files(["d/trial-4.json", "d/trial-2.json", "d/trial-3.json"]) == "d/trial-{2..4}.json"
    assert (
        compact_files(["d/trial-1.json", "e/trial-1.json", "d/trial-2.json"]) == "d/trial-{1..2}.json, e/trial-1.json"
    )
    assert compact_files(["d/trial-9.json", "d/trial-10.json", "d/trial-12.json"]) == "d/trial-{9,10,12}.json"


def test_csv_files_are_read_with_newline_empty(tmp_path):
    """A quoted field keeps its CRLF (``open(..., newline="")``, as the csv module requires)."""
    import csv

    from gdir.check import load_ledger, load_published

    with open(tmp_path / "deviations.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["table", "row", "column", "cause", "evidence"])
        w.writerow([3, "A", "*", "line one\r\nline two", ""])
    assert load_ledger(tmp_path / "deviations.csv")[(3, "A", "*")]["cause"] == "line one\r\nline two"
    with open(tmp_path / "table_98.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["table", "row", "column", "value"])
        w.writerow([98, "two\r\nlines", "c", "1"])
    assert load_published(tmp_path) == {(98, "two\r\nlines", "c"): "1"}


def test_write_text_atomic_reraises_the_original_error(tmp_path, monkeypatch):
    """A rename that fails after the temporary file vanished: the caller sees the rename's
    error, not a FileNotFoundError from the clean-up."""
    import importlib

    render_mod = importlib.import_module("gdir.results")

    def failing_replace(src, dst):
        os.unlink(src)
        raise PermissionError("no rename here")

    monkeypatch.setattr(render_mod.os, "replace", failing_replace)
    with pytest.raises(PermissionError, match="no rename here"):
        render_mod.write_text_atomic(tmp_path / "t.md", "x")
    assert os.listdir(tmp_path) == []


def test_a_ledger_entry_only_explains_cells_that_differ():
    """Table 27 from the committed results with the whole Random row in the ledger: the cells
    that are exact carry no cause."""
    from conftest import REPO

    from gdir.check import classify, load_published

    published = {k: v for k, v in load_published(REPO / "paper_tables" / "published").items() if k[0] == 27}
    recs = classify(published, REPO / "results", {(27, "Random", "*"): {"cause": "why"}})
    random = [r for r in recs if r["row"] == "Random"]
    assert len(random) == 6 and any(r["class"] == "exact" for r in random)
    assert all(("cause" in r) == (r["class"] == "known deviation") for r in recs)


def test_ppo_tables_are_tested_each_on_its_own(tmp_path):
    """Table 39 published without Table 36: its rows are still tested (the committed sets are
    complete, every row has a test).  With no results at all every PPO cell is missing."""
    from conftest import REPO

    from gdir.check import classify, load_published

    everything = load_published(REPO / "paper_tables" / "published")
    t39 = {k: v for k, v in everything.items() if k[0] == 39}
    recs = classify(t39, REPO / "results", {})
    assert len(recs) == 44 and all("test" in r and r["class"] != "missing" for r in recs)
    recs = classify({k: v for k, v in everything.items() if k[0] == 36}, tmp_path, {})
    assert len(recs) == 66 and {(r["class"], r["regenerated"], "test" in r) for r in recs} == {("missing", "?", False)}


def test_load_published_message():
    from gdir.check import load_published

    with pytest.raises(FileNotFoundError) as info:
        load_published("/nonexistent/published")
    assert str(info.value) == "no published tables under /nonexistent/published"
