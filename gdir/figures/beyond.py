"""The beyond figure: the paper's agents on the extra environments (``gdir beyond --png``).

One panel per environment: each agent row's first solve run (IQM over seeds, and over instances
where the environment has them) with its stratified-bootstrap 95 % interval, drawn from the
report of :func:`gdir.beyond.beyond_report`, so that the figure and ``beyond.md`` show the same
numbers.  The twin without GDIR of a GDIR agent has a hollow marker of the same colour (the
registry gives twins one colour), next to it in the registry's row order; labels are the
registry's.  Not one of the ``python -m gdir.figures``
figures: it needs the config's env ids, and its code record is the beyond rule's.

The figure fits whatever the number of environments: the title wraps to the figure's width, the
legend takes as many columns as fit in it, and every panel's vertical range holds every interval
drawn (``tests/test_beyond.py`` checks the drawn Figure).
"""

from __future__ import annotations

from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from gdir import registry
from gdir.beyond import _capped
from gdir.figures.plots import _grid, _plain_log, agent_colour, agent_label, env_label

#: (report key, x offset, marker) of the two variations.
AXES = (("seeds", -0.15, "o"), ("instances", 0.15, "s"))


def _row_label(entry) -> str:
    agent = agent_label(entry["agent"])
    return agent if entry["replay"] or not registry.agent(entry["agent"]).replay else f"{agent} (no replay)"


def beyond_figure(report: dict) -> Figure:
    """First solve run IQM [95 % CI] per agent row, over seeds and over instances, per environment."""
    infos = report["envs"]
    drawn = [e[key]["first_solve"] for e in report["cells"] for key, _, _ in AXES if isinstance(e[key], dict)]
    top = max([float(e["ours"]) for e in report["cells"]] + [s.hi for s in drawn] + [1.0])
    bottom = min([0.8] + [s.lo / 1.25 for s in drawn if s.lo > 0])
    fig, axes = _grid(max(len(infos), 1), min(max(len(infos), 1), 2), size=(6.4, 3.4))
    if not infos:
        axes[0].text(
            0.5,
            0.5,
            "no environments beyond the paper (config extra_envs is empty)",
            ha="center",
            va="center",
            transform=axes[0].transAxes,
        )
        axes[0].set_axis_off()
    twins = {n for _, n in registry.gdir_twins()}  # the twins without GDIR
    capped_any = any(_capped(info, report) for info in infos)
    for ax, info in zip(axes, infos, strict=False):
        entries = [e for e in report["cells"] if e["env"] == info["env"]]
        for i, e in enumerate(entries):
            for key, dx, marker in AXES:
                s = e[key]
                if not isinstance(s, dict):
                    continue
                est = s["first_solve"]
                colour = agent_colour(e["agent"])
                line = ax.errorbar(
                    [i + dx],
                    [est.value],
                    yerr=[[est.value - est.lo], [est.hi - est.value]],
                    fmt=marker,
                    ms=5,
                    color=colour,
                    mfc="white" if e["agent"] in twins else colour,
                    capsize=2,
                    lw=1,
                )
                line.lines[0].set_gid(f"{info['env']}:{e['agent']}:{'replay' if e['replay'] else 'no-replay'}:{key}")
        ax.set_xticks(
            range(len(entries)), [_row_label(e) for e in entries], rotation=45, ha="right", fontsize="x-small"
        )
        _plain_log(ax)
        ax.set_ylim(bottom, top * 1.3)
        ax.set_ylabel("first solve run (IQM)")
        capped = _capped(info, report)  # config beyond_limits
        ax.set_title(env_label(info["env"]) + (f" ({capped})" if capped else ""), fontsize="medium")
    handles = [
        Line2D([], [], color="0.3", marker="o", ls="none", label="over agent seeds (95% CI)"),
        Line2D([], [], color="0.3", marker="s", ls="none", label="over environment instances (95% CI)"),
        Line2D(
            [], [], color="0.3", marker="o", mfc="white", ls="none", label="hollow: a GDIR agent's twin without GDIR"
        ),
    ]
    fig.suptitle(
        f"Beyond the paper: first solve run over {report['seeds']} seeds and {report['instances']} "
        "instances (unsolved = the run budget)" + ("; fewer where a panel says" if capped_any else ""),
        wrap=True,
    )
    _legend_fitting(fig, handles)
    return fig


def _legend_fitting(fig: Figure, handles) -> None:
    """The legend below the panels, in as many columns (at most one per entry) as fit in the figure's width."""
    for ncol in range(len(handles), 0, -1):
        legend = fig.legend(handles=handles, loc="outside lower center", ncol=ncol, fontsize="small", frameon=False)
        fig.draw_without_rendering()
        box = legend.get_window_extent()
        if ncol == 1 or (box.x0 >= 0 and box.x1 <= fig.bbox.width):
            return
        legend.remove()
