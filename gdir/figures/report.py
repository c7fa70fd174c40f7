"""Tables for Snakemake's report: a rendered Markdown table as a small self-contained HTML page.

The report shows HTML inline (Markdown only as a download), so each ``paper_tables/table_NN.md``
gets a twin ``paper_figures/tables/table_NN.html``: the same text, pipe tables as ``<table>``,
``**bold**`` as ``<b>``, fenced blocks as ``<pre>``; the claims audit and the robustness report
(``paper_figures/pages/{claims,robustness}.html``) also use headings (``## C07`` becomes an
anchor ``#c07``), links to them and block quotes.
"""

from __future__ import annotations

import html
import re

#: Report category of each table (the figures use the same four).
TABLE_CATEGORIES = {
    **{n: "discrete" for n in (1, 2, 6, *range(8, 20), *range(25, 30))},
    **{n: "continuous" for n in (3, 7, *range(30, 40))},
    **{n: "ablations" for n in (4, 5, *range(20, 25))},
}

_STYLE = (
    "body{font-family:sans-serif;font-size:14px;margin:1em}"
    "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px}"
    "td.r{text-align:right}pre{font-size:11px;line-height:1}"
)


def _inline(text: str) -> str:
    out = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", html.escape(text.strip()))
    return re.sub(r"\[([^\]]+)\]\((#[\w-]+)\)", r'<a href="\2">\1</a>', out)


def _cells(line: str) -> list[str]:
    return line.strip().strip("|").split("|")


def markdown_table_html(md: str, title: str) -> str:
    """The HTML page of a rendered table (the subset of Markdown that gdir.tables writes)."""
    out = [
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
        f"<style>{_STYLE}</style></head><body>",
    ]
    lines = md.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            out.append("<pre>" + html.escape("\n".join(lines[i + 1 : j])) + "</pre>")
            i = j + 1
            continue
        if line.startswith("|"):
            block = []
            while i < len(lines) and lines[i].startswith("|"):
                block.append(lines[i])
                i += 1
            align = [c.strip().endswith(":") for c in _cells(block[1])] if len(block) > 1 else []
            out.append(
                "<table><thead><tr>"
                + "".join(f"<th>{_inline(c)}</th>" for c in _cells(block[0]))
                + "</tr></thead><tbody>"
            )
            for row in block[2:]:
                cells = _cells(row)
                out.append(
                    "<tr>"
                    + "".join(
                        f"<td{' class=r' if k < len(align) and align[k] else ''}>{_inline(c)}</td>"
                        for k, c in enumerate(cells)
                    )
                    + "</tr>"
                )
            out.append("</tbody></table>")
            continue
        heading = re.match(r"(#{1,4}) (.+)", line)
        if heading:
            n, text = len(heading.group(1)), heading.group(2).strip()
            anchor = re.sub(r"[^\w-]", "", text.lower().replace(" ", "-"))
            out.append(f'<h{n} id="{anchor}">{_inline(text)}</h{n}>')
        elif line.startswith("> "):
            out.append(f"<blockquote>{_inline(line[2:])}</blockquote>")
        elif line.strip():
            out.append(f"<p>{_inline(line)}</p>")
        i += 1
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def write_table_html(md_path, out_path) -> None:
    from pathlib import Path

    from gdir.tables import write_text_atomic

    md = Path(md_path).read_text()
    write_text_atomic(out_path, markdown_table_html(md, Path(md_path).stem.replace("_", " ").title()))
