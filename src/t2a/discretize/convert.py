"""Turn what users hand us (a `t2a.Mesh`, a `trimesh.Trimesh` or `trimesh.Scene`) into a `Mesh`.

Conversion happens at the edge of the discretize stage, so everything behind it
works on one validated type. Problems are `t2a.MeshError`s that say what was
wrong with the input and what to do.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from t2a.errors import MeshError
from t2a.models import Mesh

__all__ = ["Triangles", "as_mesh", "triangles"]


def as_mesh(mesh: Any) -> Mesh:
    """Return ``mesh`` as a `t2a.Mesh`.

    Args:
        mesh: a `t2a.Mesh` (returned as is), a `trimesh.Trimesh`, or a
            `trimesh.Scene` (its geometries are concatenated in the scene's frame,
            and their node names become the mesh's source groups). trimesh
            objects carry no up axis or units: they are taken as z-up metres.

    Raises:
        MeshError: the input is not a mesh, is empty, or has NaN or infinite
            vertices.
    """
    if isinstance(mesh, Mesh):
        return mesh
    try:
        import trimesh
    except ImportError as exc:  # pragma: no cover - trimesh is a core dependency
        raise MeshError(f"cannot convert {type(mesh).__name__} without trimesh: {exc}") from exc
    groups: tuple[str, ...] = ()
    face_group = None
    if isinstance(mesh, trimesh.Scene):
        parts = []
        names = []
        for node in mesh.graph.nodes_geometry:
            transform, geometry_name = mesh.graph[node]
            geometry = mesh.geometry[geometry_name]
            if not isinstance(geometry, trimesh.Trimesh) or len(geometry.faces) == 0:
                continue
            copy = geometry.copy()
            copy.apply_transform(transform)
            parts.append(copy)
            names.append(str(node))
        if not parts:
            raise MeshError("the scene holds no triangle geometry; give a file with triangles")
        groups = tuple(names)
        face_group = np.repeat(np.arange(len(parts), dtype=np.int32), [len(p.faces) for p in parts])
        vertices = np.concatenate([np.asarray(p.vertices, float) for p in parts])
        offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
        faces = np.concatenate([np.asarray(p.faces, np.int64) + o for p, o in zip(parts, offsets)])
    elif isinstance(mesh, trimesh.Trimesh):
        vertices = np.asarray(mesh.vertices, dtype=float)
        faces = np.asarray(mesh.faces, dtype=np.int64)
    else:
        raise MeshError(
            f"expected a t2a.Mesh, trimesh.Trimesh or trimesh.Scene, got {type(mesh).__name__}"
        )
    vertices = vertices.reshape(-1, 3)
    faces = faces.reshape(-1, 3)
    if len(faces) == 0 or len(vertices) == 0:
        raise MeshError("the mesh is empty (no triangles); give a mesh with at least one face")
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise MeshError(
            f"{int(bad.sum())} of {len(vertices)} vertices have NaN or infinite coordinates; "
            "repair or re-export the mesh"
        )
    try:
        return Mesh(
            vertices=vertices,
            faces=faces,
            group_names=groups,
            face_group=face_group,
            source=getattr(mesh, "metadata", {}).get("file_name"),
        )
    except ValidationError as exc:
        raise MeshError(f"the mesh is malformed: {exc}") from exc


@dataclass(frozen=True)
class Triangles:
    """The usable triangles of a mesh, laid out for fast vectorized passes.

    Arrays are "structure of arrays": one contiguous row per coordinate, so
    that every pass over the triangles reads contiguous memory.

    Attributes:
        corners: (3, 3, m) float: ``corners[k, c]`` is coordinate ``c`` of
            corner ``k`` of every triangle (mesh units).
        keep: (m,) indices of these faces in ``mesh.faces``.
        cross: (3, m) cross product of the edges from corner 0 (along the
            right-hand normal, length twice the area).
        lo: minimum corner of the bounding box of the faces' vertices.
        hi: maximum corner of that box.
    """

    corners: np.ndarray
    keep: np.ndarray
    cross: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    def __len__(self) -> int:
        return int(self.corners.shape[2])


def triangles(mesh: Mesh) -> Triangles:
    """The mesh's non-degenerate triangles.

    A triangle is degenerate when its area is below ``1e-12`` times the squared
    diagonal of the bounding box of the used vertices (zero area up to rounding).
    Vertices that no face uses do not count for the bounding box.

    Raises:
        MeshError: the mesh has no faces, or every face is degenerate.
    """
    if len(mesh.faces) == 0:
        raise MeshError("the mesh is empty (no triangles); give a mesh with at least one face")
    vt = np.ascontiguousarray(mesh.vertices.T)
    ft = np.ascontiguousarray(mesh.faces.T)
    corners = np.empty((3, 3, ft.shape[1]))
    for k in range(3):
        for c in range(3):
            np.take(vt[c], ft[k], out=corners[k, c])
    lo = corners.min(axis=(0, 2))
    hi = corners.max(axis=(0, 2))
    diag2 = float(np.sum((hi - lo) ** 2))
    u = corners[1] - corners[0]
    v = corners[2] - corners[0]
    cross = np.empty_like(u)
    np.subtract(u[1] * v[2], u[2] * v[1], out=cross[0])
    np.subtract(u[2] * v[0], u[0] * v[2], out=cross[1])
    np.subtract(u[0] * v[1], u[1] * v[0], out=cross[2])
    doubled2 = cross[0] ** 2 + cross[1] ** 2 + cross[2] ** 2
    good = doubled2 > (2e-12 * diag2) ** 2 if diag2 > 0 else np.zeros(ft.shape[1], dtype=bool)
    if not good.any():
        raise MeshError(
            f"all {len(mesh.faces)} faces of the mesh are degenerate (zero area): "
            "the mesh has no surface to discretize; check the export"
        )
    if good.all():
        return Triangles(corners, np.arange(ft.shape[1]), cross, lo, hi)
    keep = np.flatnonzero(good)
    corners = np.ascontiguousarray(corners[:, :, keep])
    return Triangles(
        corners,
        keep,
        np.ascontiguousarray(cross[:, keep]),
        corners.min(axis=(0, 2)),
        corners.max(axis=(0, 2)),
    )
