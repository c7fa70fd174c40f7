"""Claims of Section 4 (the environments): which environment is hard, what the baselines meet."""

from __future__ import annotations

from gdir.claims.common import (
    CARTPOLE,
    DISCRETE_FAMILIES,
    PAPER_ENVS,
    PPO,
    PPO_ENVS,
    TABLE_AGENTS,
    TD_Q_TRAIN,
    UNWALLED,
    WALLED,
    lab,
    ppo_solves,
    sequence_items,
    solved_fraction,
    unsolved_item,
)
from gdir.claims.engine import ALL, EFFECT, MOST, Part, check, claim, compare
from gdir.claims.views import View

DIFFICULTY = (
    "Difficulty is read as the fraction of the (environment, agent) cells of the family's tables (Tables 8-29, "
    "the 11 agents) that are solved within 100 runs: fewer solved, harder."
)


def _fractions(v: View) -> dict[str, tuple[float, int, int]]:
    return {name: solved_fraction(v, envs) for name, envs in DISCRETE_FAMILIES}


def _frac(x: tuple[float, int, int]) -> str:
    return f"{x[1]}/{x[2]} = {x[0]:.2f}"


@claim(
    "C52",
    section="4 Experiments",
    tables=tuple(range(8, 40)),
    quote="This will pose difficulty for traditional RL algorithms, and hence enable us to explore the limits of our proposed Go-Explore variants.",
    lenient=(
        "'traditional RL algorithms' as the tabular baselines Section 4.1 names (TD-Learning, Q-Learning)",
        lambda v: Part(
            "TD/Q leave the environment unsolved",
            MOST,
            tuple(unsolved_item(v, e, a) for e in PAPER_ENVS for a in TD_Q_TRAIN),
        ),
    ),
    reading=(
        "the sparse rewards pose difficulty for the traditional RL algorithms, which the abstract names (PPO, "
        "TD-Learning, Q-Learning): most of their cells are unsolved within 100 runs (TD/Q: their Train rows in "
        "the 19 environments of Tables 8-38; PPO: the majority of its 10 sets unsolved, in the 5 environments of "
        "Tables 36 and 39)."
    ),
)
def sparse_rewards_hard_for_traditional(v: View):
    items = [unsolved_item(v, e, a) for e in PAPER_ENVS for a in TD_Q_TRAIN]
    for e in PPO_ENVS:
        for p in PPO:
            s, n = v.sets_solved(e, p)
            items.append(check(f"{e}: {lab(p)}", n - s > n / 2, f"{s}/{n} sets solve"))
    return Part("traditional algorithms leave the environment unsolved", MOST, tuple(items))


@claim(
    "C53",
    section="4.1 Discrete state environments",
    tables=(8, 9, 10, 14, 15, 16),
    quote="The unwalled and walled mazes are designed to test easy and difficult spatial navigation respectively.",
    reading=(
        "the walled maze is the harder one at every size: of the 11 agents of Tables 8-10 and 14-16, fewer solve "
        "the walled maze than the unwalled maze of the same size (10, 20, 100)."
    ),
)
def walled_harder_than_unwalled(v: View):
    items = []
    for u, w in zip(UNWALLED, WALLED):
        nu = sum(v.solved(u, a) for a in TABLE_AGENTS)
        nw = sum(v.solved(w, a) for a in TABLE_AGENTS)
        items.append(compare(f"{w} vs {u}: agents that solve", nw, nu))
    return Part("fewer agents solve the walled maze", ALL, tuple(items))


