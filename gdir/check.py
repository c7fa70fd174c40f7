"""The regression gate: every published number against its regenerated value.

Classes (best first):

- ``exact``: equal as printed (``561`` equals ``561.0``; ``-`` equals ``-``);
- ``consistent``: a stochastic PPO row whose 10 regenerated sets are consistent with the
  paper's 10 by a two-sided Mann-Whitney U test (p > 0.05; unsolved sets count as 100), with
  a bootstrap 95% CI of the mean difference reported beside it;
- ``known deviation``: differs, and the ledger (``paper_tables/deviations.csv``) explains why;
- ``missing``: not computed yet;
- ``mismatch``: differs with no ledger entry.

``paper_tables/expected.json`` holds the blessed class of every cell.  The check fails when any
cell is a ``mismatch`` or is worse than its blessed class; ``--bless`` rewrites the blessed
classes (and refuses to bless a mismatch).
"""

from __future__ import annotations

import csv
import json
from collections import Counter, defaultdict
from decimal import Decimal, InvalidOperation
from pathlib import Path

from gdir import experiments as ex
from gdir.results import result_path
from gdir.tables import DASH, MISSING, table_data, write_text_atomic

CLASSES = ("exact", "consistent", "known deviation", "missing", "mismatch")
RANK = {c: i for i, c in enumerate(CLASSES)}
ALPHA = 0.05
PPO_ROWS_TABLE3 = dict(ex.TABLE3_PPO_ROWS)


def cell_name(table: int, row: str, column: str) -> str:
    return f"{table}/{row}/{column}"


def compact_files(paths) -> str:
    """Result files in a short form: ``dir/trial-{0..9}.json`` for the trials of one cell."""
    by_dir: dict[str, list[str]] = {}
    for p in paths:
        p = Path(p)
        by_dir.setdefault(p.parent.as_posix(), []).append(p.name)
    parts = []
    for d, names in by_dir.items():
        trials = [n[len("trial-") : -len(".json")] for n in names]
        if (
            len(names) > 1
            and all(n.startswith("trial-") and n.endswith(".json") for n in names)
            and all(t.isdigit() for t in trials)
        ):
            ks = sorted(int(t) for t in trials)
            if ks == list(range(ks[0], ks[-1] + 1)):
                parts.append(f"{d}/trial-{{{ks[0]}..{ks[-1]}}}.json")
            else:
                parts.append(f"{d}/trial-{{{','.join(map(str, ks))}}}.json")
        else:
            parts.extend(f"{d}/{n}" for n in names)
    return ", ".join(parts)


def load_published(root) -> dict[tuple[int, str, str], str]:
    out = {}
    for path in sorted(Path(root).glob("table_*.csv")):
        with open(path, newline="") as fh:
            for rec in csv.DictReader(fh):
                out[(int(rec["table"]), rec["row"], rec["column"])] = rec["value"]
    if not out:
        raise FileNotFoundError(f"no published tables under {root}")
    return out


def load_ledger(path) -> dict[tuple[int, str, str], dict]:
    """Ledger rows keyed by (table, row, column); column ``*`` covers the whole row."""
    path = Path(path)
    if not path.exists():
        return {}
    with open(path, newline="") as fh:
        return {(int(r["table"]), r["row"], r["column"]): r for r in csv.DictReader(fh)}


def _ledger_entry(ledger, table, row, column):
    return ledger.get((table, row, column)) or ledger.get((table, row, "*"))


def _parts(v: str) -> tuple[Decimal, ...] | None:
    try:
        return tuple(Decimal(p) for p in v.split("/"))
    except InvalidOperation:
        return None


def equal_as_printed(published: str, regenerated: str) -> bool:
    if published == DASH or regenerated == DASH:
        return published == regenerated
    a, b = _parts(published), _parts(regenerated)
    return a is not None and a == b


def _set_value(v: str) -> float:
    return 100.0 if v == DASH else float(v)


