"""Checks on a parametric mesh's solids: how many pieces a part has, whether they form one body."""

from __future__ import annotations

import warnings

import numpy as np
import trimesh
from scipy import ndimage

import t2a


def bodies(mesh: t2a.Mesh) -> list[trimesh.Trimesh]:
    """The mesh's closed solids (each primitive keeps its own vertices)."""
    return trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).split(only_watertight=False)


def is_one_body(mesh: t2a.Mesh) -> bool:
    """Whether the mesh's solids form one group in which each touches or overlaps another
    (their bounding boxes do)."""
    boxes = [body.bounds for body in bodies(mesh)]
    parent = list(range(len(boxes)))

    def root(i: int) -> int:
        while parent[i] != i:
            i = parent[i]
        return i

    for i, a in enumerate(boxes):
        for j in range(i):
            b = boxes[j]
            if (a[0] <= b[1] + 1e-6).all() and (b[0] <= a[1] + 1e-6).all():
                parent[root(i)] = root(j)
    return len({root(i) for i in range(len(boxes))}) == 1


def surface_components(mesh: t2a.Mesh, cells: int = 120) -> int:
    """How many separate pieces the mesh's surfaces make, seen at ``cells`` voxels along its
    longest side: 1 when every solid touches or cuts into another (a slanted rod that misses
    its neighbour, which bounding boxes may hide, makes 2)."""
    pitch = float(mesh.extents.max()) / cells
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)  # far more cells than a build has
        grid = t2a.voxelize(mesh, pitch, max_cubes=None, islands="keep", fill=False, bridge=False)
    _, n = ndimage.label(grid.occupancy, structure=np.ones((3, 3, 3)))
    return int(n)


def pieces(mesh: t2a.Mesh, part: str) -> int:
    """How many separate solids carry the part name ``part``."""
    index = mesh.part_names.index(part)
    sub = trimesh.Trimesh(mesh.vertices, mesh.faces[mesh.face_part == index], process=False)
    return len(sub.split(only_watertight=False))


def points(mesh: t2a.Mesh, part: str) -> np.ndarray:
    """The (n, 3) vertices of the faces named ``part``, metres."""
    index = mesh.part_names.index(part)
    return mesh.vertices[np.unique(mesh.faces[mesh.face_part == index])]