@claim(
    "C54",
    section="4.1 Discrete state environments",
    tables=(8, 9, 10, 14, 15, 16, 25, 26),
    quote=(
        "Towers of Hanoi is a more difficult search problem with a specific sequence of moves to follow, though there "
        "is room for a few redundant moves to achieve the goal since we give the agents a move limit which is 4 "
        "times more than the optimal number of moves needed."
    ),
    reading=(
        "Towers of Hanoi is more difficult than the mazes the previous sentence introduces: its solved fraction is "
        "lower than the unwalled maze's and than the walled maze's. " + DIFFICULTY
    ),
    notes="The move limit (Table 6: 2^(N+2), about 4 times the optimum 2^N - 1) is the setup, not a result.",
)
def hanoi_harder_than_mazes(v: View):
    f = _fractions(v)
    items = [
        compare(
            f"Towers of Hanoi vs {name}: solved fraction", f["Towers of Hanoi"][0], f[name][0], fmt=lambda x: f"{x:.2f}"
        )
        for name in ("Unwalled Maze", "Walled Maze")
    ]
    return Part("Towers of Hanoi solved less often", ALL, tuple(items))


@claim(
    "C55",
    section="4.1 Discrete state environments",
    tables=tuple(range(8, 30)),
    quote=(
        "Nim, repackaged as a single player environment with perfect play opponent (See Section D for strategy for "
        "perfect play), is the hardest search problem whereby we only have one possible option per move in order to "
        "win the perfect play opponent."
    ),
    reading="Nim is the hardest discrete family: its solved fraction is lower than each other family's. " + DIFFICULTY,
)
def nim_hardest(v: View):
    f = _fractions(v)
    items = [
        compare(f"Nim vs {name}: solved fraction", f["Nim"][0], f[name][0], fmt=lambda x: f"{x:.2f}")
        for name, _ in DISCRETE_FAMILIES
        if name != "Nim"
    ]
    return Part("Nim solved least often", ALL, tuple(items), note="; ".join(f"{k} {_frac(x)}" for k, x in f.items()))


@claim(
    "C56",
    section="4.1 Discrete state environments",
    tables=tuple(range(8, 30)),
    quote="These environments are proposed in order to test the efficiency of the Go-Explore variants on problems of increasing difficulty.",
    reading=(
        "in the order Section 4.1 lists them (Unwalled Maze, Walled Maze, Towers of Hanoi, Nim) the families are "
        "of increasing difficulty: the solved fraction falls at every step. " + DIFFICULTY
    ),
)
def discrete_increasing_difficulty(v: View):
    f = _fractions(v)
    items = sequence_items({k: x[0] for k, x in f.items()}, -1, str)
    return Part(
        "solved fraction falls along the order",
        ALL,
        tuple(items),
        note="; ".join(f"{k} {_frac(x)}" for k, x in f.items()),
    )


@claim(
    "C57",
    section="4.2 Continuous state environments",
    tables=(30, 31, 32, 33, 34, 35, 37),
    quote=(
        "Cart Pole is a problem where we need to continue to maintain the initial state of a balanced pole which we "
        "were in, while Mountain Car is a challenging problem with a goal state that requires going further away "
        "from it to reach it."
    ),
    reading=(
        "Mountain Car is the challenging one: fewer of the 11 agents of Table 37 solve it than solve each Cart "
        "Pole variant (Tables 30-35)."
    ),
)
def mountaincar_challenging(v: View):
    m = sum(v.solved("mountaincar", a) for a in TABLE_AGENTS)
    items = [
        compare(f"mountaincar vs {e}: agents that solve", m, sum(v.solved(e, a) for a in TABLE_AGENTS))
        for e in CARTPOLE
    ]
    return Part("fewer agents solve Mountain Car", ALL, tuple(items))


@claim(
    "C58",
    section="4.2 Continuous state environments",
    tables=(36, 39),
    quote="To provide a baseline, we also compare the performance of the Go-Explore variants against the competitive PPO agent.",
    reading=(
        "PPO is competitive on these sparse tasks: each PPO agent solves each environment it is run on (Tables 36 "
        "and 39) in at least one of its 10 sets (its mean is a number, not '-')."
    ),
    notes="'competitive' names no standard of comparison; the weakest reading that the tables can refute is taken.",
)
def ppo_competitive(v: View):
    return ppo_solves(v, PPO_ENVS, quantifier=EFFECT)
