"""`label_faces`: the exterior voxel faces of a grid, merged into labeled coplanar regions.

An exterior face is a face of an occupied cell whose neighbour across it is
empty (or outside the grid). A region is a maximal set of exterior faces that
point the same way, lie on one plane and are 4-connected within it (two faces
connect when they share an edge). Every exterior face belongs to exactly one
region. Reachability follows `t2a.discretize.reach`.

Labels 1..N go to the reachable regions in this order: by direction ``+z``,
``+x``, ``-x``, ``+y``, ``-y``; then by centroid height, top first; then by
centroid y, then x, ascending. ``LabeledFaces.regions`` lists the labeled
regions in label order, then the unreachable ones in the same order.
"""

from __future__ import annotations

import gc
import math
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from scipy import ndimage

from t2a.discretize.reach import (
    DOWNWARD,
    ENCLOSED,
    INWARD,
    approach_blocked,
    approach_steps,
    enclosed_voids,
    exterior_faces,
)
from t2a.errors import DiscretizationError
from t2a.models import DIRECTIONS, NORMALS, FaceRegion, LabeledFaces, VoxelGrid

__all__ = ["DEFAULT_APPROACH_DISTANCE", "LABEL_ORDER", "label_faces"]

#: Default approach distance, metres: the default `t2a.Cell` safe height.
DEFAULT_APPROACH_DISTANCE = 0.15

#: Direction ranks of the label order.
LABEL_ORDER: tuple[str, ...] = ("+z", "+x", "-x", "+y", "-y", "-z")

_REASONS: tuple[str | None, ...] = (None, ENCLOSED, DOWNWARD, INWARD)

_ORDER_TEXT = "direction +z,+x,-x,+y,-y; centroid z descending; centroid y, x ascending"


def _plane_structure(axis: int) -> np.ndarray:
    """Connectivity structure that links faces 4-connected within planes normal to ``axis``."""
    cross = ndimage.generate_binary_structure(2, 1)
    structure = np.zeros((3, 3, 3), dtype=bool)
    index: list[Any] = [slice(None)] * 3
    index[axis] = 1
    structure[tuple(index)] = cross
    return structure


def label_faces(
    grid: VoxelGrid,
    *,
    approach_distance: float = DEFAULT_APPROACH_DISTANCE,
    blocked_fraction: float = 0.5,
) -> LabeledFaces:
    """Merge the exterior faces of ``grid`` into coplanar regions and label the reachable ones.

    Args:
        grid: the voxel grid (any occupancy; it need not be one structure).
        approach_distance: how far in front of a vertical face (metres, along
            its outward normal) the panel's straight approach must be free of
            the object; default 0.15 m, the default cell's safe height.
        blocked_fraction: a vertical region is "inward-facing" when more than
            this fraction of its faces have a blocked approach (default: half).

    Returns:
        `LabeledFaces` with every region, labels 1..N on the reachable ones
        (order in the module docstring) and the options used.

    Raises:
        DiscretizationError: the grid has no cube, or an option is out of range.
    """
    distance, fraction = _options(grid, approach_distance, blocked_fraction)
    occ = np.asarray(grid.occupancy)
    if not occ.any():
        raise DiscretizationError("the grid has no cube: there are no faces to label")

    pitch = grid.pitch
    origin = np.asarray(grid.origin)
    steps = approach_steps(pitch, distance)
    voids = np.pad(enclosed_voids(occ), 1)
    part_names = grid.part_names
    voxel_part = grid.voxel_part if grid.voxel_part is not None and part_names else None
    batches = []
    for d in range(len(DIRECTIONS)):
        batch = _direction_regions(occ, d, grid, voids, steps, fraction, voxel_part, part_names)
        if batch is not None:
            batches.append(batch)
    return LabeledFaces(
        regions=_ordered_regions(batches, pitch),
        pitch=pitch,
        origin=origin,
        grid_shape=grid.shape,
        options={
            "approach_distance": distance,
            "approach_steps": steps,
            "blocked_fraction": fraction,
            "label_order": _ORDER_TEXT,
        },
    )


def _options(grid: Any, approach_distance: Any, blocked_fraction: Any) -> tuple[float, float]:
    """The checked grid type and options: ``(approach_distance, blocked_fraction)``."""
    if not isinstance(grid, VoxelGrid):
        raise DiscretizationError(
            f"label_faces needs a t2a.VoxelGrid (from t2a.voxelize), got {type(grid).__name__}"
        )
    distance = _number(approach_distance)
    if not (math.isfinite(distance) and distance >= 0):
        raise DiscretizationError(
            f"approach_distance must be a length in metres >= 0, got {approach_distance!r}"
        )
    fraction = _number(blocked_fraction)
    if not (0 <= fraction < 1):
        raise DiscretizationError(f"blocked_fraction must be in [0, 1), got {blocked_fraction!r}")
    return distance, fraction


