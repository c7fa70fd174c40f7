"""Claims of Section 7 (conclusion and future work)."""

from __future__ import annotations

from gdir.claims.common import CONTINUOUS, COUNT_AGENTS, DISCRETE, beyond_count_discrete, solved_fraction
from gdir.claims.engine import ALL, Part, check, claim
from gdir.claims.views import View


@claim(
    "C43",
    beyond=beyond_count_discrete,
    section="7 Conclusion and future work",
    paragraph="Incorporating Neural Networks for Generalization",
    tables=(1, 3),
    quote="The proposed count-based approach is most effective for discrete state and action spaces.",
    reading=(
        "the count-based variants (Go-Explore-Count, Explore-Count, with and without GDIR) solve a larger fraction "
        "of the discrete environments (Table 1) than of the continuous ones (Table 3)."
    ),
    notes="'most effective' has no metric; the solved fraction is our reading.",
)
def count_most_effective_discrete(v: View):
    d = solved_fraction(v, DISCRETE, COUNT_AGENTS)
    c = solved_fraction(v, CONTINUOUS, COUNT_AGENTS)
    return Part(
        "solves more of the discrete environments",
        ALL,
        (
            check(
                "solved fraction, discrete vs continuous",
                d[0] > c[0],
                f"{d[1]}/{d[2]} = {d[0]:.2f} vs {c[1]}/{c[2]} = {c[0]:.2f}",
            ),
        ),
    )
