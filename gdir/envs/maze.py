"""Unwalled and Walled Maze (Table 6).

Positions are (row, column), row 0 at the top; a node is the integer ``row * N + column``.
Canonical actions: 0 left, 1 right, 2 up, 3 down.  A move is valid when it stays on the grid
and lands on a free cell or the door; moving onto the door gives reward 1 and ends the episode.
Step limit N×N.  GDIR: -(Manhattan distance to the door) / (H + W - 2).
"""

from __future__ import annotations

from gdir.envs.base import EnvInfo, Graph

ACTIONS = ("left", "right", "up", "down")
_MOVES = ((0, -1), (0, 1), (-1, 0), (1, 0))


class Maze(Graph):
    """An N×N grid maze with the agent at (0, 0) and the door at (N-1, N-1)."""

    sticky = True
    kind = ""

    def __init__(self, n: int, bricks: frozenset[tuple[int, int]]) -> None:
        super().__init__()
        self.n = n
        self.bricks = bricks
        self.start = 0
        self.door = n * n - 1
        self.step_limit = n * n
        self.env_id = f"{self.kind}-maze-{n}"
        free = [[(r, c) not in bricks for c in range(n)] for r in range(n)]
        scale = 2 * n - 2
        self._gdir = [-((n - 1 - r) + (n - 1 - c)) / scale for r in range(n) for c in range(n)]
        for r in range(n):
            for c in range(n):
                if not free[r][c]:
                    continue
                node = r * n + c
                succ = []
                for a, (dr, dc) in enumerate(_MOVES):
                    rr, cc = r + dr, c + dc
                    if 0 <= rr < n and 0 <= cc < n and free[rr][cc]:
                        succ.append((a, rr * n + cc))
                self._succ[node] = tuple(succ)

    def _successors(self, node):
        raise KeyError(f"{self.env_id}: node {node} is a brick")

    def goal_of(self, node: int) -> int:
        return 1 if node == self.door else 0

    def terminal_of(self, node: int) -> bool:
        return node == self.door

    def gdir_of(self, node: int) -> float:
        return self._gdir[node]

    def position(self, node: int) -> tuple[int, int]:
        return divmod(node, self.n)

    def drawing(self) -> list[str]:
        """The grid as text: X agent, D door, # brick, . free."""
        rows = []
        for r in range(self.n):
            row = []
            for c in range(self.n):
                if (r, c) == (0, 0):
                    row.append("X")
                elif (r, c) == (self.n - 1, self.n - 1):
                    row.append("D")
                else:
                    row.append("#" if (r, c) in self.bricks else ".")
            rows.append("".join(row))
        return rows

    def info(self) -> EnvInfo:
        return EnvInfo(
            name=f"{self.kind.capitalize()} Maze",
            state_space="Agent position (row, column)",
            action_space="Left, Right, Up, Down to an open cell or the door; no wraparound",
            start_state="Agent at top left (0, 0), door at bottom right (N-1, N-1)",
            goal_state="Agent reaches the door",
            max_timestep="Height*Width",
            extrinsic_reward="1 if the door is reached before the step limit, 0 otherwise",
            intrinsic_reward="-(Manhattan distance of agent to door)/(Height+Width-2)",
        )


class UnwalledMaze(Maze):
    """Unwalled Maze: ``N*N//10`` bricks placed uniformly at random (generator seeded with 1).

    ``layout_seed`` S != 1 draws another layout (env id ``unwalled-maze-N-lS``): same size,
    start, door and brick count, the bricks drawn from a generator seeded with S.
    """

    kind = "unwalled"

    def __init__(self, n: int, layout_seed: int = 1) -> None:
        super().__init__(n, unwalled_bricks(n, layout_seed))
        self.layout_seed = layout_seed
        if layout_seed != 1:
            self.env_id = f"{self.env_id}-l{layout_seed}"


class WalledMaze(Maze):
    """Walled Maze: four chambers and a narrow final pathway to the door."""

    kind = "walled"

    def __init__(self, n: int) -> None:
        super().__init__(n, walled_bricks(n))


def unwalled_bricks(n: int, seed: int = 1) -> frozenset[tuple[int, int]]:
    """Bricks of the unwalled maze: each on a free cell drawn by ``randint(#free)``.

    Free cells are enumerated row by row, excluding bricks, the start and the door, and
    re-enumerated after each brick; the generator is ``RandomState(seed)`` (the paper: 1).
    """
    from gdir.rng import LegacyRandom

    rng = LegacyRandom(seed)
    free = [(r, c) for r in range(n) for c in range(n) if (r, c) not in ((0, 0), (n - 1, n - 1))]
    bricks = []
    for _ in range(n * n // 10):
        bricks.append(free.pop(int(rng.randint(len(free)))))
    return frozenset(bricks)


def walled_bricks(n: int) -> frozenset[tuple[int, int]]:
    """Walls on column N//2-1, row N//2 and column N-2 from row 1 down, with four openings."""
    walls = set()
    for i in range(n):
        walls.add((i, n // 2 - 1))
        walls.add((n // 2, i))
    for r in range(1, n):
        walls.add((r, n - 2))
    for opening in ((n // 2, n // 4), (n // 2, 3 * n // 4 - 1), (3 * n // 4, n // 2 - 1), (n // 2, n - 1)):
        walls.discard(opening)
    walls.discard((0, 0))
    walls.discard((n - 1, n - 1))
    return frozenset(walls)


# --- the registry records (gdir.registry): Unwalled and Walled Maze ------------------------------


def _parse(env_id: str, kind: str) -> tuple | None:
    import re

    from gdir.registry import EnvIdError

    m = re.fullmatch(rf"{kind}-maze-(0|[1-9][0-9]*)", env_id)
    if m is None:
        return None
    n = int(m.group(1))
    if n < 4:
        raise EnvIdError(f"env {env_id!r}: maze size N must be >= 4, got {n}")
    return (n,)


def parse_unwalled(env_id: str) -> tuple | None:
    """``unwalled-maze-N`` (N >= 4) -> ``(N,)``."""
    return _parse(env_id, "unwalled")


def parse_walled(env_id: str) -> tuple | None:
    """``walled-maze-N`` (N >= 4) -> ``(N,)``."""
    return _parse(env_id, "walled")


def _register() -> None:
    from gdir.registry import EnvFamily, InstanceSuffix, register_env

    gdir = "-(Manhattan distance of agent to door)/(Height+Width-2)"
    common = dict(kind="discrete", gdir=gdir, modules=("gdir/envs/maze.py",), fields=lambda p: {"size": p[0]})
    register_env(
        EnvFamily(
            name="unwalled-maze",
            pattern="unwalled-maze-N",
            parse=parse_unwalled,
            build=lambda p, instance: UnwalledMaze(p[0], layout_seed=instance),
            label="Unwalled Maze",
            order=1,
            instance=InstanceSuffix(
                "l", "the brick layout: bricks drawn from a generator seeded with S instead of 1", check_reachable=True
            ),
            env_label=lambda p: f"Unwalled Maze {p[0]}x{p[0]}",
            examples=("unwalled-maze-10", "unwalled-maze-20", "unwalled-maze-100"),
            **common,
        )
    )
    register_env(
        EnvFamily(
            name="walled-maze",
            pattern="walled-maze-N",
            parse=parse_walled,
            build=lambda p, instance: WalledMaze(p[0]),
            label="Walled Maze",
            order=2,
            env_label=lambda p: f"Walled Maze {p[0]}x{p[0]}",
            examples=("walled-maze-10", "walled-maze-20", "walled-maze-100"),
            **common,
        )
    )


_register()
