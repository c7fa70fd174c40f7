"""Rendering the audit as ``paper_tables/claims.md``, and the command line."""

from __future__ import annotations

import sys

from gdir.claims import coverage
from gdir.claims.audit import EVALUATIONS, Across, Audit, audit, clean_cell_ids, turned, worse
from gdir.claims.engine import EXCEPTIONS, FAILS, HOLDS, NA, ORDER, THRESHOLDS, TIES, Verdict
from gdir.claims.stats import REPS, SEED
from gdir.claims.views import CLEAN_ROOT, DuplicateRow, ResultsMissing, load, results_folder

SHORT = {HOLDS: "holds", TIES: "ties only", EXCEPTIONS: "counterexamples", FAILS: "fails", NA: "n/a"}
LIMIT = 12
"""Exceptions listed per part (the rest counted)."""


def _esc(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def _anchor(cid: str) -> str:
    return f"[{cid}](#{cid.lower()})"


def _poi_text(label, axis, st) -> str:
    if st is None:
        return f"{label} ({axis}): n/a (no cell of it varies: fewer than 2 runs)"
    p, lo, hi, (nx, ny), t = st
    word = "X better" if lo > 0.5 else ("Y better" if hi < 0.5 else "no clear difference")
    return f"{label} ({axis}; {nx} vs {ny} runs, {t} tasks): PoI {p:.2f} [{lo:.2f}, {hi:.2f}], {word}"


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
    return s


def _short_across(a: Across) -> str:
    """holds / ties only / with counterexamples / fails (/ not checkable) of the views that vary a
    cell it reads."""
    if not a.varied:
        return "n/a"
    c = a.counts
    return f"{c[HOLDS]}/{c[TIES]}/{c[EXCEPTIONS]}/{c[FAILS]}" + (f"/{c[NA]}" if c[NA] else "")


def _verdict_lines(name: str, v: Verdict) -> list[str]:
    if v.status == NA:
        return [f"- **{name}**: not checkable: {v.missing}"]
    lines = [f"- **{name}**: {v.status}."]
    for p in v.parts:
        line = f"  - {p.what}: {p.status}; {p.tally()}"
        exc = p.exceptions()
        if exc:
            more = f" (+{len(exc) - LIMIT} more)" if len(exc) > LIMIT else ""
            line += f". Exceptions: {'; '.join(i.said() for i in exc[:LIMIT])}{more}"
        forced = p.forced()
        if forced:
            more = f" (+{len(forced) - LIMIT} more)" if len(forced) > LIMIT else ""
            line += f". Forced (uninformative): {'; '.join(i.said() for i in forced[:LIMIT])}{more}"
        if p.quantifier == "some" and p.count("for"):
            firsts = [i.text() for i in p.items if i.outcome == "for"][:3]
            line += f". For: {'; '.join(firsts)}"
        if p.note:
            line += f". {p.note}"
        lines.append(line + ".")
    return lines


def rule_lines() -> list[str]:
    q = THRESHOLDS
    return [
        "## How a claim is graded",
        "",
        "One rule for every claim. A claim is one statement of one sentence, read strictly: its **plain",
        "meaning**, as a predicate over the results. The statement quantifies over *items* (environments,",
        "pairs of agents, steps of a sequence); each item is **for** (the stated relation holds, strictly:",
        "a tie is never a win, a shared best is not 'the best'), a **tie**, or **against**.",
        "",
        "- An item the environment **forces** is uninformative: both agents at the breadth-first optimum (in Nim the line the perfect-play opponent forces on every solver), both first solving in run 1 (the floor), both solving every run (the ceiling). It is counted and listed apart, never an exception, and a shared best at a forced value is not a failure of 'the best'. The grade is decided by the other items.",
        f"- Quantifier thresholds: **all** (a strict universal: 'only', 'all', 'every', 'never', 'always', 'the best', 'worst-case for all', a definite statement about named cells): {q['all']}; **effect** (a generic statement of an effect: 'GDIR helps', 'replay leads to'): {q['effect']}; **most** ('most', 'often'): {q['most']}; **trend** ('generally', 'tend to', 'in general', 'overall' over unnamed environments): {q['trend']}; **some** ('can', 'may', 'could', 'some'): {q['some']}.",
        "- **holds**: the threshold is met.",
        "- **holds, ties only**: the threshold is not met, but no item is against: only ties stand in the way.",
        "- **holds with counterexamples**: the threshold is not met, some items are against, but more are for than against; never for a strict universal, which one real counterexample refutes. The two grades are apart because they are different findings: a tie says the data cannot separate the agents, a counterexample says they separate them the other way.",
        "- **fails**: as many items against as for, or more; a strict universal with an item against; a statement whose every item is forced (nothing decides it).",
        "- **not checkable**: a cell the claim reads is missing from that view (named); sentences the tables cannot decide are listed at the end with the reason.",
        "- A statement with several parts (a and b) takes its worst part's verdict. A sentence with two statements is two claims.",
        "- Learning speed is the first solve run (unsolved = the run budget, 100; PPO: the mean of its 10 sets, the paper's rule), and it is compared on the **Train rows** of TD-Learning and Q-Learning: their Test rows are greedy runs after a 100-run training phase. Minimum steps (efficiency) use both rows.",
        "- A **lenient reading**, where the text invites one, is a second line with its own verdict, never the headline.",
        "",
    ]


def _counts(audits: list[Audit]) -> list[str]:
    lines = [
        "| evaluation | holds | holds, ties only | holds with counterexamples | fails | not checkable |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for w in EVALUATIONS:
        c = {k: 0 for k in ORDER}
        for a in audits:
            c[a.verdict(w).status] += 1
        lines.append(f"| {w} | {c[HOLDS]} | {c[TIES]} | {c[EXCEPTIONS]} | {c[FAILS]} | {c[NA]} |")
    return lines


def _finding(a: Audit, v: Verdict) -> str:
    c = a.claim
    return (
        f"{_anchor(c.id)} ({c.section}) *{_esc(c.quote[:90])}{'...' if len(c.quote) > 90 else ''}*: {_esc(v.brief())}"
    )


def findings(audits: list[Audit]) -> list[str]:
    """The summary in words: what fails on the paper's own numbers, what depends on the code's
    quirks, what does not survive other seeds or instances, each with its deciding numbers."""
    fail = [a for a in audits if a.published.status == FAILS]
    exc = [a for a in audits if a.published.status == EXCEPTIONS]
    ties = [a for a in audits if a.published.status == TIES]
    quirks = [a for a in audits if worse(a.clean.status, a.paper.status) and a.clean.status != NA]
    clean_better = [a for a in audits if worse(a.paper.status, a.clean.status) and a.paper.status != NA]
    ours = [a for a in audits if a.paper.status != a.published.status]

    seeds = [a for a in audits if a.seeds.fragile()]
    inst = [a for a in audits if a.instances.fragile()]
    n = len(audits)
    lines = [
        "## Findings",
        "",
        f"{n} claims. On the paper's own numbers {sum(a.published.status == HOLDS for a in audits)} hold, "
        f"{len(ties)} hold with ties only, {len(exc)} hold with counterexamples and {len(fail)} fail; {len(quirks)} lose their verdict when the code's quirks are "
        f"switched off (clean fidelity); of those that hold (in any of the three grades) on our paper-fidelity results, "
        f"{len(seeds)} keep their grade in at most half of the other seeds and {len(inst)} in at most half of the other "
        "environment instances.",
        "",
        f"**Fail on the paper's own numbers** ({len(fail)}):",
        "",
    ]
    lines += [f"- {_finding(a, a.published)}" for a in fail] or ["- none"]
    lines += ["", f"**Hold with counterexamples on the paper's own numbers** ({len(exc)}):", ""]
    lines += [f"- {_finding(a, a.published)}" for a in exc] or ["- none"]
    lines += ["", f"**Hold with ties only on the paper's own numbers** ({len(ties)}):", ""]
    lines += [f"- {_finding(a, a.published)}" for a in ties] or ["- none"]
    lines += ["", f"**Hold only because of the code's quirks** (paper fidelity better than clean; {len(quirks)}):", ""]
    lines += [
        f"- {_finding(a, a.clean)} (paper fidelity: {a.paper.status}, clean: {a.clean.status})" for a in quirks
    ] or ["- none"]
    same = [(a, turned(a.paper, a.clean)) for a in audits if a.clean.status == a.paper.status]
    same = sorted(((a, t) for a, t in same if t), key=lambda at: -len(at[1]))
    if same:
        lines += [
            "",
            f"Same grade under clean fidelity, but items turn against the sentence ({len(same)} claims; the "
            f"{min(len(same), 10)} with the most):",
            "",
        ]
        for a, t in same[:10]:
            shown = "; ".join(f"{_esc(k)} ({p} -> {c})" for k, p, c in t[:3]) + (
                f" (+{len(t) - 3} more)" if len(t) > 3 else ""
            )
            lines.append(f"- {_anchor(a.claim.id)} ({a.claim.section}, {a.clean.status}): {shown}")
    if clean_better:
        lines += ["", f"Better under clean fidelity ({len(clean_better)}):", ""]
        lines += [
            f"- {_anchor(a.claim.id)}: paper fidelity {a.paper.status}, clean {a.clean.status}" for a in clean_better
        ]
    for title, key, what, group in (
        ("the seed", "seeds", "trials", seeds),
        ("the environment instance", "instances", "draws", inst),
    ):
        lines += [
            "",
            f"**Fragile to {title}** (keeps its grade in at most half of the {what} that change a cell it reads; {len(group)}):",
            "",
        ]
        for a in group:
            x = getattr(a, key)
            line = f"- {_anchor(a.claim.id)} ({a.claim.section}, {a.paper.status}): keeps it in {x.keeping()}/{x.varied} {what}"
            flips = x.top_flips()
            if flips:
                line += "; turned most often: " + "; ".join(f"{_esc(k)} (in {n} of {x.varied})" for k, n in flips)
            if x.held:
                line += " (PPO held at its paper instance)"
            lines.append(line)
        if not group:
            lines.append("- none")
        else:
            envs: dict[str, int] = {}
            for a in group:
                for e in {k.split(":", 1)[0] for k, _ in getattr(a, key).top_flips() if ":" in k}:
                    envs[e] = envs.get(e, 0) + 1
            top = sorted(envs.items(), key=lambda kv: (-kv[1], kv[0]))
            lines += ["", "Where they turn: " + ", ".join(f"{e} ({n} claim{'s' * (n > 1)})" for e, n in top) + "."]
    lines += [
        "",
        f"**Our regenerated results grade differently from the printed ones** ({len(ours)}; our PPO sets are other draws than the paper's, whose policy initialisation was unseeded: deviations.md):",
        "",
    ]
    lines += [
        f"- {_anchor(a.claim.id)}: published {a.published.status}, paper fidelity {a.paper.status}: {_esc(a.paper.brief(2))}"
        for a in ours
    ] or ["- none"]
    return lines + [""]


def beyond_lines(audits: list[Audit]) -> list[str]:
    """The claims that are not about a specific environment of the paper, over the environments
    beyond it whose results are present (the registry's other families and sizes)."""
    general = [a for a in audits if a.beyond is not None]
    if not general:
        return []
    envs = sorted(
        {
            k[0]
            for a in general
            for p in a.beyond.parts
            for i in p.items
            for k in [(i.label.split(":", 1)[0],)]
            if ":" in i.label
        }
    )
    lines = [
        "",
        "## New environments",
        "",
        "The claims that are not about a specific environment of the paper, evaluated on trial 0 of the environments "
        "beyond it whose results are present (other sizes of the paper's families, other families of the registry; "
        "computed by other rules), under the same rule. "
        + (f"Environments read: {', '.join(envs)}." if envs else "No such result is present."),
        "",
        "| id | claim | new environments |",
        "|---|---|---|",
    ]
    for a in general:
        q = a.claim.quote if len(a.claim.quote) <= 70 else a.claim.quote[:67] + "..."
        text = a.beyond.missing if a.beyond.status == NA else a.beyond.brief(2)
        lines.append(f"| {_anchor(a.claim.id)} | {_esc(q)} | {a.beyond.status}: {_esc(text)} |")
    return lines


def render(audits: list[Audit]) -> str:
    cov = coverage.summary([a.claim for a in audits])
    lines = [
        "# Claims audit: does the paper hold?",
        "",
        "Generated by `snakemake claims` (`python -m gdir.claims`, package `gdir/claims/`); do not edit.",
        f"{cov['sentences']} sentences of the abstract, the introduction, Sections 3-7 and the appendices: "
        f"{cov['checkable']} checkable, all {cov['checkable']} audited as {len(audits)} claims; {cov['ledger']} "
        f"statements of how the tables were made, checked against the tables in the ledger "
        "(`published/contradictions.md`); "
        f"{cov['not_checkable']} not checkable (listed at the end with the reason). Section 2 (related work) "
        "describes other papers and is not audited.",
        "",
    ]
    lines += findings(audits)
    lines += rule_lines()
    lines += [
        "- The views. Each claim is evaluated on the **published** numbers (the appendix tables, `paper_tables/published/`), on "
        "our **paper**-fidelity results (trial 0, instance 1), under **clean** fidelity (`results-clean-r100/`: the "
        "Go-Explore variants with every quirk of `gdir/fidelity.py` off; tabular agents and PPO have no quirk and "
        "keep their paper cells), and **across seeds and instances**: in how many of the extra trials k (trial k "
        "replaces trial 0; a seed-invariant cell stands for itself) and of the instance draws j (the j-th other "
        "instance of each environment that has instances: the unwalled mazes' layouts, classic control's start "
        "states; PPO, computed on the paper's instance only, is held there) it holds, counting the views that "
        "change a cell it reads. Where a claim compares agents, rliable's probability of improvement (PoI) of X "
        f"over Y with a stratified-bootstrap 95 % interval ({REPS} resamples, seed {SEED}); run k of a cell is "
        "trial k (PPO: set k; random range: its trial) or instance draw k, complete cases only; unsolved first "
        "solve = 100 runs, unsolved min steps = worst. A claim that fails is a finding about the paper (or about "
        "our reading), not a bug.",
        "",
    ]
    lines += ["## Overview", ""] + _counts(audits) + [""]
    lines += [
        "Seeds and instances: the views that change a cell the claim reads, as holds / ties only / with counterexamples / fails (/ not checkable).",
        "",
        "| id | where | claim | published | paper | clean | seeds | instances |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for a in audits:
        c = a.claim
        q = c.quote if len(c.quote) <= 70 else c.quote[:67] + "..."
        lines.append(
            f"| {_anchor(c.id)} | {_esc(c.where)} | {_esc(q)} | {SHORT[a.published.status]} | {SHORT[a.paper.status]} | "
            f"{SHORT[a.clean.status]} | {_short_across(a.seeds)} | {_short_across(a.instances)} |"
        )
    lines += beyond_lines(audits)
    for a in audits:
        c = a.claim
        lines += [
            "",
            f"## {c.id}",
            "",
            f"`{c.name}`: {c.where}.",
            "",
            f"> {c.quote}",
            "",
            f"- **Reading**: {c.reading}",
        ]
        if c.notes:
            lines.append(f"- **Notes**: {c.notes}")
        for w in EVALUATIONS:
            lines += _verdict_lines(
                {"published": "Published", "paper": "Paper fidelity", "clean": "Clean fidelity"}[w], a.verdict(w)
            )
        if c.lenient is not None:
            ln = "; ".join(f"{w} {a.lenient[w].status}" for w in EVALUATIONS)
            lines.append(f"- **Lenient reading** ({c.lenient.text}): {ln}.")
            for w in EVALUATIONS:
                if a.lenient[w].status != a.verdict(w).status:
                    lines.append(f"  - {w}: {_esc(a.lenient[w].brief())}")
        if a.beyond is not None:
            lines.append(
                f"- **New environments**: {a.beyond.status}"
                + ("" if a.beyond.status == NA else f": {_esc(a.beyond.brief())}")
            )
            lines += [f"  - {_esc(p.note)}" for p in a.beyond.parts if p.note]
        lines.append(f"- **Across seeds**: {_across_text(a.seeds, 'trial')}")
        lines.append(f"- **Across instances**: {_across_text(a.instances, 'draw')}")
        for label, axis, st in a.rliable:
            lines.append(f"- **rliable**: {_poi_text(label, axis, st)}")
    lines += ["", "## Sentences not audited as claims", ""] + coverage.render_not_checkable()
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    import argparse

    from gdir.results import ResultError, write_text_atomic

    p = argparse.ArgumentParser(
        prog="python -m gdir.claims", description="Render the claims audit (paper_tables/claims.md)."
    )
    p.add_argument("--results", default="results")
    p.add_argument("--clean", default=CLEAN_ROOT)
    p.add_argument("--out", default="paper_tables/claims.md")
    p.add_argument("--list-clean-cells", action="store_true", help="print the clean cells the claims need and exit")
    args = p.parse_args(argv)
    if args.list_clean_cells:
        print("\n".join(clean_cell_ids()))
        return 0
    try:
        for root in (args.results, args.clean):
            results_folder(root)
        text = render(audit(load(args.results), load(args.clean)))
    except (ResultsMissing, DuplicateRow, ResultError) as exc:
        print(f"gdir.claims: {exc}", file=sys.stderr)
        return 1
    write_text_atomic(args.out, text)
    return 0
