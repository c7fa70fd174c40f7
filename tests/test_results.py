"""A cache that proves itself: loading a result validates it, and the CLI and Snakemake turn a
broken file into one line naming the file and the field (never a traceback).

The faults are made on copies of a committed result (Nim 11, Explore-Count GDIR); the CLI
runs in a subprocess on the checkout under test (``conftest.run_gdir``).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import run_gdir
from synthetic import result_doc, write_result

from gdir import experiments as ex
from gdir.results import ResultError, load_result, result_path
from gdir.summary import summarise

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
CID = "nim-11/explore-count-gdir/replay/trial-0"
OTHER = "nim-11/explore-count/replay/trial-0"
SNAKEMAKE = shutil.which("snakemake") or str(Path(sys.executable).with_name("snakemake"))


def committed(cid: str = CID) -> dict:
    return json.loads((RESULTS / f"{cid}.json").read_text())


# --- every committed result loads -------------------------------------------------------------


def test_every_committed_result_loads():
    paths = sorted(RESULTS.glob("**/*.json"))
    assert len(paths) >= 300
    ppo_without_draws = 0
    for path in paths:
        cid = path.relative_to(RESULTS).with_suffix("").as_posix()
        doc = load_result(path, cid)
        assert doc["summary"]["runs"] == len(doc["runs_detail"])
        if doc["cell"]["agent"].startswith("ppo"):
            ppo_without_draws += all("draws" not in r for r in doc["runs_detail"])
    assert ppo_without_draws > 0  # PPO records carry no "draws": valid


# --- the faults: one line naming the file and the field ----------------------------------------


def _edit_runs_keep_summary(doc):
    doc["runs_detail"][5]["steps"] += 3  # a solved run: its steps count in the summary
    return doc


def _drop_a_run_keep_summary(doc):
    doc["runs_detail"].pop()
    return doc


def _set(path: str, value):
    def edit(doc):
        *parents, last = path.split(".")
        obj = doc
        for p in parents:
            obj = obj[int(p)] if isinstance(obj, list) else obj[p]
        key = int(last) if isinstance(obj, list) else last
        if value is KeyError:
            del obj[key]
        else:
            obj[key] = value
        return doc

    return edit


FAULTS = {
    # name: (edit of the parsed document, or bytes to write; expected field/text in the message)
    "truncated": (lambda raw: raw[: len(raw) // 2], "not a readable result JSON"),
    "non-utf8": (lambda raw: raw.replace(b'"paper"', b'"pap\xe9r"'), "not UTF-8"),
    "empty": (lambda raw: b"", "not a readable result JSON"),
    "wrong-cell": (lambda doc: committed(OTHER), "field 'cell.id': holds cell 'nim-11/explore-count/replay/trial-0'"),
    "runs-edited-summary-kept": (_edit_runs_keep_summary, "field 'summary.steps_"),
    "run-dropped-summary-kept": (_drop_a_run_keep_summary, "field 'summary.runs': 100 but runs_detail has 99 runs"),
    "no-code-hash": (_set("provenance.code_hash", KeyError), "field 'provenance.code_hash': missing"),
    "null-code-hash": (_set("provenance.code_hash", None), "field 'provenance.code_hash': expected 16 hex digits"),
    "no-fidelity": (_set("fidelity", KeyError), "field 'fidelity': missing"),
    "bad-fidelity": (_set("fidelity", "paper-without:no_such_quirk"), "field 'fidelity'"),
    "no-summary": (_set("summary", KeyError), "field 'summary': missing"),
    "summary-not-object": (_set("summary", []), "field 'summary': expected an object"),
    "summary-key-missing": (_set("summary.steps_avg", KeyError), "field 'summary.steps_avg': missing"),
    "summary-extra-key": (_set("summary.bonus", 1), "field 'summary.bonus': not a summary key"),
    "summary-bool-for-int": (_set("summary.first_solve_run", True), "field 'summary.first_solve_run'"),
    "no-provenance": (_set("provenance", KeyError), "field 'provenance': missing"),
    "schema": (_set("schema", 2), "field 'schema': schema 2, expected 1"),
    "cell-trial-type": (_set("cell.trial", "0"), "field 'cell.trial': expected an integer >= 0"),
    "cell-replay-type": (_set("cell.replay", 1), "field 'cell.replay': expected true or false"),
    "cell-runs-missing": (_set("cell.runs", KeyError), "field 'cell.runs': missing"),
    "cell-runs-other": (_set("cell.runs", 99), "field 'cell.runs': 99 but runs_detail has 100 runs"),
    "cell-id-vs-fields": (_set("cell.trial", 3), "field 'cell.id'"),
    "steps-string": (_set("runs_detail.0.steps", "34"), "field 'runs_detail[0].steps': expected an integer"),
    "solved-int": (_set("runs_detail.0.solved", 1), "field 'runs_detail[0].solved': expected true or false"),
    "memory-float": (_set("runs_detail.3.memory", 2.5), "field 'runs_detail[3].memory'"),
    "record-not-object": (_set("runs_detail.7", [True, 3]), "field 'runs_detail[7]': expected an object"),
    "draws-negative": (_set("runs_detail.2.draws", -1), "field 'runs_detail[2].draws': expected an integer >= 0"),
    "draws-float": (_set("runs_detail.2.draws", 1.0), "field 'runs_detail[2].draws'"),
}


def write_fault(root: Path, name: str) -> Path:
    edit, _ = FAULTS[name]
    path = result_path(root, CID)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = (RESULTS / f"{CID}.json").read_bytes()
    if name in ("truncated", "non-utf8", "empty"):
        path.write_bytes(edit(raw))
    else:
        path.write_text(json.dumps(edit(json.loads(raw))))
    return path


@pytest.mark.parametrize("name", sorted(FAULTS))
def test_fault_is_one_line_naming_file_and_field(tmp_path, name):
    path = write_fault(tmp_path, name)
    with pytest.raises(ResultError) as info:
        load_result(path, CID)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: ")
    assert FAULTS[name][1] in message, message


def test_the_unedited_copy_loads(tmp_path):
    path = result_path(tmp_path, CID)
    path.parent.mkdir(parents=True)
    shutil.copy(RESULTS / f"{CID}.json", path)
    assert load_result(path, CID) == committed()


def test_draws_are_optional_integers(tmp_path):
    doc = committed()
    for i, rec in enumerate(doc["runs_detail"]):
        rec["draws"] = 1000 + i
    path = tmp_path / "x.json"
    path.write_text(json.dumps(doc))
    assert load_result(path, CID)["runs_detail"][4]["draws"] == 1004


def test_summary_must_follow_from_the_runs_even_when_both_change_printed_values():
    """The check compares with summarise(), not with a copy: an edit recomputed is valid."""
    doc = committed()
    doc["runs_detail"][5]["steps"] += 3
    doc["summary"] = summarise(doc["runs_detail"])
    from gdir.results import validate_result

    validate_result(doc, CID)  # consistent again: no error


def test_a_ppo_set_without_a_code_hash_does_not_load_whatever_its_commit(tmp_path):
    """No exempt commits: the 44 PPO sets that once carried none were recomputed (issue 16)."""
    cell = ex.parse_cell("cartpole-50/ppo-discrete/no-replay/trial-4")
    records = [{"solved": False, "steps": 50, "memory": None, "eval_reward": 0.0}] * 2 + [
        {"solved": True, "steps": 50, "memory": None, "eval_reward": 1.0}
    ]
    doc = result_doc(cell, records, runs=100)
    doc["summary"]["runs_budget"] = 100
    path = tmp_path / "set.json"
    for legacy in ("2835a8733c4d55b69efffb819f9a15f58ad5495d", "f" * 40):
        doc["provenance"] = {"git_commit": legacy}
        path.write_text(json.dumps(doc))
        with pytest.raises(ResultError, match=r"field 'provenance.code_hash': missing"):
            load_result(path, cell.id)
    doc["provenance"] = {"code_hash": "0123456789abcdef"}
    path.write_text(json.dumps(doc))
    assert load_result(path, cell.id)["summary"]["first_solve_run"] == 3
    doc["provenance"] = {"code_hash": "0123456789abcdef"}
    doc["summary"]["runs_budget"] = 2  # fewer than the runs it holds
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultError, match=r"field 'summary.runs_budget'"):
        load_result(path, cell.id)


# --- the CLI and Snakemake: one line, non-zero exit, no traceback ------------------------------


@pytest.fixture
def nim_root(tmp_path) -> Path:
    """Table 27's results (valid synthetic files) with one fault planted by the test."""
    root = tmp_path / "results"
    for _, cell in ex.table_rows(27):
        write_result(root, cell, 100, 1, 5, 10.0, 10, 10)
    return root


