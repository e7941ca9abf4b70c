"""Frames and sizes in plain numpy: poses as 4x4 matrices, the table's turn, part boxes.

What the report models, the URScript writer and the executors need from the
robot layer without loading a solver. Poses are ``(x, y, z, rx, ry, rz)``:
metres and a rotation vector (rad); matrices are 4x4 homogeneous transforms.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from t2a.models import ComponentLibrary

__all__ = ["held_size", "matrix_to_pose", "pose_to_matrix", "table_turn"]

_EPS = float(np.finfo(float).eps)
#: below this angle (rad) the rotation uses its Taylor expansion, as Pinocchio's ``exp3``
_TAYLOR = _EPS ** (1 / 4)


def pose_to_matrix(pose: Sequence[float] | np.ndarray) -> np.ndarray:
    """``(x, y, z, rx, ry, rz)`` (metres, rotation vector) to a 4x4 matrix.

    The rotation is Rodrigues' formula in the order of operations of Pinocchio's
    ``exp3``, so the result is the same to the last bit as the solvers'.
    """
    p = np.asarray(pose, dtype=float).reshape(6)
    v = p[3:]
    x, y, z = float(v[0]), float(v[1]), float(v[2])
    t2 = (x * x + y * y + z * z) + _EPS * _EPS
    t = math.sqrt(t2)
    ct, st = math.cos(t), math.sin(t)
    if t > _TAYLOR:
        a, b = (1 - ct) / t2, st / t
    else:
        a, b, ct = 0.5 - t2 / 24, 1 - t2 / 6, 1 - t2 / 2
    rot = np.outer(a * v, v)
    rot[0, 1] -= b * z
    rot[1, 0] += b * z
    rot[0, 2] += b * y
    rot[2, 0] -= b * y
    rot[1, 2] -= b * x
    rot[2, 1] += b * x
    rot[np.diag_indices(3)] += ct
    out = np.eye(4)
    out[:3, :3] = rot
    out[:3, 3] = p[:3]
    return out


def matrix_to_pose(matrix: np.ndarray) -> np.ndarray:
    """A 4x4 matrix to ``(x, y, z, rx, ry, rz)`` (metres, rotation vector, |r| <= π).

    Uses Pinocchio's ``log3`` (imported here, on first use): only the checks write poses.
    """
    import pinocchio as pin

    m = np.asarray(matrix, dtype=float)
    return np.concatenate([m[:3, 3], pin.log3(m[:3, :3])])


def table_turn(angle: float) -> np.ndarray:
    """The turntable's turn by ``angle`` (rad) about the build z axis (4x4).

    A point of the structure at ``p`` in the build frame is at ``table_turn(angle) @ p``
    in the cell frame.
    """
    c, s = math.cos(angle), math.sin(angle)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    return out


def held_size(kind: str, library: ComponentLibrary) -> np.ndarray:
    """Box size (x, y, z) of a component of ``kind`` in its own frame (m)."""
    if kind == "structural":
        return np.full(3, library.cube_edge)
    w, h = library.panel_size
    return np.array([w, h, library.panel_thickness])
