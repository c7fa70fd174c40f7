"""Hand-computed unit tests of the agents on the 4x4 unwalled maze (reference-semantics.md).

The maze (``unwalled-maze-4``; one brick, ``4*4//10 = 1``, drawn by RandomState(1))::

        col 0 1 2 3
    row 0   X . . .        nodes  0  1  2  3
    row 1   . . # .               4  5 [6] 7
    row 2   . . . .               8  9 10 11
    row 3   . . . D              12 13 14 15 (door)

A state key is the node ``row*4 + col``.  Actions: 0 left, 1 right, 2 up, 3 down.
GDIR(row, col) = -((3 - row) + (3 - col)) / 6, e.g. (2,2) -> -2/6, (2,1) -> -3/6, (2,3) and
(3,2) -> -1/6, the door -> 0, the start -> -1.
An archive entry is ``[reward, intrinsic, moves, selected, visits, trajectory, order]``.
"""

from __future__ import annotations

import pytest

from gdir.agents.go_explore import GoExploreAgent, selection_score
from gdir.agents.replay import hippocampal_replay
from gdir.agents.tabular import QAgent, TDAgent
from gdir.agents.trajectory import from_list, to_list
from gdir.envs import build_env
from gdir.envs.base import Graph
from gdir.fidelity import PAPER, Fidelity
from gdir.intrinsic import GDIR, NONE
from gdir.rng import LegacyRandom


def head(entry) -> list:
    """The first five archive fields, in the order of Eq. 1's arguments."""
    return [entry.reward, entry.intrinsic, entry.moves, entry.selected, entry.visits]

LEFT, RIGHT, UP, DOWN = 0, 1, 2, 3
SIXTH = 1 / 6


@pytest.fixture(scope="module")
def maze():
    env = build_env("unwalled-maze-4")
    assert env.drawing() == ["X...", "..#.", "....", "...D"]
    return env


def at(env, actions):
    """The episode reached from the start by ``actions`` (all valid, no draw)."""
    ep = env.reset()
    for a in actions:
        assert a in ep.valid_actions()
        ep.step(a, None)
    return ep


TO_10 = [DOWN, DOWN, RIGHT, RIGHT]  # (1,0) (2,0) (2,1) (2,2): node 10 at step 4
TO_14 = [DOWN, DOWN, DOWN, RIGHT, RIGHT]  # (1,0) (2,0) (3,0) (3,1) (3,2): node 14 at step 5
TO_DOOR = TO_14 + [RIGHT]


def same_stream(rng: LegacyRandom, twin: LegacyRandom) -> bool:
    """True when both generators are at the same point of the stream."""
    return rng.rand() == twin.rand()


# --- Eq. 1 ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        ((0, 0.0, 0, 0, 0), 0.0),  # a fresh start entry
        ((1, 1.0, 9, 0, 0), 1013.0),  # 1000*1 + 10*1 + sqrt(9)
        ((0, -0.5, 4, 1, 3), -203.0),  # 10*(-0.5) + sqrt(4) - 100*sqrt(1 + 3) = -5 + 2 - 200
        ((0, -1.0, 16, 0, 1), -106.0),  # -10 + 4 - 100
        ((0, 0.0, 25, 2, 2), -195.0),  # 5 - 100*sqrt(4): the count term is subtracted
    ],
    ids=["fresh-start", "solved-entry", "selected-and-visited", "visited-once", "minus-sign"],
)
def test_selection_score_eq1_as_run(args, expected):
    assert selection_score(*args) == expected


# --- TD-Learning (Section A.2) ----------------------------------------------------------------------


