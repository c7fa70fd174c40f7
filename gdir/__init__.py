"""gdir: a reproduction of "Go-Explore with a guide" (GDIR), Tan & Motani."""

# First: every gdir module imported from here on is compiled from bytes that are recorded
# (gdir/sources.py), so a result's code hash is that of the code that computed it.
from gdir import sources as _sources

_sources.install()

__version__ = "0.1.0"
