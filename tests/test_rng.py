"""``gdir.rng.LegacyRandom`` draws exactly what ``numpy.random.RandomState`` draws.

The notebooks reseed ``numpy.random`` at every run and draw with ``randint``, ``rand`` and
``choice``; the published numbers depend on every single draw, so the equality is checked
draw for draw over long mixed sequences, across reseeds, for both the block boundaries of the
buffered stream (2048 words) and the special cases (``randint(1)`` consumes nothing,
``rand_at`` consumes ``count`` doubles at once).
"""

from __future__ import annotations

import numpy as np
import pytest

from gdir.rng import LegacyRandom

# randint bounds: 1 (no draw), powers of two (mask exact), just above powers of two (many
# rejections), the sizes the agents use (2-6 actions), and large bounds.
BOUNDS = (1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 100, 255, 256, 257, 1000, 9998, 65537, 2**31 - 1, 2**32)


def _mixed_ops(length: int, seed: int) -> list[tuple]:
    """A reproducible mixed sequence of operations (chosen by an unrelated generator)."""
    chooser = np.random.default_rng(seed)
    ops = []
    for _ in range(length):
        kind = int(chooser.integers(5))
        if kind == 0:
            ops.append(("randint", BOUNDS[int(chooser.integers(len(BOUNDS)))]))
        elif kind == 1:
            ops.append(("rand",))
        elif kind == 2:
            ops.append(("choice", list(range(int(chooser.integers(1, 7))))))
        elif kind == 3:
            ops.append(("rand_at", 10, int(chooser.integers(10))))
        else:
            ops.append(("randint", 1))
    return ops


def _legacy(rng: LegacyRandom, op: tuple):
    if op[0] == "randint":
        return rng.randint(op[1])
    if op[0] == "rand":
        return rng.rand()
    if op[0] == "choice":
        return rng.choice(op[1])
    return rng.rand_at(op[1], op[2])


def _numpy(rs: np.random.RandomState, op: tuple):
    if op[0] == "randint":
        return int(rs.randint(op[1]))
    if op[0] == "rand":
        return float(rs.rand())
    if op[0] == "choice":
        return int(rs.choice(op[1]))
    return float(rs.rand(op[1])[op[2]])


@pytest.mark.parametrize("seed", [0, 1, 7, 99, 2**31 - 1, 4294967295], ids=lambda s: f"seed-{s}")
def test_mixed_sequence_equals_randomstate(seed):
    ours = LegacyRandom(seed)
    ref = np.random.RandomState(seed)
    for n, op in enumerate(_mixed_ops(5000, seed)):
        a, b = _legacy(ours, op), _numpy(ref, op)
        assert a == b, f"draw {n} {op}: LegacyRandom {a!r} != RandomState {b!r}"
        assert type(a) is type(b), f"draw {n} {op}: type {type(a)} vs {type(b)}"


def test_reseeding_mid_stream_equals_numpy_seed():
    """Algorithm 4 reseeds at every run, with draws of earlier runs left in the buffer."""
    ours = LegacyRandom(0)
    ref = np.random.RandomState(0)
    ops = _mixed_ops(400, 123)
    for run in range(60):
        ours.seed(run)
        ref.seed(run)
        for n, op in enumerate(ops[: 5 + (run * 37) % 400]):
            a, b = _legacy(ours, op), _numpy(ref, op)
            assert a == b, f"run {run}, draw {n} {op}: {a!r} != {b!r}"


def test_randint_one_consumes_nothing():
    ours = LegacyRandom(5)
    ref = np.random.RandomState(5)
    for _ in range(100):
        assert ours.randint(1) == 0
    assert ours.rand() == ref.rand()
    # numpy's legacy randint(1) does not draw either
    ref2 = np.random.RandomState(5)
    ref2.randint(1)
    assert LegacyRandom(5).rand() == ref2.rand()


def test_randint_zero_is_an_error():
    with pytest.raises(ValueError):
        LegacyRandom(0).randint(0)


@pytest.mark.parametrize("index", range(10), ids=lambda i: f"index-{i}")
def test_rand_at_is_element_of_rand_10(index):
    """Tables 20-24: the random intrinsic reward is ``rand(10)[trial]``; all 10 are consumed."""
    ours = LegacyRandom(3)
    ref = np.random.RandomState(3)
    for _ in range(300):  # crosses several 2048-word block boundaries (20 words per call)
        assert ours.rand_at(10, index) == ref.rand(10)[index]
    assert ours.rand() == ref.rand()


def test_long_stream_crosses_block_boundaries():
    """Odd-sized draws (rand = 2 words) straddle the 2048-word buffer boundary."""
    ours = LegacyRandom(42)
    ref = np.random.RandomState(42)
    ours.randint(2)
    ref.randint(2)  # shift the stream by one word so that a rand() straddles the boundary
    for n in range(20000):
        assert ours.rand() == ref.rand(), n


def test_choice_is_randint_of_length():
    seq = ("a", "b", "c", "d", "e")
    ours = LegacyRandom(11)
    ref = np.random.RandomState(11)
    for _ in range(1000):
        assert ours.choice(seq) == seq[ref.randint(len(seq))]


def test_same_seed_same_stream_and_fresh_generator_unaffected():
    a, b = LegacyRandom(8), LegacyRandom(8)
    draws_a = [a.randint(6) for _ in range(50)]
    draws_b = [b.randint(6) for _ in range(50)]
    assert draws_a == draws_b
    assert draws_a != [LegacyRandom(9).randint(6) for _ in range(50)]


@pytest.mark.parametrize("n", [2**32 + 1, 2**40], ids=lambda n: f"randint-{n}")
def test_randint_above_32_bits_is_refused(n):
    # RandomState draws 64-bit words for such bounds; the agents never need them, so the
    # stream refuses them instead of silently diverging.
    with pytest.raises(ValueError, match="2\\*\\*32"):
        LegacyRandom(0).randint(n)
