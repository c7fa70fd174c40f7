"""The environment contract (``gdir.envs.base``) and the environments of Table 6 as run.

One contract test per discrete env id (as gymnasium's ``check_env`` is run for every
registered spec), walking the reachable states — including the states after the goal for the
"sticky" maze and Hanoi — and checking at every state: canonical valid actions, the step
counter, an independent ``branch()``, hashable and consistent keys, ``lookahead()`` equal to
branch + step, the substitution of invalid actions by ``valid[randint(len(valid))]`` (the only
draw an environment makes) and determinism of ``step``.  Then the specific facts of each
environment (reference-semantics.md, "Environments as run").
"""

from __future__ import annotations

import csv
from collections import deque
from pathlib import Path

import pytest

from gdir.envs import EnvIdError, build_env, make_env, parse_env_id
from gdir.envs.hanoi import PAIRS
from gdir.envs.maze import Maze
from gdir.envs.nim import Nim, perfect_play
from gdir.rng import LegacyRandom

PUBLISHED = Path(__file__).resolve().parents[1] / "paper_tables" / "published"

DISCRETE_ENVS = (
    "unwalled-maze-4",
    "unwalled-maze-10",
    "unwalled-maze-10-l7",
    "walled-maze-4",
    "walled-maze-10",
    "walled-maze-20",
    "hanoi-1",
    "hanoi-3",
    "nim-1",
    "nim-11",
    "nim-5-k1",
    "nim-21-k4",
)
MAZE_MOVES = {0: (0, -1), 1: (0, 1), 2: (-1, 0), 3: (1, 0)}  # left, right, up, down as (drow, dcol)
MAX_STATES = 1500


def snapshot(ep) -> tuple:
    return (ep.node, ep.key, ep.steps, ep.reward, ep.done)


def reachable(env, max_states: int = MAX_STATES) -> list:
    """Episodes at every reachable (node, reward, done), breadth first from the start.

    For sticky environments (maze, Hanoi) this includes the states reached by moving on after
    the goal, where reward 1 and done stay set.
    """
    start = env.reset()
    seen = {(start.node, start.reward, start.done)}
    out = [start]
    queue = deque([start])
    while queue and len(out) < max_states:
        ep = queue.popleft()
        for a in ep.valid_actions():
            nxt = ep.branch()
            nxt.step(a, None)  # a valid action never draws: None would raise if it did
            tag = (nxt.node, nxt.reward, nxt.done)
            if tag not in seen:
                seen.add(tag)
                out.append(nxt)
                queue.append(nxt)
    return out


def expected_valid(env, ep) -> tuple[int, ...]:
    """The valid actions of ``ep`` in canonical order, computed independently of the env code."""
    if isinstance(env, Maze):
        n = env.n
        r, c = divmod(ep.node, n)
        out = []
        for a in range(4):
            dr, dc = MAZE_MOVES[a]
            rr, cc = r + dr, c + dc
            if 0 <= rr < n and 0 <= cc < n and (rr, cc) not in env.bricks:
                out.append(a)
        return tuple(out)
    if isinstance(env, Nim):
        matches = ep.key[0]
        return tuple(range(1, min(matches, env.k) + 1)) if matches > 0 else (0,)
    poles = ep.node
    return tuple(a for a, (s, d) in enumerate(PAIRS) if poles[s] and (not poles[d] or poles[d][-1] > poles[s][-1]))


def check_step_semantics(env, before, action, after) -> None:
    """What one valid action does, computed independently of the env code."""
    if isinstance(env, Maze):
        r, c = divmod(before.node, env.n)
        dr, dc = MAZE_MOVES[action]
        assert after.node == (r + dr) * env.n + (c + dc)
        at_door = after.node == env.door
        assert after.reward == (1 if (at_door or before.reward) else 0)
        assert after.done == (at_door or before.done)
    elif isinstance(env, Nim):
        if before.done:
            assert snapshot(after) == snapshot(before)
            return
        left = before.key[0] - action
        if left == 0:
            assert (after.key, after.reward, after.done) == ((0, env.k), 1, True)
            return
        rest = left - perfect_play(left, env.k)
        if rest == 0:
            assert (after.key, after.reward, after.done) == ((-1, env.k), 0, True)
        else:
            assert (after.key, after.reward, after.done) == ((rest, env.k), 0, False)
        assert after.intrinsic() == -left / env.n
    else:
        src, dst = PAIRS[action]
        disk = before.node[src][-1]
        assert after.node[src] == before.node[src][:-1]
        assert after.node[dst] == before.node[dst] + (disk,)
        assert sum(len(p) for p in after.node) == env.n
        assert after.reward == (1 if (after.node == env.goal or before.reward) else 0)


