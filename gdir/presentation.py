"""How the paper's environment families and agents are shown: labels, colours, order, titles.

Plain data keyed by record name, the one place for these facts.  No cell's computation imports
this module: the registry's records (:mod:`gdir.registry`) read it on first access to a
presentation attribute (``label``, ``colour``, ``order``, ...), which only the renderers, the
frame and the listings make.  A result's key is what its computation loads (:mod:`gdir.key`),
so relabelling, recolouring or reordering here stales no result
(``tests/test_presentation.py``).

A record that passes a presentation value itself (a plugin's) keeps it; a value missing from
both falls back to the registry's default (the record's name for a label, after the paper's
for the order).
"""

from __future__ import annotations

#: Environment families: ``label`` (the family in the paper's words), ``order`` (position in
#: the paper's environment order, Tables 8-38; none: after the paper's, by name), ``env_label``
#: (``params -> str``, an environment's name in figures), ``env_title`` (``params -> str``, in a
#: table caption), ``gdir`` (the goal-directed intrinsic reward in words), ``instance`` (what
#: an instance suffix varies, in words).
ENV_FAMILIES: dict[str, dict] = {
    "unwalled-maze": {
        "label": "Unwalled Maze",
        "order": 1,
        "env_label": lambda p: f"Unwalled Maze {p[0]}x{p[0]}",
        "gdir": "-(Manhattan distance of agent to door)/(Height+Width-2)",
        "instance": "the brick layout: bricks drawn from a generator seeded with S instead of 1",
    },
    "walled-maze": {
        "label": "Walled Maze",
        "order": 2,
        "env_label": lambda p: f"Walled Maze {p[0]}x{p[0]}",
        "gdir": "-(Manhattan distance of agent to door)/(Height+Width-2)",
    },
    "hanoi": {
        "label": "Towers of Hanoi",
        "order": 3,
        "env_label": lambda p: f"Towers of Hanoi {p[0]}",
        "env_title": lambda p: f"Towers of Hanoi with {p[0]} disks",
        "gdir": "(Number of disks matching goal state - N)/N",
    },
    "nim": {
        "label": "Nim",
        "order": 4,
        "env_label": lambda p: f"Nim {p[0]}" + ("" if p[1] == 3 else f"-k{p[1]}"),
        "env_title": lambda p: f"Nim with {p[0]} matches" + ("" if p[1] == 3 else f" (remove 1-{p[1]})"),
        "gdir": "-Matchsticks remaining after move/N",
    },
    "cartpole": {
        "label": "Cart Pole",
        "order": 5,
        "env_label": lambda p: f"Cart Pole {p[0]}{'R' if p[1] else ''}",
        "env_title": lambda p: (
            f"Cart Pole with {p[0]} timesteps{' and repeated states' if p[1] else ''} (binary reward)"
        ),
        "gdir": "-0.5|x_c|/2.4 - 0.5|p_theta|/0.2095",
        "instance": "the start state: where gymnasium's own reset(seed=S) puts it instead of the forced start",
    },
    "mountaincar": {
        "label": "Mountain Car",
        "order": 6,
        "env_label": lambda p: "Mountain Car" + (" (repeated actions)" if p[0] else ""),
        "env_title": lambda p: (
            "Mountain Car with 10 repeated actions (binary reward)" if p[0] else "Mountain Car (binary reward)"
        ),
        "gdir": "x - 0.5",
        "instance": "the start state: where gymnasium's own reset(seed=S) puts it instead of the forced start",
    },
    # the plugins shipped in gdir/envs/ (entry points minigrid, frozenlake, acrobot)
    "minigrid-doorkey": {
        "label": "MiniGrid DoorKey",
        "env_label": lambda p: f"MiniGrid DoorKey {p[0]}x{p[0]}",
        "gdir": "-(Manhattan distance of agent to goal)/(Width+Height-6)",
        "instance": "the layout and start: MiniGrid's reset(seed=S) (the plain id: seed 1)",
    },
    "minigrid-fourrooms": {
        "label": "MiniGrid FourRooms",
        "gdir": "-(Manhattan distance of agent to goal)/(Width+Height-6)",
        "instance": "the layout and start: MiniGrid's reset(seed=S) (the plain id: seed 1)",
    },
    "minigrid-multiroom": {
        "label": "MiniGrid MultiRoom",
        "env_label": lambda p: f"MiniGrid MultiRoom N{p[0]}-S{p[1]}",
        "gdir": "-(Manhattan distance of agent to goal)/(Width+Height-6)",
        "instance": "the layout and start: MiniGrid's reset(seed=S) (the plain id: seed 1)",
    },
    "frozenlake": {
        "label": "FrozenLake",
        "env_label": lambda p: f"FrozenLake {p[0]}x{p[0]}",
        "gdir": "-(Manhattan distance of agent to goal)/(2N-2)",
        "instance": "the map: gymnasium's generate_random_map(size=N, seed=S)",
    },
    "acrobot": {
        "label": "Acrobot",
        "gdir": "-cos(theta1) - cos(theta1 + theta2) - 1",
        "instance": "the start state: where gymnasium's own reset(seed=S) puts it",
    },
}

