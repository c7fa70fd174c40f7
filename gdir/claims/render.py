"""Rendering the audit in three layers, and the command line.

1. ``claims.md``: the **verdict** in prose (the paper's contributions: the claims of the abstract
   and the introduction, each with its grade, the number that decides it and whether it
   survives other seeds, instances and clean fidelity), then **one table of every claim** (its
   grade per view, views that agree written once, and its deciding evidence in one line), the
   rule, and short lists of what fails or does not survive.
2. ``claims/<part>.md``: the full evidence of each claim, one page per part of the paper (one
   per claims module), and ``claims/not-checkable.md``, the sentences not audited as claims.
3. ``claims.html``: the paper's text annotated with the verdicts (:mod:`gdir.claims.annotate`).
"""

from __future__ import annotations

import sys
from pathlib import Path

from gdir.claims import coverage
from gdir.claims.audit import EVALUATIONS, Across, Audit, audit, clean_cell_ids, turned, worse
from gdir.claims.engine import EXCEPTIONS, FAILS, HOLDS, NA, ORDER, THRESHOLDS, TIES, Verdict
from gdir.claims.stats import REPS, SEED
from gdir.claims.views import CLEAN_ROOT, DuplicateRow, ResultsMissing, load, results_folder

SHORT = {HOLDS: "holds", TIES: "ties only", EXCEPTIONS: "counterexamples", FAILS: "fails", NA: "n/a"}
VIEW_NAMES = {"published": "Published", "paper": "Paper fidelity", "clean": "Clean fidelity"}
LIMIT = 12
"""Exceptions listed per part on the evidence pages (the rest counted)."""
PAGES = "claims"
"""The folder of the evidence pages, beside ``claims.md``."""
NOT_CHECKABLE = "not-checkable"
#: The sections whose claims are the paper's contributions: the verdict's sentences.
HEADLINE_SECTIONS = ("Abstract", "1 Introduction")


