"""`VoxelGrid`: the structural cubes of an object, one occupied cell per cube."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, model_validator

from t2a.models.base import Array, T2AModel

__all__ = ["VoxelGrid"]


class VoxelGrid(T2AModel):
    """Occupancy of a regular grid in the build frame (metres, z up).

    Cell ``(i, j, k)`` is the cube centred at ``origin + pitch * (i, j, k)``;
    ``occupancy`` is indexed x, y, z. ``pitch`` equals the structural cube edge.
    Optional per-cell part names: ``part_names`` indexed by ``voxel_part``
    (-1 for none; same shape as ``occupancy``).
    """

    occupancy: Annotated[np.ndarray, Array(bool, (None, None, None), compact=True)]
    origin: Annotated[np.ndarray, Array(np.float64, (3,))] = Field(
        description="centre of cell (0,0,0), metres"
    )
    pitch: float = Field(gt=0, allow_inf_nan=False, description="cube edge, metres")
    part_names: tuple[str, ...] = ()
    voxel_part: Annotated[np.ndarray, Array(np.int16, (None, None, None), compact=True)] | None = (
        None
    )

    @model_validator(mode="after")
    def _check_parts(self) -> VoxelGrid:
        if self.voxel_part is not None:
            if self.voxel_part.shape != self.occupancy.shape:
                raise ValueError(
                    f"voxel_part has shape {self.voxel_part.shape}; "
                    f"occupancy has {self.occupancy.shape}"
                )
            if self.voxel_part.size and (
                self.voxel_part.min() < -1 or self.voxel_part.max() >= len(self.part_names)
            ):
                raise ValueError("voxel_part entries must be -1 or index part_names")
        return self

    @property
    def shape(self) -> tuple[int, int, int]:
        """Number of cells along x, y, z."""
        nx, ny, nz = self.occupancy.shape
        return (nx, ny, nz)

    @property
    def count(self) -> int:
        """Number of occupied cells (structural cubes)."""
        return int(self.occupancy.sum())

    @property
    def indices(self) -> np.ndarray:
        """(n, 3) int array of occupied cell indices, in x-y-z lexicographic order."""
        return np.argwhere(self.occupancy)

    def centers(self, indices: np.ndarray | None = None) -> np.ndarray:
        """Centres (metres, build frame) of the given cells, or of every occupied cell."""
        idx = self.indices if indices is None else np.asarray(indices)
        return self.origin + self.pitch * idx

    def part_of(self, index: tuple[int, int, int]) -> str | None:
        """Part name of one cell, or None."""
        if self.voxel_part is None:
            return None
        p = int(self.voxel_part[index])
        return self.part_names[p] if p >= 0 else None
