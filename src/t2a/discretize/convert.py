"""Turn what users hand us (a `t2a.Mesh`, a `trimesh.Trimesh` or `trimesh.Scene`) into a `Mesh`.

Conversion happens at the edge of the discretize stage, so everything behind it
works on one validated type. Problems are `t2a.MeshError`s that say what was
wrong with the input and what to do.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pydantic import ValidationError

from t2a.errors import MeshError
from t2a.models import Mesh

__all__ = ["as_mesh", "triangles"]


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


def triangles(mesh: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """The mesh's non-degenerate triangles and their indices.

    A triangle is degenerate when its area is below ``1e-12`` times the squared
    diagonal of the bounding box of the used vertices (zero area up to rounding).

    Returns:
        ``(tri, keep)``: ``tri`` is an (m, 3, 3) float array of corner
        coordinates (mesh units), ``keep`` the (m,) indices of those faces in
        ``mesh.faces``.

    Raises:
        MeshError: the mesh has no faces, or every face is degenerate.
    """
    if len(mesh.faces) == 0:
        raise MeshError("the mesh is empty (no triangles); give a mesh with at least one face")
    tri = mesh.vertices[mesh.faces]
    lo = tri.reshape(-1, 3).min(axis=0)
    hi = tri.reshape(-1, 3).max(axis=0)
    diag2 = float(np.sum((hi - lo) ** 2))
    doubled = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    keep = np.flatnonzero(doubled > 2e-12 * diag2) if diag2 > 0 else np.zeros(0, np.int64)
    if len(keep) == 0:
        raise MeshError(
            f"all {len(mesh.faces)} faces of the mesh are degenerate (zero area): "
            "the mesh has no surface to discretize; check the export"
        )
    return tri[keep], keep
