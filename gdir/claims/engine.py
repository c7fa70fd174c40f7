"""The grading rule and the registry of claims.

A claim is a predicate over a :class:`~gdir.claims.views.View`, declared with :func:`claim`
under a stable id (``C07``) with its quote, section and reading as explicit arguments.  The
predicate returns one or more :class:`Part`: the sentence's statement(s), each a quantifier
over :class:`Item` (an environment, a pair of agents, a step of a sequence), each item graded
*for* (the sentence's relation holds, strictly: a tie is never a win), *tie*, *against*, or
*forced*: an item the environment decides whatever the agents do (both at the breadth-first
optimum, both first solving in run 1, both solving every run, both at the line Nim's
perfect-play opponent forces).  A forced item is uninformative: counted and shown apart, never
an exception, and a shared best at a forced value is not a failure of "the best".

The grading rule (:func:`grade`), the same for every claim, over the informative items:

- the quantifier's threshold: ``all`` (a strict universal: "only", "all", "every", "never",
  "always", "the best", a definite statement about named cells): every item for; ``effect``
  (a generic statement of an effect: "GDIR helps", "replay leads to"): every item for;
  ``most`` ("most", "often"): more than half of the items for (a tie is not for); ``trend``
  ("generally", "tend to", "in general", "overall" over unnamed environments): more items for
  than against, ties set aside and counted; ``some`` ("can", "may", "could", "some"): at least
  one item for;
- **holds**: the threshold is met;
- **holds, ties only**: not met, but no item is against: only ties stand in its way;
- **holds with counterexamples**: not met, some items against, but more for than against; never
  for a strict universal, which one real counterexample refutes;
- **fails**: as many items against as for, or more; a strict universal with an item against;
  a statement whose every item is forced (nothing decides it);
- **not checkable**: a cell the claim reads is not in the view (the view names it).

"Holds with exceptions" is split in two because the two are different findings: ties only say
the data cannot separate the agents where the sentence says one is better; a counterexample says
the data separate them the other way.

A claim's verdict is the worst of its parts'.  A lenient reading, where the text invites one,
is a second predicate with its own verdict, shown beside the headline, never instead of it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

# The views know nothing of the grading: the engine reads them, never the other way round.
from gdir.claims.views import BUDGET, Missing, View, _true  # noqa: F401 (re-exported)

FOR, TIE, AGAINST, FORCED = "for", "tie", "against", "forced"
OUTCOMES = (FOR, TIE, AGAINST, FORCED)
ALL, EFFECT, MOST, TREND, SOME = "all", "effect", "most", "trend", "some"
QUANTIFIERS = (ALL, EFFECT, MOST, TREND, SOME)
HOLDS, TIES, EXCEPTIONS, FAILS, NA = (
    "holds",
    "holds, ties only",
    "holds with counterexamples",
    "fails",
    "not checkable",
)
#: Verdicts from best to worst (a claim's verdict is its worst part's).
ORDER = (HOLDS, TIES, EXCEPTIONS, FAILS, NA)
#: The threshold of each quantifier, in words (rendered with the rule).
THRESHOLDS = {
    ALL: "every item for, and one item against refutes it",
    EFFECT: "every item for",
    MOST: "more than half of all items for (a tie is not for)",
    TREND: "more items for than against (ties set aside, and counted)",
    SOME: "at least one item for",
}

_ID = re.compile(r"C\d{2,3}")
#: The values the environment forces on every agent (``compare(..., forced=...)``): no agent
#: first solves before run 1, none solves more than every run.
FIRST_FLOOR = (1.0, "run 1 is the floor")
SOLVE_CEILING = (float(BUDGET), "every run solved is the ceiling")


def grade(quantifier: str, n_for: int, n_tie: int, n_against: int) -> str:
    """The verdict of one part from its informative items (forced ones set aside): its
    quantifier's threshold, else ties only, else the balance of for and against."""
    n = n_for + n_tie + n_against
    if quantifier in (ALL, EFFECT):
        met = n > 0 and n_for == n
    elif quantifier == MOST:
        met = n_for > n / 2
    elif quantifier == TREND:
        met = n_for > n_against
    elif quantifier == SOME:
        met = n_for >= 1
    else:
        raise ValueError(f"quantifier {quantifier!r}; valid: {', '.join(QUANTIFIERS)}")
    if met:
        return HOLDS
    if n_for <= n_against or (quantifier == ALL and n_against):
        return FAILS
    return TIES if n_against == 0 else EXCEPTIONS


