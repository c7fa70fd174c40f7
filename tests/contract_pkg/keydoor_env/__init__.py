"""A key-and-door corridor for gdir: cells 0..N-1, the key at cell 1, a locked door at cell N-1.

A node is ``(x, has_key)``; actions 0 left, 1 right, 2 pick up (valid on the key's cell only,
before the key is held).  The door opens to a holder of the key: reaching cell N-1 with the key
gives reward 1 and ends the episode; without it, cell N-1 cannot be entered.  Instance S starts
at cell S mod (N-2).  GDIR: minus the remaining distance (to the key, then to the door), scaled.
"""

import re

from gdir.envs.base import EnvInfo, Graph
from gdir.registry import EnvFamily, EnvIdError, InstanceSuffix, register_env


class KeyDoor(Graph):
    def __init__(self, n: int, instance: int = 1) -> None:
        super().__init__()
        self.n, self.step_limit = n, 6 * n
        self.start = (0 if instance == 1 else instance % (n - 2), False)
        self.env_id = f"keydoor-{n}" + (f"-s{instance}" if instance > 1 else "")

    def _successors(self, node):
        x, key = node
        out = [(0, (x - 1, key))] if x > 0 else []
        if x + 1 < self.n - 1 or (x + 1 == self.n - 1 and key):
            out.append((1, (x + 1, key)))
        if x == 1 and not key:
            out.append((2, (x, True)))
        return tuple(out)

    def goal_of(self, node) -> int:
        return int(node == (self.n - 1, True))

    def gdir_of(self, node) -> float:
        x, key = node
        left = (self.n - 1 - x) if key else abs(x - 1) + 1 + (self.n - 2)
        return -left / (2 * self.n)

    def info(self) -> EnvInfo:
        return EnvInfo(
            "Key and door",
            "Cell x, key held",
            "Left, right, pick up",
            "x = 0",
            "x = N-1 with the key",
            "6N",
            "1 at the open door",
            "-(distance left)/(2N)",
        )


def parse(env_id: str):
    m = re.fullmatch(r"keydoor-(0|[1-9][0-9]*)", env_id)
    if m is None:
        return None
    if int(m.group(1)) < 4:
        raise EnvIdError(f"env {env_id!r}: a key-and-door corridor needs N >= 4 cells")
    return (int(m.group(1)),)


def register() -> None:
    register_env(
        EnvFamily(
            name="keydoor",
            pattern="keydoor-N",
            parse=parse,
            build=lambda params, instance: KeyDoor(params[0], instance),
            kind="discrete",
            label="Key and door",
            gdir="-(distance left)/(2N)",
            modules=("keydoor_env/__init__.py",),
            instance=InstanceSuffix("s", "the start cell: S mod (N-2)"),
            examples=("keydoor-12",),
        )
    )
