"""Coverage: every sentence of the audited sections, as a claim or with the reason it is not one.

``sentences.tsv`` (beside this module) lists every sentence of :func:`gdir.claims.paper.sentences`
in the paper's order with its status: ``claim`` (some claim quotes it, or a part of it) or the
reason it is not audited as a claim (:data:`REASONS`).  The tests hold the file against the
paper's text and against the claims' quotes, so the counts rendered in ``claims.md`` are the
paper's without reading the paper at render time.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

TSV = Path(__file__).with_name("sentences.tsv")

#: Why a sentence is not a claim.
REASONS = {
    "ledger": "a statement of how the tables were made or of the setup: checked against the tables and specifications in the ledger (`published/contradictions.md`)",
    "background": "background or motivation: other work, the field, the authors' aims",
    "method": "describes the method or the setup (what was done), not a result",
    "definition": "a property of the method's design, true by construction",
    "pointer": "points to a table, section or algorithm, or explains the tables' notation",
    "speculation": "an explanation or a hypothesis that the experiments do not test",
    "not-run": "about a setting the paper did not run (other architectures, stochastic or real-world systems, other bins, rewards or selection rules)",
    "future": "future work",
    "derivation": "a derivation about the game or the algorithm, not an experimental result",
    "argument": "an argument for a design choice, not a result",
    "restated": "restates a finding audited in the same paragraph",
    "ocr": "garbled by the OCR",
}
CLAIM = "claim"


@dataclass(frozen=True)
class Entry:
    section: str
    status: str
    text: str


@lru_cache(maxsize=1)
def entries() -> tuple[Entry, ...]:
    lines = TSV.read_text().splitlines()
    return tuple(Entry(*line.split("\t")) for line in lines[1:])


def claims_of(entry: Entry, claims) -> list:
    """The claims whose quote lies in the sentence (same section)."""
    return [c for c in claims if c.section == entry.section and c.quote in entry.text]


def summary(claims) -> dict:
    es = entries()
    checkable = [e for e in es if e.status == CLAIM]
    return {
        "sentences": len(es),
        "checkable": len(checkable),
        "ledger": sum(e.status == "ledger" for e in es),
        "not_checkable": sum(e.status not in (CLAIM, "ledger") for e in es),
    }


def render_not_checkable() -> list[str]:
    lines = ["Reasons: " + "; ".join(f"**{k}**: {v}" for k, v in REASONS.items()) + ".", ""]
    section = None
    for e in entries():
        if e.status == CLAIM:
            continue
        if e.section != section:
            section = e.section
            lines += ["", f"### {section}", "", "| reason | sentence |", "|---|---|"]
        lines.append(f"| {e.status} | {e.text.replace('|', chr(92) + '|')} |")
    return lines