@dataclass(frozen=True)
class Item:
    """One thing a statement quantifies over, graded for / tie / against / forced."""

    label: str
    """What is compared, in words: ``walled-maze-10: Explore-Count GDIR vs Explore-Count``."""
    outcome: str
    detail: str = ""
    """The deciding numbers: ``34 vs 42``."""
    why: str = ""
    """For a forced item, what forces it: ``the breadth-first optimum``."""

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"item outcome {self.outcome!r}")
        if (self.outcome == FORCED) != bool(self.why):
            raise ValueError("a forced item, and only a forced item, names what forces it")

    def text(self) -> str:
        return f"{self.label} ({self.detail})" if self.detail else self.label

    def said(self) -> str:
        """The item with its outcome in words: ``hanoi-3: A vs B: tie at 9``, ``...: 21 vs 8, against``."""
        head, _, rest = self.detail.partition(";")
        a, sep, b = head.partition(" vs ")
        tail = f";{rest}" if rest else ""
        if self.outcome in (TIE, FORCED) and sep and a.strip() == b.strip():
            at = "both unsolved" if a.strip() == "-" else f"tie at {a.strip()}"
            why = f", {self.why}" if self.outcome == FORCED else ""
            return f"{self.label}: {at}{why}{tail}"
        if self.outcome == FORCED:
            return f"{self.label}: {self.detail}, {self.why}"
        word = {FOR: "for", TIE: "tie", AGAINST: "against"}[self.outcome]
        return f"{self.label}: {self.detail}, {word}" if self.detail else f"{self.label}: {word}"

    @property
    def key(self) -> str:
        """The label without the list of who is best (which may differ between views)."""
        return re.sub(r" \(([^()]|\([^()]*\))*\)$", "", self.label) if "the best other" in self.label else self.label


@dataclass(frozen=True)
class Part:
    """A statement of the sentence: a quantifier over items."""

    what: str
    quantifier: str
    items: tuple[Item, ...]
    note: str = ""
    """Numbers that do not decide but explain (the largest gap, a test's p value)."""

    def __post_init__(self) -> None:
        if self.quantifier not in QUANTIFIERS:
            raise ValueError(f"quantifier {self.quantifier!r}; valid: {', '.join(QUANTIFIERS)}")

    def count(self, outcome: str) -> int:
        return sum(i.outcome == outcome for i in self.items)

    @property
    def counts(self) -> tuple[int, int, int]:
        """For, tie, against: the informative items."""
        return self.count(FOR), self.count(TIE), self.count(AGAINST)

    @property
    def status(self) -> str:
        return grade(self.quantifier, *self.counts)

    def exceptions(self) -> list[Item]:
        """Items against, then ties (for ``some``: none; the quantifier needs one item only).
        Forced items are never exceptions (:meth:`forced`)."""
        if self.quantifier == SOME:
            return []
        return [i for i in self.items if i.outcome == AGAINST] + [i for i in self.items if i.outcome == TIE]

    def forced(self) -> list[Item]:
        """The uninformative items: decided by the environment, not by the agents."""
        return [i for i in self.items if i.outcome == FORCED]

    def tally(self, short: bool = False) -> str:
        """``3 for, 1 tie, 0 against, 2 forced (all: ...)``; ``short``: the quantifier unexplained."""
        f, t, a = self.counts
        u = self.count(FORCED)
        forced = f", {u} forced" if u else ""
        rule = self.quantifier if short else f"{self.quantifier}: {THRESHOLDS[self.quantifier]}"
        return f"{f} for, {t} tie{'s' * (t != 1)}, {a} against{forced} ({rule})"


