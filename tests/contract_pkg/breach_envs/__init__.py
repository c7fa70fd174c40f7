"""Six corridors of five cells (start 0, goal 4), each breaking one rule of gdir's environment
contract, as issue 23 measured them: ``breach-half`` (goal reward 0.5), ``breach-two`` (2),
``breach-flip`` (the goal's reward alternates 1, 0, 1 between calls), ``breach-noend`` (reward 1
on a state that does not end the episode), ``breach-minus`` (reward -1 on one state) and
``breach-nan`` (GDIR NaN on one state)."""

import math

from gdir.envs.base import EnvInfo, Graph
from gdir.registry import EnvFamily, register_env

#: env id suffix -> the rule of gdir.envs.base.RULES it breaks
BREACHES = {
    "half": "reward",
    "two": "reward",
    "flip": "stable-reward",
    "noend": "goal-ends",
    "minus": "reward",
    "nan": "gdir-finite",
}


class Breach(Graph):
    def __init__(self, kind: str) -> None:
        super().__init__()
        self.kind, self.start, self.step_limit, self.env_id = kind, 0, 20, f"breach-{kind}"
        self.calls = 0

    def _successors(self, x):
        return tuple((a, y) for a, y in ((0, x - 1), (1, x + 1)) if 0 <= y < 5)

    def goal_of(self, x):
        if self.kind == "minus" and x == 2:
            return -1
        if x != 4:
            return 0
        if self.kind == "flip":
            self.calls += 1
            return self.calls % 2
        return {"half": 0.5, "two": 2}.get(self.kind, 1)

    def terminal_of(self, x) -> bool:
        return False if self.kind == "noend" else x == 4

    def gdir_of(self, x) -> float:
        return math.nan if self.kind == "nan" and x == 2 else -(4 - x) / 4

    def info(self) -> EnvInfo:
        return EnvInfo("Breach", "x", "Left, right", "x = 0", "x = 4", "20", "see the id", "-(4-x)/4")


def register() -> None:
    register_env(
        EnvFamily(
            name="breach",
            pattern="breach-KIND",
            parse=lambda env_id: (env_id[7:],) if env_id[7:] in BREACHES and env_id[:7] == "breach-" else None,
            build=lambda params, instance: Breach(params[0]),
            kind="discrete",
            label="Breach",
            gdir="-(4-x)/4",
            modules=("breach_envs/__init__.py",),
            examples=tuple(f"breach-{k}" for k in BREACHES),
        )
    )