def test_td_update_next_to_the_door(maze):
    agent = TDAgent(epsilon=0.0)
    rng, twin = LegacyRandom(4), LegacyRandom(4)
    # At the door (reward 1): V(door) = 1, no draw, no action.
    assert agent.act(at(maze, TO_DOOR), None, None, False, rng) is None
    assert agent.V == {15: 1}
    assert same_stream(rng, twin)

    # At (3,2), node 14: valid left -> 13, right -> 15 (door), up -> 10.  Reads V(13) = 0
    # (inserted), V(15) = 1, V(10) = 0 (inserted); the first strict max from -1 is right.
    # V(14) = r(current) + 0.99 * 1 = 0 + 0.99.  u = rand() is drawn although epsilon is 0.
    rng, twin = LegacyRandom(4), LegacyRandom(4)
    a = agent.act(at(maze, TO_14), None, None, False, rng)
    assert a == RIGHT
    assert agent.V == {15: 1, 13: 0, 10: 0, 14: 0.99}
    assert agent.memory_size() == 4  # every key read counts
    twin.rand()
    assert same_stream(rng, twin)


def test_td_exploring_keeps_the_greedy_update(maze):
    """Epsilon 1: u < 1 always, a second draw picks the action; V(current) is still greedy."""
    agent = TDAgent(epsilon=1.0)
    agent.V[15] = 1
    rng, twin = LegacyRandom(9), LegacyRandom(9)
    a = agent.act(at(maze, TO_14), None, None, False, rng)
    twin.rand()
    assert a == (LEFT, RIGHT, UP)[twin.randint(3)]
    assert agent.V[14] == 0.99
    assert same_stream(rng, twin)


def test_td_fresh_table_reads_zero(maze):
    agent = TDAgent(epsilon=0.0)
    a = agent.act(at(maze, TO_10), None, None, False, LegacyRandom(0))
    # node 10: left 9, right 11, down 14 (up is the brick): all 0, first strict max -> left
    assert a == LEFT
    assert agent.V == {9: 0, 11: 0, 14: 0, 10: 0.0}


# --- Q-Learning (Section A.1) -----------------------------------------------------------------------


def test_q_update_next_to_the_door(maze):
    agent = QAgent(epsilon=0.0)
    rng = LegacyRandom(2)
    # At the door: Q(door, a) = 1 for its valid actions left and up.
    assert agent.act(at(maze, TO_DOOR), None, None, False, rng) is None
    assert agent.Q == {(15, LEFT): 1, (15, UP): 1}
    agent.Q[(14, RIGHT)] = 0.5  # a value left by an earlier run
    # At node 14: greedy over Q(14, left) = 0, Q(14, right) = 0.5, Q(14, up) = 0 -> right.
    # Next state: the door, max_a' Q(15, a') = 1; Q(14, right) = 0 + 0.99 * 1.
    rng, twin = LegacyRandom(2), LegacyRandom(2)
    a = agent.act(at(maze, TO_14), None, None, False, rng)
    assert a == RIGHT
    assert agent.Q[(14, RIGHT)] == 0.99
    assert agent.Q[(14, LEFT)] == 0 and agent.Q[(14, UP)] == 0  # read, hence inserted
    assert agent.memory_size() == 5
    twin.rand()
    assert same_stream(rng, twin)


def test_q_fresh_table(maze):
    agent = QAgent(epsilon=0.0)
    a = agent.act(at(maze, TO_14), None, None, False, LegacyRandom(0))
    # all Q(14, .) = 0: first strict max from -1 is left -> node 13, whose valid actions are
    # left, right, up (read and inserted); Q(14, left) = 0 + 0.99 * 0.
    assert a == LEFT
    assert set(agent.Q) == {(14, LEFT), (14, RIGHT), (14, UP), (13, LEFT), (13, RIGHT), (13, UP)}
    assert agent.Q[(14, LEFT)] == 0.0


# --- One call of Explore-Count / Go-Explore-Count (Algorithm 1 as run) ----------------------------

COUNT_VARIANTS = [("go-explore-count", "go-explore-count-gdir"), ("explore-count", "explore-count-gdir")]


