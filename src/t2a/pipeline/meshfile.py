"""The run folder's ``mesh.glb``: the normalized mesh, readable by any glTF viewer.

glTF is y-up by its specification, so the z-up build-frame mesh is turned
(x, y, z) -> (x, z, -y) on the way out and back on the way in. Each part name
becomes one named node, so part names survive the round trip.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np
import trimesh

from t2a.assembly.export import BUILD_TO_GLTF as _TO_GLTF  # z up -> y up, as assembly.glb
from t2a.errors import RunFolderError
from t2a.models import Mesh

__all__ = ["mesh_from_glb", "mesh_to_glb"]

_UNNAMED = "unnamed"


def mesh_to_glb(mesh: Mesh) -> bytes:
    """GLB bytes of a build-frame mesh, one node per part name."""
    vertices = mesh.vertices @ _TO_GLTF.T
    parts = mesh.face_part if mesh.face_part is not None else np.full(len(mesh.faces), -1)
    scene = trimesh.Scene()
    for p in np.unique(parts):
        faces = mesh.faces[parts == p]
        used, inverse = np.unique(faces, return_inverse=True)
        name = mesh.part_names[p] if p >= 0 else _UNNAMED
        geom = trimesh.Trimesh(vertices[used], inverse.reshape(-1, 3), process=False)
        scene.add_geometry(geom, node_name=name, geom_name=name)
    data: bytes = scene.export(file_type="glb")
    return data


def mesh_from_glb(data: bytes, *, source: str | None = None) -> Mesh:
    """Read a ``mesh.glb`` written by `mesh_to_glb` back into a build-frame `Mesh`."""
    try:
        scene: Any = trimesh.load(io.BytesIO(data), file_type="glb", force="scene", process=False)
    except Exception as exc:  # trimesh raises many kinds on a broken file
        raise RunFolderError(f"mesh.glb cannot be read ({exc}); re-run the design") from exc
    vertices, faces, face_part, names = [], [], [], []
    offset = 0
    for node in scene.graph.nodes_geometry:
        transform, geom_name = scene.graph[node]
        geom = scene.geometry[geom_name]
        v = trimesh.transform_points(np.asarray(geom.vertices), transform)
        vertices.append(v @ _TO_GLTF)  # inverse of a rotation is its transpose
        faces.append(np.asarray(geom.faces) + offset)
        offset += len(v)
        if node == _UNNAMED:
            face_part.append(np.full(len(geom.faces), -1))
        else:
            names.append(str(node))
            face_part.append(np.full(len(geom.faces), len(names) - 1))
    if not faces:
        raise RunFolderError("mesh.glb holds no mesh; re-run the design")
    return Mesh(
        vertices=np.concatenate(vertices),
        faces=np.concatenate(faces),
        part_names=tuple(names),
        face_part=np.concatenate(face_part) if names else None,
        source=source,
    )
