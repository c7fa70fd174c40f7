"""The paper's printing rules: number formats, the missing and unsolved marks, the bolding rule,
and escaping for LaTeX and Markdown.

``k/100`` solve rates, integers for runs and memory sizes, one decimal for steps (Python's
``.1f``), ``-`` where a cell is unsolved (or has no memory, for Random), ``?`` where a result
has not been computed yet (never invented).  Averages of printed values (Tables 20-24, 36, 39)
round half up (:func:`round_half_up`).
"""

from __future__ import annotations

from decimal import ROUND_HALF_UP, Decimal

DASH = "-"
MISSING = "?"


def fmt_steps(x: float | None) -> str:
    return DASH if x is None else f"{x:.1f}"


def fmt_int(x) -> str:
    return DASH if x is None else str(int(x))


def round_half_up(x: Decimal, places: int = 1) -> Decimal:
    return x.quantize(Decimal(1).scaleb(-places), rounding=ROUND_HALF_UP)


def _num(v: str) -> float | None:
    if v in (DASH, MISSING):
        return None
    return float(v.split("/")[0])


def bold_best(rows: list[tuple[str, list[str]]], higher_is_better: tuple[bool, ...]) -> set[tuple[int, int]]:
    """The paper's bolding rule: the best value of each column (ties all bold)."""
    out = set()
    for ci, higher in enumerate(higher_is_better):
        vals = [(_num(vals[ci]), ri) for ri, (_, vals) in enumerate(rows)]
        vals = [(v, ri) for v, ri in vals if v is not None]
        if not vals:
            continue
        best = max(v for v, _ in vals) if higher else min(v for v, _ in vals)
        out |= {(ri, ci) for v, ri in vals if v == best}
    return out


_TEX = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "#": r"\#",
    "_": r"\_",
    "^": r"\^{}",
    "$": r"\$",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "|": r"\textbar{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
}


def tex_escape(text: str) -> str:
    """Escape LaTeX specials in one pass (so replacements are never escaped again)."""
    return "".join(_TEX.get(ch, ch) for ch in str(text))


def md_escape(text: str) -> str:
    """Escape the Markdown table separator."""
    return str(text).replace("|", "\\|")
