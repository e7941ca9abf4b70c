"""`LabeledFaces`: exterior voxel faces merged into numbered coplanar regions."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field, model_validator

from t2a.models.base import Array, T2AModel
from t2a.models.directions import Direction

__all__ = ["FaceRegion", "LabeledFaces"]


class FaceRegion(T2AModel):
    """One maximal 4-connected set of exterior voxel faces on one plane.

    ``faces`` holds the voxel index of each member face; all of them point in
    ``direction``. ``label`` is the integer shown to the VLM, or None when the
    region is not reachable (``reason`` says why).
    """

    label: int | None = Field(default=None, ge=1)
    direction: Direction
    faces: Annotated[np.ndarray, Array(np.int32, (None, 3))]
    plane: float = Field(allow_inf_nan=False, description="plane coordinate on its axis, metres")
    area: float = Field(gt=0, allow_inf_nan=False, description="square metres")
    centroid: Annotated[np.ndarray, Array(np.float64, (3,))]
    parts: tuple[str, ...] = ()
    reachable: bool = True
    reason: str | None = None

    @model_validator(mode="after")
    def _check(self) -> FaceRegion:
        if len(self.faces) == 0:
            raise ValueError("a region needs at least one face")
        if self.reachable and self.label is None:
            raise ValueError("a reachable region needs a label")
        if not self.reachable and (self.label is not None or not self.reason):
            raise ValueError("an unreachable region has no label and needs a reason")
        return self


class LabeledFaces(T2AModel):
    """Every exterior face of a `VoxelGrid`, grouped into regions.

    ``pitch``, ``origin`` and ``grid_shape`` repeat the grid's, so that the
    faces can be drawn and checked on their own.
    """

    regions: tuple[FaceRegion, ...]
    pitch: float = Field(gt=0, allow_inf_nan=False)
    origin: Annotated[np.ndarray, Array(np.float64, (3,))]
    grid_shape: tuple[int, int, int]
    options: dict[str, float | int | str | bool] = Field(
        default_factory=dict, description="the labelling options used"
    )

    @model_validator(mode="after")
    def _check_labels(self) -> LabeledFaces:
        labels = [r.label for r in self.regions if r.label is not None]
        if len(set(labels)) != len(labels):
            raise ValueError("labels must be unique")
        return self

    @property
    def labels(self) -> list[int]:
        """Every label, ascending."""
        return sorted(r.label for r in self.regions if r.label is not None)

    def region(self, label: int) -> FaceRegion:
        """The region with this label; `KeyError` naming the valid labels otherwise."""
        for r in self.regions:
            if r.label == label:
                return r
        raise KeyError(f"no region has label {label}; labels are {self.labels}")
