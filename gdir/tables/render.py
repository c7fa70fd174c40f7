"""Rendering a :class:`~gdir.tables.data.TableData` as LaTeX (booktabs) or Markdown through the
jinja2 templates in ``templates/`` (``grid`` for every numeric table, ``spec`` for Tables 6, 7),
and (re-exported from :mod:`gdir.results`) the atomic file writer.
"""

from __future__ import annotations

from pathlib import Path

from gdir.results import write_text_atomic  # noqa: F401  (re-exported: the one atomic writer)
from gdir.tables.data import TableData
from gdir.tables.format import md_escape, tex_escape
from gdir.tables.spec import spec_tex


def _jinja():
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(Path(__file__).parent / "templates")),
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
    )
    env.filters["tex"] = tex_escape
    env.filters["md"] = md_escape
    env.filters["spec_tex"] = spec_tex
    return env


def render(data: TableData, fmt: str) -> str:
    """Render a table as ``md`` or ``tex``."""
    if fmt not in ("md", "tex"):
        raise ValueError(f"unknown format {fmt!r}; valid: md, tex")
    if data.groups and sum(span for _, span in data.groups) != len(data.columns):
        raise ValueError(
            f"table {data.number}: column groups span {sum(s for _, s in data.groups)} columns, "
            f"the table has {len(data.columns)}"
        )
    template = _jinja().get_template(f"{'spec' if data.kind == 'spec' else 'grid'}.{fmt}.j2")
    cells = [
        (label, [(v, (ri, ci) in data.bold) for ci, v in enumerate(values)])
        for ri, (label, values) in enumerate(data.rows)
    ]
    return template.render(t=data, cells=cells)
