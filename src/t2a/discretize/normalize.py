"""`normalize`: any mesh into the build frame (z up, on the ground, centred, metres)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from t2a.discretize.convert import as_mesh, triangles
from t2a.errors import MeshError
from t2a.models import Mesh
from t2a.models.mesh import UNIT_SCALE

__all__ = ["UP_ROTATIONS", "normalize"]

#: Proper rotations (det +1) taking each possible up axis to +z; applied as ``R @ v``.
UP_ROTATIONS: dict[str, np.ndarray] = {
    "+z": np.eye(3),
    "-z": np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]),
    "+y": np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
    "-y": np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]]),
    "+x": np.array([[0.0, 0, -1], [0, 1, 0], [1, 0, 0]]),
    "-x": np.array([[0.0, 0, 1], [0, 1, 0], [-1, 0, 0]]),
}
for _r in UP_ROTATIONS.values():
    _r.setflags(write=False)


def normalize(
    mesh: Mesh | Any,
    *,
    up: str | None = None,
    height: float | None = None,
    units: str | None = None,
) -> Mesh:
    """Put a mesh into the build frame: z up, resting on z = 0, centred in x and y, metres.

    The mesh is turned so that its ``up`` axis points along +z (a proper
    rotation, so faces keep their winding), scaled to metres, then moved so that
    the bounding box of its faces' vertices has its lowest point on z = 0 and its
    centre on x = y = 0. Vertices that no face uses are carried along but do not
    count for the bounding box.

    Args:
        mesh: a `t2a.Mesh`, `trimesh.Trimesh` or `trimesh.Scene`.
        up: the axis that points up in the mesh as given ("+x", "-x", "+y",
            "-y", "+z", "-z"); default ``mesh.up`` (glTF files load as "+y").
        height: when given, scale uniformly so that the object is this tall
            (metres, along the new z); ``units`` is then irrelevant.
        units: the mesh's length unit ("m", "cm", "mm", "inch"); default
            ``mesh.units``.

    Returns:
        A new `Mesh` with ``up="+z"`` and ``units="m"``; part and group names
        are kept.

    Raises:
        MeshError: empty or degenerate mesh, unknown ``up`` or ``units``, a
            ``height`` that is not a positive length, or a flat mesh (no extent
            along z) asked to have a height.
    """
    m = as_mesh(mesh)
    surface = triangles(m)
    up_axis = m.up if up is None else up
    if up_axis not in UP_ROTATIONS:
        raise MeshError(f"unknown up axis {up_axis!r}; use one of {', '.join(UP_ROTATIONS)}")
    unit = m.units if units is None else units
    if unit not in UNIT_SCALE:
        raise MeshError(f"unknown units {unit!r}; use one of {', '.join(UNIT_SCALE)}")
    rot = UP_ROTATIONS[up_axis]
    corners = np.stack([surface.lo, surface.hi]) @ rot.T
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    if height is None:
        scale = UNIT_SCALE[unit]
    else:
        if not (isinstance(height, (int, float)) and math.isfinite(height) and height > 0):
            raise MeshError(f"height must be a positive length in metres, got {height!r}")
        tall = float(hi[2] - lo[2])
        if tall <= 0:
            raise MeshError(
                f"the mesh is flat along its up axis {up_axis}: it cannot be scaled to "
                f"{height} m tall; check `up` or leave `height` out"
            )
        scale = height / tall
    shift = -np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]]) * scale
    vertices = (m.vertices @ rot.T) * scale + shift
    return m.model_copy(update={"vertices": _frozen(vertices), "up": "+z", "units": "m"})


def _frozen(a: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(a, dtype=np.float64)
    out.setflags(write=False)
    return out