def _esc(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def part_of(c) -> str:
    """The part of the paper a claim belongs to: its module (``results_discrete``)."""
    return c.func.__module__.rsplit(".", 1)[-1]


def part_title(part: str) -> str:
    """The part's title: the first line of its module's docstring."""
    module = sys.modules.get(f"gdir.claims.{part}") or sys.modules.get(part)
    doc = (module.__doc__ or "").strip() if module is not None else ""
    return doc.splitlines()[0].rstrip(".") if doc else part


def link(cid: str, c=None, here: str | None = None) -> str:
    """A Markdown link to a claim's evidence: from ``claims.md`` (``here`` None), or from the
    evidence page ``here``."""
    from gdir.claims.engine import by_id

    part = part_of(c or by_id(cid))
    if here is None:
        return f"[{cid}]({PAGES}/{part}.md#{cid.lower()})"
    return f"[{cid}](#{cid.lower()})" if here == part else f"[{cid}]({part}.md#{cid.lower()})"


def _quote(c, n: int = 80) -> str:
    return c.quote if len(c.quote) <= n else c.quote[: n - 1].rstrip() + "…"


# --- the words of a verdict ------------------------------------------------------------------------


def deciding(v: Verdict) -> str:
    """The one number that decides a verdict: its worst part's counts (forced items apart)."""
    if v.status == NA:
        return f"not checkable: {v.missing}"
    worst = max(v.parts, key=lambda p: ORDER.index(p.status))
    f, t, a = worst.counts
    u = worst.count("forced")
    rest = [f"{t} tie{'s' * (t != 1)}"] if t else []
    rest += [f"{u} forced"] if u else []
    return f"{worst.what}: {', '.join([f'{f} for', f'{a} against', *rest])}"


def _keeps(a: Across, what: str) -> str:
    return f"no other {what} changes a cell it reads" if not a.varied else f"{a.keeping()}/{a.varied} {what}s"


def grades(a: Audit) -> str:
    """The grade per view, views that agree written once: ``fails`` or ``counterexamples
    (published, paper); fails (clean)``."""
    groups: dict[str, list[str]] = {}
    for w in EVALUATIONS:
        groups.setdefault(a.verdict(w).status, []).append(w)
    if len(groups) == 1:
        return SHORT[next(iter(groups))]
    return "; ".join(f"{SHORT[s]} ({', '.join(ws)})" for s, ws in groups.items())


def verdict_prose(audits: list[Audit]) -> list[str]:
    """The verdict in ten sentences or fewer: the counts, one sentence per claim of the abstract
    and the introduction, what fails on the paper's own numbers, what depends on the quirks."""
    n = {s: sum(a.published.status == s for a in audits) for s in ORDER}
    head = [a for a in audits if a.claim.section in HEADLINE_SECTIONS]
    out = [
        f"Of the paper's {len(audits)} claims, {n[HOLDS]} hold on its own published numbers, {n[TIES]} hold "
        f"with ties only, {n[EXCEPTIONS]} hold with counterexamples and {n[FAILS]} fail; its contributions, "
        f"as the abstract and the introduction state them ({len(head)} claims), fare as follows."
    ]
    for a in head:
        c = a.claim
        clean = "the same" if a.clean.status == a.paper.status else a.clean.status
        out.append(
            f"{link(c.id, c)} *{_quote(c)}* **{a.published.status}** ({deciding(a.published)}); on our "
            f"results it {a.paper.status}, keeping that grade in {_keeps(a.seeds, 'seed')} and "
            f"{_keeps(a.instances, 'instance')}, and under clean fidelity {clean}."
        )
    fails = [a for a in audits if a.published.status == FAILS]
    out.append(
        f"On the paper's own numbers {len(fails)} claims fail: "
        + ", ".join(f"{link(a.claim.id, a.claim)} ({a.claim.section})" for a in fails)
        + "; a strict universal or superlative ('the only', 'the best', 'for all') fails on one real counterexample."
    )
    quirks = [a for a in audits if worse(a.clean.status, a.paper.status) and a.clean.status != NA]
    out.append(
        f"{len(quirks)} claims lose their grade when the code's quirks are switched off (clean fidelity): "
        + (", ".join(link(a.claim.id, a.claim) for a in quirks) or "none")
        + "."
    )
    return out


def _evidence_line(a: Audit, n: int = 170) -> str:
    """The deciding evidence in one line: the published verdict's counts and first exception
    (or the first view that differs, named)."""
    v = a.published
    text = v.missing if v.status == NA else v.brief(1)
    return text if len(text) <= n else text[: n - 1].rstrip() + "…"


def claims_table(audits: list[Audit]) -> list[str]:
    lines = [
        "| id | section | grade | seeds | instances | deciding evidence (published) |",
        "|---|---|---|---|---|---|",
    ]
    for a in audits:
        c = a.claim
        lines.append(
            f"| {link(c.id, c)} | {_esc(c.section)} | {grades(a)} | {_short_across(a.seeds)} | "
            f"{_short_across(a.instances)} | {_esc(_evidence_line(a))} |"
        )
    return lines


def _short_across(a: Across) -> str:
    """Views (other seeds, other instances) keeping the grade on our results, of those that change
    a cell the claim reads."""
    return f"{a.keeping()}/{a.varied}" if a.varied else "n/a"


# --- the rule ---------------------------------------------------------------------------------------


def rule_lines() -> list[str]:
    q = THRESHOLDS
    return [
        "## How a claim is graded",
        "",
        "One rule for every claim (`gdir/claims/engine.py`). A claim is one statement of one sentence, read strictly: its",
        "**plain meaning**, as a predicate over the results. The statement quantifies over *items* (environments,",
        "pairs of agents, steps of a sequence); each item is **for** (the stated relation holds, strictly: a tie is",
        "never a win), a **tie**, **against**, or **forced**.",
        "",
        "- An item the environment **forces** is uninformative: both agents at the breadth-first optimum (in Nim the line the perfect-play opponent forces on every solver), both first solving in run 1 (the floor), both solving every run (the ceiling). It is counted and listed apart, never an exception, and a shared best at a forced value is not a failure of 'the best'. The other items decide the grade.",
        f"- Quantifiers: **all** (a strict universal: 'only', 'all', 'every', 'never', 'always', 'the best', 'worst-case for all', a definite statement about named cells): {q['all']}; **effect** (a generic statement of an effect: 'GDIR helps', 'replay leads to'): {q['effect']}; **most** ('most', 'often'): {q['most']}; **trend** ('generally', 'tend to', 'in general', 'overall' over unnamed environments): {q['trend']}; **some** ('can', 'may', 'could', 'some'): {q['some']}.",
        "- **holds**: the threshold is met. **holds, ties only**: not met, but no item is against. **holds with counterexamples**: not met, some items against, more for than against; never for a strict universal. **fails**: as many items against as for, or more; a strict universal with an item against; a statement whose every item is forced. **not checkable**: a cell it reads is missing from that view.",
        "- 'Holds with exceptions' is two grades because they are two findings: a tie says the data cannot separate the agents where the sentence says one is better; a counterexample says the data separate them the other way.",
        "- A statement with several parts (a and b) takes its worst part's verdict; a sentence with two statements is two claims. A **lenient reading**, where the text invites one, has its own verdict on the evidence page, never the headline.",
        "- Learning speed is the first solve run (unsolved = the run budget, 100; PPO: the mean of its 10 sets, the paper's rule), compared on the **Train rows** of TD-Learning and Q-Learning (their Test rows are greedy runs after 100 training runs); minimum steps use both rows.",
        "- The views: the **published** numbers (`paper_tables/published/`), our **paper**-fidelity results (trial 0, instance 1), **clean** fidelity (`results-clean-r100/`: the Go-Explore variants with every quirk of `gdir/fidelity.py` off; tabular agents and PPO keep their paper cells), and **across seeds and instances**: the extra trials k (trial k replaces trial 0) and instance draws j (the j-th other instance of each environment that has instances; PPO, computed on the paper's instance only, is held there), counting the views that change a cell the claim reads. "
        f"Where a claim compares agents, rliable's probability of improvement with a stratified-bootstrap 95 % interval ({REPS} resamples, seed {SEED}) is on its evidence page.",
        "",
    ]


def _counts(audits: list[Audit]) -> list[str]:
    lines = [
        "| view | holds | holds, ties only | holds with counterexamples | fails | not checkable |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for w in EVALUATIONS:
        c = {k: sum(a.verdict(w).status == k for a in audits) for k in ORDER}
        lines.append(f"| {w} | {c[HOLDS]} | {c[TIES]} | {c[EXCEPTIONS]} | {c[FAILS]} | {c[NA]} |")
    return lines


def _ids(group: list[Audit]) -> str:
    return ", ".join(link(a.claim.id, a.claim) for a in group) or "none"


def findings(audits: list[Audit]) -> list[str]:
    """What does not survive, as lists of claims (their evidence is on their pages)."""
    quirks = [a for a in audits if worse(a.clean.status, a.paper.status) and a.clean.status != NA]
    better = [a for a in audits if worse(a.paper.status, a.clean.status) and a.paper.status != NA]
    ours = [a for a in audits if a.paper.status != a.published.status]
    turning = [a for a in audits if a.clean.status == a.paper.status and turned(a.paper, a.clean)]
    seeds = [a for a in audits if a.seeds.fragile()]
    inst = [a for a in audits if a.instances.fragile()]
    return [
        "## What does not survive",
        "",
        f"- **Worse under clean fidelity** (the code's quirks carry it; {len(quirks)}): {_ids(quirks)}.",
        f"- **Better under clean fidelity** ({len(better)}): {_ids(better)}.",
        f"- **Same grade under clean fidelity, but items turn against the sentence** ({len(turning)}): {_ids(turning)}.",
        f"- **Fragile to the seed** (keeps its grade in at most half of the other trials that change a cell it reads; {len(seeds)}): {_ids(seeds)}.",
        f"- **Fragile to the environment instance** ({len(inst)}): {_ids(inst)}.",
        f"- **Our regenerated results grade differently from the printed ones** ({len(ours)}; our PPO sets are other draws than the paper's, whose policy initialisation was unseeded: deviations.md): {_ids(ours)}.",
        "",
    ]


def beyond_lines(audits: list[Audit]) -> list[str]:
    """The claims that are not about a specific environment of the paper, over the environments
    beyond it whose results are present (the registry's other families and sizes)."""
    general = [a for a in audits if a.beyond is not None]
    if not general:
        return []
    envs = sorted(
        {i.label.split(":", 1)[0] for a in general for p in a.beyond.parts for i in p.items if ":" in i.label}
    )
    lines = [
        "## New environments",
        "",
        "The claims that are not about a specific environment of the paper, on trial 0 of the environments beyond it "
        "whose results are present, under the same rule; the probabilities of improvement over their seeds and "
        "instances (pooled only over environments with the same runs) are on the evidence pages. "
        + (f"Environments read: {', '.join(envs)}." if envs else "No such result is present."),
        "",
        "| id | new environments |",
        "|---|---|",
    ]
    for a in general:
        v = a.beyond
        text = v.missing if v.status == NA else deciding(v)
        lines.append(f"| {link(a.claim.id, a.claim)} | {SHORT[v.status]}: {_esc(text)} |")
    return lines + [""]


def render(audits: list[Audit]) -> str:
    """``claims.md``: the verdict, the table of every claim, the rule, what does not survive."""
    cov = coverage.summary([a.claim for a in audits])
    parts = sorted({part_of(a.claim) for a in audits}, key=[part_of(a.claim) for a in audits].index)
    lines = [
        "# Claims audit: does the paper hold?",
        "",
        "Generated by `snakemake claims` (`python -m gdir.claims`, package `gdir/claims/`); do not edit. "
        f"{cov['sentences']} sentences of the abstract, the introduction, Sections 3-7 and the appendices: "
        f"{cov['checkable']} checkable, all audited as {len(audits)} claims; {cov['ledger']} statements of how the "
        "tables were made, checked in the ledger (`published/contradictions.md`); "
        f"{cov['not_checkable']} [not checkable]({PAGES}/{NOT_CHECKABLE}.md). The paper annotated with the verdicts: "
        "[claims.html](claims.html). The full evidence per claim, by part of the paper: "
        + ", ".join(f"[{part_title(p)}]({PAGES}/{p}.md)" for p in parts)
        + ".",
        "",
        "## Verdict",
        "",
        " ".join(verdict_prose(audits)),
        "",
        "## Every claim",
        "",
        "Grade on the published numbers, our paper-fidelity results and clean fidelity (one word when the three "
        "agree); seeds and instances: the other trials and instance draws that keep the grade on our results, of "
        "those that change a cell the claim reads.",
        "",
        *claims_table(audits),
        "",
        "## Overview",
        "",
        *_counts(audits),
        "",
        *findings(audits),
        *beyond_lines(audits),
        *rule_lines(),
    ]
    return "\n".join(lines).rstrip("\n") + "\n"


# --- the evidence pages ----------------------------------------------------------------------------


def _part_lines(v: Verdict) -> list[str]:
    lines = []
    for p in v.parts:
        line = f"  - {p.what}: {p.status}; {p.tally(short=True)}"
        exc = p.exceptions()
        if exc:
            more = f" (+{len(exc) - LIMIT} more)" if len(exc) > LIMIT else ""
            line += f". Exceptions: {'; '.join(i.said() for i in exc[:LIMIT])}{more}"
        forced = p.forced()
        if forced:
            more = f" (+{len(forced) - LIMIT} more)" if len(forced) > LIMIT else ""
            line += f". Forced (uninformative): {'; '.join(i.said() for i in forced[:LIMIT])}{more}"
        if p.quantifier == "some" and p.count("for"):
            line += ". For: " + "; ".join([i.said() for i in p.items if i.outcome == "for"][:3])
        if p.note:
            line += f". {p.note}"
        lines.append(line + ".")
    return lines


def _views_lines(a: Audit) -> list[str]:
    """The three views' verdicts, views with the same evidence written once."""
    blocks: dict[tuple, list[str]] = {}
    for w in EVALUATIONS:
        v = a.verdict(w)
        body = (v.status, v.missing) if v.status == NA else (v.status, *_part_lines(v))
        blocks.setdefault(body, []).append(VIEW_NAMES[w])
    out = []
    for body, names in blocks.items():
        who = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
        if body[0] == NA:
            out.append(f"- **{who}**: not checkable: {body[1]}")
        else:
            out += [f"- **{who}**: {body[0]}.", *body[1:]]
    return out


def _across_text(a: Across, what: str) -> str:
    if a.varied == 0:
        return f"n/a (no {what} varies a cell it reads)"
    c = a.counts
    parts = [f"keeps its grade ({a.reference}) or better in {a.keeping()}/{a.varied} {what}s; holds in {c[HOLDS]}"]
    if c[TIES]:
        parts.append(f"ties only in {c[TIES]}")
    if c[EXCEPTIONS]:
        parts.append(f"with counterexamples in {c[EXCEPTIONS]}")
    if c[FAILS]:
        parts.append(f"fails in {c[FAILS]} ({', '.join(a.views[FAILS][:LIMIT])}{', ...' if c[FAILS] > LIMIT else ''})")
    if c[NA]:
        parts.append(f"not checkable in {c[NA]} (a cell missing)")
    s = "; ".join(parts)
    if a.held:
        s += ". PPO is held at its paper instance (its sets are computed on the paper's start state only)"
    if a.first_failure is not None:
        s += f". First {what} below its grade: {a.first_failure.brief(2)}"
    flips = a.top_flips()
    if flips:
        s += ". Turned most often: " + "; ".join(f"{k} (in {n} of {a.varied})" for k, n in flips)
    return s


def _poi_text(label, axis, st) -> str:
    if st is None:
        return f"{label} ({axis}): n/a (no cell of it varies: fewer than 2 runs)"
    p, lo, hi, (nx, ny), t = st
    word = "X better" if lo > 0.5 else ("Y better" if hi < 0.5 else "no clear difference")
    return f"{label} ({axis}; {nx} vs {ny} runs, {t} tasks): PoI {p:.2f} [{lo:.2f}, {hi:.2f}], {word}"


def claim_block(a: Audit, here: str) -> list[str]:
    c = a.claim
    lines = [
        "",
        f"## {c.id}",
        "",
        f"`{c.name}`: {c.where}. Grade: {grades(a)}.",
        "",
        f"> {c.quote}",
        "",
        f"- **Reading**: {c.reading}",
    ]
    if c.notes:
        lines.append(f"- **Notes**: {c.notes}")
    lines += _views_lines(a)
    if c.lenient is not None:
        ln = "; ".join(f"{w} {a.lenient[w].status}" for w in EVALUATIONS)
        lines.append(f"- **Lenient reading** ({c.lenient.text}): {ln}.")
        for w in EVALUATIONS:
            if a.lenient[w].status != a.verdict(w).status:
                lines.append(f"  - {w}: {a.lenient[w].brief()}")
    if a.clean.status == a.paper.status:
        t = turned(a.paper, a.clean)
        if t:
            shown = "; ".join(f"{k} ({p} -> {q})" for k, p, q in t[:LIMIT]) + (
                f" (+{len(t) - LIMIT} more)" if len(t) > LIMIT else ""
            )
            lines.append(
                f"- **Turned under clean fidelity** (for on our paper-fidelity results, not under clean): {shown}"
            )
    if a.beyond is not None:
        v = a.beyond
        lines.append(f"- **New environments**: {v.status}" + ("" if v.status == NA else f": {v.brief()}"))
        lines += [f"  - {p.note}" for p in v.parts if p.note]
    lines.append(f"- **Across seeds**: {_across_text(a.seeds, 'trial')}")
    lines.append(f"- **Across instances**: {_across_text(a.instances, 'draw')}")
    for label, axis, st in a.rliable:
        lines.append(f"- **rliable**: {_poi_text(label, axis, st)}")
    return lines


def pages(audits: list[Audit]) -> dict[str, str]:
    """``{file name: text}`` of the evidence pages: one per part of the paper, and the sentences
    not audited as claims."""
    by_part: dict[str, list[Audit]] = {}
    for a in audits:
        by_part.setdefault(part_of(a.claim), []).append(a)
    out = {}
    for part, group in by_part.items():
        lines = [
            f"# Claims audit: {part_title(part)}",
            "",
            f"The full evidence of {len(group)} claims ({', '.join(a.claim.id for a in group)}); the verdict, the "
            "table of every claim and the rule: [claims.md](../claims.md). Generated by `snakemake claims`; do not edit.",
        ]
        for a in group:
            lines += claim_block(a, part)
        out[f"{part}.md"] = "\n".join(lines) + "\n"
    out[f"{NOT_CHECKABLE}.md"] = (
        "\n".join(
            [
                "# Claims audit: sentences not audited as claims",
                "",
                "Every sentence of the audited sections that is not a claim, with the reason "
                "(`gdir/claims/sentences.tsv`); the claims: [claims.md](../claims.md).",
                "",
                *coverage.render_not_checkable(),
            ]
        )
        + "\n"
    )
    return out


def main(argv=None) -> int:
    import argparse

    from gdir.claims.annotate import annotate
    from gdir.results import ResultError, write_text_atomic

    p = argparse.ArgumentParser(
        prog="python -m gdir.claims",
        description="Render the claims audit: claims.md, its evidence pages (claims/) and the annotated paper (claims.html).",
    )
    p.add_argument("--results", default="results")
    p.add_argument("--clean", default=CLEAN_ROOT)
    p.add_argument("--out", default="paper_tables/claims.md", help="claims.md; the pages and the HTML go beside it")
    p.add_argument("--list-clean-cells", action="store_true", help="print the clean cells the claims need and exit")
    args = p.parse_args(argv)
    if args.list_clean_cells:
        print("\n".join(clean_cell_ids()))
        return 0
    try:
        for root in (args.results, args.clean):
            results_folder(root)
        audits = audit(load(args.results), load(args.clean))
    except (ResultsMissing, DuplicateRow, ResultError) as exc:
        print(f"gdir.claims: {exc}", file=sys.stderr)
        return 1
    out = Path(args.out)
    folder = out.parent / PAGES
    folder.mkdir(parents=True, exist_ok=True)
    texts = pages(audits)
    for stale in folder.glob("*.md"):
        if stale.name not in texts:
            stale.unlink()
    for name, text in texts.items():
        write_text_atomic(folder / name, text)
    write_text_atomic(out.with_suffix(".html"), annotate(audits, verdict=" ".join(verdict_prose(audits))))
    write_text_atomic(out, render(audits))
    return 0