def invalid_candidates(env) -> list[int]:
    if isinstance(env, Maze):
        return [0, 1, 2, 3, 4, -1]
    if isinstance(env, Nim):
        return list(range(-1, env.k + 2))
    return list(range(7))


@pytest.mark.parametrize("env_id", DISCRETE_ENVS)
def test_env_contract(env_id):
    env = build_env(env_id)
    start = env.reset()
    assert (start.steps, start.reward, start.done) == (0, 0, False)
    assert env.reset() is not start

    episodes = reachable(env)
    assert len(episodes) > 1
    # a generator and its twin, kept in lockstep: any draw the env makes that the test does
    # not mirror (or the other way round) desynchronises them for good
    rng, twin = LegacyRandom(17), LegacyRandom(17)
    keys_of_node: dict = {}
    for ep in episodes:
        before = snapshot(ep)
        valid = ep.valid_actions()

        # valid actions: a tuple in the canonical order
        assert isinstance(valid, tuple)
        assert valid == expected_valid(env, ep), f"state {ep.node}"
        assert list(valid) == sorted(set(valid))

        # key: hashable, a function of the state
        hash(ep.key)
        keys_of_node.setdefault(ep.node, ep.key)
        assert keys_of_node[ep.node] == ep.key
        assert ep.branch().key == ep.key

        # lookahead == branch + step, for every valid action, in canonical order
        look = ep.lookahead()
        assert tuple(o[0] for o in look) == valid
        for a, nkey, nrew, ngdir, _ in look:
            nxt = ep.branch()
            nxt.step(a, None)
            assert (nkey, nrew, ngdir) == (nxt.key, nxt.reward, nxt.intrinsic()), f"state {ep.node} action {a}"
        assert snapshot(ep) == before, "lookahead changed the episode"

        for a in valid:
            # branch independence: stepping the branch leaves the original alone ...
            b = ep.branch()
            b.step(a, None)
            assert snapshot(ep) == before
            if env.sticky or not ep.done:
                assert b.steps == ep.steps + 1
            else:
                assert snapshot(b) == before, "a step once done is ignored (Nim)"
            check_step_semantics(env, ep, a, b)
            # ... and stepping the original leaves the branch alone
            orig = ep.branch()
            b2 = orig.branch()
            orig.step(a, None)
            assert snapshot(b2) == before
            # determinism of step
            again = ep.branch()
            again.step(a, None)
            assert snapshot(again) == snapshot(b)
            # no draw for a valid action
            ep.branch().step(a, rng)
            assert rng.rand() == twin.rand()

        # invalid actions: valid[randint(len(valid))] from the run's generator
        for bad in invalid_candidates(env):
            if bad in valid:
                continue
            for _ in range(2):
                got = ep.branch()
                got.step(bad, rng)
                want = ep.branch()
                if env.sticky or not ep.done:
                    want.step(valid[twin.randint(len(valid))], None)
                assert snapshot(got) == snapshot(want), f"state {ep.node}, invalid action {bad}"
                assert rng.rand() == twin.rand(), "the generator must advance by exactly one randint"

    # keys are injective for maze and Hanoi (Nim keys only the matches left: Section D)
    if not isinstance(env, Nim):
        assert len(set(keys_of_node.values())) == len(keys_of_node)


@pytest.mark.parametrize("env_id", DISCRETE_ENVS)
def test_random_walk_is_deterministic(env_id):
    """Two walks with the same actions (some invalid) and the same seed are identical."""
    env = make_env(env_id)

    def walk():
        chooser = LegacyRandom(123)
        rng = LegacyRandom(5)
        ep = env.reset()
        trace = []
        for _ in range(3 * env.step_limit + 5):
            ep.step(chooser.randint(8) - 1, rng)
            trace.append(snapshot(ep))
        return trace

    assert walk() == walk()


@pytest.mark.parametrize("env_id", DISCRETE_ENVS)
def test_step_limit(env_id):
    env = make_env(env_id)
    family, params = parse_env_id(env_id)
    if family.endswith("maze"):
        assert env.step_limit == params[0] ** 2
    elif family == "hanoi":
        assert env.step_limit == 2 ** (params[0] + 2)
    else:
        assert env.step_limit == params[0]


