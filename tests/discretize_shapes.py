"""Meshes for the discretize tests, built with trimesh.creation (no generator needed)."""

from __future__ import annotations

import numpy as np
import trimesh

from t2a.models import Mesh


def box(extents, centre=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    """A closed box of ``extents`` (m) centred at ``centre``."""
    b = trimesh.creation.box(extents=extents)
    b.apply_translation(np.asarray(centre, float))
    return b


def box_between(lo, hi) -> trimesh.Trimesh:
    """A closed box from corner ``lo`` to corner ``hi`` (m)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return box(hi - lo, (lo + hi) / 2)


def with_parts(pieces: list[tuple[str, trimesh.Trimesh]], **fields) -> Mesh:
    """One `Mesh` of the named pieces, each piece's faces carrying its part name."""
    names = sorted({name for name, _ in pieces})
    vertices, faces, part = [], [], []
    offset = 0
    for name, piece in pieces:
        vertices.append(np.asarray(piece.vertices))
        faces.append(np.asarray(piece.faces) + offset)
        part.append(np.full(len(piece.faces), names.index(name), dtype=np.int32))
        offset += len(piece.vertices)
    return Mesh(
        vertices=np.concatenate(vertices),
        faces=np.concatenate(faces),
        part_names=tuple(names),
        face_part=np.concatenate(part),
        **fields,
    )


def chair(width: float = 0.3, leg: float = 0.1, seat_z: float = 0.3) -> Mesh:
    """A chair of boxes: four ``leg``-square legs, a seat slab and a backrest (part names)."""
    w = width
    pieces = [
        ("leg", box_between((x, y, 0), (x + leg, y + leg, seat_z)))
        for x in (0, w - leg)
        for y in (0, w - leg)
    ]
    pieces.append(("seat", box_between((0, 0, seat_z), (w, w, seat_z + leg))))
    pieces.append(("backrest", box_between((0, w - leg, seat_z + leg), (w, w, seat_z + 4 * leg))))
    return with_parts(pieces)


def cup(radius: float = 0.15, height: float = 0.3, wall: float = 0.02) -> trimesh.Trimesh:
    """An open cup: an annulus wall on a disc bottom (open at the top, not watertight)."""
    wall_mesh = trimesh.creation.annulus(r_min=radius - wall, r_max=radius, height=height)
    wall_mesh.apply_translation([0, 0, height / 2])
    bottom = trimesh.creation.cylinder(radius=radius, height=wall)
    bottom.apply_translation([0, 0, wall / 2])
    return trimesh.util.concatenate([wall_mesh, bottom])


def l_shape(pitch: float = 0.1) -> trimesh.Trimesh:
    """A closed L of whole pitches: a 3 × 1 × 1 foot and a 1 × 1 × 2 upright on its end.

    Made as one watertight mesh (a boolean union), so the faces inside the
    corner exist only where they bound the solid.
    """
    foot = box_between((0, 0, 0), (3 * pitch, pitch, pitch))
    upright = box_between((0, 0, pitch), (pitch, pitch, 3 * pitch))
    return trimesh.boolean.union([foot, upright], engine="manifold")
