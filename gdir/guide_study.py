"""How good must the guide be? (issue 24; ``gdir guides``, ``snakemake -j2 guides``.)

The grid (:func:`grid`): for each environment of config ``guides_envs`` (any discrete env id,
a plugin's included), each of the paper's three GDIR agents (with replay) and each guide of
config ``guides`` that applies to the environment (:func:`gdir.guides.applies`), the *draws*
of the robustness grid: trials 0..S on the plain instance and trial 0 on instances 2..I+1
(:func:`gdir.experiments.instance_numbers`), S and I capped per env id by ``guides_limits``
as ``beyond_limits`` caps the beyond grid's.  Each draw has its references on the same draw:
the exact guide, which is the paper's GDIR cell (:func:`gdir.guides.alias`: the same id), and
the no-guide twin, the paper's twin cell.  A guide's decoy and noise are drawn from the draw's
trial and instance, so the draws sample them.

Statistics are rliable's, through :mod:`gdir.robustness` (fixed seeds, named per estimate): the
score of a draw is its first solve run, an unsolved cell counted as its runs (the robustness
report's ``first_solve_run_budget``); per (env, agent, guide) the IQM with its stratified
bootstrap 95 % interval, and the probability of improvement (a sooner first solve) over the
twin on the same draws.  The *break-even error* of a kind of guide (offset, noise) is the
largest error of that kind at which the guide still beats no guide with the interval above 0.5.
The opening answer of ``guides.md`` is written from these numbers (:func:`answer`).
"""

from __future__ import annotations

from dataclasses import dataclass

from gdir import guides as gd

#: The study's guides (config ``guides``), in the table's order.
GUIDES = (
    "offset-0",
    "offset-1",
    "offset-2",
    "offset-4",
    "offset-8",
    "offset-d4",
    "offset-d2",
    "noise-10",
    "noise-30",
    "noise-100",
    "true",
    "inverted",
)
#: The GDIR agents of the study (the paper's three; replay on).
AGENTS = tuple(a for a, _ in gd.GUIDED_AGENTS)
#: A guide kind whose error varies (the figure's series; break-even errors).
ERROR_KINDS = ("offset", "noise")


class GuideStudyError(ValueError):
    """The grid is incomplete under a results folder (the message names the first missing cells)."""


@dataclass(frozen=True)
class Draw:
    env: str
    """The env id of the draw (an instance of the study's env)."""
    trial: int
    instance: int


def draws(env: str, seeds: int, instances: int) -> list[Draw]:
    """Trials 0..seeds on the plain instance, trial 0 on the robustness instances 2..instances+1."""
    from gdir import experiments as ex

    out = [Draw(env, k, 1) for k in range(seeds + 1)]
    if instances and ex.has_instances(env):
        out += [Draw(ex.instance_env(env, s), 0, s) for s in ex.instance_numbers(env, instances)]
    return out


def sizes(envs, seeds: int, instances: int, limits=None) -> dict[str, tuple[int, int]]:
    """``env -> (seeds, instances)``: the config's, capped per env id by ``limits``
    (``{env: {seeds: s, instances: i}}``; ``None`` lifts a cap).  A cap on an env id that
    ``envs`` does not list has no effect; one that is no env id is an error (its closest names)."""
    from gdir import experiments as ex

    limits = dict(limits or {})
    for env in limits:
        ex.extra_env(env)
    out = {}
    for env in envs:
        cap = limits.get(env) or {}
        out[env] = (min(seeds, cap.get("seeds", seeds)), min(instances, cap.get("instances", instances)))
    return out


def applicable(env: str, guide_ids) -> list[str]:
    """The guides of ``guide_ids`` that apply to ``env`` (its plain instance)."""
    from gdir.envs import make_env

    graph = make_env(env)
    return [g for g in guide_ids if gd.applies(g, graph) is None]