def _one_line(proc: subprocess.CompletedProcess, path: Path, field: str) -> None:
    assert proc.returncode not in (0, None), proc.stdout + proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"gdir: error: {path}: ")
    assert field in lines[0], lines[0]


@pytest.mark.parametrize(
    ("name", "field"),
    [
        ("truncated", "not a readable result JSON"),
        ("non-utf8", "not UTF-8"),
        ("wrong-cell", "field 'cell.id'"),
        ("runs-edited-summary-kept", "field 'summary.steps_"),
        ("no-code-hash", "field 'provenance.code_hash'"),
    ],
)
def test_gdir_table_and_check_print_one_line(nim_root, tmp_path, name, field):
    path = write_fault(nim_root, name)
    table = run_gdir("table", "27", "--results", str(nim_root), cwd=tmp_path)
    _one_line(table, path, field)
    published = tmp_path / "published"
    published.mkdir()
    shutil.copy(ROOT / "paper_tables" / "published" / "table_27.csv", published)
    check = run_gdir(
        *("check", "--results", str(nim_root), "--published", str(published)),
        *("--expected", str(tmp_path / "e.json"), "--ledger", str(tmp_path / "l.csv")),
        *("--out-md", str(tmp_path / "diff.md"), "--out-json", str(tmp_path / "diff.json")),
        cwd=tmp_path,
    )
    _one_line(check, path, field)
    assert not (tmp_path / "diff.md").exists()  # no report from a broken cache


