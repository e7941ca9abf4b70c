"""Meshes people already have: `load_mesh` and the ``file`` generator.

OBJ, STL, PLY, OFF and glTF (GLB or GLTF) files load into one `t2a.Mesh`.
Scenes are flattened: every node that holds triangles is moved by its
world transform and kept as a source group, named as the file names it
(``group_names``/``face_group``; real files read like "Scene_11.113").
Those names are never taken as part names: pass ``parts`` to map groups to
part names explicitly. Open and multi-body meshes are kept as they are.

The loader does not move, scale or turn the mesh. It records the up axis
(glTF: +y, by its specification; other formats: +z unless told) and the
units (glTF: metres; others: as the file says, else metres unless told) so
that `t2a.normalize` can turn it z-up, metres, on the ground.

A file that cannot be parsed as its format (random bytes, a binary STL
shorter than its header says, text that holds no vertex) is a `t2a.MeshError`
naming the file and saying it may be truncated or corrupt. A mesh that loads
but cannot make a solid (flat, or fewer than four triangles) gets a
`t2a.T2AWarning` saying what to expect (`t2a.generators.meshcheck`).
"""

from __future__ import annotations

import fnmatch
import io
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError

from t2a._text import label_text
from t2a.errors import MeshError
from t2a.generators.meshcheck import check_bytes, no_geometry, warn_degenerate
from t2a.models import Mesh
from t2a.models.mesh import Units, UpAxis
from t2a.plugins.backends import Generator

__all__ = ["SUPPORTED_FORMATS", "FileGenerator", "load_mesh", "mesh_from_bytes"]

#: File extension -> trimesh file type.
SUPPORTED_FORMATS: dict[str, str] = {
    ".obj": "obj",
    ".stl": "stl",
    ".ply": "ply",
    ".off": "off",
    ".glb": "glb",
    ".gltf": "gltf",
}

_UNIT_ALIASES: dict[str, str] = {
    "m": "m", "meter": "m", "meters": "m", "metre": "m", "metres": "m",
    "cm": "cm", "centimeter": "cm", "centimeters": "cm", "centimetre": "cm", "centimetres": "cm",
    "mm": "mm", "millimeter": "mm", "millimeters": "mm", "millimetre": "mm", "millimetres": "mm",
    "inch": "inch", "inches": "inch", "in": "inch",
}  # fmt: skip
_UP_AXES: tuple[str, ...] = get_args(UpAxis)


def _check_up(up: str | None) -> UpAxis | None:
    if up is None:
        return None
    value = up.strip().lower()
    if value in ("x", "y", "z"):
        value = "+" + value
    if value not in _UP_AXES:
        raise MeshError(f"up must be one of {', '.join(_UP_AXES)}; got {up!r}")
    return value  # type: ignore[return-value]


def _check_units(units: str | None) -> Units | None:
    if units is None:
        return None
    value = _UNIT_ALIASES.get(units.strip().lower())
    if value is None:
        raise MeshError(f"units must be one of m, cm, mm, inch; got {units!r}")
    return value  # type: ignore[return-value]


