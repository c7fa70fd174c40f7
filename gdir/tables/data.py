"""A table as printed: :class:`TableData` (labels, values, bold cells, the cells behind them).

One builder per table shape (:mod:`.agents`, :mod:`.trials`, :mod:`.ppo`, :mod:`.grid`,
:mod:`.ablation`, :mod:`.replay`, :mod:`.spec`) returns one; :mod:`.render` prints any of them
and :mod:`gdir.check` compares the same values with the published ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class TableData:
    """A table as printed: labels, values (strings) and bolded cells."""

    number: int
    caption: str
    row_header: str
    columns: list[str]
    rows: list[tuple[str, list[str]]]
    groups: list[tuple[str, int]] = field(default_factory=list)
    subhead: list[str] | None = None
    bold: set[tuple[int, int]] = field(default_factory=set)
    notes: list[str] = field(default_factory=list)
    #: maze drawings below a specification table: (env id, lines)
    drawings: list[tuple[str, list[str]]] = field(default_factory=list)
    kind: str = "grid"
    #: cell ids behind each printed value: ``(row, column)``, or ``(row, None)`` for a whole row
    sources: dict[tuple[str, str | None], tuple[str, ...]] = field(default_factory=dict)

    def cell(self, row: str, column: str) -> str:
        ci = self.columns.index(column)
        for label, values in self.rows:
            if label == row:
                return values[ci]
        raise KeyError((row, column))

    def source(self, row: str, column: str) -> tuple[str, ...]:
        """The cell ids whose results the printed value at ``(row, column)`` is computed from."""
        found = self.sources.get((row, column))
        return found if found is not None else self.sources.get((row, None), ())

    def items(self):
        """``(row, column, value)`` for every printed cell, in order."""
        for label, values in self.rows:
            for col, v in zip(self.columns, values, strict=True):
                yield label, col, v
