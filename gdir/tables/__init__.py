"""Tables 1-39 as data, rendered as LaTeX (booktabs) and Markdown through jinja2 templates.

Where things are:

- :mod:`.data`: :class:`TableData`, a table as printed (and the result cells behind each value);
- :mod:`.format`: the printing rules (number formats, ``-`` and ``?``, bolding, escaping);
- one builder per table shape: :mod:`.agents` (Tables 8-19, 25-35, 37, 38), :mod:`.trials`
  (20-24), :mod:`.ppo` (36, 39), :mod:`.grid` (1-3), :mod:`.ablation` (4), :mod:`.replay` (5),
  :mod:`.spec` (6, 7);
- :mod:`.render`: the jinja2 renderer (``templates/``) and atomic file writing.

:func:`table_data` picks the builder of a table number.  The checker (:mod:`gdir.check`)
compares the same :class:`TableData` with the published numbers, so what is rendered is exactly
what is checked.
"""

from __future__ import annotations

from gdir import experiments as ex
from gdir.tables.ablation import ABLATION_COLUMNS, ABLATION_ROWS, ablation_table
from gdir.tables.agents import (
    AGENT_BETTER,
    AGENT_COLUMNS,
    AGENT_GROUPS,
    AGENT_SUBHEAD,
    ENV_TITLES,
    agent_table,
    agent_values,
    env_table,
)
from gdir.tables.data import TableData
from gdir.tables.format import (
    DASH,
    MISSING,
    bold_best,
    fmt_int,
    fmt_steps,
    md_escape,
    round_half_up,
    tex_escape,
)
from gdir.tables.grid import GRID_COLUMNS, GRID_GROUPS, PPO_GRID_ROWS, summary_grid
from gdir.tables.ppo import ppo_average, ppo_set_value, ppo_table
from gdir.tables.render import render, write_text_atomic
from gdir.tables.replay import REPLAY_AGENTS, replay_table
from gdir.tables.spec import SPEC_FIELDS, spec_table
from gdir.tables.trials import trial_average, trials_table

__all__ = [
    "ABLATION_COLUMNS",
    "ABLATION_ROWS",
    "AGENT_BETTER",
    "AGENT_COLUMNS",
    "AGENT_GROUPS",
    "AGENT_SUBHEAD",
    "DASH",
    "ENV_TITLES",
    "GRID_COLUMNS",
    "GRID_GROUPS",
    "MISSING",
    "PPO_GRID_ROWS",
    "REPLAY_AGENTS",
    "SPEC_FIELDS",
    "TableData",
    "ablation_table",
    "agent_table",
    "agent_values",
    "bold_best",
    "env_table",
    "fmt_int",
    "fmt_steps",
    "md_escape",
    "ppo_average",
    "ppo_set_value",
    "ppo_table",
    "render",
    "render_table",
    "replay_table",
    "round_half_up",
    "spec_table",
    "summary_grid",
    "table_data",
    "tex_escape",
    "trial_average",
    "trials_table",
    "write_text_atomic",
]


def table_data(number: int, results_root="results") -> TableData:
    """The data of Table ``number`` (1-39) from the results under ``results_root``."""
    if number in (1, 2, 3):
        return summary_grid(number, results_root)
    if number == 4:
        return ablation_table(results_root)
    if number == 5:
        return replay_table(results_root)
    if number in (6, 7):
        return spec_table(number)
    if number in ex.RANDOM_TABLES:
        return trials_table(number, results_root)
    if number in ex.PPO_TABLES:
        return ppo_table(number, results_root)
    if number in ex.AGENT_TABLES:
        return agent_table(number, results_root)
    raise ValueError(f"unknown table {number}; valid: 1..39")


def render_table(number: int, fmt: str, results_root="results") -> str:
    return render(table_data(number, results_root), fmt)
