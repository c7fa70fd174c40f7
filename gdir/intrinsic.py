"""Intrinsic reward functions: GDIR (Tables 6 and 7) and the random-range ablation (Tables 20-24).

The GDIR of a state is computed by its environment (``episode.intrinsic()``, and the fourth
field of every lookahead outcome); this module chooses which intrinsic value an agent uses.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Intrinsic:
    """The intrinsic function of an agent.

    kind: ``none`` (always 0), ``gdir`` (the environment's GDIR) or ``random``.
    scale: R of the random range [-R, 0].
    index: for ``random`` with trials as coordinates, which of the 10 draws is returned.
    draws: how many uniforms one evaluation draws (10 as run, 1 for independent trials).
    """

    kind: str = "none"
    scale: int = 0
    index: int = 0
    draws: int = 10

    def random_value(self, rng) -> float:
        """One evaluation of the random intrinsic function: ``-R * rand(draws)[index]``."""
        return -self.scale * rng.rand_at(self.draws, self.index)


NONE = Intrinsic()
GDIR = Intrinsic("gdir")