def ppo_row_test(published: list[str], regenerated: list[str], seed: int = 0) -> dict:
    """Two-sided Mann-Whitney U over the sets and a bootstrap CI of the mean difference."""
    import numpy as np
    from scipy.stats import mannwhitneyu

    a = np.array([_set_value(v) for v in regenerated])
    b = np.array([_set_value(v) for v in published])
    u = mannwhitneyu(a, b, alternative="two-sided")
    rng = np.random.default_rng(seed)
    diffs = rng.choice(a, (10000, a.size)).mean(1) - rng.choice(b, (10000, b.size)).mean(1)
    lo, hi = np.percentile(diffs, [2.5, 97.5])
    return {
        "test": "two-sided Mann-Whitney U",
        "U": float(u.statistic),
        "p": float(u.pvalue),
        "mean_ours": float(a.mean()),
        "mean_paper": float(b.mean()),
        "mean_diff_ci95": [round(float(lo), 2), round(float(hi), 2)],
    }


def classify(published: dict, results_root, ledger: dict) -> list[dict]:
    """One record per published cell: table, row, column, published, regenerated, class, and
    ``files``, the result files the regenerated value is computed from."""
    tables = sorted({t for t, _, _ in published})
    data = {t: table_data(t, results_root) for t in tables}
    ppo_tests: dict[tuple[int, str], dict | None] = {}
    for t in ex.PPO_TABLES:
        if t not in data:
            continue
        for label, values in data[t].rows:
            sets_ours = values[: ex.PPO_SETS]
            sets_paper = [published[(t, label, str(k + 1))] for k in range(ex.PPO_SETS)]
            ppo_tests[(t, label)] = None if MISSING in sets_ours else ppo_row_test(sets_paper, sets_ours)
    records = []
    for (t, row, column), pub in published.items():
        try:
            regen = data[t].cell(row, column)
        except (KeyError, ValueError):
            regen = MISSING
        files = [str(result_path(results_root, cid)) for cid in data[t].source(row, column)]
        test = None
        if t in ex.PPO_TABLES:
            test = ppo_tests.get((t, row))
        elif t == 3 and row in PPO_ROWS_TABLE3:
            env = ex.ppo_env(ex.AGENT_TABLES[dict(_t3_columns())[column]][0])
            src = ex.ppo_table_of(env)
            label = next(lab for lab, e, a in ex.PPO_TABLES[src] if e == env and a == PPO_ROWS_TABLE3[row])
            test = ppo_tests.get((src, label))
            if (src, label) not in ppo_tests:
                test = None
        stochastic = t in ex.PPO_TABLES or (t == 3 and row in PPO_ROWS_TABLE3)
        entry = _ledger_entry(ledger, t, row, column)
        if regen == MISSING or (stochastic and test is None):
            cls = "missing"
        elif stochastic:
            cls = "consistent" if test["p"] > ALPHA else ("known deviation" if entry else "mismatch")
        elif equal_as_printed(pub, regen):
            cls = "exact"
        else:
            cls = "known deviation" if entry else "mismatch"
        rec = {"table": t, "row": row, "column": column, "published": pub, "regenerated": regen, "class": cls}
        if test is not None:
            rec["test"] = test
        if entry and cls == "known deviation":
            rec["cause"] = entry["cause"]
        rec["files"] = files
        records.append(rec)
    return records


def _t3_columns():
    from gdir.tables import GRID_COLUMNS

    return GRID_COLUMNS[3]


def gate(records: list[dict], expected: dict[str, str]) -> list[str]:
    """Failures: mismatches, and cells worse than their blessed class."""
    failures = []
    for r in records:
        name = cell_name(r["table"], r["row"], r["column"])
        blessed = expected.get(name)
        files = r.get("files")
        where = f" in {compact_files(files)}" if files else ""
        if r["class"] == "mismatch":
            failures.append(f"{name}: mismatch (published {r['published']}, regenerated {r['regenerated']}){where}")
        elif blessed is not None and RANK[r["class"]] > RANK[blessed]:
            failures.append(
                f"{name}: {r['class']} but blessed {blessed} "
                f"(published {r['published']}, regenerated {r['regenerated']}){where}"
            )
    return failures


