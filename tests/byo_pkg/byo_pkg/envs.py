"""A corridor of N cells for gdir: start at cell 0, the goal at cell N-1 (README example)."""

import re

from gdir.envs.base import EnvInfo, Graph
from gdir.registry import EnvFamily, EnvIdError, InstanceSuffix, register_env


class Corridor(Graph):
    """Actions 0 (left) and 1 (right); instance S starts at cell S mod (N-1)."""

    def __init__(self, n: int, instance: int = 1) -> None:
        super().__init__()
        self.n, self.step_limit = n, 4 * n
        self.start = 0 if instance == 1 else instance % (n - 1)
        self.env_id = f"corridor-{n}" + (f"-s{instance}" if instance > 1 else "")

    def _successors(self, x):
        return tuple((a, y) for a, y in ((0, x - 1), (1, x + 1)) if 0 <= y < self.n)

    def goal_of(self, x) -> int:
        return int(x == self.n - 1)

    def gdir_of(self, x) -> float:
        return -(self.n - 1 - x) / (self.n - 1)

    def info(self) -> EnvInfo:
        return EnvInfo("Corridor", "Cell x", "Left, right", "x = 0", "x = N-1", "4N", "1 at the goal", "-(N-1-x)/(N-1)")


def parse(env_id: str):
    m = re.fullmatch(r"corridor-([0-9]+)", env_id)
    if m is None:
        return None
    if int(m.group(1)) < 3:
        raise EnvIdError(f"env {env_id!r}: a corridor needs N >= 3 cells")
    return (int(m.group(1)),)


def register() -> None:
    register_env(
        EnvFamily(
            name="corridor",
            pattern="corridor-N",
            parse=parse,
            build=lambda params, instance: Corridor(params[0], instance),
            kind="discrete",
            label="Corridor",
            gdir="-(N-1-x)/(N-1)",
            modules=("byo_pkg/envs.py",),
            instance=InstanceSuffix("s", "the start cell: S mod (N-1)"),
            fields=lambda params: {"size": params[0]},
            examples=("corridor-10",),
        )
    )
