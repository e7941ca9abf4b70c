"""Hand-made grids and labeled faces for the assembly tests.

`faces_of` computes the exterior faces of an occupancy array and merges them
into 4-connected coplanar regions with `scipy.ndimage.label`, labelling every
region except downward faces (as the paper omits them), so the assembly tests
do not depend on the discretization stage.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

import t2a
from t2a.models import DIRECTIONS, NORMALS


def grid_of(occ: np.ndarray, pitch: float = 0.1) -> t2a.VoxelGrid:
    """A grid whose bottom layer rests on z = 0, centred on the plate in x and y."""
    occ = np.asarray(occ, bool)
    nx, ny, _ = occ.shape
    origin = np.array([-(nx - 1) * pitch / 2, -(ny - 1) * pitch / 2, pitch / 2])
    return t2a.VoxelGrid(occupancy=occ, origin=origin, pitch=pitch)


def faces_of(grid: t2a.VoxelGrid, *, label_down: bool = False) -> t2a.LabeledFaces:
    """Exterior faces of ``grid`` merged into labeled coplanar regions."""
    occ = np.pad(grid.occupancy, 1)
    regions = []
    label = 0
    p = grid.pitch
    for d, name in enumerate(DIRECTIONS):
        axis = d // 2
        step = NORMALS[d].astype(int)
        shifted = np.roll(occ, -step, axis=(0, 1, 2))
        exposed = occ & ~shifted
        structure = np.zeros((3, 3, 3), bool)
        sl = [slice(None)] * 3
        sl[axis] = 1
        structure[tuple(sl)] = ndimage.generate_binary_structure(2, 1)
        labels, count = ndimage.label(exposed, structure=structure)
        for r in range(1, count + 1):
            cells = np.argwhere(labels == r) - 1
            centres = grid.origin + p * cells + NORMALS[d] * p / 2
            reachable = name != "-z" or label_down
            if reachable:
                label += 1
            regions.append(
                t2a.FaceRegion(
                    label=label if reachable else None,
                    direction=name,
                    faces=cells,
                    plane=float(centres[0, axis]),
                    area=len(cells) * p * p,
                    centroid=centres.mean(axis=0),
                    reachable=reachable,
                    reason=None if reachable else "faces down",
                )
            )
    return t2a.LabeledFaces(
        regions=tuple(regions), pitch=p, origin=grid.origin, grid_shape=grid.shape
    )


def labels_facing(faces: t2a.LabeledFaces, *directions: str) -> tuple[int, ...]:
    """Labels of the regions pointing in any of ``directions``."""
    return tuple(
        r.label for r in faces.regions if r.label is not None and r.direction in directions
    )


def assign(faces: t2a.LabeledFaces, labels) -> t2a.Assignment:
    """An assignment of ``labels`` (method 'rule')."""
    return t2a.Assignment(prompt="test object", labels=tuple(labels), method="rule")


def shelf(tiers: int = 2, gap: int = 3, width: int = 4, depth: int = 3) -> np.ndarray:
    """Four legs and ``tiers`` solid boards, ``gap`` empty layers between boards."""
    height = tiers * (gap + 1)
    occ = np.zeros((width, depth, height), bool)
    for i in (0, width - 1):
        for j in (0, depth - 1):
            occ[i, j, :] = True
    for tier in range(tiers):
        occ[:, :, tier * (gap + 1) + gap] = True
    return occ


def chair() -> np.ndarray:
    """Four legs, a seat and a backrest along the -y edge."""
    occ = np.zeros((4, 4, 8), bool)
    for i in (0, 3):
        for j in (0, 3):
            occ[i, j, :3] = True
    occ[:, :, 3] = True
    occ[:, 0, 4:] = True
    return occ


def cantilever(length: int, base: int = 3, height: int = 2) -> np.ndarray:
    """A solid ``base`` x ``base`` block ``height`` tall with an arm of ``length`` along +x."""
    occ = np.zeros((base + length, base, height), bool)
    occ[:base, :, :] = True
    occ[base:, base // 2, height - 1] = True
    return occ