def _direction_regions(
    occ: np.ndarray,
    d: int,
    grid: VoxelGrid,
    voids: np.ndarray,
    steps: int,
    fraction: float,
    voxel_part: np.ndarray | None,
    part_names: tuple[str, ...],
) -> dict[str, Any] | None:
    """The regions of exterior faces pointing along direction ``d``, as arrays; None if none."""
    pitch = grid.pitch
    origin = np.asarray(grid.origin)
    rank = {dd: LABEL_ORDER.index(dd) for dd in DIRECTIONS}
    direction = DIRECTIONS[d]
    axis, sign = d // 2, int(NORMALS[d, d // 2])
    ext = exterior_faces(occ, d)
    labels, count = ndimage.label(ext, structure=_plane_structure(axis))
    if count == 0:
        return None
    coords = np.nonzero(labels)
    ids = labels[coords] - 1
    order = np.argsort(ids, kind="stable")
    sizes = np.bincount(ids, minlength=count)
    faces = np.stack(coords, axis=1)[order].astype(np.int32)
    faces.setflags(write=False)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    means = (
        np.stack([np.bincount(ids, weights=c, minlength=count) for c in coords], axis=1)
        / sizes[:, None]
    )
    front = tuple(c + 1 + int(NORMALS[d, a]) for a, c in enumerate(coords))
    enclosed = np.bincount(ids, weights=voids[front], minlength=count) > 0
    if axis < 2:
        blocked = approach_blocked(occ, d, steps, coords)
        share = np.bincount(ids, weights=blocked, minlength=count) / sizes
    else:
        share = np.zeros(count)
    reason = np.where(
        enclosed,
        1,
        np.where(direction == "-z", 2, np.where(share > fraction, 3, 0)),
    )
    return {
        "direction": np.full(count, d),
        "rank": np.full(count, rank[direction]),
        "faces": [faces[a : a + n] for a, n in zip(starts.tolist(), sizes.tolist())],
        "sizes": sizes,
        "plane": origin[axis] + pitch * (faces[starts, axis] + 0.5 * sign),
        "centroid": origin + pitch * (means + 0.5 * NORMALS[d]),
        "parts": _region_parts(ids, coords, voxel_part, part_names, count),
        "reason": reason,
    }


def _ordered_regions(batches: list[dict[str, Any]], pitch: float) -> tuple[FaceRegion, ...]:
    """Every region in label order (module docstring), labels 1..N on the reachable ones."""
    direction_of = np.concatenate([b["direction"] for b in batches])
    reason_of = np.concatenate([b["reason"] for b in batches])
    sizes_of = np.concatenate([b["sizes"] for b in batches])
    plane_of = np.concatenate([b["plane"] for b in batches])
    centroid_of = np.concatenate([b["centroid"] for b in batches])
    centroid_of.setflags(write=False)
    faces_of = [f for b in batches for f in b["faces"]]
    parts_of = [p for b in batches for p in b["parts"]]
    key = np.round(centroid_of / pitch, 6)
    order = np.lexsort(
        (
            key[:, 0],
            key[:, 1],
            -key[:, 2],
            np.concatenate([b["rank"] for b in batches]),
            reason_of > 0,
        )
    )
    reachable = reason_of[order] == 0
    labels_in_order = np.where(reachable, np.cumsum(reachable), 0).tolist()
    order_list = order.tolist()
    direction_list = direction_of.tolist()
    plane_list = plane_of.tolist()
    area_list = (sizes_of * (pitch * pitch)).tolist()
    reason_list = reason_of.tolist()
    # Every array below is built with the dtype, shape and read-only flag the
    # model validates, so the regions are copied from one validated prototype
    # without validating again (a fine grid has thousands of regions).
    prototype = FaceRegion(
        label=1, direction="+z", faces=faces_of[0], plane=0.0, area=1.0, centroid=[0, 0, 0]
    )
    with _gc_paused():
        regions = tuple(
            prototype.model_copy(
                update={
                    "label": lab or None,
                    "direction": DIRECTIONS[direction_list[i]],
                    "faces": faces_of[i],
                    "plane": plane_list[i],
                    "area": area_list[i],
                    "centroid": centroid_of[i],
                    "parts": parts_of[i],
                    "reachable": lab > 0,
                    "reason": _REASONS[reason_list[i]],
                }
            )
            for i, lab in zip(order_list, labels_in_order)
        )
    return regions


def _number(value: Any) -> float:
    """``value`` as a float, NaN when it is not a number (so range checks fail)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


@contextmanager
def _gc_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector while many acyclic objects are made.

    Building a hundred thousand regions otherwise triggers repeated full
    collections that cost as much as the building itself.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _region_parts(
    ids: np.ndarray,
    coords: tuple[np.ndarray, ...],
    voxel_part: np.ndarray | None,
    part_names: tuple[str, ...],
    count: int,
) -> list[tuple[str, ...]]:
    """Part names under each region, most faces first (ties by name)."""
    out: list[tuple[str, ...]] = [() for _ in range(count)]
    if voxel_part is None:
        return out
    part = voxel_part[coords].astype(np.int64)
    named = part >= 0
    if not named.any():
        return out
    n = len(part_names)
    keys, hits = np.unique(ids[named] * n + part[named], return_counts=True)
    region, which = keys // n, keys % n
    order = np.lexsort((np.array(part_names, dtype=object)[which].astype(str), -hits, region))
    collected: list[list[str]] = [[] for _ in range(count)]
    for i in order.tolist():
        collected[int(region[i])].append(part_names[int(which[i])])
    return [tuple(c) for c in collected]