def cell_of(agent: str, guide_id: str, draw: Draw):
    from gdir.cell import Cell

    return Cell(draw.env, gd.alias(gd.guided_agent(agent, guide_id)), True, draw.trial)


def grid(envs, guide_ids=GUIDES, seeds: int = 0, instances: int = 0, limits=None, agents=AGENTS):
    """``[(env, agent, guide id, draw, cell)]`` of the study, the references ``exact`` and
    ``none`` included (their cells are the paper's ids)."""
    out = []
    for env, (s, i) in sizes(envs, seeds, instances, limits).items():
        ds = draws(env, s, i)
        for agent in agents:
            for gid in ("exact", "none", *applicable(env, [g for g in guide_ids if g not in ("exact", "none")])):
                out += [(env, agent, gid, d, cell_of(agent, gid, d)) for d in ds]
    return out


def grid_cells(envs, guide_ids=GUIDES, seeds: int = 0, instances: int = 0, limits=None) -> list:
    """The distinct cells of the grid, in order."""
    seen, out = set(), []
    for *_, cell in grid(envs, guide_ids, seeds, instances, limits):
        if cell.id not in seen:
            seen.add(cell.id)
            out.append(cell)
    return out


# --- the report -------------------------------------------------------------------------------------


def _score(doc: dict) -> float:
    first = doc["summary"]["first_solve_run"]
    return float(doc["summary"]["runs"] if first is None else first)


def _load(results: str, cell) -> dict | None:
    import json
    from pathlib import Path

    path = Path(results) / f"{cell.id}.json"
    return json.loads(path.read_text()) if path.exists() else None


def report(results: str, envs, guide_ids=GUIDES, seeds: int = 0, instances: int = 0, limits=None) -> dict:
    """The study's numbers from the results under ``results`` (:class:`GuideStudyError` naming
    the missing cells when the grid is incomplete)."""
    import numpy as np

    from gdir.envs import make_env
    from gdir.robustness import interval, probability_of_improvement

    rows = grid(envs, guide_ids, seeds, instances, limits)
    scores, missing = {}, []
    for env, agent, gid, _draw, cell in rows:
        doc = _load(results, cell)
        if doc is None:
            missing.append(cell.id)
            continue
        scores.setdefault((env, agent, gid), []).append(_score(doc))
    if missing:
        more = f" and {len(missing) - 5} more" if len(missing) > 5 else ""
        raise GuideStudyError(f"{len(missing)} cells of the guide study are missing: {', '.join(missing[:5])}{more}")
    out = {"envs": [], "cells": [], "break_even": []}
    for env, (s, i) in sizes(envs, seeds, instances, limits).items():
        out["envs"].append({"env": env, "seeds": s, "instances": len(draws(env, s, i)) - s - 1})
        graph = make_env(env)
        for agent in AGENTS:
            twin = np.asarray(scores[(env, agent, "none")])
            for gid in ("exact", "none", *applicable(env, [g for g in guide_ids if g not in ("exact", "none")])):
                x = np.asarray(scores[(env, agent, gid)])
                g, _ = gd.guide(gid)
                entry = {
                    "env": env,
                    "agent": agent,
                    "guide": gid,
                    "kind": g.kind or g.name,
                    "error": gd.error_of(gid, graph),
                    "n": len(x),
                    "iqm": interval(x[:, None], "iqm", f"guides/{env}/{agent}/{gid}/iqm"),
                    "poi": None
                    if gid == "none"
                    else probability_of_improvement(-x[:, None], -twin[:, None], f"guides/{env}/{agent}/{gid}/poi"),
                }
                if gid == "true":
                    exact = np.asarray(scores[(env, agent, "exact")])
                    entry["poi_exact"] = probability_of_improvement(
                        -x[:, None], -exact[:, None], f"guides/{env}/{agent}/true/exact"
                    )
                out["cells"].append(entry)
            for kind in ERROR_KINDS:
                out["break_even"].append(break_even(out["cells"], env, agent, kind))
    return out