@pytest.mark.parametrize("variant", [v for v, _ in COUNT_VARIANTS], ids=[i for _, i in COUNT_VARIANTS])
def test_count_call_at_2_2(maze, variant):
    agent = GoExploreAgent(variant, GDIR)
    ep = at(maze, TO_10)
    a = agent.act(ep, from_list(TO_10), None, False, LegacyRandom(0))
    # Current (2,2), steps 4: new entry, GDIR -2/6, visits 1.  Next entries (moves 4 + 1 = 5):
    #   left  (2,1) node 9:  I = -3/6, score 10*(-0.5) + sqrt(5) = -2.764
    #   right (2,3) node 11: I = -1/6, score -1.667 + 2.236 = 0.569
    #   down  (3,2) node 14: I = -1/6, score 0.569 (a tie: the first strict maximum stays right)
    # Current intrinsic = 0.99 * max(-3/6, -1/6, -1/6) = 0.99 * (-1/6).
    assert a == RIGHT
    assert agent.memory_size() == 4
    cur = agent.index[10]
    assert head(cur) == [0, 0.99 * -SIXTH, 4, 0, 1]
    assert to_list(cur.trajectory) == TO_10
    assert head(agent.index[9]) == [0, -0.5, 5, 0, 0]
    assert head(agent.index[11]) == [0, -SIXTH, 5, 0, 0]
    assert head(agent.index[14]) == [0, -SIXTH, 5, 0, 0]
    for key, action in ((9, LEFT), (11, RIGHT), (14, DOWN)):
        assert to_list(agent.index[key].trajectory) == TO_10 + [action]
    assert [e.order for e in agent.entries] == [0, 1, 2, 3]
    assert [k for k in agent.index] == [10, 9, 11, 14]  # insertion order: current, then canonical

    # Step right to (2,3) at step 5 and call again: its entry exists (visits 0 -> 1); next
    # (2,2) exists (moves 4 < 6: unchanged), (1,3) new I = -2/6, the door new with reward 1.
    # Best next intrinsic is the door's 0 -> I(2,3) = 0; best score is the door -> down.
    ep11 = at(maze, TO_10 + [RIGHT])
    assert agent.act(ep11, from_list(TO_10 + [RIGHT]), None, False, LegacyRandom(0)) == DOWN
    assert head(agent.index[11]) == [0, 0.0, 5, 0, 1]
    assert head(agent.index[15]) == [1, 0.0, 6, 0, 0]
    assert agent.index[10].moves == 4
    assert agent.solved_trajectory() == TO_10 + [RIGHT, DOWN]

    # Back at (2,2): visits 2.  Now (2,3) has I = 0 and one visit: score 0 + sqrt(5) - 100;
    # (3,2) still scores 0.569 -> down.  I(2,2) = 0.99 * max(-0.5, 0, -1/6) = 0.
    assert agent.act(ep, from_list(TO_10), None, False, LegacyRandom(0)) == DOWN
    assert head(agent.index[10]) == [0, 0.0, 4, 0, 2]


def scenario_selected(fidelity: Fidelity, maze) -> int:
    agent = GoExploreAgent("explore-count", GDIR, fidelity)
    ep = at(maze, TO_10)
    agent.act(ep, from_list(TO_10), None, False, LegacyRandom(0))
    agent.index[11].visits = 1  # (2,3): score 0.569 - 100
    agent.index[14].selected = 4  # (3,2): selected 4 times in Go phases
    return agent.act(ep, from_list(TO_10), None, False, LegacyRandom(0))


def test_explore_score_ignores_selection_count(maze):
    # paper: (3,2) scores 0.569 (selection count taken as 0) -> down
    assert scenario_selected(PAPER, maze) == DOWN
    # Algorithm 1 as printed: (3,2) scores 0.569 - 100*sqrt(4) = -199.4; (2,1) -2.764 -> left
    assert scenario_selected(Fidelity.parse("paper-without:explore_score_ignores_selected"), maze) == LEFT


def test_shorter_path_resets_moves_counts_and_trajectory(maze):
    agent = GoExploreAgent("explore-count", GDIR)
    long_way = [DOWN, DOWN, DOWN, RIGHT, RIGHT, UP]  # reaches (2,2) at step 6
    agent.act(at(maze, long_way), from_list(long_way), None, False, LegacyRandom(0))
    assert agent.index[11].moves == 7
    agent.index[11].visits = 3
    agent.index[11].intrinsic = -0.25  # a stored value that the update must not touch
    agent.act(at(maze, TO_10), from_list(TO_10), None, False, LegacyRandom(0))
    # same reward, stored moves 7 > 4 + 1: moves 5, counts 0, trajectory via the short way
    assert head(agent.index[11]) == [0, -0.25, 5, 0, 0]
    assert to_list(agent.index[11].trajectory) == TO_10 + [RIGHT]
    # the current (2,2) entry itself keeps the moves of its first visit
    assert agent.index[10].moves == 6


