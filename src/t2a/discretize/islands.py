"""Loose islands: cubes not face-connected to the structure that stands on the ground.

The *structure* is the largest face-connected (6-connected) set of occupied
cells that touches z layer 0; every other face-connected set is an *island*.
An island can be dropped, joined to the structure by a bridge of cubes, or
kept (the grid is then not buildable as one piece).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import ndimage

__all__ = ["FACE_CONNECTIVITY", "IslandMode", "IslandReport", "resolve_islands"]

IslandMode = Literal["drop", "join", "keep"]

#: 6-connectivity: cells connect through shared faces only.
FACE_CONNECTIVITY = ndimage.generate_binary_structure(3, 1)


@dataclass(frozen=True)
class IslandReport:
    """What `resolve_islands` did.

    Attributes:
        islands: number of islands found.
        cubes: cubes they held.
        bridge: cubes added to join them (``join`` only).
        mode: what was done with them.
    """

    islands: int
    cubes: int
    bridge: int
    mode: IslandMode

    def message(self) -> str:
        """One sentence for a warning."""
        held = f"{self.islands} loose island(s) holding {self.cubes} cube(s)"
        where = "not face-connected to the structure standing on the ground"
        if self.mode == "drop":
            return (
                f"{held} were dropped ({where}); pass islands='join' to bridge them to the "
                "structure or islands='keep' to keep them"
            )
        if self.mode == "join":
            return f"{held} were joined to the structure ({where}) by {self.bridge} added cube(s)"
        return (
            f"{held} were kept ({where}): the cubes do not form one buildable structure; "
            "pass islands='drop' or 'join'"
        )


def resolve_islands(occupancy: np.ndarray, mode: IslandMode) -> tuple[np.ndarray, IslandReport]:
    """Find the islands of ``occupancy`` and drop, join or keep them.

    Args:
        occupancy: (nx, ny, nz) bool grid with at least one occupied cell in layer 0.
        mode: ``"drop"``, ``"join"`` or ``"keep"``.

    Returns:
        The new occupancy (a new array) and the report.
    """
    labels, count = ndimage.label(occupancy, structure=FACE_CONNECTIVITY)
    if count <= 1:
        return occupancy.copy(), IslandReport(0, 0, 0, mode)
    sizes = np.bincount(labels.ravel(), minlength=count + 1)
    grounded = np.unique(labels[:, :, 0])
    grounded = grounded[grounded > 0]
    main = int(grounded[np.argmax(sizes[grounded])])
    structure = labels == main
    cubes = int(occupancy.sum() - sizes[main])
    if mode == "keep":
        return occupancy.copy(), IslandReport(count - 1, cubes, 0, mode)
    if mode == "drop":
        return structure, IslandReport(count - 1, cubes, 0, mode)
    joined = occupancy.copy()
    distance, nearest = ndimage.distance_transform_edt(
        ~structure, return_distances=True, return_indices=True
    )
    others = [i for i in range(1, count + 1) if i != main]
    starts = ndimage.minimum_position(distance, labels, index=others)
    added = 0
    for start in starts:
        a = np.array(start)
        b = nearest[(slice(None), int(a[0]), int(a[1]), int(a[2]))]
        added += _bridge(joined, a, b)
    return joined, IslandReport(count - 1, cubes, added, mode)


def _bridge(occupancy: np.ndarray, a: np.ndarray, b: np.ndarray) -> int:
    """Occupy an axis-by-axis path of cells from ``a`` to ``b`` (z first); cells added."""
    added = 0
    here = a.copy()
    for axis in (2, 0, 1):
        target = int(b[axis])
        lo, hi = sorted((int(here[axis]), target))
        index: list[int | slice] = [int(here[0]), int(here[1]), int(here[2])]
        index[axis] = slice(lo, hi + 1)
        path = tuple(index)
        added += int((~occupancy[path]).sum())
        occupancy[path] = True
        here[axis] = target
    return added
