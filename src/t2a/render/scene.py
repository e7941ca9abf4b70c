"""Geometry to draw: voxel-face squares from `LabeledFaces`, box faces, mesh triangles.

Everything here is in the build frame (metres). A voxel face of direction
``d`` at voxel index ``i`` is the square of side ``pitch`` centred at
``origin + pitch * i + normal(d) * pitch / 2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.models import LabeledFaces
from t2a.models.directions import DIRECTIONS, NORMALS

__all__ = ["FaceScene", "box_quads", "face_scene", "shared_faces", "square_corners"]

# For each direction index: the two in-plane axes; corners go round the square
# as (-,-), (+,-), (+,+), (-,+) in those axes.
_TANGENTS = {0: (1, 2), 1: (2, 1), 2: (2, 0), 3: (0, 2), 4: (0, 1), 5: (1, 0)}
_SIGNS = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)


@dataclass(frozen=True)
class FaceScene:
    """The exterior voxel faces of a `LabeledFaces`, flattened for drawing.

    Attributes:
        corners: (n, 4, 3) corners of each face square, metres.
        direction: (n,) index into `t2a.models.directions.DIRECTIONS`.
        region: (n,) index into ``faces.regions`` of each face's region.
        labels: (r,) label of each region, 0 where the region has none.
    """

    corners: np.ndarray
    direction: np.ndarray
    region: np.ndarray
    labels: np.ndarray


def square_corners(centers: np.ndarray, direction: np.ndarray, half: float) -> np.ndarray:
    """Corners (n, 4, 3) of axis-aligned squares of half side ``half`` (metres).

    Args:
        centers: (n, 3) square centres.
        direction: (n,) direction index of each square's outward normal.
        half: half of the side length.
    """
    centers = np.asarray(centers, dtype=float)
    direction = np.asarray(direction, dtype=np.int64)
    out = np.repeat(centers[:, None, :], 4, axis=1)
    for d, (u, v) in _TANGENTS.items():
        sel = direction == d
        if sel.any():
            out[sel, :, u] += _SIGNS[:, 0] * half
            out[sel, :, v] += _SIGNS[:, 1] * half
    return out


def face_scene(faces: LabeledFaces) -> FaceScene:
    """Every member face of every region of ``faces`` as a square."""
    regions = faces.regions
    counts = np.array([len(r.faces) for r in regions], dtype=np.int64)
    if len(regions) == 0 or counts.sum() == 0:
        empty = np.zeros((0,), dtype=np.int64)
        return FaceScene(np.zeros((0, 4, 3)), empty, empty, np.zeros(0, dtype=np.int64))
    index = np.concatenate([r.faces for r in regions]).astype(np.int64)
    dir_of_region = np.array([DIRECTIONS.index(r.direction) for r in regions], dtype=np.int64)
    region = np.repeat(np.arange(len(regions)), counts)
    direction = dir_of_region[region]
    centers = faces.origin + faces.pitch * index + NORMALS[direction] * (faces.pitch / 2.0)
    labels = np.array([r.label or 0 for r in regions], dtype=np.int64)
    return FaceScene(
        square_corners(centers, direction, faces.pitch / 2.0), direction, region, labels
    )


def box_quads(boxes_min: np.ndarray, boxes_max: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The six faces of each axis-aligned box.

    Args:
        boxes_min: (n, 3) minimum corners, metres.
        boxes_max: (n, 3) maximum corners, metres.

    Returns:
        ``(corners, direction)``: (6n, 4, 3) face corners, box ``i``'s faces
        at rows ``6i .. 6i+5`` in `DIRECTIONS` order, and their (6n,)
        direction indices.
    """
    lo = np.asarray(boxes_min, dtype=float)
    hi = np.asarray(boxes_max, dtype=float)
    n = len(lo)
    center = (lo + hi) / 2.0
    half = (hi - lo) / 2.0
    direction = np.tile(np.arange(6), n)
    box = np.repeat(np.arange(n), 6)
    axis = direction // 2
    sign = np.where(direction % 2 == 0, 1.0, -1.0)
    face_center = center[box].copy()
    face_center[np.arange(6 * n), axis] += sign * half[box, axis]
    corners = np.repeat(face_center[:, None, :], 4, axis=1)
    for d, (u, v) in _TANGENTS.items():
        sel = direction == d
        corners[sel, :, u] += _SIGNS[None, :, 0] * half[box[sel], u][:, None]
        corners[sel, :, v] += _SIGNS[None, :, 1] * half[box[sel], v][:, None]
    return corners, direction


def shared_faces(boxes_min: np.ndarray, boxes_max: np.ndarray) -> np.ndarray:
    """Which box faces are covered exactly by an opposite face of another box.

    Two boxes that touch face to face (neighbouring cubes) hide both of those
    faces from every view; leaving them out saves the rasterizer most of the
    work for solid stacks of cubes.

    Args:
        boxes_min: (n, 3) minimum corners, metres.
        boxes_max: (n, 3) maximum corners.

    Returns:
        (6n,) bool in `box_quads` order: True for a hidden shared face.
    """
    lo = np.asarray(boxes_min, dtype=float)
    hi = np.asarray(boxes_max, dtype=float)
    n = len(lo)
    if n < 2:
        return np.zeros(6 * n, dtype=bool)
    span = float(np.max(hi.max(axis=0) - lo.min(axis=0))) or 1.0
    tol = span * 1e-9
    q_lo = np.rint((lo - lo.min(axis=0)) / tol).astype(np.int64)
    q_hi = np.rint((hi - lo.min(axis=0)) / tol).astype(np.int64)
    direction = np.tile(np.arange(6), n)
    box = np.repeat(np.arange(n), 6)
    axis = direction // 2
    positive = direction % 2 == 0
    plane = np.where(positive, q_hi[box, axis], q_lo[box, axis])
    u = (axis + 1) % 3
    v = (axis + 2) % 3
    key = np.stack([axis, plane, q_lo[box, u], q_hi[box, u], q_lo[box, v], q_hi[box, v]], axis=1)
    # Faces of boxes flat along their own axis would match themselves: keep them.
    flat = q_lo[box, axis] == q_hi[box, axis]
    order = np.lexsort(key.T[::-1])
    sorted_key = key[order]
    starts = np.r_[True, (sorted_key[1:] != sorted_key[:-1]).any(axis=1)]
    group = np.empty(len(key), dtype=np.int64)
    group[order] = np.cumsum(starts) - 1
    pos = np.bincount(group[positive & ~flat], minlength=group.max() + 1)
    neg = np.bincount(group[~positive & ~flat], minlength=group.max() + 1)
    return ~flat & (pos[group] > 0) & (neg[group] > 0)
