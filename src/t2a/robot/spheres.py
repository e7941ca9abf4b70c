"""The bounding-sphere broad phase of the collision checks, in numpy.

Every robot-side object (link cylinder, gripper box, held part) is covered by
a row of spheres along its longest axis; obstacles are bounded by their
axis-aligned boxes. A sphere that clears every box proves its object free, so
coal (`t2a.robot.collision.CollisionScene.probe`) only sees the pairs left.
Lengths in metres; sphere centres are in the frame the caller gives.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["SelfPairs", "cover", "half_extents", "self_pairs"]


def half_extents(kind: str, size: Sequence[float]) -> np.ndarray:
    """Half extents (m) of a box, or of the box around a z-axis cylinder, in its own frame.

    Args:
        kind: ``"box"`` (``size`` its half sides) or ``"cylinder"`` (``size`` is
            radius and half length).
        size: the shape's dimensions as above (m).
    """
    if kind == "cylinder":
        r, half = float(size[0]), float(size[1])
        return np.array([r, r, half])
    return np.asarray(size, float)


def cover(kind: str, size: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Spheres covering a box or z-axis cylinder in its frame: centres (n, 3), radii (n,).

    Args:
        kind: ``"box"`` or ``"cylinder"`` (`half_extents`).
        size: half sides of the box, or radius and half length of the cylinder (m).
    """
    if kind == "cylinder":
        axis, half, cross = 2, float(size[1]), float(size[0])
    else:
        hs = np.asarray(size, float)
        axis = int(np.argmax(hs))
        half = float(hs[axis])
        cross = float(np.linalg.norm(np.delete(hs, axis)))
    n = max(1, math.ceil(half / max(cross, 1e-6)))
    centres = np.zeros((n, 3))
    centres[:, axis] = -half + (2 * np.arange(n) + 1) * half / n
    return centres, np.full(n, math.hypot(cross, half / n))


@dataclass(frozen=True)
class SelfPairs:
    """The robot's self-collision pairs as flat sphere-index pairs.

    Sphere indices run over the moving spheres first, then `fixed_centres`.

    Attributes:
        fixed_centres: (k, 3) centres of the spheres of fixed objects (world frame, m).
        radii: radii of the moving spheres, then of the fixed ones (m).
        first, second: the two spheres of each tested sphere pair.
        starts: where each object pair's sphere pairs begin in ``first``/``second``.
        pairs: the object pairs (geometry indices), one per entry of ``starts``.
    """

    fixed_centres: np.ndarray
    radii: np.ndarray
    first: np.ndarray
    second: np.ndarray
    starts: np.ndarray
    pairs: list[tuple[int, int]]


def self_pairs(
    owner: np.ndarray,
    moving_radii: np.ndarray,
    active: Sequence[tuple[int, int]],
    fixed: Callable[[int], tuple[np.ndarray, np.ndarray] | None],
) -> SelfPairs:
    """Sphere pairs of the active self-collision pairs of objects.

    Args:
        owner: (n,) the object each moving sphere covers.
        moving_radii: (n,) their radii (m).
        active: object pairs ``(a, b)``; ``a`` moves, ``b`` may be fixed.
        fixed: for a fixed object its spheres (world centres (k, 3), radii (k,)),
            ``None`` for an object that moves.
    """
    n_moving = len(owner)
    fixed_c: list[np.ndarray] = []
    fixed_r: list[np.ndarray] = []
    fixed_at: dict[int, np.ndarray] = {}
    ia_all: list[np.ndarray] = []
    ib_all: list[np.ndarray] = []
    starts: list[int] = []
    pairs: list[tuple[int, int]] = []
    for a, b in active:
        ia = np.nonzero(owner == a)[0]
        spheres = None if b in fixed_at else fixed(b)
        if spheres is not None:
            at = n_moving + int(sum(len(x) for x in fixed_r))
            fixed_at[b] = np.arange(at, at + len(spheres[1]))
            fixed_c.append(spheres[0])
            fixed_r.append(spheres[1])
        ib = fixed_at[b] if b in fixed_at else np.nonzero(owner == b)[0]
        if not len(ia) or not len(ib):
            continue
        ii, jj = np.meshgrid(ia, ib, indexing="ij")
        starts.append(int(sum(len(x) for x in ia_all)))
        ia_all.append(ii.ravel())
        ib_all.append(jj.ravel())
        pairs.append((a, b))
    return SelfPairs(
        fixed_centres=np.concatenate(fixed_c) if fixed_c else np.zeros((0, 3)),
        radii=np.concatenate([moving_radii, *fixed_r]),
        first=np.concatenate(ia_all) if ia_all else np.zeros(0, int),
        second=np.concatenate(ib_all) if ib_all else np.zeros(0, int),
        starts=np.array(starts, dtype=int),
        pairs=pairs,
    )
