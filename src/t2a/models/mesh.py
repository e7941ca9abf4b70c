"""`Mesh`: a triangle mesh as a pure value, with optional part and source names."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from t2a.models.base import Array, T2AModel

__all__ = ["UNIT_SCALE", "Mesh", "Units", "UpAxis"]

UpAxis = Literal["+x", "-x", "+y", "-y", "+z", "-z"]
Units = Literal["m", "cm", "mm", "inch"]

#: Metres per unit.
UNIT_SCALE: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001, "inch": 0.0254}


class Mesh(T2AModel):
    """A triangle mesh.

    Coordinates are in ``units`` along the mesh's own axes, ``up`` being the axis
    that points up as loaded (``normalize`` turns any mesh into z-up metres on
    the ground). Meshes may be open, multi-body "polygon soup".

    Part names (``part_names`` indexed by ``face_part``, -1 for none) are
    semantic labels such as ``seat`` or ``leg``, set only by generators that
    know them. Source groups (``group_names`` indexed by ``face_group``) are
    the object or node names of an imported file, kept as found.
    """

    vertices: Annotated[np.ndarray, Array(np.float64, (None, 3))]
    faces: Annotated[np.ndarray, Array(np.int64, (None, 3))]
    part_names: tuple[str, ...] = ()
    face_part: Annotated[np.ndarray, Array(np.int32, (None,))] | None = None
    group_names: tuple[str, ...] = ()
    face_group: Annotated[np.ndarray, Array(np.int32, (None,))] | None = None
    up: UpAxis = "+z"
    units: Units = "m"
    source: str | None = Field(default=None, description="generator name or file name")

    @model_validator(mode="after")
    def _check_indices(self) -> Mesh:
        n, m = len(self.vertices), len(self.faces)
        if m and (self.faces.min() < 0 or self.faces.max() >= n):
            raise ValueError(f"faces index vertices 0..{n - 1}; found indices outside that range")
        for names, index, field in (
            (self.part_names, self.face_part, "face_part"),
            (self.group_names, self.face_group, "face_group"),
        ):
            if index is None:
                continue
            if len(index) != m:
                raise ValueError(f"{field} needs one entry per face ({m}), got {len(index)}")
            if len(index) and (index.min() < -1 or index.max() >= len(names)):
                raise ValueError(f"{field} entries must be -1 or index its names list")
        return self

    @property
    def face_part_names(self) -> list[str | None]:
        """Part name of each face, or None where the face has none."""
        if self.face_part is None:
            return [None] * len(self.faces)
        lookup = [*self.part_names, None]
        return [lookup[i] for i in self.face_part.tolist()]

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) array: minimum and maximum corner, in the mesh's units."""
        if len(self.vertices) == 0:
            return np.zeros((2, 3))
        return np.stack([self.vertices.min(axis=0), self.vertices.max(axis=0)])

    @property
    def extents(self) -> np.ndarray:
        """Size along x, y, z, in the mesh's units."""
        b = self.bounds
        return b[1] - b[0]

    def to_trimesh(self) -> Any:
        """A `trimesh.Trimesh` copy (not processed: vertices and faces as they are)."""
        import trimesh

        return trimesh.Trimesh(
            vertices=np.array(self.vertices), faces=np.array(self.faces), process=False
        )