@dataclass(frozen=True)
class Verdict:
    status: str
    parts: tuple[Part, ...] = ()
    missing: str = ""
    numbers: dict = field(default_factory=dict)

    @classmethod
    def of(cls, parts: Part | Iterable[Part], numbers: dict | None = None) -> Verdict:
        parts = (parts,) if isinstance(parts, Part) else tuple(parts)
        if not parts:
            raise ValueError("a verdict needs at least one part")
        status = max((p.status for p in parts), key=ORDER.index)
        return cls(status, parts, numbers=numbers or {})

    def brief(self, limit: int = 3) -> str:
        """One line: the worst part's tally and its first exceptions."""
        if self.status == NA:
            return f"not checkable here: {self.missing}"
        worst = max(self.parts, key=lambda p: ORDER.index(p.status))
        exc = worst.exceptions()
        more = f" (+{len(exc) - limit} more)" if len(exc) > limit else ""
        tail = f"; exceptions: {'; '.join(i.said() for i in exc[:limit])}{more}" if exc else ""
        u = worst.count(FORCED)
        forced = f", {u} forced" if u else ""
        return f"{worst.what}: {worst.counts[0]} for, {worst.counts[1]} tie, {worst.counts[2]} against{forced}{tail}"


# --- items --------------------------------------------------------------------------------------


def _nan(x) -> bool:
    return x is None or (isinstance(x, float) and math.isnan(x))


def compare(
    label: str, a: float, b: float, lower_is_better: bool = True, fmt=None, forced: tuple | None = None
) -> Item:
    """``a`` better than ``b`` (strictly): for; equal: tie; worse: against.  NaN (unsolved, no
    value) is the worst value; two NaNs are a tie.  ``forced``: ``(value, why)``, the value the
    environment forces (the best any agent can reach): both at it is a forced item."""
    f = fmt or _fmt
    detail = f"{f(a)} vs {f(b)}"
    if _nan(a) and _nan(b):
        return Item(label, TIE, detail)
    if _nan(b):
        return Item(label, FOR, detail)
    if _nan(a):
        return Item(label, AGAINST, detail)
    if a == b:
        if forced is not None and forced[0] is not None and a == forced[0]:
            return Item(label, FORCED, detail, forced[1])
        return Item(label, TIE, detail)
    better = a < b if lower_is_better else a > b
    return Item(label, FOR if better else AGAINST, detail)


def check(label: str, ok: bool, detail: str = "") -> Item:
    """A yes/no item: for or against."""
    return Item(label, FOR if ok else AGAINST, detail)


# --- the registry -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Reading:
    """A lenient reading: its text and its predicate (View -> Part | parts)."""

    text: str
    func: Callable


@dataclass(frozen=True)
class Comparison:
    """X better than Y on ``metric`` over ``tasks`` (pairs of cell keys), for the rliable verdict."""

    label: str
    tasks: tuple  # ((x_key, y_key), ...), key = (env, agent, replay)
    metric: str = "first_solve_run_budget"
    lower_is_better: bool = True


@dataclass(frozen=True)
class Claim:
    id: str
    name: str
    section: str
    """The paper's section (a label of :data:`gdir.claims.paper.SECTIONS`)."""
    paragraph: str
    """The run-in heading of its paragraph (``First Solve``), or ``""``."""
    tables: tuple[int, ...]
    """The tables the claim reads."""
    quote: str
    reading: str
    """The strict reading: the plain meaning of the sentence, as a predicate."""
    notes: str
    """Where the sentence is vague, and what the reading chose."""
    func: Callable
    lenient: Reading | None = None
    compare: Callable | None = None
    order: int = 0
    beyond: Callable | None = None
    """The claim's predicate over the environments beyond the paper (View -> Part | [Part]), for
    a claim that is not about a specific environment of the paper; None: not applicable."""

    @property
    def where(self) -> str:
        head = f"Section {self.section}" if self.section[0].isdigit() else self.section
        tables = ""
        if self.tables:
            t = sorted(self.tables)
            tables = f" (Table{'s' * (len(t) > 1)} {_ranges(t)})"
        return head + (f", {self.paragraph}" if self.paragraph else "") + tables

    def evaluate(self, view, func: Callable | None = None) -> Verdict:
        """The verdict on ``view`` (a View or a frame); a missing cell: not checkable."""
        v = view if isinstance(view, View) else View(view)
        try:
            out = (func or self.func)(v)
        except Missing as exc:
            return Verdict(NA, missing=str(exc))
        return out if isinstance(out, Verdict) else Verdict.of(out)

    def __call__(self, view) -> Verdict:
        return self.evaluate(view)

    def evaluate_lenient(self, view) -> Verdict | None:
        return None if self.lenient is None else self.evaluate(view, self.lenient.func)

    def evaluate_beyond(self, view) -> Verdict | None:
        """The verdict over the new environments' view; not checkable when none of its items exists."""
        if self.beyond is None:
            return None
        v = self.evaluate(view, self.beyond)
        if v.status != NA and not any(p.items for p in v.parts):
            return Verdict(NA, missing="no cell it reads exists in the new environments")
        return v


