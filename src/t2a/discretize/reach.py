"""Which exterior voxel faces a panel can be put on, and why not.

A panel goes onto its face along the face's outward normal: horizontally for a
vertical face, from above for an upward face. A face is *unreachable* for one
of three reasons, checked in this order:

- ``"enclosed"``: the empty cell in front of it belongs to a void that the
  structure encloses (no face-connected path of empty cells leads out of the
  grid).
- ``"downward"``: it faces -z (the paper leaves downward faces unlabelled).
- ``"inward-facing"``: it is vertical and the straight approach along its
  outward normal is blocked by the object itself within the approach
  distance: some occupied cell lies in the face's own column of cells, less
  than ``approach_distance`` in front of the face plane (the inner walls of a
  bin, the facing sides of two legs).

Upward faces (+z) are always reachable unless enclosed: an upward face under an
overhang is reached by placing its panels before what covers it, which is the
assembly sequence's job.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

__all__ = [
    "DOWNWARD",
    "ENCLOSED",
    "INWARD",
    "approach_blocked",
    "approach_steps",
    "enclosed_voids",
    "exterior_faces",
]

ENCLOSED = "enclosed"
DOWNWARD = "downward"
INWARD = "inward-facing"

_FACE_CONNECTIVITY = ndimage.generate_binary_structure(3, 1)


def exterior_faces(occupancy: np.ndarray, direction: int) -> np.ndarray:
    """Bool grid: occupied cells whose neighbour in ``DIRECTIONS[direction]`` is empty.

    Cells at the edge of the grid count as having an empty neighbour outside it.
    """
    axis, sign = direction // 2, 1 if direction % 2 == 0 else -1
    neighbour = np.zeros_like(occupancy)
    src = [slice(None)] * 3
    dst = [slice(None)] * 3
    if sign > 0:
        src[axis], dst[axis] = slice(1, None), slice(None, -1)
    else:
        src[axis], dst[axis] = slice(None, -1), slice(1, None)
    neighbour[tuple(dst)] = occupancy[tuple(src)]
    return occupancy & ~neighbour


def enclosed_voids(occupancy: np.ndarray) -> np.ndarray:
    """Bool grid: empty cells with no face-connected path of empty cells out of the grid."""
    empty = np.pad(~occupancy, 1, constant_values=True)
    labels, _ = ndimage.label(empty, structure=_FACE_CONNECTIVITY)
    outside = labels[0, 0, 0]
    inner = (labels != outside) & empty
    return inner[1:-1, 1:-1, 1:-1]


def approach_steps(pitch: float, approach_distance: float) -> int:
    """Cells in front of a face that the approach sweeps: ``ceil(distance / pitch)``.

    A cell ``t`` cells in front of a face (``t = 1`` the adjacent one) begins
    ``(t - 1) * pitch`` from the face plane; it blocks when that is less than
    the approach distance.
    """
    return max(1, math.ceil(approach_distance / pitch - 1e-9))


def approach_blocked(
    occupancy: np.ndarray, direction: int, steps: int, cells: tuple[np.ndarray, ...]
) -> np.ndarray:
    """Whether each of ``cells`` has an occupied cell 1..``steps`` cells ahead.

    Args:
        occupancy: (nx, ny, nz) bool grid.
        direction: index into `t2a.models.DIRECTIONS` of the way to look.
        steps: how many cells ahead to look (see `approach_steps`).
        cells: the cells' indices as three (k,) int arrays (as `numpy.nonzero` gives).

    Returns:
        (k,) bool array. Cells beyond the grid are empty. Vectorized over the
        cells; the loop runs over the steps.
    """
    axis, sign = direction // 2, 1 if direction % 2 == 0 else -1
    n = occupancy.shape[axis]
    blocked = np.zeros(len(cells[0]), dtype=bool)
    for t in range(1, steps + 1):
        ahead = cells[axis] + sign * t
        inside = (ahead >= 0) & (ahead < n)
        if not inside.any():
            break
        index = [c[inside] for c in cells]
        index[axis] = ahead[inside]
        blocked[inside] |= occupancy[tuple(index)]
    return blocked
