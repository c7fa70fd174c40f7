"""Fidelity: the authors' behaviour (``paper``) or the algorithm as the text describes it (``clean``).

Every quirk of ``reference-semantics.md`` has a name here.  ``paper`` switches all of them on,
``clean`` all of them off; ``paper-without:NAME`` switches one off to measure its effect.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

QUIRKS: dict[str, str] = {
    "go_excludes_solved": "Go phase skips archive entries whose extrinsic reward is 1 "
    "(Algorithm 2 considers every entry).",
    "replay_only_after_solve": "Hippocampal replay runs only right after a run that solved "
    "(the text: after every run once a solving entry exists).",
    "preplay_one_behind": "Pre-play calls the agent with the action list one action behind.",
    "replay_shared_lists": "The replay pass sees the complete state history and action list "
    "(pre-play kept appending to the same list objects).",
    "explore_score_ignores_selected": "Explore-phase scores take the selection count as 0 "
    "(Algorithm 1 scores the next entry with all its counts).",
    "visit_before_done_check": "The visit count is updated before the done check (Algorithm 1 checks done first).",
    "stored_next_intrinsic": "The best next intrinsic value is read from the stored entries "
    "(Algorithm 1 takes the fresh GDIR of each next state).",
    "explore_count_inloop_intrinsic": "Explore-Count writes the current entry's intrinsic value "
    "inside the action loop (Algorithm 1 writes it after the loop).",
    "random_intrinsic_coordinates": "The random-intrinsic trials are coordinates of one stream of "
    "10 draws per evaluation, not independent seeds.",
}


@dataclass(frozen=True)
class Fidelity:
    """Which of the authors' quirks are on (True = behave as the notebooks did)."""

    go_excludes_solved: bool = True
    replay_only_after_solve: bool = True
    preplay_one_behind: bool = True
    replay_shared_lists: bool = True
    explore_score_ignores_selected: bool = True
    visit_before_done_check: bool = True
    stored_next_intrinsic: bool = True
    explore_count_inloop_intrinsic: bool = True
    random_intrinsic_coordinates: bool = True

    @property
    def name(self) -> str:
        off = [f.name for f in fields(self) if not getattr(self, f.name)]
        if not off:
            return "paper"
        if len(off) == len(QUIRKS):
            return "clean"
        return "paper-without:" + ",".join(off)

    @classmethod
    def parse(cls, text: str) -> Fidelity:
        """``paper``, ``clean`` or ``paper-without:q1,q2``."""
        if text == "paper":
            return cls()
        if text == "clean":
            return cls(**{q: False for q in QUIRKS})
        prefix = "paper-without:"
        if text.startswith(prefix):
            names = [n for n in text[len(prefix) :].split(",") if n]
            bad = [n for n in names if n not in QUIRKS]
            if bad or not names:
                raise ValueError(f"unknown quirk {','.join(bad) or '(none)'!s}; valid quirks: {', '.join(QUIRKS)}")
            return replace(cls(), **{n: False for n in names})
        raise ValueError(f"unknown fidelity {text!r}; valid: paper, clean, paper-without:QUIRK[,QUIRK]")


PAPER = Fidelity()
CLEAN = Fidelity.parse("clean")