def test_higher_reward_updates_entry_and_solved_trajectory(maze):
    agent = GoExploreAgent("go-explore-count", NONE)
    agent._add(15, 0, 0.0, 99, from_list([UP]))  # the door known with reward 0 (artificial)
    agent._add(3, 1, 0.0, 3, from_list([RIGHT, RIGHT, RIGHT]))  # an unrelated solved entry
    assert agent.solved_trajectory() == [RIGHT, RIGHT, RIGHT]
    path = TO_10 + [RIGHT]
    agent.act(at(maze, path), from_list(path), None, False, LegacyRandom(0))
    # reward 1 > 0: reward, moves 5 + 1, counts 0, trajectory; intrinsic unchanged (0)
    assert head(agent.index[15]) == [1, 0.0, 6, 0, 0]
    # the door entry (insertion order 0) is not the *last* solved entry: entry 1 stays
    assert agent.solved_trajectory() == [RIGHT, RIGHT, RIGHT]


def test_go_explore_returns_a_random_valid_action(maze):
    agent = GoExploreAgent("go-explore", GDIR)
    rng, twin = LegacyRandom(6), LegacyRandom(6)
    a = agent.act(at(maze, TO_10), from_list(TO_10), None, False, rng)
    assert a == (LEFT, RIGHT, DOWN)[twin.randint(3)]
    assert agent.memory_size() == 4
    assert agent.index[10].intrinsic == 0.99 * -SIXTH
    assert same_stream(rng, twin)


def test_done_state_sets_intrinsic_to_reward(maze):
    agent = GoExploreAgent("explore-count", NONE)
    assert agent.act(at(maze, TO_DOOR), from_list(TO_DOOR), None, False, LegacyRandom(0)) is None
    # visits counted before the done check [quirk]; intrinsic becomes the reward 1
    assert head(agent.index[15]) == [1, 1, 6, 0, 1]
    clean = GoExploreAgent("explore-count", NONE, Fidelity.parse("paper-without:visit_before_done_check"))
    clean.act(at(maze, TO_DOOR), from_list(TO_DOOR), None, False, LegacyRandom(0))
    assert head(clean.index[15]) == [1, 1, 6, 0, 0]


# --- The Go phase (Algorithm 2 as run) ----------------------------------------------------------------


def go_archive(fidelity: Fidelity) -> GoExploreAgent:
    agent = GoExploreAgent("go-explore-count", GDIR, fidelity)
    rows = [
        # reward, intrinsic, moves, selected, visits      score (Eq. 1 as run)
        (0, -1.0, 0, 0, 1),  # -10 + 0 - 100           = -110
        (0, -0.5, 4, 0, 0),  # -5 + 2                  = -3     <- first strict maximum
        (0, 0.0, 1, 1, 0),  # 0 + 1 - 100              = -99
        (0, -0.5, 4, 0, 0),  # -3, a tie: not chosen
        (1, 1.0, 9, 0, 0),  # 1000 + 10 + 3            = 1013 (solved)
    ]
    for k, (rew, intr, moves, sel, vis) in enumerate(rows):
        e = agent._add(100 + k, rew, intr, moves, None)
        e.selected, e.visits = sel, vis
    return agent


def test_go_phase_choice_paper():
    agent = go_archive(PAPER)
    assert agent.choose_go_entry() == 1
    agent.entries[1].selected += 1  # -3 - 100 = -103: now entry 3 is the first maximum
    assert agent.choose_go_entry() == 3


def test_go_phase_includes_solved_without_quirk():
    agent = go_archive(Fidelity.parse("paper-without:go_excludes_solved"))
    assert agent.choose_go_entry() == 4


