"""The claims audit: every claim predicate on small synthetic frames (one true, one false case).

Each frame holds exactly the cells the claim reads (``claim_cells``), filled by a hand-written
function ``fill(env, agent, replay) -> make_row keyword arguments``; PPO cells get 10 identical
sets, random-range cells 10 identical trials.  The expected verdict is written beside each case.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO, require_file

from gdir import claims as cl
from gdir.claims import CONTINUOUS, EC, ECG, GE, GEC, GECG, GEG, PPO, make_row, to_frame

PAPER = REPO.parent / "shared" / "paper" / "gdir-paper.txt"

PUB = cl.published_frame()


def S(first, n=100, mn=10.0, mx=20.0, mem=50):
    """Solved: first solve run, solve count, min/max steps, first-solve memory."""
    return {"first_solve_run": first, "solve_count": n, "steps_min": mn, "steps_max": mx, "memory": mem}


U = {"first_solve_run": None, "solve_count": 0}


def synth(claim_fn, fill):
    c = next(c for c in cl.CLAIMS if c.func is claim_fn)
    rows = []
    for env, agent, replay in sorted(cl.claim_cells(c, PUB)):
        reps = 10 if (cl.is_ppo(agent) or cl.is_random_range(agent)) else 1
        for k in range(reps):
            rows.append(make_row(env, agent, replay, k, **fill(env, agent, replay)))
    return to_frame(rows)


def gdir(a):
    return a.endswith("-gdir")


def size(e):
    return int(e.split("-")[-1].rstrip("r"))


def rng(a):
    return int(a.rsplit("-", 1)[1])


LEADERS = {
    ("cartpole-50", GECG),
    ("cartpole-175", GEG),
    ("cartpole-100", GEG),
    ("cartpole-100", GECG),
    ("mountaincar", ECG),
}
UNW_BEST = {"td-test", GEC, GECG, EC, ECG}

CASES = [
    # (claim, fill that makes it hold, fill that makes it fail)
    (
        cl.abstract_gdir_faster,
        lambda e, a, r: S(3) if gdir(a) else S(5),
        lambda e, a, r: S(6) if (e, a) == ("cartpole-50", ECG) else (S(3) if gdir(a) else S(5)),
    ),
    (
        cl.abstract_faster_than_ppo,
        lambda e, a, r: S(10) if a in PPO else S(2),
        lambda e, a, r: S(1) if a in PPO and e == "mountaincar" else (S(10) if a in PPO else S(2)),
    ),
    (
        cl.ec_gdir_first_solve_1_or_2,
        lambda e, a, r: S(10 if e == "hanoi-7" else 2),
        lambda e, a, r: S(10 if e == "hanoi-7" else 3 if e == "nim-21" else 2),
    ),
    (
        cl.ec_gdir_best_first_solve,
        lambda e, a, r: S(1) if a == ECG else S(3),
        lambda e, a, r: S(1) if (a == ECG and e != "hanoi-7") or (e, a) == ("hanoi-7", "td-test") else S(3),
    ),
    (
        cl.gec_gdir_all_but_hanoi7,
        lambda e, a, r: U if e == "hanoi-7" else S(1),
        lambda e, a, r: S(1),
    ),
    (
        cl.count_without_gdir_more_runs,
        lambda e, a, r: S(1) if gdir(a) else S(2),
        lambda e, a, r: S(1) if (e, a) == ("nim-11", EC) else (S(2) if gdir(a) else S(3)),
    ),
    (
        cl.baselines_fail_complex,
        lambda e, a, r: U,
        lambda e, a, r: S(5) if a == GE else U,
    ),
    (
        cl.ec_gdir_min_steps_walled_nim,
        lambda e, a, r: S(1, mn=10) if a == ECG else S(1, mn=20),
        lambda e, a, r: S(1, mn=5) if (e, a) == ("walled-maze-10", "random") else S(1, mn=10 if a == ECG else 20),
    ),
    (
        cl.td_min_steps_unwalled,
        lambda e, a, r: S(1, mn=18) if a == "td-test" else S(1, mn=20),
        lambda e, a, r: S(1, mn=10) if (e, a) == ("unwalled-maze-20", ECG) else S(1, mn=18 if a == "td-test" else 20),
    ),
    (
        cl.go_variants_higher_min_steps,
        lambda e, a, r: S(1, mn=30) if a.startswith("go-") else S(1, mn=20),
        lambda e, a, r: S(1, mn=20),
    ),
    (
        cl.gec_mitigates_go,
        lambda e, a, r: S(1) if a in (GEC, GECG) else U,
        lambda e, a, r: S(1),
    ),
    (
        cl.cp50_gec_gdir_best,
        lambda e, a, r: S(3) if a == GECG else S(5),
        lambda e, a, r: S(4) if a == GECG else S(5),
    ),
    (
        cl.cp175_ge_gdir_best,
        lambda e, a, r: S(20) if a == GEG else (S(50) if a in PPO else U),
        lambda e, a, r: S(20) if a == GEG else (S(10) if a in PPO else U),
    ),
    (
        cl.cp100_both_6,
        lambda e, a, r: S(6) if a in (GEG, GECG) else S(10),
        lambda e, a, r: S(6) if a == GEG else (S(7) if a == GECG else S(10)),
    ),
    (
        cl.mc_ec_gdir_best,
        lambda e, a, r: S(7) if a == ECG else (S(40) if a in PPO else U),
        lambda e, a, r: S(3) if a == ECG else (S(40) if a in PPO else U),  # Table 37's 3, not 7
    ),
    (
        cl.leaders_faster_than_ppo,
        lambda e, a, r: S(50) if a in PPO else S(5),
        lambda e, a, r: S(2) if a in PPO else S(5),
    ),
    (
        cl.non_gdir_fail_cp175_mc,
        lambda e, a, r: S(50) if a in PPO else U,
        lambda e, a, r: U,
    ),
    (
        cl.cp175r_go_beat_ppo,
        lambda e, a, r: S(60) if a in PPO else S(20),
        lambda e, a, r: S(60) if a in PPO else S(70 if a == GE else 20),
    ),
    (
        cl.mcr_ge_gdir_beats_ppo,
        lambda e, a, r: S(3) if a in PPO else S(2),
        lambda e, a, r: S(3),
    ),
    (
        cl.ppo_discretized_better,
        lambda e, a, r: S(3) if a == "ppo-discrete" else S(6),
        lambda e, a, r: S(10 if e == "cartpole-175" else 3) if a == "ppo-discrete" else S(6),
    ),
    (
        cl.random_range_solve_rate,
        lambda e, a, r: S(1, n=100 - rng(a)),
        lambda e, a, r: S(1, n=100 if rng(a) == 10 else 100 - rng(a)),
    ),
    (
        cl.random_range_first_solve,
        lambda e, a, r: S(rng(a)),
        lambda e, a, r: S(5),
    ),
    (
        cl.random_range_memory,
        lambda e, a, r: S(1, mem=1000 * rng(a)),
        lambda e, a, r: S(1, mem=1000),
    ),
    (
        cl.random_range_lower_min_steps,
        lambda e, a, r: S(1, mn=1424) if a == ECG else S(5, mn=600),
        lambda e, a, r: S(1, mn=1424) if a == ECG else S(5, mn=2000 if a.endswith("-5") else 600),
    ),
    (
        cl.gdir_calibrated_faster,
        lambda e, a, r: S(1) if a in (ECG, EC) else S(3),
        lambda e, a, r: S(2) if a == ECG else S(1) if a == EC else S(3),
    ),
    (
        cl.replay_no_effect_first_solve,
        lambda e, a, r: S(1, mem=50),
        lambda e, a, r: S(1, mem=60 if (e, a, r) == ("walled-maze-10", GEC, False) else 50),
    ),
    (
        cl.no_replay_lower_rate_higher_max,
        lambda e, a, r: S(1, n=100, mx=100) if r else S(1, n=50, mx=200),
        lambda e, a, r: S(1, n=100, mx=100) if r else S(1, n=100 if a == GEC else 50, mx=200),
    ),
    (
        cl.no_replay_shorter_solution,
        lambda e, a, r: S(1, n=100, mn=50, mx=100) if r else S(1, n=50, mn=40, mx=200),
        lambda e, a, r: S(1, n=100, mn=50, mx=100) if r else S(1, n=50, mn=60, mx=200),
    ),
    (
        cl.no_replay_shortest_path,
        lambda e, a, r: S(1, mn=2 * (size(e) - 1) + (0 if a == EC else 4)),
        lambda e, a, r: S(1, mn=2 * (size(e) - 1) + (2 if e == "unwalled-maze-20" else 0)),
    ),
    (
        cl.gdir_significantly_faster,
        lambda e, a, r: S(3) if gdir(a) else S(5),
        lambda e, a, r: S(3),
    ),
    (
        cl.count_faster_than_td_q,
        lambda e, a, r: S(1) if a in (GEC, EC) else U,
        lambda e, a, r: S(1),
    ),
    (
        cl.count_gdir_faster_than_ppo_everywhere,
        lambda e, a, r: S(10) if a in PPO else S(2),
        lambda e, a, r: S(2 if e == "mountaincar-repeat" else 10) if a in PPO else S(2),
    ),
    (
        cl.unwalled_best_agents,
        lambda e, a, r: S(1) if a in UNW_BEST else S(5),
        lambda e, a, r: S(2) if (e, a) == ("unwalled-maze-20", GEC) else (S(1) if a in UNW_BEST else S(5)),
    ),
    (
        cl.walled_best_agents,
        lambda e, a, r: S(1) if a in (GEC, GECG, EC, ECG) else U,
        lambda e, a, r: S(1) if a in (GECG, EC, ECG) else U,
    ),
    (
        cl.hanoi7_only_ec,
        lambda e, a, r: S(5) if a in (EC, ECG) else U,
        lambda e, a, r: S(5) if a in (EC, ECG) else (S(50) if a == "random" else U),
    ),
    (
        cl.nim1001_count_variants,
        lambda e, a, r: S(2) if a in (GEC, GECG, EC, ECG) else U,
        lambda e, a, r: S(2) if a in (GEC, GECG, EC, ECG) else (S(1) if a == GE else U),
    ),
    (
        cl.cartpole_fewer_solvers,
        lambda e, a, r: S(1) if cl.TABLE1_AGENTS.index(a) < {50: 11, 100: 6, 175: 2}[size(e)] else U,
        lambda e, a, r: S(1),
    ),
    (
        cl.cartpole_gdir_except_ec,
        lambda e, a, r: (S(5) if gdir(a) else S(3)) if a.startswith("explore") else (S(3) if gdir(a) else S(5)),
        lambda e, a, r: S(3),
    ),
    (
        cl.cartpole_repeated_states_help,
        lambda e, a, r: S(3, n=80) if e.endswith("r") else S(5, n=50),
        lambda e, a, r: S(5, n=50) if e.endswith("r") else S(3, n=80),
    ),
    (
        cl.ppo_cartpole_harder,
        lambda e, a, r: S(size(e) // 10),
        lambda e, a, r: S(5),
    ),
    (
        cl.mc_only_ec_gdir,
        lambda e, a, r: S(3) if a == ECG else U,
        lambda e, a, r: S(3) if a in (ECG, EC) else U,
    ),
    (
        cl.mcr_all_gdir_solve,
        lambda e, a, r: {GEG: S(2), GECG: S(5), ECG: S(3)}.get(a, U),
        lambda e, a, r: {GEG: S(2), ECG: S(3)}.get(a, U),
    ),
    (
        cl.count_most_effective_discrete,
        lambda e, a, r: U if e in CONTINUOUS else S(1),
        lambda e, a, r: S(1),
    ),
]


def test_every_claim_has_cases_and_complete_fields():
    assert len(cl.CLAIMS) >= 20
    assert {c.func for c in cl.CLAIMS} == {fn for fn, _, _ in CASES}
    for c in cl.CLAIMS:
        assert c.quote and c.where and c.strict and c.ambiguity, c.name


def test_quotes_are_verbatim():
    """Every quote occurs verbatim (up to line breaks) in the paper; under CI=true a missing
    paper fails this test instead of skipping it."""
    paper = require_file(PAPER, "the paper's text")
    text = " ".join(paper.read_text().split())
    for c in cl.CLAIMS:
        assert c.quote in text, f"{c.id}: {c.quote[:60]}"


@pytest.mark.parametrize(("fn", "true_fill", "false_fill"), CASES, ids=[fn.__name__ for fn, _, _ in CASES])
def test_claim_true_and_false(fn, true_fill, false_fill):
    assert fn(synth(fn, true_fill)).status == "holds", fn(synth(fn, true_fill)).text()
    assert fn(synth(fn, false_fill)).status == "fails", fn(synth(fn, false_fill)).text()


def test_missing_cell_is_na():
    f = synth(cl.hanoi7_only_ec, lambda e, a, r: U)
    v = cl.hanoi7_only_ec(f[f["agent"] != "random"])
    assert v.status == "n/a" and "random" in v.numbers["missing"]


def test_published_frame_maps_the_appendix_tables():
    v = cl.View(PUB)
    assert v.first("walled-maze-100", ECG) == 1 and v.stat("walled-maze-100", ECG, "steps_min") == 1424
    assert v.solve_count("walled-maze-100", EC, False) == 32  # Table 19 (Table 5: Explore-Count*)
    assert v.first("mountaincar", ECG) == 3  # Table 37 (Table 3 prints 7: a ledgered contradiction)
    assert v.first("cartpole-100", "ppo-discrete") == pytest.approx(39.7)  # Table 36 average
    assert v.first("walled-maze-100", "explore-count-random-50") == pytest.approx(96.2)  # Table 24 Avg
    assert v.stat("walled-maze-100", "explore-count-random-5", "steps_min") == pytest.approx(557.2)  # Table 21


def test_poi_matches_rliable_and_a_hand_value():
    from rliable import metrics

    x = np.array([[3.0, 1.0], [2.0, 1.0], [5.0, 0.0]])
    y = np.array([[1.0, 1.0], [2.0, 2.0], [4.0, 1.0]])
    # task 0: x>y in 6 of 9 pairs, 1 tie -> 6.5/9; task 1: x>y in none, 4 ties -> 2/9
    assert cl.poi(x, y) == pytest.approx((6.5 / 9 + 2 / 9) / 2)
    assert cl.poi(x, y) == pytest.approx(metrics.probability_of_improvement(x, y))
    p, lo, hi = cl.probability_of_improvement_ci(x, y, reps=200)
    assert lo <= p <= hi and p == pytest.approx(cl.poi(x, y))


def test_seed_view_uses_trial_k_and_seed_invariant_cells():
    rows = [
        make_row("hanoi-7", EC, True, 0, first_solve_run=17),
        make_row("hanoi-7", EC, True, 1, first_solve_run=30),
        make_row("hanoi-7", ECG, True, 0, first_solve_run=10, seed_invariant=True),
        make_row("hanoi-7", GEC, True, 0, first_solve_run=None),  # draws, no trial 1: missing
    ]
    view, varied = cl.seed_view(to_frame(rows), 1)
    v = cl.View(view)
    assert v.first("hanoi-7", EC) == 30 and v.first("hanoi-7", ECG) == 10
    assert varied == {("hanoi-7", EC, True)}
    with pytest.raises(cl.Missing):
        v.get("hanoi-7", GEC)


def test_instance_view_varies_only_instanced_environments():
    rows = [
        make_row("unwalled-maze-10", ECG, True, 0, 1, first_solve_run=1),
        make_row("unwalled-maze-10", ECG, True, 0, 2, first_solve_run=4),
        make_row("walled-maze-10", ECG, True, 0, 1, first_solve_run=1),
    ]
    view, varied = cl.instance_view(to_frame(rows), 2)
    v = cl.View(view)
    assert v.first("unwalled-maze-10", ECG) == 4 and v.first("walled-maze-10", ECG) == 1
    assert varied == {("unwalled-maze-10", ECG, True)}


def test_across_counts_only_views_that_change_a_cell_read():
    fill = lambda e, a, r: S(5) if a in (EC, ECG) else U  # noqa: E731
    base = synth(cl.hanoi7_only_ec, fill)
    extra = to_frame([make_row("hanoi-7", "random", False, 1, first_solve_run=40)])
    frame = __import__("pandas").concat([base, extra], ignore_index=True)
    frame.loc[frame["trial"] == 0, "seed_invariant"] = True
    views = []
    for k in cl.seed_trials(frame):
        rows, varied = cl.seed_view(frame, k)
        views.append((f"trial {k}", cl.View(rows, f"trial {k}", frozenset(varied))))
    c = next(c for c in cl.CLAIMS if c.func is cl.hanoi7_only_ec)
    out = cl._across(c, views)
    assert out["counts"] == {"holds": 0, "fails": 1, "n/a": 0} and out["failing"] == ["trial 1"]


def test_render_lists_every_claim():
    text = cl.render(cl.audit(PUB, PUB.iloc[0:0], PUB, reps=10))
    for c in cl.CLAIMS:
        assert f"## {c.id}" in text and c.quote in text
    assert "| published | " in text


def test_render_is_deterministic():
    some = [c for c in cl.CLAIMS if c.name in ("ppo_discretized_better", "random_range_solve_rate")]
    t1 = cl.render(cl.audit(PUB, PUB.iloc[0:0], PUB, reps=100, claims=some))
    t2 = cl.render(cl.audit(PUB, PUB.iloc[0:0], PUB, reps=100, claims=some))
    assert t1 == t2 and "PoI" in t1


def test_clean_cells_are_go_explore_variants_only():
    ids = cl.clean_cell_ids()
    assert ids == sorted(ids) and len(ids) == len(set(ids))
    assert all(i.split("/")[1] not in cl.TABULAR_AGENTS + cl.PPO_AGENTS for i in ids)
    assert "walled-maze-100/explore-count-random-50/replay/trial-9" in ids
    assert "hanoi-7/explore-count/replay/trial-0" in ids


# --- missing data, duplicates, the atomic write (issue 16 item 5) ------------------------------


@pytest.mark.parametrize("which", ["--results", "--clean"])
def test_missing_results_folder_is_a_one_line_error(tmp_path, capsys, which):
    out = tmp_path / "claims.md"
    args = ["--results", "results", "--clean", "results-clean-r100", "--out", str(out)]
    args[args.index(which) + 1] = str(tmp_path / "nowhere")
    assert cl.main(args) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(tmp_path / "nowhere") in err and "missing" in err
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
