"""Shared test data."""

import pytest


@pytest.fixture
def walled_maze_10_picture() -> list[str]:
    """The 10x10 Walled Maze drawn by hand: walls on column 4, row 5 and column 8 from row 1
    down, openings (5,2), (5,6), (7,4), (5,9); X the agent, D the door."""
    return [
        "X...#.....",
        "....#...#.",
        "....#...#.",
        "....#...#.",
        "....#...#.",
        "##.###.##.",
        "....#...#.",
        "........#.",
        "....#...#.",
        "....#...#D",
    ]
