"""Towers of Hanoi (Table 6).

A node is a tuple of three poles, each a tuple of disk sizes from bottom to top (disks
``n..1``).  Canonical actions 0-5 are the pole pairs (0,1),(0,2),(1,0),(1,2),(2,0),(2,1):
move the top disk of the first pole onto the second, valid when the first is not empty and
the second is empty or has a larger top disk.  Goal: all disks on pole C in order.  Step limit
2^(n+2).  GDIR: (disks already in place on pole C counted from the bottom - n) / n.
"""

from __future__ import annotations

from gdir.envs.base import EnvInfo, Graph

PAIRS = ((0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1))


class Hanoi(Graph):
    sticky = True

    def __init__(self, n: int) -> None:
        super().__init__()
        self.n = n
        self.tower = tuple(range(n, 0, -1))
        self.start = (self.tower, (), ())
        self.goal = ((), (), self.tower)
        self.step_limit = 2 ** (n + 2)
        self.env_id = f"hanoi-{n}"

    def _successors(self, node):
        out = []
        for a, (src, dst) in enumerate(PAIRS):
            s, d = node[src], node[dst]
            if s and (not d or d[-1] > s[-1]):
                poles = list(node)
                poles[src] = s[:-1]
                poles[dst] = d + (s[-1],)
                out.append((a, tuple(poles)))
        return out

    def goal_of(self, node) -> int:
        return 1 if node == self.goal else 0

    def gdir_of(self, node) -> float:
        placed = 0
        for have, want in zip(node[2], self.tower):
            if have != want:
                break
            placed += 1
        return (placed - self.n) / self.n

    def info(self) -> EnvInfo:
        return EnvInfo(
            name="Towers of Hanoi",
            state_space="Disk positions on the three poles",
            action_space="Move the top disk from one pole to another (onto a larger disk or an empty pole)",
            start_state="N disks stacked smallest to largest from top to bottom on pole A",
            goal_state="N disks stacked smallest to largest from top to bottom on pole C",
            max_timestep="2^(N+2)",
            extrinsic_reward="1 if the goal is reached before the step limit, 0 otherwise",
            intrinsic_reward="(Number of disks matching goal state - N)/N",
        )


# --- the registry record (gdir.registry) ---------------------------------------------------------


def parse_id(env_id: str) -> tuple | None:
    """``hanoi-N`` (N >= 1 disks) -> ``(N,)``."""
    import re

    from gdir.registry import EnvIdError

    m = re.fullmatch(r"hanoi-(0|[1-9][0-9]*)", env_id)
    if m is None:
        return None
    n = int(m.group(1))
    if n < 1:
        raise EnvIdError(f"env {env_id!r}: Hanoi needs N >= 1 disks, got {n}")
    return (n,)


def _register() -> None:
    from gdir.registry import EnvFamily, register_env

    register_env(
        EnvFamily(
            name="hanoi",
            pattern="hanoi-N",
            parse=parse_id,
            build=lambda p, instance: Hanoi(*p),
            kind="discrete",
            label="Towers of Hanoi",
            gdir="(Number of disks matching goal state - N)/N",
            modules=("gdir/envs/hanoi.py",),
            order=3,
            env_label=lambda p: f"Towers of Hanoi {p[0]}",
            env_title=lambda p: f"Towers of Hanoi with {p[0]} disks",
            fields=lambda p: {"size": p[0]},
            examples=("hanoi-3", "hanoi-7"),
        )
    )


_register()