def break_even(cells, env: str, agent: str, kind: str) -> dict:
    """The largest error of guides of ``kind`` at which the guide beats no guide with the POI's
    interval above 0.5 (None: none does); ``tested``: the kind's errors in the grid; ``all``:
    whether every tested error of the kind beats it."""
    mine = sorted(
        (c for c in cells if c["env"] == env and c["agent"] == agent and c["kind"] == kind and c["error"] is not None),
        key=lambda c: c["error"],
    )
    beats = [c["error"] for c in mine if c["poi"] is not None and c["poi"].lo > 0.5]
    return {
        "env": env,
        "agent": agent,
        "kind": kind,
        "error": max(beats) if beats else None,
        "tested": [c["error"] for c in mine],
        "all": bool(mine) and len(beats) == len(mine),
    }


# --- words -------------------------------------------------------------------------------------------


def _family(env: str):
    from gdir import registry

    return registry.lookup_env(env)[0]


def _err(x: float | None) -> str:
    return "none" if x is None else f"{x:.2f}"


def answer(rep: dict) -> list[str]:
    """The opening answer: at most five sentences, every number from ``rep``."""
    if not rep["cells"]:
        return ["The guide study has no environments (config guides_envs is empty)."]
    families = []
    for info in rep["envs"]:
        fam = _family(info["env"]).label
        if fam not in families:
            families.append(fam)
    sentences = []
    for kind, what in (("offset", "a displaced goal (offset / diameter)"), ("noise", "a noisy guide (noise / range)")):
        parts, pairs = [], 0
        for fam in families:
            rows = [
                b for b in rep["break_even"] if b["kind"] == kind and _family(b["env"]).label == fam and b["tested"]
            ]
            if not rows:
                continue
            pairs = max(pairs, len(rows))
            errs = sorted((b["error"] for b in rows), key=lambda e: -1.0 if e is None else e)
            mid = errs[(len(errs) - 1) // 2]
            parts.append(f"{fam} {'none' if mid is None else _err(mid)}")
        if parts:
            sentences.append(
                f"With {what}, GDIR still beats no guide (probability of improvement, 95 % interval above 0.5) up to: "
                + ", ".join(parts)
                + " (the median break-even error over the environments and agents of each family)."
            )
    true = [c for c in rep["cells"] if c["guide"] == "true"]
    if true:
        better = sum(c["poi_exact"].lo > 0.5 for c in true)
        worse = sum(c["poi_exact"].hi < 0.5 for c in true)
        sentences.append(
            f"The perfect guide (breadth-first distance) solves sooner than the paper's in {better} of {len(true)} "
            f"env-agent pairs and later in {worse} (the rest undecided)."
        )
    inv = [c for c in rep["cells"] if c["guide"] == "inverted"]
    if inv:
        sentences.append(
            f"An inverted guide beats no guide in {sum(c['poi'].lo > 0.5 for c in inv)} of {len(inv)} pairs "
            f"and loses to it in {sum(c['poi'].hi < 0.5 for c in inv)}."
        )
    return sentences[:5]


def _agent_label(agent: str) -> str:
    from gdir import registry

    return registry.agent_label(agent)


def _env_label(env: str) -> str:
    from gdir import envs

    return envs.env_label(env)


def _guide_label(gid: str) -> str:
    g, params = gd.guide(gid)
    return (g.label or gid).format(**params)


def _poi_text(e) -> str:
    if e is None:
        return "-"
    mark = "+" if e.lo > 0.5 else "-" if e.hi < 0.5 else ""
    return f"{e.value:.2f} [{e.lo:.2f}, {e.hi:.2f}]{mark}"


def _columns(rep, env) -> list[str]:
    return list(dict.fromkeys(c["guide"] for c in rep["cells"] if c["env"] == env and c["guide"] != "none"))


def _break_text(b) -> str:
    if not b["tested"]:
        return "n/a"
    if b["error"] is None:
        return "none"
    return f">= {b['error']:.2f}" if b["all"] else f"{b['error']:.2f}"


def render_md(rep: dict) -> str:
    lines = ["# How good must the guide be?", "", " ".join(answer(rep)), ""]
    lines += [
        "Per environment and GDIR agent (replay on): rliable's probability that the guided agent's first "
        "solve comes sooner than the no-guide twin's, on the same draws (trials and instances), with its "
        "stratified-bootstrap 95 % interval (+: above 0.5, -: below); the IQM first solve run of every "
        "guide; and the break-even error, the largest offset (a fraction of the diameter) or noise (a "
        "fraction of the guide's range) at which the guide still beats no guide with the interval above "
        "0.5 (>= : every tested error does; none: no tested error does).",
        "",
    ]
    for info in rep["envs"]:
        env = info["env"]
        cols = _columns(rep, env)
        lines += [f"## {_env_label(env)} (`{env}`)", ""]
        lines.append(f"Draws: trials 0..{info['seeds']} and {info['instances']} other instances.")
        lines.append("")
        lines.append("| Agent | " + " | ".join(f"{g}" for g in cols) + " | break-even offset | break-even noise |")
        lines.append("|" + "---|" * (len(cols) + 3))
        for agent in AGENTS:
            cells = {c["guide"]: c for c in rep["cells"] if c["env"] == env and c["agent"] == agent}
            bes = {b["kind"]: b for b in rep["break_even"] if b["env"] == env and b["agent"] == agent}
            row = [_agent_label(agent)] + [_poi_text(cells[g]["poi"]) for g in cols]
            row += [_break_text(bes["offset"]), _break_text(bes["noise"])]
            lines.append("| " + " | ".join(row) + " |")
        lines += ["", "IQM first solve run [95 % interval]:", ""]
        lines.append("| Agent | none | " + " | ".join(cols) + " |")
        lines.append("|" + "---|" * (len(cols) + 2))
        for agent in AGENTS:
            cells = {c["guide"]: c for c in rep["cells"] if c["env"] == env and c["agent"] == agent}
            row = [_agent_label(agent)] + [_iqm_text(cells[g]["iqm"]) for g in ["none", *cols]]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    lines += ["Guides:", ""]
    seen = list(dict.fromkeys(c["guide"] for c in rep["cells"]))
    lines += [f"- `{g}`: {_guide_label(g)}" for g in seen]
    return "\n".join(lines).rstrip() + "\n"


def _iqm_text(e) -> str:
    return f"{e.value:.1f} [{e.lo:.1f}, {e.hi:.1f}]"


def _tex(text: str) -> str:
    for a, b in (
        ("\\", r"\textbackslash{}"),
        ("&", r"\&"),
        ("%", r"\%"),
        ("_", r"\_"),
        ("#", r"\#"),
        (">=", r"$\geq$"),
    ):
        text = text.replace(a, b)
    return text


def render_tex(rep: dict) -> str:
    """One longtable per environment: a row per guide (its error and, per agent, the probability
    of improvement over no guide), then the break-even errors."""
    from gdir.robustness import tex_longtable

    out = []
    for info in rep["envs"]:
        env = info["env"]
        spec = "ll" + "c" * len(AGENTS)
        header = "Guide & error & " + " & ".join(_tex(_agent_label(a)) for a in AGENTS) + r" \\"
        by = {(c["agent"], c["guide"]): c for c in rep["cells"] if c["env"] == env}
        body = []
        for gid in _columns(rep, env):
            err = by[(AGENTS[0], gid)]["error"]
            cells = [_poi_text(by[(a, gid)]["poi"]) for a in AGENTS]
            body.append(" & ".join(_tex(x) for x in [gid, "-" if err is None else f"{err:.2f}", *cells]) + r" \\")
        bes = {(b["agent"], b["kind"]): b for b in rep["break_even"] if b["env"] == env}
        body.append(r"\midrule")
        for kind in ERROR_KINDS:
            row = [f"break-even {kind}", ""] + [_break_text(bes[(a, kind)]) for a in AGENTS]
            body.append(" & ".join(_tex(x) for x in row) + r" \\")
        caption = (
            f"{_tex(_env_label(env))}: probability that the guided agent first solves sooner than no guide "
            r"(rliable, 95\% interval; + above 0.5, - below) and the break-even errors."
        )
        out += tex_longtable(spec, caption, header, body)
    if not out:
        out = ["% the guide study has no environments", ""]
    return "\n".join([f"% {' '.join(answer(rep))}", *out])


# --- the figure ------------------------------------------------------------------------------------------


def guides_figure(rep: dict):
    """IQM first solve run [95 % CI] against the guide's error, per environment (rows) and agent
    (columns): one line per kind of guide (offset, noise), the twin's interval as a band, the true
    guide's IQM as a dashed line."""
    from matplotlib.figure import Figure

    from gdir import registry

    envs = [i["env"] for i in rep["envs"]] or [None]
    fig = Figure(figsize=(3.4 * len(AGENTS), 2.6 * len(envs) + 0.8), layout="constrained")
    axes = fig.subplots(len(envs), len(AGENTS), squeeze=False)
    styles = {"offset": ("o", "-"), "noise": ("s", "--")}
    for r, env in enumerate(envs):
        for c, agent in enumerate(AGENTS):
            ax = axes[r][c]
            if env is None:
                ax.text(0.5, 0.5, "no environments", ha="center", va="center", transform=ax.transAxes)
                ax.set_axis_off()
                continue
            cells = [e for e in rep["cells"] if e["env"] == env and e["agent"] == agent]
            by = {e["guide"]: e for e in cells}
            colour = registry.agent(agent).colour
            twin = by["none"]["iqm"]
            ax.axhspan(twin.lo, twin.hi, color="0.85", label="no guide (95 % CI)")
            ax.axhline(twin.value, color="0.5", lw=0.8)
            exact = by["exact"]
            for kind in ERROR_KINDS:
                series = sorted(
                    [exact] + [e for e in cells if e["kind"] == kind and e["error"] is not None],
                    key=lambda e: e["error"],
                )
                if len(series) < 2:
                    continue
                marker, ls = styles[kind]
                xs = [e["error"] for e in series]
                ys = [e["iqm"].value for e in series]
                err = [[e["iqm"].value - e["iqm"].lo for e in series], [e["iqm"].hi - e["iqm"].value for e in series]]
                ax.errorbar(xs, ys, yerr=err, marker=marker, ls=ls, color=colour, capsize=2, ms=3, label=kind)
            if "true" in by:
                ax.axhline(by["true"]["iqm"].value, color=colour, ls=":", lw=1, label="true (BFS)")
            if r == 0:
                ax.set_title(_agent_label(agent), fontsize=9)
            if c == 0:
                ax.set_ylabel(f"{_env_label(env)}\nIQM first solve run", fontsize=8)
            if r == len(envs) - 1:
                ax.set_xlabel("guide error (offset: / diameter; noise: / range)", fontsize=8)
            ax.tick_params(labelsize=7)
    handles, labels = axes[0][0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncol=len(handles), fontsize=8)
    return fig


def render(
    results: str, envs, guide_ids=GUIDES, seeds=0, instances=0, limits=None, md=None, tex=None, png=None, pdf=None
):
    """Write the study's outputs; returns the report."""
    from gdir.results import write_text_atomic

    rep = report(results, envs, guide_ids, seeds, instances, limits)
    if md:
        write_text_atomic(md, render_md(rep))
    if tex:
        write_text_atomic(tex, render_tex(rep))
    if png or pdf:
        from gdir.figures.render import save

        save(guides_figure(rep), png=png, pdf=pdf)
    return rep
