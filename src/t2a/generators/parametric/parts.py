"""`PartsBuilder`: a mesh assembled from named solid primitives.

Every primitive is a closed triangle mesh (box, cylinder, frustum, rod, a
revolved profile, or a prism or loft between convex polygons) added under a
part name; `PartsBuilder.build` concatenates them into one `t2a.Mesh` whose
``face_part`` says which part each face belongs to. Pieces may touch or
overlap (a multi-body mesh), as real generators' output does. Coordinates
are metres in the object frame: z up, x across the object's width, y along
its depth (front is -y), origin under its centre.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence

import numpy as np

from t2a.models import Mesh

__all__ = ["PartsBuilder"]

Point = Sequence[float] | np.ndarray
Profile = Sequence[Sequence[float]] | np.ndarray


def _box(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and outward-wound faces of the axis-aligned box ``lo``..``hi``."""
    corners = np.array(
        [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=np.float64
    )
    vertices = lo + corners * (hi - lo)
    faces = np.array(
        [
            [0, 1, 3], [0, 3, 2],  # -x
            [4, 6, 7], [4, 7, 5],  # +x
            [0, 4, 5], [0, 5, 1],  # -y
            [2, 3, 7], [2, 7, 6],  # +y
            [0, 2, 6], [0, 6, 4],  # -z
            [1, 5, 7], [1, 7, 3],  # +z
        ],
        dtype=np.int64,
    )  # fmt: skip
    return vertices, faces


def _revolve(profile: np.ndarray, sections: int) -> tuple[np.ndarray, np.ndarray]:
    """Revolve a closed (radius, z) polygon about the z axis into a closed solid.

    Points on the axis (radius 0) are kept as single vertices, so solid discs
    and cones close without slivers.
    """
    prof = np.asarray(profile, dtype=np.float64)
    if np.allclose(prof[0], prof[-1]):
        prof = prof[:-1]
    r, z = prof[:, 0], prof[:, 1]
    area = 0.5 * np.sum(r * np.roll(z, -1) - np.roll(r, -1) * z)
    if area < 0:  # counter-clockwise in (r, z) gives outward normals below
        prof = prof[::-1]
        r, z = prof[:, 0], prof[:, 1]
    n = len(prof)
    theta = np.linspace(0.0, 2 * np.pi, sections, endpoint=False)
    on_axis = r <= 1e-12
    # vertex index of profile point i at angle j
    index = np.zeros((n, sections), dtype=np.int64)
    vertices: list[np.ndarray] = []
    count = 0
    for i in range(n):
        if on_axis[i]:
            vertices.append(np.array([[0.0, 0.0, z[i]]]))
            index[i, :] = count
            count += 1
        else:
            ring = np.column_stack(
                [r[i] * np.cos(theta), r[i] * np.sin(theta), np.full(sections, z[i])]
            )
            vertices.append(ring)
            index[i, :] = count + np.arange(sections)
            count += sections
    faces: list[np.ndarray] = []
    j = np.arange(sections)
    jn = (j + 1) % sections
    for i in range(n):
        k = (i + 1) % n
        a, b = index[i, j], index[i, jn]
        c, d = index[k, jn], index[k, j]
        quads_a = np.column_stack([a, b, c])
        quads_b = np.column_stack([a, c, d])
        if on_axis[i] and on_axis[k]:
            continue
        if on_axis[i]:
            faces.append(quads_b)
        elif on_axis[k]:
            faces.append(quads_a)
        else:
            faces.append(quads_a)
            faces.append(quads_b)
    return np.vstack(vertices), np.vstack(faces)


class PartsBuilder:
    """Collects named solid pieces and builds them into one `t2a.Mesh`.

    Args:
        sections: segments around every round piece (cylinders, revolved profiles).
    """

    def __init__(self, sections: int = 32) -> None:
        self.sections = int(sections)
        self._pieces: list[tuple[str, np.ndarray, np.ndarray]] = []

    @property
    def parts(self) -> list[str]:
        """Part names in the order they were first added."""
        return list(dict.fromkeys(name for name, _, _ in self._pieces))

    def add(self, part: str, vertices: np.ndarray, faces: np.ndarray) -> None:
        """Add a raw triangle mesh (metres, object frame) under ``part``."""
        self._pieces.append(
            (part, np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64))
        )

    def box(self, part: str, lo: Point, hi: Point) -> None:
        """An axis-aligned box from corner ``lo`` to corner ``hi`` (metres)."""
        a, b = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
        self.add(part, *_box(np.minimum(a, b), np.maximum(a, b)))

    def centered_box(self, part: str, center: Point, size: Point) -> None:
        """A box of ``size`` (x, y, z extents) centred on ``center``."""
        c, s = np.asarray(center, dtype=np.float64), np.asarray(size, dtype=np.float64) / 2
        self.box(part, c - s, c + s)

    def revolve(self, part: str, profile: Profile, xy: Point = (0.0, 0.0)) -> None:
        """A solid of revolution about a vertical axis through ``xy``.

        Args:
            part: the part name.
            profile: closed polygon of (radius, z) points, metres.
            xy: where the axis stands.
        """
        vertices, faces = _revolve(np.asarray(profile, dtype=np.float64), self.sections)
        vertices[:, :2] += np.asarray(xy, dtype=np.float64)
        self.add(part, vertices, faces)

    def frustum(
        self,
        part: str,
        r0: float,
        r1: float,
        z0: float,
        z1: float,
        xy: Point = (0.0, 0.0),
    ) -> None:
        """A solid vertical frustum (a cylinder when ``r0 == r1``) from z0 (radius r0) to z1."""
        self.revolve(part, [(0.0, z0), (r0, z0), (r1, z1), (0.0, z1)], xy)

    def cylinder(
        self, part: str, radius: float, z0: float, z1: float, xy: Point = (0.0, 0.0)
    ) -> None:
        """A solid vertical cylinder."""
        self.frustum(part, radius, radius, z0, z1, xy)

    def tube(
        self,
        part: str,
        r0: float,
        r1: float,
        z0: float,
        z1: float,
        thickness: float,
        xy: Point = (0.0, 0.0),
    ) -> None:
        """An open, thin-walled vertical tube or cone wall (outer radius r0 at z0, r1 at z1)."""
        t = float(thickness)
        self.revolve(part, [(r0 - t, z0), (r0, z0), (r1, z1), (r1 - t, z1)], xy)

    def prism(self, part: str, polygon: Profile, start: float, end: float, axis: str = "y") -> None:
        """A straight prism: a convex polygon extruded along a coordinate axis.

        Args:
            part: the part name.
            polygon: the convex cross-section, (u, v) points in metres in the plane
                across ``axis``: (x, z) for "y", (y, z) for "x", (x, y) for "z".
            start: where the prism begins along ``axis`` (metres).
            end: where it ends.
            axis: "x", "y" or "z".
        """
        ring = np.asarray(polygon, dtype=np.float64)
        self.loft(part, ring, start, ring, end, axis)

    def loft(
        self,
        part: str,
        lower: Profile,
        start: float,
        upper: Profile,
        end: float,
        axis: str = "z",
    ) -> None:
        """A solid between two convex polygons with as many corners, joined corner to corner.

        A hull (a wide deck outline over a narrow keel), a tapered fin or an
        octagonal tower is one loft.

        Args:
            part: the part name.
            lower: the cross-section at ``start``, (u, v) points in metres (see `prism`).
            start: its position along ``axis``.
            upper: the cross-section at ``end``, corner i joined to ``lower``'s corner i.
            end: its position along ``axis``.
            axis: "x", "y" or "z", the direction the solid runs.
        """
        a, b = np.asarray(lower, dtype=np.float64), np.asarray(upper, dtype=np.float64)
        if a.shape != b.shape or a.ndim != 2 or a.shape[1] != 2 or len(a) < 3:
            raise ValueError(
                f"a loft joins two polygons of 3 or more (u, v) corners with as many "
                f"corners each, got {a.shape} and {b.shape}"
            )
        n = len(a)
        slots = {"x": (1, 2, 0), "y": (0, 2, 1), "z": (0, 1, 2)}[axis]
        vertices = np.zeros((2 * n, 3))
        for ring, at, rows in ((a, start, slice(0, n)), (b, end, slice(n, 2 * n))):
            vertices[rows, slots[0]], vertices[rows, slots[1]] = ring[:, 0], ring[:, 1]
            vertices[rows, slots[2]] = at
        i = np.arange(n)
        j = (i + 1) % n
        fan = np.arange(1, n - 1)
        faces = np.vstack(
            [
                np.column_stack([np.zeros(n - 2, dtype=np.int64), fan + 1, fan]),  # start cap
                np.column_stack([np.full(n - 2, n), n + fan, n + fan + 1]),  # end cap
                np.column_stack([i, j, n + j]),
                np.column_stack([i, n + j, n + i]),
            ]
        ).astype(np.int64)
        v = vertices[faces]
        if np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() < 0:
            faces = faces[:, ::-1]  # wound inwards: turn every face over
        self.add(part, vertices, faces)

    def rod(self, part: str, start: Point, end: Point, radius: float) -> None:
        """A round rod (cylinder) between two points, for slanted legs and rails."""
        a, b = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
        axis = b - a
        length = float(np.linalg.norm(axis))
        if length <= 0:
            return
        unit_v, faces = _unit_rod(max(8, self.sections // 2))
        vertices = unit_v * np.array([radius, radius, length])
        rot = _rotation_z_to(axis / length)
        self.add(part, vertices @ rot.T + a, faces)

    def build(self, source: str = "parametric", fit: Mapping[str, float] | None = None) -> Mesh:
        """One `t2a.Mesh` of every piece, standing on z = 0, with per-face part names.

        Args:
            source: recorded as the mesh's ``source``.
            fit: overall extents in metres ("width" along x, "depth" y, "height" z)
                the mesh must have exactly; it is scaled along those axes (about the
                z axis and the ground) to them. Parts that stick out a little (a rim,
                a lid, splayed legs) are so brought inside a stated size.
        """
        if not self._pieces:
            raise ValueError("nothing was added to the builder")
        names = self.parts
        lookup = {name: i for i, name in enumerate(names)}
        offsets = np.cumsum([0] + [len(v) for _, v, _ in self._pieces])
        vertices = np.vstack([v for _, v, _ in self._pieces])
        faces = np.vstack([f + off for (_, _, f), off in zip(self._pieces, offsets[:-1])])
        face_part = np.concatenate(
            [np.full(len(f), lookup[name], dtype=np.int32) for name, _, f in self._pieces]
        )
        vertices[:, 2] -= vertices[:, 2].min()
        for axis, name in enumerate(("width", "depth", "height")):
            if fit is not None and name in fit:
                extent = float(np.ptp(vertices[:, axis]))
                if extent > 0:
                    vertices[:, axis] *= fit[name] / extent
        return Mesh(
            vertices=vertices,
            faces=faces,
            part_names=tuple(names),
            face_part=face_part,
            up="+z",
            units="m",
            source=source,
        )


@functools.lru_cache(maxsize=16)
def _unit_rod(sections: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed cylinder of radius 1 from z = 0 to z = 1 (read-only arrays)."""
    vertices, faces = _revolve(np.array([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]), sections)
    vertices.setflags(write=False)
    faces.setflags(write=False)
    return vertices, faces


def _rotation_z_to(direction: np.ndarray) -> np.ndarray:
    """Rotation matrix taking +z onto the unit vector ``direction``."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, direction)
    c = float(np.dot(z, direction))
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx * (1.0 / (1.0 + c))