def test_go_phase_only_solved_entries():
    agent = GoExploreAgent("go-explore-count", GDIR)
    agent._add(1, 1, 1.0, 3, None)
    assert agent.choose_go_entry() == -1
    assert GoExploreAgent("go-explore-count", GDIR).choose_go_entry() == -1


def test_go_phase_scores_match_selection_score():
    agent = go_archive(Fidelity.parse("paper-without:go_excludes_solved"))
    scores = [selection_score(*head(e)) for e in agent.entries]
    assert scores == [-110.0, -3.0, -99.0, -3.0, 1013.0]


def test_go_replays_the_chosen_entry(maze):
    agent = GoExploreAgent("go-explore-count", GDIR)
    agent.act(at(maze, TO_10), from_list(TO_10), None, False, LegacyRandom(0))
    # Go scores: (2,2) 10*(0.99*-1/6) + 2 - 100 = -99.65; (2,1) -2.764; (2,3) 0.569; (3,2) 0.569
    assert agent.choose_go_entry() == 2
    rng, twin = LegacyRandom(3), LegacyRandom(3)
    ep, trajectory = agent.go(maze, rng, None)
    assert (ep.node, ep.steps, ep.reward, ep.done) == (11, 5, 0, False)
    assert to_list(trajectory) == TO_10 + [RIGHT]
    assert agent.index[11].selected == 1
    assert same_stream(rng, twin)  # replaying valid actions draws nothing
    # now (2,3) scores 0.569 - 100: the next Go phase goes to (3,2)
    ep, trajectory = agent.go(maze, rng, None)
    assert ep.node == 14 and to_list(trajectory) == TO_10 + [DOWN]


# --- Hippocampal replay (Algorithm 3 as run) ------------------------------------------------------

SOLVE = [RIGHT, RIGHT, RIGHT, DOWN, DOWN, DOWN]  # (0,1) (0,2) (0,3) (1,3) (2,3) (3,3)
SOLVE_NODES = [0, 1, 2, 3, 7, 11, 15]  # state k of the path; the door is 6 - k = 0 steps away


REPLAY_AGENTS = [(v, i) for v in ("go-explore", "go-explore-count", "explore-count") for i in (GDIR, NONE)]


@pytest.mark.parametrize(
    ("variant", "intrinsic"),
    REPLAY_AGENTS,
    ids=[f"unwalled-maze-4/{v}{'-gdir' if i is GDIR else ''}" for v, i in REPLAY_AGENTS],
)
def test_hippocampal_replay_resets_counts_and_discounts_intrinsic(maze, variant, intrinsic):
    agent = GoExploreAgent(variant, intrinsic)
    rng = LegacyRandom(0)
    # an ordinary solving run along SOLVE (the agent's own choices ignored)
    ep = maze.reset()
    actions = None
    for a in SOLVE:
        agent.act(ep, actions, None, False, rng)
        ep.step(a, rng)
        actions = (actions, a)
    agent.act(ep, actions, None, False, rng)
    assert ep.reward == 1
    for node in SOLVE_NODES:
        agent.index[node].selected = 3
        assert agent.index[node].visits == 1
    # before replay, only the door and its predecessor know about the reward
    assert agent.index[15].intrinsic == 1  # the final call on the door writes its reward
    assert agent.index[11].intrinsic == 0.0  # 0.99 * the door's stored value (0) at that call

    hippocampal_replay(agent, maze, SOLVE, rng, PAPER, False)

    # every entry on the path: visits and selections 0, intrinsic 0.99^k (k steps before the
    # door; the door itself holds its reward 1).  Off-path values are <= 0, so the maximum over
    # next entries is always the path's successor; computed here in the same order of products.
    expected = 1.0
    for k, node in enumerate(reversed(SOLVE_NODES)):
        e = agent.index[node]
        assert (e.selected, e.visits) == (0, 0), f"node {node}"
        assert e.intrinsic == expected, f"node {node}: {k} steps before the door"
        expected = 0.99 * expected
    assert agent.index[0].intrinsic == 0.99 * (0.99 * (0.99 * (0.99 * (0.99 * 0.99))))
    assert agent.index[0].intrinsic == pytest.approx(0.99**6)


