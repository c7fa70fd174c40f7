"""Nim against a perfect opponent (Table 6, Appendix D).

A node is ``(matches, after_agent)``: the matches left at the agent's turn and the matches
left right after the agent's own last move (GDIR reads the latter).  The agent removes 1..K;
if it took the last match it wins (matches 0, reward 1).  Otherwise the opponent plays
Algorithm 5 (take ``matches mod (K+1)``, or 1 when that is 0); if the opponent took the last
match the episode ends with reward 0 and matches recorded as -1, so that a loss and a win are
different states.  State key: ``(matches, K)``.  Step limit N.  A step once done is ignored.
"""

from __future__ import annotations

from gdir.envs.base import EnvInfo, Graph


def perfect_play(matches: int, k: int) -> int:
    """Algorithm 5: the perfect player's move."""
    take = matches % (k + 1)
    return take if take > 0 else 1


class Nim(Graph):
    sticky = False

    def __init__(self, n: int, k: int = 3) -> None:
        super().__init__()
        self.n = n
        self.k = k
        self.start = (n, n)
        self.step_limit = n
        self.env_id = f"nim-{n}" if k == 3 else f"nim-{n}-k{k}"

    def _successors(self, node):
        matches = node[0]
        if matches <= 0:
            return [(0, node)]
        out = []
        for take in range(1, min(matches, self.k) + 1):
            left = matches - take
            if left == 0:
                out.append((take, (0, 0)))
                continue
            after = left - perfect_play(left, self.k)
            out.append((take, (-1 if after == 0 else after, left)))
        return out

    def key_of(self, node):
        return (node[0], self.k)

    def goal_of(self, node) -> int:
        return 1 if node[0] == 0 else 0

    def terminal_of(self, node) -> bool:
        return node[0] <= 0

    def gdir_of(self, node) -> float:
        return -node[1] / self.n

    def info(self) -> EnvInfo:
        return EnvInfo(
            name="Nim",
            state_space="Number of matchsticks remaining",
            action_space="Remove 1-K matchstick(s)",
            start_state="N matchsticks; the agent moves first against a perfect opponent",
            goal_state="Be the player to remove the last matchstick",
            max_timestep="N",
            extrinsic_reward="1 if the agent removes the last matchstick, 0 otherwise",
            intrinsic_reward="-Matchsticks remaining after move/N",
        )


# --- the registry record (gdir.registry) ---------------------------------------------------------


def parse_id(env_id: str) -> tuple | None:
    """``nim-N`` (K = 3) or ``nim-N-kK`` (K != 3), N, K >= 1 -> ``(N, K)``."""
    import re

    from gdir.registry import EnvIdError

    m = re.fullmatch(r"nim-(0|[1-9][0-9]*)(?:-k(0|[1-9][0-9]*))?", env_id)
    if m is None:
        return None
    n = int(m.group(1))
    k = int(m.group(2)) if m.group(2) is not None else 3
    if n < 1 or k < 1:
        raise EnvIdError(f"env {env_id!r}: Nim needs N >= 1 matches and K >= 1, got N={n}, K={k}")
    if m.group(2) is not None and k == 3:
        raise EnvIdError(f"env {env_id!r}: write K = 3 as 'nim-{n}' (one id per environment)")
    return (n, k)


def _register() -> None:
    from gdir.registry import EnvFamily, register_env

    register_env(
        EnvFamily(
            name="nim",
            pattern="nim-N[-kK]",
            parse=parse_id,
            build=lambda p, instance: Nim(*p),
            kind="discrete",
            label="Nim",
            gdir="-Matchsticks remaining after move/N",
            modules=("gdir/envs/nim.py",),
            order=4,
            env_label=lambda p: f"Nim {p[0]}" + ("" if p[1] == 3 else f"-k{p[1]}"),
            env_title=lambda p: f"Nim with {p[0]} matches" + ("" if p[1] == 3 else f" (remove 1-{p[1]})"),
            fields=lambda p: {"size": p[0]},
            examples=("nim-11", "nim-21", "nim-1001"),
        )
    )


_register()