def _ranges(nums: list[int]) -> str:
    out, start = [], None
    for i, n in enumerate(nums):
        if start is None:
            start = n
        if i + 1 == len(nums) or nums[i + 1] != n + 1:
            out.append(str(start) if start == n else f"{start}-{n}")
            start = None
    return ", ".join(out)


class ClaimError(ValueError):
    """A claim declared twice under one id, with an invalid id, section or empty field."""


class Registry:
    """Claims by id; :meth:`ordered` lists them in the paper's order (section, then declaration)."""

    def __init__(self) -> None:
        self._by_id: dict[str, Claim] = {}

    def add(self, c: Claim) -> Claim:
        if c.id in self._by_id:
            raise ClaimError(f"claim id {c.id} declared twice: {self._by_id[c.id].name} and {c.name}")
        self._by_id[c.id] = c
        return c

    def get(self, cid: str) -> Claim:
        return self._by_id[cid]

    def __contains__(self, cid: str) -> bool:
        return cid in self._by_id

    def __len__(self) -> int:
        return len(self._by_id)

    def ordered(self) -> list[Claim]:
        from gdir.claims.paper import SECTIONS

        return sorted(self._by_id.values(), key=lambda c: (SECTIONS.index(c.section), c.order))


#: The claims of the paper.
REGISTRY = Registry()
_COUNTER = [0]


def claim(
    cid: str,
    *,
    section: str,
    quote: str,
    reading: str,
    paragraph: str = "",
    tables: tuple[int, ...] = (),
    notes: str = "",
    lenient: tuple[str, Callable] | None = None,
    compare: Callable | None = None,
    beyond: Callable | None = None,
    registry: Registry | None = None,
):
    """Register the decorated predicate (View -> Part | [Part]) as claim ``cid``."""
    from gdir.claims.paper import SECTIONS

    if not _ID.fullmatch(cid):
        raise ClaimError(f"claim id {cid!r}: expected C and two or three digits")
    if section not in SECTIONS:
        raise ClaimError(f"claim {cid}: section {section!r} is not one of the audited sections")
    for name, value in (("quote", quote), ("reading", reading)):
        if not isinstance(value, str) or not value.strip():
            raise ClaimError(f"claim {cid}: {name} must be a non-empty string")

    def deco(func):
        _COUNTER[0] += 1
        c = Claim(
            id=cid,
            name=func.__name__,
            section=section,
            paragraph=paragraph,
            tables=tuple(tables),
            quote=" ".join(quote.split()),
            reading=" ".join(reading.split()),
            notes=" ".join(notes.split()),
            func=func,
            lenient=None if lenient is None else Reading(" ".join(lenient[0].split()), lenient[1]),
            compare=compare,
            order=_COUNTER[0],
            beyond=beyond,
        )
        (REGISTRY if registry is None else registry).add(c)
        func.claim = c
        return func

    return deco


def claims() -> list[Claim]:
    """Every claim of the paper, in the paper's order."""
    return REGISTRY.ordered()


def by_id(cid: str) -> Claim:
    return REGISTRY.get(cid)


# --- formatting ---------------------------------------------------------------------------------


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if x is None:
        return "-"
    if isinstance(x, float):
        if math.isnan(x):
            return "-"
        return str(int(x)) if x == int(x) else f"{x:.4g}"
    return str(x)


def fs(v: float) -> str:
    """A first solve run with the budget rule made visible (unsolved = ``-``)."""
    return "-" if v >= BUDGET else _fmt(v)
