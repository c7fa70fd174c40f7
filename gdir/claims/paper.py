"""The paper's text as sections and sentences: what the claims' coverage is counted against.

:func:`sentences` cuts ``../shared/paper/gdir-paper.txt`` (the OCR of the paper, beside the
checkout) into the sentences of the sections the audit covers: the abstract, the introduction,
Sections 3-7 and the appendices (Section 2, related work, describes other papers and is out of
scope, as are the title, the references, the tables' cells, the algorithms' listings and the
equations).  Table and figure captions are sentences of the section they appear in.

Only the tests and ``python -m gdir.claims --coverage`` read the paper: the rendered audit takes
its counts from the declared claims and the list of sentences that cannot be checked
(:mod:`gdir.claims.coverage`), which the tests hold against this segmentation, so that
``claims.md`` renders the same from a checkout without the paper beside it.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

#: The paper's text, beside the checkout.
#: The paper's text: ``GDIR_PAPER`` if set (CI in another folder), else beside the checkout.
PAPER = Path(os.environ.get("GDIR_PAPER") or Path(__file__).resolve().parents[3] / "shared" / "paper" / "gdir-paper.txt")

#: Section headings of the OCR, in order, with the label the audit uses; None: not audited.
HEADINGS: tuple[tuple[str, str | None], ...] = (
    ("ABSTRACT", "Abstract"),
    ("1 Introduction", "1 Introduction"),
    ("2 RELATED WORK", None),
    ("3 Methods", "3 Methods"),
    ("4 EXPERIMENTS", "4 Experiments"),
    ("4.1 DISCRETE STATE ENVIRONMENTS", "4.1 Discrete state environments"),
    ("4.2 CONTINUOUS STATE ENVIRONMENTS", "4.2 Continuous state environments"),
    ("4.3 GOAL DIRECTED INTRINSIC REWARD", "4.3 Goal directed intrinsic reward"),
    ("4.4 EVALUATION DETAILS", "4.4 Evaluation details"),
    ("5 RESULTS", "5 Results"),
    ("5.1 DISCRETE STATE ENVIRONMENTS", "5.1 Discrete state environments"),
    ("5.2 CONTINUOUS STATE ENVIRONMENTS", "5.2 Continuous state environments"),
    ("5.3 ABLATION STUDY", "5.3 Ablation study"),
    ("6 DISCUSSION", "6 Discussion"),
    ("7 CONCLUSION AND FUTURE WORK", "7 Conclusion and future work"),
    ("REFERENCES", None),
    ("A Q-LEARNING AND TD-LEARNING AGENTS", "Appendix A"),
    ("A.1 Q-LEARNING", "Appendix A.1"),
    ("A.2 TD-LEARNING AGENT", "Appendix A.2"),
    ("B ALGORITHMS", "Appendix B"),
    ("C SPECIFICATIONS FOR ENVIRONMENTS", "Appendix C"),
    ("D STRATEGY FOR NIM", "Appendix D"),
    ("D.1 OVERVIEW", "Appendix D.1"),
    ("D.2 WORKING BACKWARDS FROM WIN STATE", "Appendix D.2"),
    ("D.3 A STRATEGY FOR ALL OPPONENT RESPONSES", "Appendix D.3"),
    ("D.4 THE WINNING ALGORITHM", "Appendix D.4"),
    ("E FULL RESULTS FOR UNWALLED MAZE", "Appendix E"),
    ("E.1 WITH HIPPOCAMPAL REPLAY", "Appendix E.1"),
    ("E.2 WITHOUT HIPPOCAMPAL REPLAY", "Appendix E.2"),
    ("F FULL RESULTS FOR WALLED MAZE", "Appendix F"),
    ("F.1 WITH HIPPOCAMPAL REPLAY", "Appendix F.1"),
    ("F.2 WITHOUT HIPPOCAMPAL REPLAY", "Appendix F.2"),
    ("F.3 WITH RANDOM INTRINSIC REWARDS", "Appendix F.3"),
    ("G FULL RESULTS FOR TOWERS OF HANOI", "Appendix G"),
    ("H FULL RESULTS FOR NIM", "Appendix H"),
    ("I FULL RESULTS FOR CART POLE", "Appendix I"),
    ("J FULL RESULTS FOR MOUNTAIN CAR", "Appendix J"),
)
#: The audited sections in the paper's order.
SECTIONS: tuple[str, ...] = tuple(label for _, label in HEADINGS if label is not None)

#: Run-in paragraph headings (``Overview.``, ``**Random Agent.**``): not sentences.
RUN_IN = (
    "Our Contributions.",
    "Model-based learning.",
    "Memory.",
    '"Go" and "Explore" State selection.',
    "GDIR.",
    "Hippocampal Replay.",
    "State Space Abstraction.",
    "Discrete Environments.",
    "Continuous Environments.",
    "Overview.",
    "First Solve Run.",
    "First Solve.",
    "Minimum Steps.",
    'Problems with jumping to the "Go" state.',
    "Repeated States/Actions.",
    "Improving PPO performance.",
    "What if intrinsic rewards are wrongly calibrated?",
    "What if we remove hippocampal replay?",
    "Advantage of GDIR.",
    "Advantage of Count-based Go-Explore and Hippocampal Replay.",
    "Satisficing Solution.",
    "Robustification.",
    "Incorporating Neural Networks for Generalization.",
    "Configurator Module.",
    "Multi-Agent Learning.",
    "Overall.",
    "Repeated States.",
    "PPO.",
    "Winning State.",
    "Losing State.",
)
#: Abbreviations after which a full stop does not end a sentence.
_ABBREVIATIONS = ("et al.", "e.g.", "i.e.", "Fig.", "Eq.", "vs.")
_SPLIT = re.compile(r"(?<=[.?!])\s+(?=[A-Z\"*])")


@dataclass(frozen=True)
class Sentence:
    section: str
    text: str


def normalise(text: str) -> str:
    """Whitespace collapsed to single spaces (quotes are compared in this form)."""
    return " ".join(text.split())


def _skip(line: str) -> bool:
    s = line.strip()
    return (
        not s
        or "\t" in line
        or s.startswith("$$")
        or s.startswith("Algorithm ")
        or re.match(r"^- \d+:", s) is not None
        or s.startswith("|")
        or re.fullmatch(r"\(\d+\)", s) is not None
    )


def _paragraphs(lines: list[str]) -> list[str]:
    """Paragraphs of a section's lines, tables, listings and equations left out; a paragraph
    cut by a page break (it ends without a full stop, a colon or a closing bracket) is joined
    with the next line of text, across the captions of tables placed in between."""
    paras: list[str] = []
    open_at: int | None = None  # index of a paragraph cut by a page break
    code = False
    for line in lines:
        if line.strip().startswith("```"):
            code = not code
            continue
        if code or _skip(line):
            continue
        s = line.strip()
        if re.match(r"(Table|Figure) \d+:", s):
            paras.append(s)
            continue
        if open_at is not None:
            head = paras[open_at]
            paras[open_at] = head[:-1] + s if head.endswith("-") else head + " " + s
        else:
            paras.append(s)
            open_at = len(paras) - 1
        open_at = None if re.search(r"[.?!:]\)?\s*$", paras[open_at]) else open_at
    return paras


def _clean(paragraph: str) -> str:
    p = re.sub(r"^- \d+\. ", "", paragraph)  # the numbered list of Section 3 and the contributions
    p = re.sub(r"^\*\*[^*]+\*\* ?", "", p)  # **Random Agent.** ...
    for head in RUN_IN:
        if p.startswith(head + " ") or p == head:
            p = p[len(head) :].strip()
            break
    return p.replace("**", "")


def split_sentences(paragraph: str) -> list[str]:
    """Sentences of one paragraph (a full stop after an abbreviation does not end one)."""
    out: list[str] = []
    for piece in _SPLIT.split(paragraph):
        if out and any(out[-1].endswith(a) for a in _ABBREVIATIONS):
            out[-1] += " " + piece
        else:
            out.append(piece)
    return [normalise(s) for s in out if s.strip()]


def read_paper(path: Path = PAPER) -> str:
    return path.read_text()


@lru_cache(maxsize=4)
def _sentences(text: str) -> tuple[Sentence, ...]:
    lines = text.splitlines()
    marks = []
    for i, line in enumerate(lines):
        for heading, label in HEADINGS:
            if line.strip() == heading:
                marks.append((i, label))
                break
    out: list[Sentence] = []
    for n, (start, label) in enumerate(marks):
        end = marks[n + 1][0] if n + 1 < len(marks) else len(lines)
        if label is None:
            continue
        for para in _paragraphs(lines[start + 1 : end]):
            para = _clean(para)
            if para:
                out += [Sentence(label, s) for s in split_sentences(para)]
    return tuple(out)


def sentences(text: str | None = None) -> tuple[Sentence, ...]:
    """Every sentence of the audited sections, in the paper's order."""
    return _sentences(read_paper() if text is None else text)


def section_text(text: str | None = None) -> dict[str, str]:
    """``{section: its sentences joined by spaces}``: where a quote must occur."""
    out: dict[str, list[str]] = {}
    for s in sentences(text):
        out.setdefault(s.section, []).append(s.text)
    return {k: " ".join(v) for k, v in out.items()}
