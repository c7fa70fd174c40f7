"""Tables 1-39 as data, rendered as LaTeX (booktabs) and Markdown through jinja2 templates.

One builder per table *shape* turns cached cell results into a :class:`TableData` (row labels,
column labels, printed values, bold cells); one template per output format renders any of
them.  The checker (:mod:`gdir.check`) compares the same :class:`TableData` with the
published numbers, so what is rendered is exactly what is checked.

Printing follows the paper: ``k/100`` solve rates, integers for runs and memory sizes, one
decimal for steps, ``-`` where a cell is unsolved (or has no memory, for Random).  A cell
whose result has not been computed yet prints as ``?`` and is never invented.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

from gdir import experiments as ex
from gdir.results import load_results

DASH = "-"
MISSING = "?"
AGENT_COLUMNS = ("Solve Rate", "First Solve Run", "Memory Size", "Avg", "Min", "Max")
AGENT_GROUPS = (("Overall", 1), ("First Solve", 2), ("Steps to Solve", 3))
AGENT_SUBHEAD = ("Solve Rate", "Run", "Memory size", "Avg", "Min", "Max")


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


# --- printing ----------------------------------------------------------------------------------


def fmt_steps(x: float | None) -> str:
    return DASH if x is None else f"{x:.1f}"


def fmt_int(x) -> str:
    return DASH if x is None else str(int(x))


def round_half_up(x: Decimal, places: int = 1) -> Decimal:
    return x.quantize(Decimal(1).scaleb(-places), rounding=ROUND_HALF_UP)


def agent_values(result: dict | None) -> list[str]:
    """The six printed values of one per-agent row (Tables 5, 8-35, 37, 38)."""
    if result is None:
        return [MISSING] * 6
    s = result["summary"]
    mem = s["first_solve_memory"]
    return [
        f"{s['solve_count']}/{s['runs']}",
        fmt_int(s["first_solve_run"]),
        fmt_int(mem),
        fmt_steps(s["steps_avg"]),
        fmt_steps(s["steps_min"]),
        fmt_steps(s["steps_max"]),
    ]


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


AGENT_BETTER = (True, False, False, False, False, False)


# --- shapes ------------------------------------------------------------------------------------


def _results(cells, root) -> dict[str, dict]:
    return load_results(root, [c.id for c in cells])


def agent_table(number: int, root) -> TableData:
    """Per-agent results of one environment (Tables 8-19, 25-35, 37, 38)."""
    rows_cells = ex.table_rows(number)
    res = _results([c for _, c in rows_cells], root)
    rows = [(label, agent_values(res.get(c.id))) for label, c in rows_cells]
    env, replay = ex.AGENT_TABLES[number]
    caption = f"Performance results for {ENV_TITLES[env]}" + ("" if replay else " (Without Hippocampal Replay)")
    return TableData(
        number,
        caption,
        "Agent",
        list(AGENT_COLUMNS),
        rows,
        list(AGENT_GROUPS),
        list(AGENT_SUBHEAD),
        bold_best(rows, AGENT_BETTER),
        kind="agents",
        sources={(label, None): (c.id,) for label, c in rows_cells},
    )


def trial_average(rows: list[list[str]], budget: int = ex.RUNS) -> list[str]:
    """The ``Avg`` row of Tables 20-24 (reference semantics, "Averages over trials").

    Per-trial values are averaged as printed and rounded half up to one decimal; the solve
    rate over all trials; an unsolved trial counts as first solve run ``budget``; memory size
    and steps over the trials that solved.
    """
    solved = [r for r in rows if r[1] != DASH]

    def avg(values: list[Decimal]) -> str:
        if not values:
            return DASH
        return str(round_half_up(sum(values, Decimal(0)) / len(values)))

    rate = avg([Decimal(r[0].split("/")[0]) for r in rows])
    first = avg([Decimal(r[1]) if r[1] != DASH else Decimal(budget) for r in rows])
    return [
        f"{rate}/{budget}" if rate != DASH else DASH,
        first,
        avg([Decimal(r[2]) for r in solved]),
        avg([Decimal(r[3]) for r in solved]),
        avg([Decimal(r[4]) for r in solved]),
        avg([Decimal(r[5]) for r in solved]),
    ]


def trials_table(number: int, root) -> TableData:
    """Explore-Count with random intrinsic rewards across 10 trials (Tables 20-24)."""
    rows_cells = ex.table_rows(number)
    res = _results([c for _, c in rows_cells], root)
    rows = [(label, agent_values(res.get(c.id))) for label, c in rows_cells]
    values = [v for _, v in rows]
    if any(MISSING in v for v in values):
        avg = [MISSING] * 6
    else:
        avg = trial_average(values)
    rows.append(("Avg", avg))
    r = ex.RANDOM_TABLES[number]
    caption = (
        f"Performance results for Explore-Count GDIR on Walled Maze 100x100 across 10 trials "
        f"(Random Intrinsic Reward between [-{r},0])"
    )
    sources = {(label, None): (c.id,) for label, c in rows_cells}
    sources[("Avg", None)] = tuple(c.id for _, c in rows_cells)
    return TableData(
        number,
        caption,
        "Trial",
        list(AGENT_COLUMNS),
        rows,
        list(AGENT_GROUPS),
        list(AGENT_SUBHEAD),
        kind="agents",
        sources=sources,
    )


def ppo_set_value(result: dict | None) -> str:
    if result is None:
        return MISSING
    return fmt_int(result["summary"]["first_solve_run"])


def ppo_average(values: list[str], budget: int = ex.RUNS) -> str:
    """Mean first solve run over the sets, an unsolved set counted as ``budget`` (Tables 36, 39)."""
    if not values or MISSING in values:
        return MISSING
    nums = [Decimal(v) if v != DASH else Decimal(budget) for v in values]
    return str(round_half_up(sum(nums, Decimal(0)) / len(nums)))


def ppo_table(number: int, root) -> TableData:
    """First solve run of 10 PPO sets per row (Tables 36 and 39)."""
    rows_cells = ex.table_rows(number)
    res = _results([c for _, c in rows_cells], root)
    rows = []
    sources = {}
    for label, _, _ in ex.PPO_TABLES[number]:
        sets = [c for lab, c in rows_cells if lab == label]
        vals = [ppo_set_value(res.get(c.id)) for c in sets]
        rows.append((label, vals + [ppo_average(vals)]))
        sources[(label, None)] = tuple(c.id for c in sets)
        sources |= {(label, str(k + 1)): (c.id,) for k, c in enumerate(sets)}
    env = "Cart Pole" if number == 36 else "Mountain Car"
    caption = (
        f"First Solve results across 10 sets of 100 runs for PPO on {env}. If unsolved after 100 runs, "
        "we count it as the first solve occurring at the 100th run for the average score."
    )
    columns = [str(k + 1) for k in range(ex.PPO_SETS)] + ["Average"]
    return TableData(
        number,
        caption,
        "Environment" if number == 36 else "State",
        columns,
        rows,
        [("Set", ex.PPO_SETS), ("", 1)],
        None,
        kind="grid",
        sources=sources,
    )


#: Tables 1-3: columns (label, appendix table).
GRID_COLUMNS = {
    1: [
        ("Unwalled 10", 8),
        ("Unwalled 20", 9),
        ("Unwalled 100", 10),
        ("Walled 10", 14),
        ("Walled 20", 15),
        ("Walled 100", 16),
        ("Hanoi 3", 25),
        ("Hanoi 7", 26),
        ("Nim 11", 27),
        ("Nim 21", 28),
        ("Nim 1001", 29),
    ],
    3: [
        ("Cart Pole 50", 30),
        ("Cart Pole 50R", 31),
        ("Cart Pole 100", 32),
        ("Cart Pole 100R", 33),
        ("Cart Pole 175", 34),
        ("Cart Pole 175R", 35),
        ("Mountain Car Normal", 37),
        ("Mountain Car Repeat", 38),
    ],
}
GRID_COLUMNS[2] = GRID_COLUMNS[1]
GRID_GROUPS = {
    1: [("Unwalled", 3), ("Walled", 3), ("Hanoi", 2), ("Nim", 3)],
    3: [("Cart Pole", 6), ("Mountain Car", 2)],
}
GRID_GROUPS[2] = GRID_GROUPS[1]
#: Table 3's PPO rows: (label, agent) -> the Table 36/39 row of each column.
PPO_GRID_ROWS = (("PPO (Discretized State)", "ppo-discrete"), ("PPO (Continuous State)", "ppo-continuous"))


def summary_grid(number: int, root) -> TableData:
    """First solve run (Tables 1, 3) or min steps (Table 2) of every agent per environment."""
    column = "First Solve Run" if number in (1, 3) else "Min"
    appendix = {t: agent_table(t, root) for _, t in GRID_COLUMNS[number]}
    rows = []
    sources = {}
    if number == 3:
        for label, agent in PPO_GRID_ROWS:
            vals = []
            for name, t in GRID_COLUMNS[3]:
                env = ex.ppo_env(ex.AGENT_TABLES[t][0])
                ppo_no = 36 if env.startswith("cartpole") else 39
                ppo = ppo_table(ppo_no, root)
                row = next(lab for lab, e, a in ex.PPO_TABLES[ppo_no] if e == env and a == agent)
                vals.append(ppo.cell(row, "Average"))
                sources[(label, name)] = ppo.source(row, "Average")
            rows.append((label, vals))
    for label, _ in ex.AGENT_ROWS:
        vals = []
        for name, t in GRID_COLUMNS[number]:
            v = appendix[t].cell(label, column)
            if number == 2 and v not in (DASH, MISSING) and v.endswith(".0"):
                v = v[:-2]  # Table 2 prints whole steps
            vals.append(v)
            sources[(label, name)] = appendix[t].source(label, column)
        rows.append((label, vals))
    titles = {
        1: "First Solve Run for Discrete State Environments (lower is better, '-' means unsolved)",
        2: "Min Steps to solve for Discrete State Environments (lower is better, '-' means unsolved)",
        3: "First Solve Run for Continuous State Environments (lower is better, '-' means unsolved). "
        "PPO results are averaged over 10 trials (refer to Tables 36 and 39 for details).",
    }
    columns = [c for c, _ in GRID_COLUMNS[number]]
    return TableData(
        number,
        titles[number],
        "Agent",
        columns,
        rows,
        GRID_GROUPS[number],
        [c.split(" ", 1)[1] if number != 3 else c.rsplit(" ", 1)[1] for c in columns],
        bold_best(rows, (False,) * len(columns)),
        sources=sources,
    )


ABLATION_COLUMNS = ("Manhattan", "0", "[-1,0]", "[-5,0]", "[-10,0]", "[-20,0]", "[-50,0]")
ABLATION_ROWS = (("First Solve", 1), ("Solve Rate", 0), ("Memory Size", 2), ("Min Steps", 4))


def ablation_table(root) -> TableData:
    """Table 4: Explore-Count GDIR on Walled Maze 100x100 with different intrinsic rewards."""
    t16 = agent_table(16, root)
    sources = (
        [t16.cell("Explore-Count GDIR", c) for c in AGENT_COLUMNS],
        [t16.cell("Explore-Count", c) for c in AGENT_COLUMNS],
    )
    cols = list(sources)
    col_sources = [t16.source("Explore-Count GDIR", None), t16.source("Explore-Count", None)]
    for t in sorted(ex.RANDOM_TABLES):
        trials = trials_table(t, root)
        cols.append(dict(trials.rows)["Avg"])
        col_sources.append(trials.source("Avg", None))
    rows = [(label, [col[i] for col in cols]) for label, i in ABLATION_ROWS]
    cell_sources = {
        (label, name): src
        for label, _ in ABLATION_ROWS
        for name, src in zip(ABLATION_COLUMNS, col_sources, strict=True)
    }
    caption = (
        "Performance of Explore-Count GDIR on Walled Maze 100x100 with different intrinsic rewards. "
        "For random intrinsic rewards in a given range [., 0], results are averaged over 10 trials."
    )
    return TableData(
        4,
        caption,
        "Attribute",
        list(ABLATION_COLUMNS),
        rows,
        [("", 1), ("Intrinsic Reward", 7)],
        sources=cell_sources,
    )


REPLAY_AGENTS = ("Go-Explore-Count", "Go-Explore-Count GDIR", "Explore-Count", "Explore-Count GDIR")


def replay_table(root) -> TableData:
    """Table 5: Walled Maze 100x100 with and without hippocampal replay ('*' = without)."""
    with_r, without = agent_table(16, root), agent_table(19, root)
    rows = []
    bold = set()
    sources = {}
    for agent in REPLAY_AGENTS:
        pair = [
            (agent, [with_r.cell(agent, c) for c in AGENT_COLUMNS]),
            (agent + "*", [without.cell(agent, c) for c in AGENT_COLUMNS]),
        ]
        base = len(rows)
        rows.extend(pair)
        sources[(agent, None)] = with_r.source(agent, None)
        sources[(agent + "*", None)] = without.source(agent, None)
        bold |= {(base + ri, ci) for ri, ci in bold_best(pair, AGENT_BETTER)}
    caption = (
        "Performance results for Walled Maze 100x100 with and without Hippocampal Replay. "
        "'*' represents without hippocampal replay. Bolded text represents better performance."
    )
    return TableData(
        5,
        caption,
        "Agent",
        list(AGENT_COLUMNS),
        rows,
        list(AGENT_GROUPS),
        list(AGENT_SUBHEAD),
        bold,
        kind="agents",
        sources=sources,
    )


SPEC_FIELDS = (
    ("State Space", "state_space"),
    ("Action Space", "action_space"),
    ("Start State", "start_state"),
    ("Goal State", "goal_state"),
    ("Max Timestep", "max_timestep"),
    ("Extrinsic Reward", "extrinsic_reward"),
    ("Intrinsic Reward", "intrinsic_reward"),
)


def spec_table(number: int) -> TableData:
    """Tables 6 and 7 from the environments' own metadata, with each maze drawn from its grid."""
    from gdir.envs import make_env

    env_ids = (
        ("unwalled-maze-10", "walled-maze-10", "hanoi-3", "nim-11") if number == 6 else ("cartpole-50", "mountaincar")
    )
    envs = [make_env(e) for e in env_ids]
    infos = [e.info() for e in envs]
    rows = [(label, [getattr(i, attr) for i in infos]) for label, attr in SPEC_FIELDS]
    notes = []
    for env_id, env in zip(env_ids, envs, strict=True):
        if hasattr(env, "drawing"):
            notes.append(f"{env_id} (X agent, D door, # brick, . free):")
            notes.extend(env.drawing())
    caption = (
        "List of discrete state environments and their specifications"
        if number == 6
        else "List of continuous state environments and their specifications"
    )
    return TableData(number, caption, "", [i.name for i in infos], rows, notes=notes, kind="spec")


