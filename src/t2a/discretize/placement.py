"""Where the voxel grid goes: the placement rule of `t2a.voxelize`.

Along each axis the grid holds ``n = ceil(extent / pitch)`` cells (at least
one; an extent within ``1e-6`` pitch of a whole multiple counts as that
multiple), where ``extent`` is the size of the bounding box of the mesh's faces.

- x and y: the cells are centred on the bounding box centre, so an odd ``n``
  puts a cell centre there and an even ``n`` a cell boundary. For a mesh from
  `t2a.normalize` the centre is the build origin, and the grid is symmetric
  about it.
- z: the bottom of layer 0 is the lowest point of the mesh (z = 0 for a
  normalized mesh), so the bottom layer of cubes rests on the build plate:
  cell centres at ``pitch/2, 3 pitch/2, ...``.

A box whose sides are whole multiples of the pitch therefore fills its grid
exactly, one cube per cell.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["GridPlacement", "place_grid"]

#: Relative tolerance (in pitches) for "a whole multiple of the pitch" and "on a grid plane".
TOLERANCE = 1e-6


@dataclass(frozen=True)
class GridPlacement:
    """A grid of ``shape`` cells of edge ``pitch`` whose lower corner is ``lower`` (metres)."""

    lower: np.ndarray
    shape: tuple[int, int, int]
    pitch: float

    @property
    def origin(self) -> np.ndarray:
        """Centre of cell (0, 0, 0), metres."""
        return self.lower + self.pitch / 2

    @property
    def cells(self) -> int:
        """Number of cells in the grid."""
        return int(np.prod(self.shape))


def place_grid(lo: np.ndarray, hi: np.ndarray, pitch: float) -> GridPlacement:
    """The grid for an object with bounding box ``lo``..``hi`` (metres) at ``pitch``."""
    extent = np.asarray(hi, float) - np.asarray(lo, float)
    n = np.maximum(1, np.ceil(extent / pitch - TOLERANCE)).astype(np.int64)
    centre = (np.asarray(lo, float) + np.asarray(hi, float)) / 2
    lower = centre - n * pitch / 2
    lower[2] = lo[2]
    return GridPlacement(lower=lower, shape=(int(n[0]), int(n[1]), int(n[2])), pitch=float(pitch))
