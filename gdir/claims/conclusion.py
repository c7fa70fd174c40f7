"""Claims of Section 7 (conclusion and future work)."""

from __future__ import annotations

from gdir.claims.common import (
    CONTINUOUS,
    DISCRETE,
    EC,
    ECG,
    GEC,
    GECG,
)
from gdir.claims.engine import (
    Verdict,
    _verdict,
    claim,
)
from gdir.claims.views import (
    View,
)


@claim(
    "C43",
    quote="The proposed count-based approach is most effective for discrete state and action spaces.",
    where="Section 7, Incorporating Neural Networks for Generalization.",
    strict=(
        "the count-based variants (Go-Explore-Count, Explore-Count, with and without GDIR) solve a "
        "larger fraction of the discrete environments (Table 1) than of the continuous ones (Table 3)."
    ),
    ambiguity='"most effective" has no metric; the solved fraction is our reading.',
)
def count_most_effective_discrete(v: View) -> Verdict:
    four = (GEC, GECG, EC, ECG)
    d = sum(v.solved(e, a) for e in DISCRETE for a in four) / (len(DISCRETE) * 4)
    c = sum(v.solved(e, a) for e in CONTINUOUS for a in four) / (len(CONTINUOUS) * 4)
    return _verdict(d > c, {"solved fraction discrete / continuous": f"{d:.2f} / {c:.2f}"})