#: Agent families: ``label`` in words, ``order`` (the paper's).
AGENT_FAMILIES: dict[str, dict] = {
    "tabular": {"label": "Tabular", "order": 1},
    "go-explore": {"label": "Go-Explore", "order": 2},
    "ppo": {"label": "PPO", "order": 3},
    "guided": {"label": "Go-Explore under a guide", "order": 4},
}

#: Agents: ``label`` (the paper's row label; for a parametrised agent a format string over its
#: parameters), ``colour`` (matplotlib colour in every figure; a GDIR agent shares its twin's
#: hue), ``order`` (the rows of Tables 8-19, then the rest), ``short_label`` (the figures'
#: legend label where it differs), ``accent`` (a colour of its own beside its twin, the maze
#: paths).
AGENTS: dict[str, dict] = {
    "random": {"label": "Random", "colour": "#7f7f7f", "order": 1},
    "td-train": {"label": "TD-Learning (Train)", "colour": "#bcbd22", "order": 2},
    "td-test": {"label": "TD-Learning (Test)", "colour": "#17becf", "order": 3},
    "q-train": {"label": "Q-Learning (Train)", "colour": "#8c564b", "order": 4},
    "q-test": {"label": "Q-Learning (Test)", "colour": "#e377c2", "order": 5},
    "go-explore": {"label": "Go-Explore", "colour": "#9467bd", "order": 6},
    "go-explore-gdir": {"label": "Go-Explore GDIR", "colour": "#9467bd", "order": 7},
    "go-explore-count": {"label": "Go-Explore-Count", "colour": "#1f77b4", "order": 8},
    "go-explore-count-gdir": {"label": "Go-Explore-Count GDIR", "colour": "#1f77b4", "order": 9},
    "explore-count": {"label": "Explore-Count", "colour": "#d62728", "order": 10},
    "explore-count-gdir": {"label": "Explore-Count GDIR", "colour": "#d62728", "order": 11, "accent": "#ff7f0e"},
    "explore-count-random-R": {"label": "Explore-Count random [-{R},0]", "colour": "k", "order": 12},
    "ppo-discrete": {
        "label": "PPO (Discretized State)",
        "colour": "#2ca02c",
        "order": 13,
        "short_label": "PPO (discrete)",
    },
    "ppo-continuous": {
        "label": "PPO (Continuous State)",
        "colour": "#98df8a",
        "order": 14,
        "short_label": "PPO (continuous)",
    },
    # The guide study's agents (gdir/guides.py, gdir's own gdir.agents plugin): the GDIR agent's hue.
    "go-explore-gdir-guide-G": {"label": "Go-Explore GDIR, guide {guide}", "colour": "#9467bd", "order": 15},
    "go-explore-count-gdir-guide-G": {"label": "Go-Explore-Count GDIR, guide {guide}", "colour": "#1f77b4", "order": 16},
    "explore-count-gdir-guide-G": {"label": "Explore-Count GDIR, guide {guide}", "colour": "#d62728", "order": 17},
}
