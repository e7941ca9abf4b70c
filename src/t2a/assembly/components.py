"""Components of an assembly: cubes at voxel centres, panels flush on voxel faces.

Conventions (build frame: origin at the plate centre, z up, metres):

- A **cube**'s frame sits at its voxel centre with no rotation.
- A **panel**'s frame sits at the panel centre, which is the centre of the
  voxel face it covers moved outward by half the panel thickness. Its z axis
  is the outward face normal. Its x axis is horizontal: the build +x axis for
  panels on horizontal faces (``+z``, ``-z``); for panels on vertical faces
  the panel y axis points up (build +z) and ``x = y × z``.
- **Approach** is the unit direction a component travels along in its final
  approach: down ``(0, 0, -1)`` for cubes and for panels on upward faces,
  against the outward normal for every other panel.

Every component is an axis-aligned box, which `component_boxes` returns.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from t2a.models import DIRECTIONS, NORMALS, AssemblyPlan, Component

__all__ = [
    "CUBE_APPROACH",
    "PANEL_ROTVECS",
    "component_boxes",
    "direction_index",
    "make_component",
    "panel_approach",
    "panel_matrix",
]

#: Direction index of "+z" and "-z" in `DIRECTIONS`.
UP, DOWN = 4, 5

#: Final approach of every cube: straight down.
CUBE_APPROACH = np.array([0.0, 0.0, -1.0])


def panel_matrix(direction: int) -> np.ndarray:
    """Rotation matrix (columns = panel x, y, z axes in the build frame) of a panel.

    Args:
        direction: index into `t2a.models.DIRECTIONS` of the face the panel covers.
    """
    z = NORMALS[direction]
    if direction in (UP, DOWN):
        x = np.array([1.0, 0.0, 0.0])
        y = np.cross(z, x)
    else:
        y = np.array([0.0, 0.0, 1.0])
        x = np.cross(y, z)
    return np.column_stack([x, y, z])


#: (6, 3) rotation vectors (radians) of a panel's frame, row ``d`` for ``DIRECTIONS[d]``.
PANEL_ROTVECS = np.stack([Rotation.from_matrix(panel_matrix(d)).as_rotvec() for d in range(6)])
PANEL_ROTVECS.setflags(write=False)


def panel_approach(direction: int) -> np.ndarray:
    """Approach of a panel on a face pointing ``DIRECTIONS[direction]`` (unit vector)."""
    if direction == UP:
        return CUBE_APPROACH.copy()
    return -NORMALS[direction]


def direction_index(vector: np.ndarray) -> int:
    """Index into `DIRECTIONS` of the axis direction closest to a unit vector."""
    return int(np.argmax(NORMALS @ np.asarray(vector, dtype=float)))


def _frozen(values: Any) -> np.ndarray:
    if isinstance(values, np.ndarray) and values.dtype == np.float64 and not values.flags.writeable:
        return values
    arr = np.array(values, dtype=np.float64)
    arr.setflags(write=False)
    return arr


_FIELDS = frozenset(Component.model_fields)


def make_component(
    kind: str,
    pose: np.ndarray,
    approach: np.ndarray,
    voxel: tuple[int, int, int],
    face: int | None = None,
    label: int | None = None,
) -> Component:
    """Build a `Component` from values already known to be valid (no re-validation).

    Planning makes tens of thousands of components; their values come from
    this package's own arithmetic, so they skip pydantic's per-field checks
    (the instance is filled the way ``model_construct`` fills it, without its
    per-call overhead). Read-only float arrays are kept as given (views).
    """
    t = 0 if kind == "structural" else 1
    obj = Component.__new__(Component)
    values = {
        "kind": kind,
        "t": t,
        "s": t,
        "pose": _frozen(pose),
        "approach": _frozen(approach),
        "voxel": voxel,
        "face": None if face is None else DIRECTIONS[face],
        "label": label,
    }
    object.__setattr__(obj, "__dict__", values)
    object.__setattr__(obj, "__pydantic_fields_set__", set(_FIELDS))
    object.__setattr__(obj, "__pydantic_extra__", None)
    object.__setattr__(obj, "__pydantic_private__", None)
    return obj


def component_boxes(plan: AssemblyPlan) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Axis-aligned boxes of a plan's components, in build order.

    Returns:
        ``(mins, maxs, is_panel)``: (n, 3) minimum and maximum corners in metres
        (build frame) and an (n,) bool array, True for panels.
    """
    lib = plan.library
    n = len(plan.components)
    centres = plan.coordinates[:, :3] if n else np.zeros((0, 3))
    half = np.empty((n, 3))
    is_panel = plan.types == 1
    half[~is_panel] = lib.cube_edge / 2
    if is_panel.any():
        faces = [DIRECTIONS.index(c.face) for c in plan.components if c.face is not None]
        dirs = np.array(faces)
        w, h = lib.panel_size
        mats = np.stack([panel_matrix(d) for d in range(6)])  # (6, 3, 3)
        local = np.array([w / 2, h / 2, lib.panel_thickness / 2])
        half[is_panel] = np.abs(mats[dirs]) @ local
    return centres - half, centres + half, is_panel