def load_mesh(
    path: str | Path,
    *,
    up: str | None = None,
    units: str | None = None,
    parts: Mapping[str, str] | None = None,
) -> Mesh:
    """Load a mesh file as a `t2a.Mesh`, as found (not moved, scaled or turned).

    Args:
        path: an .obj, .stl, .ply, .off, .glb or .gltf file.
        up: the axis that points up in the file ("+z", "+y", "-y"...). glTF
            files default to "+y" (the glTF specification), others to "+z".
        units: the file's length unit (m, cm, mm or inch). glTF defaults to
            metres; others to what the file records, else metres.
        parts: optional map from source group names (or shell-style patterns
            such as ``"Leg*"``) to part names, e.g. ``{"Seat_01": "seat"}``.
            Groups no pattern matches get no part name.

    Returns:
        The mesh with ``group_names``/``face_group`` from the file's objects
        or nodes, ``up``, ``units``, ``source`` (the file name) and, if
        ``parts`` is given, ``part_names``/``face_part``.

    Raises:
        MeshError: ``path`` is not a str or path; the file is missing, of an
            unsupported type, unreadable,
            holds no triangles, or has non-finite coordinates; or a ``parts``
            pattern matches no group.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise MeshError(
            f"the mesh path must be a file path (str or pathlib.Path); got "
            f"{type(path).__name__} {path!r:.60}"
        )
    p = Path(path)
    if not p.exists():
        raise MeshError(f"no mesh file at {str(p)!r}; check the path")
    if p.is_dir():
        raise MeshError(f"{str(p)!r} is a folder; give the path of a mesh file")
    file_type = SUPPORTED_FORMATS.get(p.suffix.lower())
    if file_type is None:
        raise MeshError(
            f"cannot read {p.name!r}: unknown extension {p.suffix or '(none)'!r}; supported "
            f"formats are {', '.join(SUPPORTED_FORMATS)}. Convert it (e.g. in Blender) first"
        )
    try:
        size = p.stat().st_size
        with p.open("rb") as fh:
            head = fh.read(1 << 16)
    except OSError as exc:
        raise MeshError(f"cannot read {p.name!r}: {exc.strerror or exc}") from None
    check_bytes(head, size, file_type, repr(label_text(p.name)))
    import trimesh

    name = label_text(p.name)
    try:
        if name == p.name:
            scene = trimesh.load(
                str(p), file_type=file_type, force="scene", **_load_args(file_type)
            )
        else:  # a name that is not UTF-8: trimesh must not see it (it encodes node names)
            with p.open("rb") as fh:
                resolver = trimesh.resolvers.FilePathResolver(str(p.parent))
                scene = trimesh.load(
                    fh,
                    file_type=file_type,
                    resolver=resolver,
                    force="scene",
                    **_load_args(file_type),
                )
    except Exception as exc:  # trimesh raises many kinds on malformed files
        raise MeshError(_unparsable(repr(name), file_type, exc)) from exc
    return _from_scene(scene, file_type, source=name, up=up, units=units, parts=parts)


def _unparsable(name: str, file_type: str, exc: Exception) -> str:
    kind = file_type.upper()
    return (
        f"{name} could not be parsed as {kind} ({type(exc).__name__}: {exc}); the file may "
        f"be truncated or corrupt, or not in the {kind} format: export it again"
    )


def mesh_from_bytes(
    data: bytes,
    file_type: str,
    *,
    source: str,
    up: str | None = None,
    units: str | None = None,
    parts: Mapping[str, str] | None = None,
) -> Mesh:
    """Read mesh file contents already in memory (a download), like `load_mesh`.

    Args:
        data: the file's bytes.
        file_type: "glb", "gltf" (self-contained), "obj", "stl", "ply" or "off".
        source: what to record as the mesh's source (e.g. the generator name).
        up: see `load_mesh`.
        units: see `load_mesh`.
        parts: see `load_mesh`.

    Raises:
        MeshError: the bytes are not a mesh of that type, or hold no triangles.
    """
    if file_type not in SUPPORTED_FORMATS.values():
        raise MeshError(
            f"unknown mesh type {file_type!r}; supported: {', '.join(SUPPORTED_FORMATS.values())}"
        )
    if not data:
        raise MeshError(f"the {file_type.upper()} data from {source} is empty (0 bytes)")
    if file_type == "glb" and data[:4] != b"glTF":
        head = data[:40].decode("utf-8", "replace")
        raise MeshError(f"the data from {source} is not a GLB file (it starts with {head!r})")
    check_bytes(data[: 1 << 16], len(data), file_type, f"the data from {source}")
    import trimesh

    try:
        scene = trimesh.load(
            io.BytesIO(data), file_type=file_type, force="scene", **_load_args(file_type)
        )
    except Exception as exc:
        raise MeshError(_unparsable(f"the data from {source}", file_type, exc)) from exc
    return _from_scene(scene, file_type, source=source, up=up, units=units, parts=parts)


def _load_args(file_type: str) -> dict[str, Any]:
    args: dict[str, Any] = {"process": False}
    if file_type == "obj":
        # keep each object and group apart so their names survive
        args.update(split_objects=True, split_groups=True, group_material=False)
    return args


def _from_scene(
    scene: Any,
    file_type: str,
    *,
    source: str,
    up: str | None,
    units: str | None,
    parts: Mapping[str, str] | None,
) -> Mesh:
    import trimesh

    up_axis = _check_up(up) or ("+y" if file_type in ("glb", "gltf") else "+z")
    unit = _check_units(units)
    if unit is None:
        found = getattr(scene, "units", None)
        recorded = _UNIT_ALIASES.get(str(found).lower()) if found else None
        is_gltf = file_type in ("glb", "gltf")
        unit = _check_units("m" if is_gltf or recorded is None else recorded)
    vertices: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    groups: list[str] = []
    skipped: list[str] = []
    offset = 0
    for node in scene.graph.nodes_geometry:
        transform, geometry_name = scene.graph[node]
        geometry = scene.geometry[geometry_name]
        if not isinstance(geometry, trimesh.Trimesh) or len(geometry.faces) == 0:
            skipped.append(type(geometry).__name__)
            continue
        v = np.asarray(geometry.vertices, dtype=np.float64)
        f = np.asarray(geometry.faces, dtype=np.int64)
        matrix = np.asarray(transform, dtype=np.float64)
        v = v @ matrix[:3, :3].T + matrix[:3, 3]
        if np.linalg.det(matrix[:3, :3]) < 0:  # a mirroring transform flips the winding
            f = f[:, ::-1]
        vertices.append(v)
        faces.append(f + offset)
        groups.append(str(node))
        offset += len(v)
    if not faces:
        raise MeshError(no_geometry(source, file_type, sorted(set(skipped))))
    all_v = np.vstack(vertices)
    bad = int((~np.isfinite(all_v)).any(axis=1).sum())
    if bad:
        raise MeshError(
            f"{source} has {bad} vertices with NaN or infinite coordinates; repair it "
            f"(e.g. in Blender: Mesh > Clean Up) and export again"
        )
    face_group = np.concatenate([np.full(len(f), i, dtype=np.int32) for i, f in enumerate(faces)])
    names = tuple(groups)
    part_names: tuple[str, ...] = ()
    face_part = None
    if parts:
        part_names, group_part = _map_parts(names, parts, source)
        face_part = group_part[face_group]
    try:
        mesh = Mesh(
            vertices=all_v,
            faces=np.vstack(faces),
            group_names=names,
            face_group=face_group,
            part_names=part_names,
            face_part=face_part,
            up=up_axis,
            units=unit,
            source=source,
        )
    except ValidationError as exc:
        raise MeshError(f"{source} is not a valid mesh: {exc.errors()[0]['msg']}") from None
    warn_degenerate(mesh, source)
    return mesh


def _map_parts(
    groups: tuple[str, ...], parts: Mapping[str, str], source: str
) -> tuple[tuple[str, ...], np.ndarray]:
    """Part names and, per group, the index of its part (-1 for none)."""
    part_names = tuple(dict.fromkeys(parts.values()))
    lookup = {name: i for i, name in enumerate(part_names)}
    group_part = np.full(len(groups), -1, dtype=np.int32)
    for pattern, part in parts.items():
        if not isinstance(part, str) or not part:
            raise MeshError(f"parts[{pattern!r}] must be a part name, got {part!r}")
        hits = [i for i, g in enumerate(groups) if g == pattern or fnmatch.fnmatchcase(g, pattern)]
        if not hits:
            shown = ", ".join(repr(g) for g in groups[:20])
            more = f" and {len(groups) - 20} more" if len(groups) > 20 else ""
            raise MeshError(
                f"parts maps {pattern!r}, but {source} has no group of that name; "
                f"its groups are {shown}{more}"
            )
        for i in hits:
            if group_part[i] == -1:  # the first pattern that matches wins
                group_part[i] = lookup[part]
    return part_names, group_part


class FileGenerator(Generator):
    """A mesh you already have, loaded from a file; the prompt is kept only as a description."""

    name = "file"
    description = "load an OBJ, STL, PLY, OFF, GLB or GLTF file (option path=...)"

    class Options(BaseModel):
        """Options of the file generator."""

        model_config = ConfigDict(extra="forbid")

        path: Path
        up: str | None = None
        units: str | None = None
        parts: dict[str, str] | None = None

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """Load the file given as option ``path`` (``up``, ``units``, ``parts`` as `load_mesh`)."""
        if "path" not in options:
            raise MeshError(
                "the file generator needs the mesh file: pass path=... "
                "(on the command line: --mesh FILE)"
            )
        opts = self.parse_options(options)
        return load_mesh(opts.path, up=opts.up, units=opts.units, parts=opts.parts)
