"""The run's random-number generator: numpy's legacy Mersenne Twister, consumed in Python.

The authors' notebooks call ``numpy.random.seed(i)`` at every run and then draw with
``numpy.random.randint``, ``numpy.random.rand`` and ``numpy.random.choice``.  Calling those
functions costs microseconds each; this class reads the same MT19937 stream in blocks and
applies numpy's legacy algorithms to it, so every draw equals the draw ``RandomState`` would
make (``tests/test_rng.py`` checks the equality over long mixed sequences):

- ``randint(n)``: masked rejection on 32-bit words (no word is consumed when ``n == 1``);
- ``rand()``: a 53-bit double from two words, ``((a >> 5) * 2**26 + (b >> 6)) / 2**53``;
- ``choice(seq)``: ``seq[randint(len(seq))]`` (what ``RandomState.choice`` does without ``p``).

:attr:`LegacyRandom.draws` counts the 32-bit words consumed since the last reseed: a run whose
count is 0 never looked at its seed, so its outcome cannot depend on it.
"""

from __future__ import annotations

_BLOCK = 2048
_TWO_26 = 67108864.0
_TWO_53 = 9007199254740992.0


class LegacyRandom:
    """A ``numpy.random.RandomState``-compatible stream owned by one evaluation."""

    __slots__ = ("_bitgen", "_buf", "_pos", "_seed", "_used")

    def __init__(self, seed: int = 0) -> None:
        self._bitgen = None
        self.seed(seed)

    def seed(self, seed: int) -> None:
        """Reseed exactly as ``numpy.random.seed(seed)`` does (legacy ``init_genrand``).

        The generator is built lazily, at the first draw after a reseed: a run that draws
        nothing (and a process that never draws) costs nothing, not even numpy's import.
        """
        self._seed = int(seed)
        self._buf: list[int] = []
        self._pos = 0
        self._used = 0

    @property
    def draws(self) -> int:
        """32-bit words of the stream consumed since the last :meth:`seed`."""
        return self._used + self._pos

    def _refill(self, keep: list[int]) -> list[int]:
        self._used += self._pos  # ``keep`` holds the words not consumed yet
        if self._seed is not None:
            if self._bitgen is None:
                import numpy as np

                self._bitgen = np.random.MT19937(0)
            self._bitgen._legacy_seeding(self._seed)
            self._seed = None
        buf = self._buf = keep + self._bitgen.random_raw(_BLOCK).tolist()
        self._pos = 0
        return buf

    def _word(self) -> int:
        pos = self._pos
        buf = self._buf
        if pos == len(buf):
            buf = self._refill([])
            pos = 0
        self._pos = pos + 1
        return buf[pos]

    def randint(self, n: int) -> int:
        """An integer in ``[0, n)``, as ``RandomState.randint(n)``."""
        if n <= 1:
            if n == 1:
                return 0
            raise ValueError("randint needs n >= 1")
        if n > 1 << 32:
            raise ValueError("randint supports n <= 2**32 (RandomState draws 64-bit words beyond)")
        rng = n - 1
        mask = (1 << rng.bit_length()) - 1
        word = self._word
        while True:
            v = word() & mask
            if v <= rng:
                return v

    def choice(self, seq):
        """An element of ``seq``, as ``RandomState.choice(seq)``."""
        return seq[self.randint(len(seq))]

    def rand(self) -> float:
        """A float in ``[0, 1)``, as ``RandomState.rand()``."""
        a = self._word() >> 5
        b = self._word() >> 6
        return (a * _TWO_26 + b) / _TWO_53

    def rand_at(self, count: int, index: int) -> float:
        """Element ``index`` of ``RandomState.rand(count)``; consumes all ``count`` draws."""
        need = 2 * count
        pos = self._pos
        buf = self._buf
        if pos + need > len(buf):
            buf = self._refill(buf[pos:])
            pos = 0
        self._pos = pos + need
        at = pos + 2 * index
        return ((buf[at] >> 5) * _TWO_26 + (buf[at + 1] >> 6)) / _TWO_53
