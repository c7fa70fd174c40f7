"""The environment specifications, from the environments' own metadata (Tables 6 and 7).

The metadata is plain text (the Markdown tables print it as it is).  In LaTeX, the values that
hold a formula are set as math from :data:`TEX_MATH` (keyed by the exact metadata text); every
other value is escaped text.  ``tests/test_latex.py`` fails when a value that looks like a
formula (an operator, or a lone variable such as ``N``) has no entry, so new metadata cannot
slip into LaTeX as escaped symbols.  The maze drawings go below the table, side by side, in
a small monospace font.
"""

from __future__ import annotations

import re

from gdir.tables.data import TableData
from gdir.tables.format import tex_escape

#: LaTeX of the metadata values that hold formulas (exact text -> LaTeX).
TEX_MATH = {
    "Remove 1-K matchstick(s)": r"Remove $1$--$K$ matchstick(s)",
    "Agent at top left (0, 0), door at bottom right (N-1, N-1)": (
        r"Agent at top left $(0, 0)$, door at bottom right $(N-1, N-1)$"
    ),
    "N disks stacked smallest to largest from top to bottom on pole A": (
        r"$N$ disks stacked smallest to largest from top to bottom on pole A"
    ),
    "N disks stacked smallest to largest from top to bottom on pole C": (
        r"$N$ disks stacked smallest to largest from top to bottom on pole C"
    ),
    "N matchsticks; the agent moves first against a perfect opponent": (
        r"$N$ matchsticks; the agent moves first against a perfect opponent"
    ),
    "Height*Width": r"$\mathit{Height} \times \mathit{Width}$",
    "2^(N+2)": r"$2^{N+2}$",
    "N": r"$N$",
    "-(Manhattan distance of agent to door)/(Height+Width-2)": (
        r"$-($Manhattan distance of agent to door$)/{}$ $(\mathit{Height}+\mathit{Width}-2)$"
    ),
    "(Number of disks matching goal state - N)/N": r"(Number of disks matching goal state $- N)/N$",
    "-Matchsticks remaining after move/N": r"$-$Matchsticks remaining after move$/N$",
    "Cart x-position, cart velocity, pole angle, pole angular velocity": (
        r"Cart $x$-position, cart velocity, pole angle, pole angular velocity"
    ),
    "Car x-position, car velocity": r"Car $x$-position, car velocity",
    "x at -0.5, v at 0": r"$x$ at $-0.5$, $v$ at $0$",
    "Not reach early termination for N timesteps": r"Not reach early termination for $N$ timesteps",
    "Car at 0.5 x-position": r"Car at $0.5$ $x$-position",
    "-0.5|x_c|/2.4 - 0.5|p_theta|/0.2095": r"$-0.5|x_c|/2.4 - 0.5|p_\theta|/0.2095$",
    "x - 0.5": r"$x - 0.5$",
}
#: A value that looks like a formula: an operator, a signed number or range, a lone variable.
LOOKS_LIKE_MATH = re.compile(r"[\^|_*/]|(?<![\w'-])[NKxv](?![\w'-])|\d-|-\d")


def spec_tex(text: str) -> str:
    """The LaTeX of one specification value: math from :data:`TEX_MATH`, else escaped text."""
    return TEX_MATH.get(text) or tex_escape(text)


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
    from gdir import experiments as ex
    from gdir.envs import env_info, make_env

    env_ids = ex.SPEC_TABLES[number]
    envs = [make_env(e) for e in env_ids]
    infos = [env_info(e) for e in env_ids]
    rows = [(label, [getattr(i, attr) for i in infos]) for label, attr in SPEC_FIELDS]
    notes = []
    drawings = []
    for env_id, env in zip(env_ids, envs, strict=True):
        if hasattr(env, "drawing"):
            notes.append(f"{env_id} (X agent, D door, # brick, . free):")
            notes.extend(env.drawing())
            drawings.append((env_id, env.drawing()))
    caption = (
        "List of discrete state environments and their specifications"
        if number == 6
        else "List of continuous state environments and their specifications"
    )
    return TableData(number, caption, "", [i.name for i in infos], rows, notes=notes, drawings=drawings, kind="spec")