def render_diff_md(records: list[dict], failures: list[str]) -> str:
    by_table: dict[int, list[dict]] = defaultdict(list)
    for r in records:
        by_table[r["table"]].append(r)
    total = Counter(r["class"] for r in records)
    lines = [
        "# Regenerated vs published",
        "",
        "Generated by `gdir check` from `results/` and `paper_tables/published/`; classes are explained in README.md.",
        "",
        "All cells: " + ", ".join(f"{c} {total.get(c, 0)}" for c in CLASSES),
        "",
        f"Gate: {'FAIL' if failures else 'pass'}" + (f" ({len(failures)} failures)" if failures else ""),
        "",
        "| Table | " + " | ".join(CLASSES) + " |",
        "|---|" + "---:|" * len(CLASSES),
    ]
    for t in sorted(by_table):
        c = Counter(r["class"] for r in by_table[t])
        lines.append(f"| {t} | " + " | ".join(str(c.get(k, 0)) for k in CLASSES) + " |")
    for t in sorted(by_table):
        odd = [r for r in by_table[t] if r["class"] != "exact"]
        if not odd:
            continue
        lines += [
            "",
            f"## Table {t}",
            "",
            "| Row | Column | Published | Regenerated | Class | Note |",
            "|---|---|---|---|---|---|",
        ]
        for r in odd:
            note = r.get("cause", "")
            if "test" in r:
                tst = r["test"]
                note = (note + " " if note else "") + (
                    f"MWU p={tst['p']:.3f}, mean ours {tst['mean_ours']:.1f} vs paper {tst['mean_paper']:.1f}, "
                    f"95% CI of difference [{tst['mean_diff_ci95'][0]}, {tst['mean_diff_ci95'][1]}]"
                )
            lines.append(
                f"| {r['row']} | {r['column']} | {r['published']} | {r['regenerated']} | {r['class']} | {note} |"
            )
    if failures:
        lines += ["", "## Gate failures", ""] + [f"- {f}" for f in failures]
    return "\n".join(lines) + "\n"


def _report_records(records: list[dict]) -> list[dict]:
    """Records for ``diff.json``: the result files are listed for the cells that are not exact."""
    out = []
    for r in records:
        r = dict(r)
        if r["class"] == "exact" or not r["files"]:
            del r["files"]
        out.append(r)
    return out


def main(args) -> int:
    published = load_published(args.published)
    ledger = load_ledger(args.ledger)
    records = classify(published, args.results, ledger)
    expected_path = Path(args.expected)
    if args.bless:
        bad = [r for r in records if r["class"] == "mismatch"]
        if bad:
            for r in bad:
                print(f"cannot bless {cell_name(r['table'], r['row'], r['column'])}: mismatch")
            return 1
        blessed = {cell_name(r["table"], r["row"], r["column"]): r["class"] for r in records}
        write_text_atomic(expected_path, json.dumps(blessed, indent=1, sort_keys=True) + "\n")
        print(f"blessed {len(blessed)} cells into {expected_path}")
        return 0
    expected = json.loads(expected_path.read_text()) if expected_path.exists() else {}
    failures = gate(records, expected)
    write_text_atomic(args.out_md, render_diff_md(records, failures))
    write_text_atomic(
        args.out_json,
        json.dumps({"records": _report_records(records), "failures": failures}, indent=1, sort_keys=True) + "\n",
    )
    counts: dict[int, Counter] = defaultdict(Counter)
    for r in records:
        counts[r["table"]][r["class"]] += 1
    for t in sorted(counts):
        print(f"table {t:2d}: " + ", ".join(f"{c} {counts[t][c]}" for c in CLASSES if counts[t][c]))
    for f in failures:
        print(f"FAIL {f}")
    print(f"gate: {'FAIL' if failures else 'pass'}")
    return 1 if failures else 0
