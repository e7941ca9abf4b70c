"""Sanity checks of mesh files and loaded meshes: say "corrupt" or "flat", never "empty".

`check_bytes` looks at a file's first bytes before trimesh does: trimesh reads
a truncated binary STL or random bytes as a file with no triangles, which
would read as "empty". `no_geometry` words the error for a file that parsed
to nothing. `warn_degenerate` warns (`t2a.T2AWarning`) about a mesh that
loads but cannot make a solid: flat along an axis (no volume) or fewer than
`FEW_FACES` triangles. Open meshes and polygon soup are normal for
downloaded models and get no warning.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from t2a.errors import MeshError, T2AWarning
from t2a.models import Mesh

__all__ = ["FEW_FACES", "check_bytes", "no_geometry", "warn_degenerate"]

#: Fewer triangles than this enclose no volume (a tetrahedron has four).
FEW_FACES = 4

#: Extent, as a fraction of the largest, under which a mesh is flat along an axis.
FLAT = 1e-9

_TEXT_FORMATS = ("obj", "off", "gltf")


def check_bytes(head: bytes, size: int, file_type: str, name: str) -> None:
    """Refuse data that cannot be a ``file_type`` mesh, from its first bytes and size.

    Args:
        head: the first bytes (64 KiB are plenty).
        size: the whole size in bytes.
        file_type: "obj", "stl", "ply", "off", "glb" or "gltf".
        name: how to name the data in a message (``"'chair.stl'"``).

    Raises:
        MeshError: the data is empty, is binary where the format is text, or is
            a binary STL whose size does not match its header.
    """
    kind = file_type.upper()
    if size == 0:
        raise MeshError(f"{name} is empty (0 bytes); export the mesh again")
    if file_type in _TEXT_FORMATS and b"\x00" in head:
        raise MeshError(
            f"{name} could not be parsed as {kind}: {kind} is text and this holds binary "
            f"data; the file may be corrupt or of another format (check its extension)"
        )
    if file_type == "stl":
        _check_stl(head, size, name)


def _check_stl(head: bytes, size: int, name: str) -> None:
    if size >= 84:
        count = int.from_bytes(head[80:84], "little")
        if size == 84 + 50 * count:
            return  # a whole binary STL
    if head[:5].lower() == b"solid" and b"\x00" not in head:
        return  # ASCII STL: the parser tells whether it holds facets
    if size < 84:
        found = f"it has {size} bytes, fewer than the 84 of a binary STL's header"
    else:
        found = (
            f"as a binary STL its header announces {count} triangles "
            f"({84 + 50 * count} bytes) but it has {size} bytes"
        )
    raise MeshError(
        f"{name} could not be parsed as STL: {found}, and it is not ASCII STL (which starts "
        f"with 'solid'); the file is truncated or corrupt: export it again"
    )


def no_geometry(source: str, file_type: str, skipped: Sequence[str]) -> str:
    """The message for a file that parsed but holds no triangles."""
    kind = file_type.upper()
    if skipped:
        return (
            f"{source} holds no triangles (only {', '.join(skipped)}); t2a needs a surface "
            f"mesh. If it should have faces, the file may be truncated: export it again"
        )
    return (
        f"{source} holds no triangles: nothing in it could be parsed as {kind} vertices or "
        f"faces; the file may be truncated or corrupt, or not in the {kind} format: "
        f"export it again"
    )


def warn_degenerate(mesh: Mesh, source: str) -> None:
    """Warn when ``mesh`` cannot make a solid: flat (no volume) or too few triangles."""
    from t2a.discretize.convert import triangles

    try:
        tris = triangles(mesh)
    except MeshError:
        return  # all faces degenerate: normalize and voxelize say so
    n = len(tris)
    extent = np.asarray(tris.hi - tris.lo, dtype=float)
    flat = [axis for axis, e in zip("xyz", extent) if e <= FLAT * float(extent.max())]
    faces = f"{n} triangle{'s' if n != 1 else ''}"
    if flat:
        warnings.warn(
            f"{source} is a flat sheet ({faces}, no volume: flat along its own "
            f"{' and '.join(flat)} axis): the cubes follow its surface only, a slab one "
            f"cube thick. If the object is solid, export it with its thickness "
            f"(e.g. Blender's Solidify modifier)",
            T2AWarning,
            stacklevel=4,
        )
    elif n < FEW_FACES:
        warnings.warn(
            f"{source} has only {faces}, too few to enclose a volume: the cubes follow its "
            f"surface only. Check that the file holds the whole object",
            T2AWarning,
            stacklevel=4,
        )