# --- mazes ---------------------------------------------------------------------------------------


def bfs_length(env) -> int | None:
    start = env.reset()
    dist = {start.node: 0}
    queue = deque([start])
    while queue:
        ep = queue.popleft()
        if ep.node == env.door:
            return dist[ep.node]
        for a in ep.valid_actions():
            nxt = ep.branch()
            nxt.step(a, None)
            if nxt.node not in dist:
                dist[nxt.node] = dist[ep.node] + 1
                queue.append(nxt)
    return None


def published_column(table: int, column: str) -> list[float]:
    with open(PUBLISHED / f"table_{table:02d}.csv", newline="") as fh:
        return [float(r["value"]) for r in csv.DictReader(fh) if r["column"] == column and r["value"] != "-"]


@pytest.mark.parametrize("n", [4, 5, 10, 20, 37, 100], ids=lambda n: f"unwalled-maze-{n}")
def test_unwalled_maze_bricks(n):
    env = make_env(f"unwalled-maze-{n}")
    assert len(env.bricks) == n * n // 10
    assert (0, 0) not in env.bricks and (n - 1, n - 1) not in env.bricks
    assert all(0 <= r < n and 0 <= c < n for r, c in env.bricks)
    drawing = env.drawing()
    assert sum(row.count("#") for row in drawing) == n * n // 10
    assert drawing[0][0] == "X" and drawing[-1][-1] == "D"


