"""The paper annotated with the audit's verdicts: ``paper_tables/claims.html``.

The paper's own text, sentence by sentence (``sentences.tsv``, the audited sections in order).
Every audited sentence is coloured by its grade on the published numbers (the worst of its
claims when it holds several) and carries ``data-claim`` (its claim ids, space-separated) and
``data-grade``; clicking it (or opening ``claims.html#C41``) shows each claim's reading, its
grade per view, the numbers that decide it and the link to its evidence page.  A sentence that
is not a claim is greyed, with its reason on hover.  Table and figure references stay inline, as
in the paper.  One self-contained file: its style, script and data are inline, nothing is fetched,
and it works from ``file://`` and as a page of the Snakemake report.
"""

from __future__ import annotations

import html
import json
import re

from gdir.claims import coverage
from gdir.claims.engine import EXCEPTIONS, FAILS, HOLDS, NA, ORDER, TIES

#: The CSS class of each grade.
SLUG = {HOLDS: "holds", TIES: "ties", EXCEPTIONS: "counter", FAILS: "fails", NA: "na"}
_CITE = re.compile(
    r"\b(?:Tables?|Figures?|Fig\.|Sections?|Appendix|Algorithms?)\s+[A-J]?\d*(?:\.\d+)?(?:\s*(?:-|–|,|and)\s*\d+)*"
)
_LINK = re.compile(r"\[([^\]]+)\]\(([^)]+)\)")

STYLE = """
body{font:16px/1.55 Georgia,serif;margin:0;color:#222;background:#fdfdfb}
header,main{max-width:46rem;margin:0 auto;padding:0 1.2rem}
h1{font-size:1.5rem;margin:1.2rem 0 .4rem}h2{font-size:1.1rem;margin:1.6rem 0 .3rem}
.verdict{font-size:.92rem;background:#f4f4ef;padding:.6rem .8rem;border-left:3px solid #999}
.legend span{margin-right:.8rem;white-space:nowrap}
.sentence.graded{cursor:pointer;border-radius:3px;padding:0 .1rem}
.sentence.graded:focus,.sentence.target{outline:2px solid #333}
details.verdict summary{cursor:pointer;font-weight:bold}
.g-holds{background:#d6f0d2}.g-ties{background:#e6f0c2}.g-counter{background:#fbe3b4}
.g-fails{background:#f7c6c2}.g-na{background:#ddd}
.ungraded{color:#9a9a9a}
cite{font-style:normal;text-decoration:underline dotted}
#panel{position:fixed;right:1rem;bottom:1rem;max-width:30rem;max-height:60vh;overflow:auto;background:#fff;
border:1px solid #888;box-shadow:0 2px 10px #0003;padding:.6rem .9rem;font:14px/1.45 sans-serif}
#panel h3{margin:.4rem 0 .2rem;font-size:1rem}#panel .close{float:right;cursor:pointer;border:0;background:none;font-size:1.2rem}
#panel dl{margin:.2rem 0}#panel dt{font-weight:bold}#panel dd{margin:0 0 .3rem 0}
"""

SCRIPT = """
(function(){
  var data = JSON.parse(document.getElementById('claims-data').textContent);
  var panel = document.getElementById('panel');
  function el(tag, text){var e=document.createElement(tag); if(text!==undefined) e.textContent=text; return e;}
  function show(ids){
    panel.textContent='';
    var close=el('button','\\u00d7'); close.className='close'; close.title='close';
    close.onclick=function(){panel.hidden=true;}; panel.appendChild(close);
    ids.forEach(function(id){
      var c=data[id]; if(!c) return;
      var h=el('h3',id+': '+c.grade); h.className='g-'+c.slug; panel.appendChild(h);
      var dl=el('dl');
      [['Reading',c.reading],['Where',c.where],['Published',c.published],['Paper fidelity',c.paper],
       ['Clean fidelity',c.clean],['Other seeds',c.seeds],['Other instances',c.instances]].forEach(function(kv){
        dl.appendChild(el('dt',kv[0])); dl.appendChild(el('dd',kv[1]));});
      panel.appendChild(dl);
      var a=el('a','evidence: '+c.link); a.href=c.link; panel.appendChild(a);
    });
    panel.hidden=false;
  }
  document.querySelectorAll('.sentence.graded').forEach(function(s){
    var ids=s.getAttribute('data-claim').split(' ');
    s.addEventListener('click',function(){show(ids);});
    s.addEventListener('keydown',function(e){if(e.key==='Enter'){show(ids);}});
  });
  var m=/^#(C[0-9]+)$/.exec(window.location.hash);
  if(m && data[m[1]]){
    show([m[1]]);
    document.querySelectorAll('.sentence.graded').forEach(function(s){
      if(s.getAttribute('data-claim').split(' ').indexOf(m[1])>=0){s.classList.add('target'); s.scrollIntoView();}
    });
  }
})();
"""


