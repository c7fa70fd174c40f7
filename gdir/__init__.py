"""gdir: a reproduction of "Go-Explore with a guide" (GDIR), Tan & Motani."""

__version__ = "0.1.0"