def test_unwalled_maze_bricks_follow_the_seeded_draws():
    """Each brick is free cell ``randint(#free)`` of RandomState(1), re-enumerated after each."""
    import numpy as np

    n = 10
    rs = np.random.RandomState(1)
    bricks = set()
    for _ in range(n * n // 10):
        free = [
            (r, c)
            for r in range(n)
            for c in range(n)
            if (r, c) not in bricks and (r, c) not in ((0, 0), (n - 1, n - 1))
        ]
        bricks.add(free[rs.randint(len(free))])
    assert make_env("unwalled-maze-10").bricks == frozenset(bricks)


def test_walled_maze_10_layout(walled_maze_10_picture):
    """Walls on column 4, row 5 and column 8 from row 1 down; openings (5,2), (5,6), (7,4), (5,9)."""
    assert make_env("walled-maze-10").drawing() == walled_maze_10_picture


@pytest.mark.parametrize("n", [4, 10, 20, 100], ids=lambda n: f"walled-maze-{n}")
def test_walled_maze_rule(n):
    env = make_env(f"walled-maze-{n}")
    openings = {(n // 2, n // 4), (n // 2, 3 * n // 4 - 1), (3 * n // 4, n // 2 - 1), (n // 2, n - 1)}
    walls = {(i, n // 2 - 1) for i in range(n)} | {(n // 2, i) for i in range(n)} | {(r, n - 2) for r in range(1, n)}
    assert env.bricks == frozenset(walls - openings - {(0, 0), (n - 1, n - 1)})


def test_walled_maze_10_shortest_path_and_table_14():
    """BFS finds the door; no published Min of Tables 14/17 beats the BFS optimum.

    The optimum is 32 moves, not Table 14's Explore-Count GDIR minimum of 34 (so the agents'
    best is 2 moves off the optimum, and the test does not claim the paper's 34 is optimal).
    """
    best = bfs_length(make_env("walled-maze-10"))
    assert best == 32
    for table in (14, 17):
        assert all(m >= best for m in published_column(table, "Min"))


@pytest.mark.parametrize(
    ("env_id", "shortest", "tables"),
    [
        ("unwalled-maze-10", 18, (8, 11)),
        ("unwalled-maze-20", 38, (9, 12)),
        ("unwalled-maze-100", 198, (10, 13)),
        ("walled-maze-20", None, (15, 18)),
        ("walled-maze-100", None, (16, 19)),
    ],
)
def test_maze_shortest_path(env_id, shortest, tables):
    """Section E.2: some agents 'find the shortest path (18, 38, 198 ...)'; nobody beats BFS."""
    best = bfs_length(make_env(env_id))
    assert best is not None
    if shortest is not None:
        assert best == shortest
        assert min(m for t in tables for m in published_column(t, "Min")) == shortest
    for t in tables:
        assert all(m >= best for m in published_column(t, "Min"))


def test_walled_maze_4_has_no_path_to_the_door():
    """The wall rule closes the 4x4 maze: the start's only exit (1,0) is a dead end."""
    env = make_env("walled-maze-4")
    assert env.drawing() == ["X#..", ".##.", "#...", "..#D"]
    assert bfs_length(env) is None


def test_maze_canonical_actions_and_gdir():
    env = make_env("unwalled-maze-10")
    ep = env.reset()
    assert ep.valid_actions() == (1,)  # (0,1) free; (1,0) is a brick; left/up off the grid
    centre = env.reset()
    for a in (1, 3, 3, 3, 1, 1, 1):  # (0,1) (1,1) (2,1) (3,1) (3,2) (3,3) (3,4)
        centre.step(a, None)
    assert env.position(centre.node) == (3, 4)
    assert centre.valid_actions() == (0, 1, 2, 3)
    assert centre.intrinsic() == -((9 - 3) + (9 - 4)) / 18
    assert env.reset().intrinsic() == -1.0


@pytest.mark.parametrize("env_id", ["unwalled-maze-4", "unwalled-maze-10", "walled-maze-10"])
def test_maze_keeps_moving_after_the_door(env_id):
    """The maze step does not check done: it moves on; reward 1 and done stay set."""
    env = make_env(env_id)
    ep = env.reset()
    rng = LegacyRandom(0)
    steps = 0
    # walk a BFS path to the door
    path = shortest_actions(env)
    for a in path:
        ep.step(a, rng)
        steps += 1
    assert ep.node == env.door and ep.reward == 1 and ep.done and ep.steps == steps
    assert ep.intrinsic() == 0.0
    ep.step(ep.valid_actions()[0], rng)
    assert ep.node != env.door
    assert (ep.reward, ep.done, ep.steps) == (1, True, steps + 1)
    ep.step(ep.valid_actions()[0], rng)
    assert (ep.reward, ep.done, ep.steps) == (1, True, steps + 2)


def shortest_actions(env) -> list[int]:
    start = env.reset()
    prev = {start.node: None}
    queue = deque([start])
    while queue:
        ep = queue.popleft()
        if ep.node == env.door:
            break
        for a in ep.valid_actions():
            nxt = ep.branch()
            nxt.step(a, None)
            if nxt.node not in prev:
                prev[nxt.node] = (ep.node, a)
                queue.append(nxt)
    actions = []
    node = env.door
    while prev[node] is not None:
        node, a = prev[node]
        actions.append(a)
    return actions[::-1]


# --- Towers of Hanoi ------------------------------------------------------------------------------


def test_hanoi_canonical_actions():
    env = make_env("hanoi-3")
    ep = env.reset()
    assert ep.node == ((3, 2, 1), (), ())
    assert ep.valid_actions() == (0, 1)  # A->B, A->C
    ep.step(1, None)  # small disk A->C
    assert ep.node == ((3, 2), (), (1,))
    # A->B (2 onto empty B), C->A (1 onto 2), C->B (1 onto empty B); A->C invalid (2 onto 1)
    assert ep.valid_actions() == (0, 4, 5)
    ep.step(0, None)
    assert ep.node == ((3,), (2,), (1,))
    assert ep.valid_actions() == (2, 4, 5)  # B->A, C->A, C->B


def _solve_hanoi(n: int, src: int = 0, dst: int = 2, via: int = 1) -> list[int]:
    if n == 0:
        return []
    return _solve_hanoi(n - 1, src, via, dst) + [PAIRS.index((src, dst))] + _solve_hanoi(n - 1, via, dst, src)


@pytest.mark.parametrize("n", [1, 3, 7])
def test_hanoi_gdir_and_goal(n):
    env = make_env(f"hanoi-{n}")
    ep = env.reset()
    assert env.step_limit == 2 ** (n + 2)
    assert ep.intrinsic() == -1.0  # nothing on pole C
    moves = _solve_hanoi(n)
    assert len(moves) == 2**n - 1
    big_done = False
    for i, a in enumerate(moves):
        ep.step(a, None)
        if ep.node[2] == (n,) and not big_done:
            big_done = True
            assert ep.intrinsic() == (1 - n) / n  # one big disk in place
        assert ep.reward == (1 if i == len(moves) - 1 else 0)
    assert ep.node == ((), (), tuple(range(n, 0, -1)))
    assert (ep.reward, ep.done, ep.intrinsic(), ep.steps) == (1, True, 0.0, 2**n - 1)
    # sticky: it moves on after the goal
    ep.step(ep.valid_actions()[0], None)
    assert (ep.reward, ep.done, ep.steps) == (1, True, 2**n)
    assert ep.node != env.goal


def test_hanoi_gdir_counts_from_the_bottom():
    env = make_env("hanoi-3")
    g = env.gdir_of
    assert g(((3, 2), (), (1,))) == -1.0  # the small disk on C is not "in place"
    assert g(((2, 1), (), (3,))) == -2 / 3  # (k - n) / n with k = 1
    assert g(((1,), (), (3, 2))) == -1 / 3  # k = 2
    assert g(((), (), (3, 2, 1))) == 0.0
    assert g(((), (3,), (2, 1))) == -1.0


# --- Nim ------------------------------------------------------------------------------------------


def test_nim_perfect_opponent():
    assert [perfect_play(m, 3) for m in range(1, 10)] == [1, 2, 3, 1, 1, 2, 3, 1, 1]
    env = make_env("nim-11")
    ep = env.reset()
    assert (ep.key, ep.valid_actions(), ep.intrinsic()) == ((11, 3), (1, 2, 3), -1.0)
    ep.step(3, None)  # 8 left, opponent takes 8 mod 4 = 0 -> 1
    assert (ep.key, ep.reward, ep.done, ep.steps) == ((7, 3), 0, False, 1)
    assert ep.intrinsic() == -8 / 11  # matches right after the agent's own move
    ep.step(3, None)  # 4 left, opponent takes 1
    assert (ep.key, ep.intrinsic()) == ((3, 3), -4 / 11)
    ep.step(3, None)  # the agent takes the last three: a win
    assert (ep.key, ep.reward, ep.done, ep.steps) == ((0, 3), 1, True, 3)
    assert ep.intrinsic() == 0.0


def test_nim_win_loss_and_ignored_steps():
    env = make_env("nim-11")
    ep = env.reset()
    ep.step(1, None)  # 10 left, opponent takes 2 -> 8
    assert ep.key == (8, 3) and ep.intrinsic() == -10 / 11
    ep.step(1, None)  # 7 left, opponent takes 3 -> 4
    ep.step(1, None)  # 3 left, opponent takes 3: a loss
    assert (ep.key, ep.reward, ep.done, ep.steps) == ((-1, 3), 0, True, 3)
    assert ep.intrinsic() == -3 / 11
    assert ep.valid_actions() == (0,)
    before = snapshot(ep)
    rng, twin = LegacyRandom(1), LegacyRandom(1)
    for a in (0, 1, 2, 3, 9):
        ep.step(a, rng)
    assert snapshot(ep) == before  # a step once done is ignored, and draws nothing
    assert rng.rand() == twin.rand()

    win = make_env("nim-1").reset()
    assert win.valid_actions() == (1,)
    win.step(1, None)
    assert (win.key, win.reward, win.done, win.steps) == ((0, 3), 1, True, 1)
    win.step(1, None)
    assert win.steps == 1


@pytest.mark.parametrize(
    ("env_id", "n", "k"),
    [("nim-5-k1", 5, 1), ("nim-21-k4", 21, 4), ("nim-11", 11, 3)],
)
def test_nim_keys_and_actions(env_id, n, k):
    env = make_env(env_id)
    ep = env.reset()
    assert ep.key == (n, k)
    assert ep.valid_actions() == tuple(range(1, min(n, k) + 1))
    assert env.step_limit == n
    # the losing key and the winning key differ
    assert env.key_of((-1, 3)) == (-1, k) != env.key_of((0, 0)) == (0, k)


def test_nim_every_episode_ends_within_the_step_limit():
    for env_id in ("nim-11", "nim-21-k4", "nim-5-k1"):
        env = make_env(env_id)
        for ep in reachable(env):
            assert ep.steps <= env.step_limit
            if ep.done:
                assert ep.key[0] in (0, -1)


# --- env ids --------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", ["walled-maze-3", "unwalled-maze-0", "hanoi-0", "nim-0", "nim-5-k0", "nim-5-k3", "foo"])
def test_parse_env_id_errors(bad):
    with pytest.raises(EnvIdError) as info:
        parse_env_id(bad)
    assert bad in str(info.value)


@pytest.mark.parametrize("env_id", DISCRETE_ENVS)
def test_parse_env_id_accepts(env_id):
    family, _ = parse_env_id(env_id)
    assert family in ("unwalled-maze", "walled-maze", "hanoi", "nim")
    assert make_env(env_id).env_id == env_id