@pytest.mark.integration
@pytest.mark.skipif(not Path(SNAKEMAKE).exists(), reason="snakemake is not installed")
def test_snakemake_table_rule_prints_the_line(tmp_path):
    """``snakemake paper_tables/table_27.md`` over a result whose runs were edited and summary
    kept: the table rule fails and shows the one line (Snakemake's error block around it, no
    Python traceback).  Every result records the current code hash, so no cell job is planned
    (an unreadable file would be recomputed by the cell rule instead)."""
    from gdir.cell import code_hash

    for name in ("Snakefile", "workflow", "gdir"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__", ".locks"))
        else:
            shutil.copy2(src, tmp_path / name)
    shutil.copytree(ROOT / "paper_tables" / "published", tmp_path / "paper_tables" / "published")
    for _, cell in ex.table_rows(27):
        doc = write_result(tmp_path / "results", cell, 100, 1, 5, 10.0, 10, 10)
        doc["provenance"]["code_hash"] = code_hash(cell)
        if cell.id == CID:
            doc["runs_detail"][5]["steps"] += 3  # summary kept
        result_path(tmp_path / "results", cell.id).write_text(json.dumps(doc))
    path = result_path(tmp_path / "results", CID)
    run_env = {**os.environ, "PYTHONPATH": str(tmp_path), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    proc = subprocess.run(
        [SNAKEMAKE, "-c1", "paper_tables/table_27.md"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=run_env,
        timeout=300,
        check=False,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out
    assert "Traceback" not in out
    assert "rule cell:" not in out
    rel = path.relative_to(tmp_path)
    lines = [ln for ln in out.splitlines() if ln.startswith("gdir: error: ")]
    assert len(lines) == 1, out
    assert lines[0].startswith(f"gdir: error: {rel}: field 'summary.steps_"), out
    assert not (tmp_path / "paper_tables" / "table_27.md").exists()


# --- messages pinned to the character; the file as written ---------------------------------------

#: (edit, the whole message after "<path>: "), written out by hand.  ``_short`` prints a string
#: with ``repr`` and anything else as JSON, whole up to 40 characters, else 37 and "...".
EXACT_MESSAGES = [
    (_set("cell.trial", "0"), "field 'cell.trial': expected an integer >= 0, got str '0'"),
    (_set("cell.env", ""), "field 'cell.env': expected a string, got str ''"),
    (_set("cell.agent", ""), "field 'cell.agent': expected a string, got str ''"),
    (_set("cell.agent", 3), "field 'cell.agent': expected a string, got int 3"),
    (_set("cell.id", None), "field 'cell.id': expected a string, got null null"),
    (_set("runs_detail", {}), "field 'runs_detail': expected a list, got dict {}"),
    (
        _set("runs_detail.0.memory", [1]),
        "field 'runs_detail[0].memory': expected an integer >= 0 or null, got list [1]",
    ),
    (_set("schema", KeyError), "field 'schema': missing (schema None, expected 1)"),
    (_set("schema", "1"), "field 'schema': schema '1', expected 1"),
    (lambda doc: [doc], "field 'schema': the document is a JSON list, not an object"),
    (_set("cell", KeyError), "field 'cell': missing"),
    (_set("cell", "x"), "field 'cell': expected an object, got str 'x'"),
    (_set("cell.replay", None), "field 'cell.replay': expected true or false, got null null"),
    (_set("cell.runs", 0), "field 'cell.runs': expected an integer >= 1, got int 0"),
    (_set("cell.runs", 99), "field 'cell.runs': 99 but runs_detail has 100 runs"),
    (
        lambda doc: committed(OTHER),
        "field 'cell.id': holds cell 'nim-11/explore-count/replay/trial-0', "
        "expected 'nim-11/explore-count-gdir/replay/trial-0' (from its path)",
    ),
    (
        _set("cell.trial", 3),
        "field 'cell.id': 'nim-11/explore-count-gdir/replay/trial-0' disagrees with "
        "cell.env/agent/replay/trial ('nim-11/explore-count-gdir/replay/trial-3')",
    ),
    (
        _set("cell.replay", False),
        "field 'cell.id': 'nim-11/explore-count-gdir/replay/trial-0' disagrees with "
        "cell.env/agent/replay/trial ('nim-11/explore-count-gdir/no-replay/trial-0')",
    ),
    (_set("fidelity", ""), "field 'fidelity': expected a fidelity name, got str ''"),
    (_set("summary.bonus", 1), "field 'summary.bonus': not a summary key"),
    (_set("summary.steps_avg", KeyError), "field 'summary.steps_avg': missing"),
    (_set("runs_detail.7", 3), "field 'runs_detail[7]': expected an object, got int"),
    (_set("runs_detail.2.draws", -1), "field 'runs_detail[2].draws': expected an integer >= 0, got int -1"),
    (_set("runs_detail.2.steps", True), "field 'runs_detail[2].steps': expected an integer >= 0, got bool true"),
    (_set("provenance", 1), "field 'provenance': expected an object, got int 1"),
    (
        _set("provenance.code_hash", "0123456789ABCDEF"),
        "field 'provenance.code_hash': expected 16 hex digits, got str '0123456789ABCDEF'",
    ),
    (
        _set("provenance.code_hash", "0123456789abcdeX"),
        "field 'provenance.code_hash': expected 16 hex digits, got str '0123456789abcdeX'",
    ),
    (
        _set("provenance.code_hash", "0123456789abcde"),
        "field 'provenance.code_hash': expected 16 hex digits, got str '0123456789abcde'",
    ),
    # repr of 38 x's is exactly 40 characters: printed whole
    (_set("cell.trial", "x" * 38), "field 'cell.trial': expected an integer >= 0, got str '" + "x" * 38 + "'"),
    # 41 characters: the first 37 and "..."
    (_set("cell.trial", "x" * 39), "field 'cell.trial': expected an integer >= 0, got str '" + "x" * 36 + "..."),
]


@pytest.mark.parametrize(("edit", "message"), EXACT_MESSAGES, ids=[m[:40] for _, m in EXACT_MESSAGES])
def test_fault_message_to_the_character(tmp_path, edit, message):
    path = tmp_path / "r.json"
    path.write_text(json.dumps(edit(committed())))
    with pytest.raises(ResultError) as info:
        load_result(path, CID)
    assert str(info.value) == f"{path}: {message}"


def test_write_json_atomic_writes_indent_1_and_a_final_newline(tmp_path):
    from gdir.results import write_json_atomic

    path = tmp_path / "a.json"
    write_json_atomic(path, {"b": [1, 2], "a": {"c": None}})
    assert path.read_text() == '{\n "b": [\n  1,\n  2\n ],\n "a": {\n  "c": null\n }\n}\n'


def test_write_json_atomic_temp_file_is_hidden_and_ends_in_tmp(tmp_path, monkeypatch):
    """``.gitignore`` ignores ``results*/**/.*.tmp``: the temporary file must match it."""
    import gdir.results as results

    seen = []
    real = os.replace

    def spy(src, dst):
        seen.append((Path(src), Path(dst)))
        return real(src, dst)

    monkeypatch.setattr(results.os, "replace", spy)
    results.write_json_atomic(tmp_path / "trial-3.json", {"x": 1})
    ((src, dst),) = seen
    assert dst == tmp_path / "trial-3.json" and src.parent == tmp_path
    assert src.name.startswith(".trial-3.json.") and src.name.endswith(".tmp")


def test_unreadable_and_budget_messages_to_the_character(tmp_path):
    missing = tmp_path / "absent.json"
    with pytest.raises(ResultError) as info:
        load_result(missing)
    assert str(info.value) == f"{missing}: cannot read (No such file or directory)"
    cell = ex.parse_cell("cartpole-50/ppo-discrete/no-replay/trial-4")
    records = [{"solved": False, "steps": 50, "memory": None}] * 3
    doc = result_doc(cell, records, runs=100)
    doc["summary"]["runs_budget"] = 2
    doc["provenance"] = {"code_hash": "0123456789abcdef"}
    path = tmp_path / "set.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultError) as info:
        load_result(path, cell.id)
    assert str(info.value) == f"{path}: field 'summary.runs_budget': 2, but 3 runs of a cell of 100"


@pytest.mark.parametrize(("field", "low"), [("steps", 0), ("memory", 0), ("draws", 0)])
def test_record_field_boundaries(tmp_path, field, low):
    """Run 0 of the committed cell set to ``low`` (summary recomputed) loads; ``low - 1`` does not."""
    doc = committed()
    run = 0
    doc["runs_detail"][run][field] = low
    doc["summary"] = summarise(doc["runs_detail"])
    path = tmp_path / "r.json"
    path.write_text(json.dumps(doc))
    assert load_result(path, CID)["runs_detail"][run][field] == low
    doc["runs_detail"][run][field] = low - 1
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultError, match=rf"field 'runs_detail\[{run}\]\.{field}': expected an integer >= 0"):
        load_result(path, CID)


def test_smallest_budget_and_cell(tmp_path):
    """One run of a cell of one run loads; a budget or a cell of 0 runs does not."""
    cell = ex.parse_cell("cartpole-50/ppo-discrete/no-replay/trial-4")
    doc = result_doc(cell, [{"solved": True, "steps": 50, "memory": None}], runs=1)
    doc["summary"]["runs_budget"] = 1
    doc["provenance"] = {"code_hash": "0123456789abcdef"}
    path = tmp_path / "set.json"
    path.write_text(json.dumps(doc))
    assert load_result(path, cell.id)["summary"]["runs_budget"] == 1
    doc["summary"]["runs_budget"] = 0
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultError) as info:
        load_result(path, cell.id)
    assert str(info.value) == f"{path}: field 'summary.runs_budget': expected an integer >= 1, got int 0"


def test_write_json_atomic_syncs_before_the_rename(tmp_path, monkeypatch):
    """Data reach the disk before the rename makes them the result (a power cut never leaves
    an empty file under the result's name)."""
    import gdir.results as results

    events = []
    real_fsync, real_replace = os.fsync, os.replace
    # at the fsync, the whole text has left Python's buffer: the file already has its final size
    monkeypatch.setattr(results.os, "fsync", lambda fd: (events.append(os.fstat(fd).st_size), real_fsync(fd)))
    monkeypatch.setattr(results.os, "replace", lambda s, d: (events.append("replace"), real_replace(s, d)))
    results.write_json_atomic(tmp_path / "r.json", {"x": 1})
    assert (tmp_path / "r.json").read_text() == '{\n "x": 1\n}\n'
    assert events == [12, "replace"]  # len of the text above


def test_load_result_takes_a_string_path(tmp_path):
    path = tmp_path / "r.json"
    path.write_text(json.dumps(committed()))
    assert load_result(str(path), CID) == committed()


def test_summary_and_json_messages_to_the_character(tmp_path):
    """Table 27 (published): Nim 11 Explore-Count GDIR solves 100/100, first in run 1."""
    doc = committed()
    doc["summary"]["first_solve_run"] = 2
    path = tmp_path / "r.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultError) as info:
        load_result(path, CID)
    assert str(info.value) == f"{path}: field 'summary.first_solve_run': 2 but runs_detail gives 1"
    path.write_text("")
    with pytest.raises(ResultError) as info:
        load_result(path, CID)
    assert str(info.value) == f"{path}: not a readable result JSON (Expecting value: line 1 column 1 (char 0))"
    path.write_bytes(b'{"a": "\xe9"}')  # byte 7 is not UTF-8
    with pytest.raises(ResultError) as info:
        load_result(path, CID)
    assert str(info.value) == f"{path}: not a readable result JSON (not UTF-8 at byte 7)"
