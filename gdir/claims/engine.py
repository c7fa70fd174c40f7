"""The registry of claims: a claim is a predicate over a :class:`~gdir.claims.views.View`,
declared with :func:`claim` under a stable id, with its quote, section and reading as
explicit arguments."""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field

HOLDS, FAILS, NA = "holds", "fails", "n/a"

_ID = re.compile(r"C\d{2,3}")


@dataclass(frozen=True)
class Verdict:
    status: str
    numbers: dict = field(default_factory=dict)

    def text(self) -> str:
        return "; ".join(f"{k}: {v}" for k, v in self.numbers.items())


class Missing(LookupError):
    """A cell the claim reads is not in the view."""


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
    quote: str
    where: str
    strict: str
    ambiguity: str
    func: Callable
    compare: Callable | None = None

    def __call__(self, frame) -> Verdict:
        return self.func(frame)


#: Every claim, in the order of declaration (:func:`claims` sorts them by id).
CLAIMS: list[Claim] = []
_BY_ID: dict[str, Claim] = {}


class ClaimError(ValueError):
    """A claim declared twice under one id, or with an invalid id or an empty field."""


def claim(
    cid: str,
    *,
    quote: str,
    where: str,
    strict: str,
    ambiguity: str = "none",
    compare: Callable | None = None,
):
    """Register the decorated predicate as claim ``cid`` (``C07``); the predicate accepts a
    frame or a :class:`~gdir.claims.views.View` and returns a :class:`Verdict`."""
    if not _ID.fullmatch(cid):
        raise ClaimError(f"claim id {cid!r}: expected C and two or three digits")
    for name, value in (("quote", quote), ("where", where), ("strict", strict), ("ambiguity", ambiguity)):
        if not isinstance(value, str) or not value.strip():
            raise ClaimError(f"claim {cid}: {name} must be a non-empty string")

    def deco(func):
        from gdir.claims.views import View

        def predicate(frame) -> Verdict:
            v = frame if isinstance(frame, View) else View(frame)
            try:
                return func(v)
            except Missing as exc:
                return Verdict(NA, {"missing": str(exc)})

        predicate.__name__ = func.__name__
        predicate.__doc__ = func.__doc__
        predicate.__wrapped__ = func
        if cid in _BY_ID:
            raise ClaimError(f"claim id {cid} declared twice: {_BY_ID[cid].name} and {func.__name__}")
        c = Claim(cid, func.__name__, " ".join(quote.split()), where, strict, ambiguity, predicate, compare)
        CLAIMS.append(c)
        _BY_ID[cid] = c
        predicate.claim_id = cid
        return predicate

    return deco


def claims() -> list[Claim]:
    """Every registered claim, by id."""
    return sorted(CLAIMS, key=lambda c: c.id)


def by_id(cid: str) -> Claim:
    return _BY_ID[cid]


# --- formatting and comparison helpers ---------------------------------------------------------

BUDGET = 100


def _na(x) -> bool:
    import pandas as pd

    return x is None or x is pd.NA or (isinstance(x, float) and math.isnan(x))


def _true(x) -> bool:
    """A boolean-dtype cell that is True (not NA)."""
    return not _na(x) and bool(x)


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        if math.isnan(x):
            return "-"
        return str(int(x)) if x == int(x) else f"{x:.4g}"
    return str(x)


def _fs(v: float) -> str:
    """A first solve run with the budget rule made visible."""
    return "-" if v >= BUDGET else _fmt(v)


def _envmap(d: dict, f=_fmt) -> str:
    return ", ".join(f"{k} {f(x)}" for k, x in d.items())


def _lt(a: float, b: float) -> bool:
    """a < b where NaN (unsolved) is worst."""
    if math.isnan(a):
        return False
    return math.isnan(b) or a < b


def _le(a: float, b: float) -> bool:
    return math.isnan(b) or (not math.isnan(a) and a <= b)


def _verdict(ok: bool, numbers: dict) -> Verdict:
    return Verdict(HOLDS if ok else FAILS, numbers)
