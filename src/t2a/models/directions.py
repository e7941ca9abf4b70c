"""The six axis directions a voxel face can point in, and their unit normals."""

from __future__ import annotations

from typing import Literal

import numpy as np

__all__ = ["DIRECTIONS", "NORMALS", "Direction", "direction_axis", "direction_sign"]

Direction = Literal["+x", "-x", "+y", "-y", "+z", "-z"]

#: Direction names in their canonical order; index ``d`` has axis ``d // 2``.
DIRECTIONS: tuple[Direction, ...] = ("+x", "-x", "+y", "-y", "+z", "-z")

#: Outward unit normals, row ``d`` for ``DIRECTIONS[d]`` (build frame).
NORMALS = np.array(
    [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float
)
NORMALS.setflags(write=False)


def direction_axis(direction: Direction) -> int:
    """Axis index (0 x, 1 y, 2 z) of a direction name."""
    return DIRECTIONS.index(direction) // 2


def direction_sign(direction: Direction) -> int:
    """+1 for a positive direction, -1 for a negative one."""
    return 1 if direction[0] == "+" else -1
