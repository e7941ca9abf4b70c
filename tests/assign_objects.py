"""Hand-made labeled objects for the assigner and feedback tests.

Each object is built from named boxes of cubes and labeled by a small
reference labeller (exterior faces merged into 4-connected coplanar regions,
-z faces and vertical faces blocked along their normal left unlabeled), so the
tests do not depend on the real voxelizer. Part names ride along on every
region: the heuristic never reads them; the tests judge it by them.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from t2a.models import FaceRegion, LabeledFaces, VoxelGrid
from t2a.models.directions import DIRECTIONS, NORMALS

Box = tuple[str, tuple[int, int, int, int, int, int]]


def build(boxes: list[Box], pitch: float = 0.05) -> tuple[VoxelGrid, LabeledFaces]:
    """Voxel grid and labeled faces of named boxes ``(part, (x0, x1, y0, y1, z0, z1))``."""
    hi = np.max([b[1][1::2] for b in boxes], axis=0)
    shape = tuple(int(v) for v in hi)
    part = -np.ones(shape, dtype=np.int16)
    names: list[str] = []
    for name, (x0, x1, y0, y1, z0, z1) in boxes:
        if name not in names:
            names.append(name)
        part[x0:x1, y0:y1, z0:z1] = names.index(name)
    occ = part >= 0
    nx, ny, _nz = shape
    origin = np.array([-(nx - 1) * pitch / 2, -(ny - 1) * pitch / 2, pitch / 2])
    grid = VoxelGrid(
        occupancy=occ, origin=origin, pitch=pitch, part_names=tuple(names), voxel_part=part
    )
    return grid, label(grid, approach=0.3)


def label(grid: VoxelGrid, approach: float = 0.3) -> LabeledFaces:
    """Reference labeller: regions, labels 1..N in (direction, plane, first face) order."""
    occ = grid.occupancy
    pad = np.pad(occ, 1)
    steps = round(approach / grid.pitch)
    found = []
    for d, name in enumerate(DIRECTIONS):
        n = NORMALS[d].astype(int)
        neighbour = pad[
            1 + n[0] : 1 + n[0] + occ.shape[0],
            1 + n[1] : 1 + n[1] + occ.shape[1],
            1 + n[2] : 1 + n[2] + occ.shape[2],
        ]
        exterior = occ & ~neighbour
        axis = d // 2
        for k in range(occ.shape[axis]):
            layer = np.take(exterior, k, axis=axis)
            comp, count = ndimage.label(layer)
            for c in range(1, count + 1):
                cells2 = np.argwhere(comp == c)
                idx = np.insert(cells2, axis, k, axis=1).astype(np.int32)
                found.append((d, name, k, idx))
    regions = []
    label_no = 0
    for d, name, _k, idx in found:
        n = NORMALS[d]
        centres = grid.origin + grid.pitch * idx + 0.5 * grid.pitch * n
        blocked = False
        reason = None
        if name == "-z":
            reason = "faces downward"
        elif name != "+z":
            for s in range(1, steps + 1):
                probe = idx + s * n.astype(int)
                ok = np.all((probe >= 0) & (probe < occ.shape), axis=1)
                if np.any(occ[tuple(probe[ok].T)]):
                    blocked = True
                    break
            if blocked:
                reason = "inward-facing: its approach is blocked by the object"
        parts = sorted({grid.part_of(tuple(v)) or "" for v in idx} - {""})
        reachable = reason is None
        if reachable:
            label_no += 1
        regions.append(
            FaceRegion(
                label=label_no if reachable else None,
                direction=name,
                faces=idx,
                plane=float(centres[0, d // 2]),
                area=len(idx) * grid.pitch**2,
                centroid=centres.mean(axis=0),
                parts=tuple(parts),
                reachable=reachable,
                reason=reason,
            )
        )
    return LabeledFaces(
        regions=tuple(regions), pitch=grid.pitch, origin=grid.origin, grid_shape=grid.shape
    )


def chair(arms: bool = False) -> list[Box]:
    """Seat 0.5 × 0.5 m at 0.45 m, four legs, a backrest up to 0.9 m (pitch 0.05)."""
    boxes: list[Box] = [
        ("leg", (0, 1, 0, 1, 0, 8)),
        ("leg", (9, 10, 0, 1, 0, 8)),
        ("leg", (0, 1, 9, 10, 0, 8)),
        ("leg", (9, 10, 9, 10, 0, 8)),
        ("seat", (0, 10, 0, 10, 8, 9)),
        ("backrest", (0, 10, 9, 10, 9, 18)),
    ]
    if arms:
        boxes += [("armrest", (0, 1, 2, 9, 12, 13)), ("armrest", (9, 10, 2, 9, 12, 13))]
    return boxes


def stool() -> list[Box]:
    return [
        ("leg", (0, 1, 0, 1, 0, 12)),
        ("leg", (6, 7, 0, 1, 0, 12)),
        ("leg", (0, 1, 6, 7, 0, 12)),
        ("leg", (6, 7, 6, 7, 0, 12)),
        ("seat", (0, 7, 0, 7, 12, 13)),
    ]


def table() -> list[Box]:
    return [
        ("leg", (0, 1, 0, 1, 0, 14)),
        ("leg", (19, 20, 0, 1, 0, 14)),
        ("leg", (0, 1, 11, 12, 0, 14)),
        ("leg", (19, 20, 11, 12, 0, 14)),
        ("apron", (0, 20, 0, 1, 13, 14)),
        ("apron", (0, 20, 11, 12, 13, 14)),
        ("tabletop", (0, 20, 0, 12, 14, 15)),
    ]


def coffee_table() -> list[Box]:
    return [
        ("base", (4, 12, 3, 7, 0, 1)),
        ("leg", (7, 9, 4, 6, 1, 7)),
        ("tabletop", (0, 16, 0, 10, 7, 8)),
    ]


def lamp() -> list[Box]:
    """Base disc, thin pole, open cylindrical shade shell on top (pitch 0.05)."""
    return [
        ("base", (2, 7, 2, 7, 0, 1)),
        ("pole", (4, 5, 4, 5, 1, 12)),
        ("shade", (0, 9, 0, 1, 10, 16)),
        ("shade", (0, 9, 8, 9, 10, 16)),
        ("shade", (0, 1, 0, 9, 10, 16)),
        ("shade", (8, 9, 0, 9, 10, 16)),
        ("shade", (1, 8, 4, 5, 12, 13)),
    ]


def shelf(tiers: int = 3) -> list[Box]:
    """Two sides, ``tiers`` boards, a back (pitch 0.05)."""
    height = 8 * tiers + 1
    boxes: list[Box] = [
        ("side", (0, 1, 0, 6, 0, height)),
        ("side", (15, 16, 0, 6, 0, height)),
        ("back", (1, 15, 5, 6, 0, height)),
    ]
    for t in range(tiers):
        boxes.append(("shelf", (1, 15, 0, 5, 8 * t, 8 * t + 1)))
    boxes.append(("shelf", (1, 15, 0, 5, height - 1, height)))
    return boxes


def trash_can() -> list[Box]:
    return [
        ("bottom", (0, 8, 0, 8, 0, 1)),
        ("wall", (0, 8, 0, 1, 1, 12)),
        ("wall", (0, 8, 7, 8, 1, 12)),
        ("wall", (0, 1, 1, 7, 1, 12)),
        ("wall", (7, 8, 1, 7, 1, 12)),
    ]


def bowl() -> list[Box]:
    """Stepped bowl: a bottom and walls that widen upwards."""
    return [
        ("bottom", (3, 9, 3, 9, 0, 1)),
        ("wall", (2, 10, 2, 3, 1, 2)),
        ("wall", (2, 10, 9, 10, 1, 2)),
        ("wall", (2, 3, 3, 9, 1, 2)),
        ("wall", (9, 10, 3, 9, 1, 2)),
        ("wall", (1, 11, 1, 2, 2, 4)),
        ("wall", (1, 11, 10, 11, 2, 4)),
        ("wall", (1, 2, 2, 10, 2, 4)),
        ("wall", (10, 11, 2, 10, 2, 4)),
        ("wall", (0, 12, 0, 1, 4, 5)),
        ("wall", (0, 12, 11, 12, 4, 5)),
        ("wall", (0, 1, 1, 11, 4, 5)),
        ("wall", (11, 12, 1, 11, 4, 5)),
    ]


OBJECTS = {
    "chair": chair,
    "stool": stool,
    "table": table,
    "coffee table": coffee_table,
    "lamp": lamp,
    "shelf": shelf,
    "trash can": trash_can,
    "bowl": bowl,
}


def parts_of(faces: LabeledFaces, labels) -> set[str]:
    """Part names under the given labels (the tests' ground truth)."""
    return {p for label in labels for p in faces.region(label).parts}


def labels_of(faces: LabeledFaces, part: str) -> set[int]:
    """Labels of every region that lies on ``part`` only."""
    return {r.label for r in faces.regions if r.label is not None and r.parts == (part,)}