ENV_TITLES = {
    "unwalled-maze-10": "Unwalled Maze 10x10",
    "unwalled-maze-20": "Unwalled Maze 20x20",
    "unwalled-maze-100": "Unwalled Maze 100x100",
    "walled-maze-10": "Walled Maze 10x10",
    "walled-maze-20": "Walled Maze 20x20",
    "walled-maze-100": "Walled Maze 100x100",
    "hanoi-3": "Towers of Hanoi with 3 disks",
    "hanoi-7": "Towers of Hanoi with 7 disks",
    "nim-11": "Nim with 11 matches",
    "nim-21": "Nim with 21 matches",
    "nim-1001": "Nim with 1001 matches",
    "cartpole-50": "Cart Pole with 50 timesteps (binary reward)",
    "cartpole-50r": "Cart Pole with 50 timesteps and repeated states (binary reward)",
    "cartpole-100": "Cart Pole with 100 timesteps (binary reward)",
    "cartpole-100r": "Cart Pole with 100 timesteps and repeated states (binary reward)",
    "cartpole-175": "Cart Pole with 175 timesteps (binary reward)",
    "cartpole-175r": "Cart Pole with 175 timesteps and repeated states (binary reward)",
    "mountaincar": "Mountain Car (binary reward)",
    "mountaincar-repeat": "Mountain Car with 10 repeated actions (binary reward)",
}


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


# --- rendering ---------------------------------------------------------------------------------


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
    return env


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


def render(data: TableData, fmt: str) -> str:
    """Render a table as ``md`` or ``tex``."""
    if fmt not in ("md", "tex"):
        raise ValueError(f"unknown format {fmt!r}; valid: md, tex")
    template = _jinja().get_template(f"{'spec' if data.kind == 'spec' else 'grid'}.{fmt}.j2")
    cells = [
        (label, [(v, (ri, ci) in data.bold) for ci, v in enumerate(values)])
        for ri, (label, values) in enumerate(data.rows)
    ]
    return template.render(t=data, cells=cells)


def render_table(number: int, fmt: str, results_root="results") -> str:
    return render(table_data(number, results_root), fmt)


def write_text_atomic(path, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