def test_replay_shared_lists_and_one_behind_on_a_fresh_archive(maze):
    """New entries store the trajectory as the quirks leave it (hand-traced below).

    Pre-play (one behind): the call at (2,3) gets the list R,R,R,D (not yet the second D), so
    the new entry (2,2) stores R,R,R,D,L — replayed, it walks from (1,3) into the brick (an
    invalid action, replaced at random), not to (2,2).
    Replay pass (shared lists): the call at the start gets the *complete* list R,R,R,D,D,D,
    so the new entry (1,0) stores R,R,R,D,D,D,D with moves 0 + 1.
    """
    agent = GoExploreAgent("explore-count", GDIR)
    hippocampal_replay(agent, maze, SOLVE, LegacyRandom(0), PAPER, False)
    assert to_list(agent.index[10].trajectory) == [RIGHT, RIGHT, RIGHT, DOWN, LEFT]
    assert to_list(agent.index[4].trajectory) == SOLVE + [DOWN]
    assert agent.index[4].moves == 1
    assert to_list(agent.index[15].trajectory) == [RIGHT, RIGHT, RIGHT, DOWN, DOWN]  # one behind too

    fixed = GoExploreAgent(
        "explore-count", GDIR, Fidelity.parse("paper-without:preplay_one_behind,replay_shared_lists")
    )
    hippocampal_replay(fixed, maze, SOLVE, LegacyRandom(0), fixed.fidelity, False)
    assert to_list(fixed.index[10].trajectory) == [RIGHT, RIGHT, RIGHT, DOWN, DOWN, LEFT]
    assert to_list(fixed.index[4].trajectory) == [DOWN]
    assert to_list(fixed.index[15].trajectory) == SOLVE


# --- Explore-Count's in-loop intrinsic write (a self-loop) ----------------------------------------


class SelfLoop(Graph):
    """Two nodes: from 0, action 0 goes to node 1 and action 1 stays at node 0 (a self-loop).

    GDIR(0) = -1, GDIR(1) = -0.5; nothing is ever solved.
    """

    sticky = True

    def __init__(self) -> None:
        super().__init__()
        self.start = 0
        self.step_limit = 10
        self.env_id = "self-loop"

    def _successors(self, node):
        return [(0, 1), (1, 0)] if node == 0 else [(0, 0)]

    def goal_of(self, node) -> int:
        return 0

    def gdir_of(self, node) -> float:
        return -1.0 if node == 0 else -0.5


@pytest.mark.parametrize(
    ("variant", "fidelity", "expected"),
    [
        # in-loop: after action 0, I(0) = 0.99 * -0.5 = -0.495; action 1 reads I(0) = -0.495
        # itself, the running max becomes -0.495, and I(0) = 0.99 * -0.495 = -0.49005
        ("explore-count", "paper", 0.99 * (0.99 * -0.5)),
        # after the loop: action 1 reads the stored GDIR -1, the max stays -0.5: 0.99 * -0.5
        ("explore-count", "paper-without:explore_count_inloop_intrinsic", 0.99 * -0.5),
        ("go-explore-count", "paper", 0.99 * -0.5),
    ],
    ids=["explore-count-gdir/in-loop", "explore-count-gdir/after-loop", "go-explore-count-gdir/after-loop"],
)
def test_intrinsic_write_with_a_self_loop(variant, fidelity, expected):
    env = SelfLoop()
    agent = GoExploreAgent(variant, GDIR, Fidelity.parse(fidelity))
    a = agent.act(env.reset(), None, None, False, LegacyRandom(0))
    assert agent.index[0].intrinsic == expected
    # scores: node 1 -> 10*(-0.5) + sqrt(1) = -4; node 0 itself -> about 10*I - 100 (one visit)
    assert a == 0
    assert agent.index[0].visits == 1
    assert head(agent.index[1]) == [0, -0.5, 1, 0, 0]
