"""Figures of the reproduction (issue 10): one function per figure, each returning a Figure.

Every function takes the results frame (:func:`gdir.frame.load_frame`) or its per-run companion
(:func:`gdir.frame.load_runs`), and for the maze figures the environment
(:func:`gdir.envs.build_env`), and returns a :class:`matplotlib.figure.Figure` built with the
object-oriented API (no pyplot state, no ``show()``).
"""