def _inline(md: str) -> str:
    """The Markdown of the verdict's prose (links, bold, italics) as HTML."""
    out, last = [], 0
    for m in _LINK.finditer(md):
        out.append(html.escape(md[last : m.start()]))
        out.append(f'<a href="{html.escape(m.group(2))}">{html.escape(m.group(1))}</a>')
        last = m.end()
    out.append(html.escape(md[last:]))
    text = "".join(out)
    text = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", text)
    return re.sub(r"\*([^*]+)\*", r"<em>\1</em>", text)


def _cited(text: str) -> str:
    """The sentence as HTML, its references to tables and figures marked as citations."""
    out, last = [], 0
    for m in _CITE.finditer(text):
        out.append(html.escape(text[last : m.start()]))
        out.append(f"<cite>{html.escape(m.group(0))}</cite>")
        last = m.end()
    return "".join(out) + html.escape(text[last:])


def claim_data(audits) -> dict:
    """Per claim id, what its panel shows."""
    from gdir.claims.render import PAGES, _short_across, part_of

    out = {}
    for a in audits:
        c = a.claim
        out[c.id] = {
            "grade": a.published.status,
            "slug": SLUG[a.published.status],
            "reading": c.reading,
            "where": c.where,
            **{w: f"{a.verdict(w).status}: {a.verdict(w).brief(2)}" for w in ("published", "paper", "clean")},
            "seeds": f"keeps its grade in {_short_across(a.seeds)}",
            "instances": f"keeps its grade in {_short_across(a.instances)}",
            "link": f"{PAGES}/{part_of(c)}.md#{c.id.lower()}",
        }
    return out


def annotate(audits, verdict: str = "") -> str:
    """The HTML page (see the module's docstring); ``verdict``: the prose of ``claims.md``'s verdict."""
    by_id = {a.claim.id: a for a in audits}
    claims = [a.claim for a in audits]
    counts = {s: sum(a.published.status == s for a in audits) for s in ORDER}
    body, section = [], None
    for e in coverage.entries():
        if e.section != section:
            if section is not None:
                body.append("</p></section>")
            section = e.section
            body.append(f"<section><h2>{html.escape(section)}</h2><p>")
        ids = [c.id for c in coverage.claims_of(e, claims) if c.id in by_id] if e.status == coverage.CLAIM else []
        if ids:
            grade = max((by_id[i].published.status for i in ids), key=ORDER.index)
            body.append(
                f'<span class="sentence graded g-{SLUG[grade]}" tabindex="0" data-claim="{" ".join(ids)}" '
                f'data-grade="{html.escape(grade)}">{_cited(e.text)}</span> '
            )
        else:
            reason = coverage.REASONS.get(e.status, e.status)
            body.append(
                f'<span class="sentence ungraded" data-reason="{html.escape(e.status)}" '
                f'title="not checked: {html.escape(reason)}">{_cited(e.text)}</span> '
            )
    if section is not None:
        body.append("</p></section>")
    legend = " ".join(
        f'<span><span class="g-{SLUG[s]}">&nbsp;{html.escape(s)}&nbsp;</span> {counts[s]}</span>' for s in ORDER
    )
    data = json.dumps(claim_data(audits), sort_keys=True, ensure_ascii=True).replace("</", "<\\/")
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<title>Go-Explore with a guide: the paper annotated with the claims audit</title>"
        f"<style>{STYLE}</style></head><body>\n<header><h1>The paper, annotated with the claims audit</h1>\n"
        "<p>Each audited sentence is coloured by its grade on the paper's own numbers (click it for the reading, "
        "the deciding numbers per view and the link to its evidence); greyed sentences are not checkable (hover "
        "for the reason). Generated by <code>snakemake claims</code>; the audit: <a href='claims.md'>claims.md</a>.</p>\n"
        f"<p class='legend'>{legend}</p>\n"
        + (
            f"<details class='verdict'><summary>Verdict</summary><p>{_inline(verdict)}</p></details>\n"
            if verdict
            else ""
        )
        + "</header>\n<main>\n"
        + "\n".join(body)
        + "\n</main>\n<aside id='panel' hidden></aside>\n"
        f"<script type='application/json' id='claims-data'>{data}</script>\n"
        f"<script>{SCRIPT}</script>\n</body></html>\n"
    )
