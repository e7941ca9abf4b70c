"""The geometry of a part program: each part's placed solids, contacts, the built mesh.

`part_solids` turns one `Part` into its closed triangle meshes, one per copy
(a repeated part has several), placed in the object frame: metres, z up, x
across the object's width, y along its depth (front is -y). `touching` tells
whether two solids touch or overlap, within a tolerance (`body_problems` and
`ground_problems` word what the check finds), and `build_mesh_from`
concatenates every solid into one `t2a.Mesh` whose ``face_part`` carries the
part names, as the parametric generator's meshes do.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.part_program import (
    Box,
    Cylinder,
    Part,
    PartProgram,
    Prism,
    Shape,
    Sphere,
    Torus,
)
from t2a.models import Mesh

__all__ = [
    "Solid",
    "body_problems",
    "build_mesh_from",
    "ground_problems",
    "part_solids",
    "touching",
]

#: A closed triangle mesh: vertices (n, 3) in metres and faces (m, 3) indices.
Solid = tuple[np.ndarray, np.ndarray]
#: A solid with the name of the part it is (a copy of).
Named = tuple[str, Solid]


def _box(sx: float, sy: float, sz: float) -> Solid:
    """A box of extents (sx, sy, sz) centred on the origin."""
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    faces = np.array(
        [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
         [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]],
        dtype=np.int64,
    )  # fmt: skip
    return corners * np.array([sx, sy, sz]) / 2, faces


def _prism(sx: float, sy: float, sz: float) -> Solid:
    """A triangular prism (a gable): triangle base sx on z = -sz/2, apex at x = 0, z = sz/2,
    extruded along y over sy; centred on the origin of its bounding box."""
    tri = np.array([[-sx / 2, -sz / 2], [sx / 2, -sz / 2], [0.0, sz / 2]])
    vertices = np.array([[x, y, z] for y in (-sy / 2, sy / 2) for x, z in tri])
    faces = np.array(
        [[0, 1, 2], [3, 5, 4], [0, 3, 4], [0, 4, 1], [1, 4, 5], [1, 5, 2], [2, 5, 3], [2, 3, 0]],
        dtype=np.int64,
    )
    return vertices, faces


def _torus(radius: float, tube: float, start: float, sweep: float, sections: int) -> Solid:
    """A torus (segment) about the z axis: ring radius ``radius``, tube radius ``tube``,
    from ``start`` to ``start + sweep`` radians counter-clockwise from +x; ends capped."""
    closed = sweep >= 2 * np.pi - 1e-9
    rings = sections if closed else max(2, int(np.ceil(sections * sweep / (2 * np.pi)))) + 1
    theta = start + np.linspace(0.0, sweep, rings, endpoint=not closed)
    phi = np.linspace(0.0, 2 * np.pi, max(8, sections // 2), endpoint=False)
    n = len(phi)
    rr = radius + tube * np.cos(phi)
    vertices = np.concatenate(
        [np.column_stack([rr * np.cos(t), rr * np.sin(t), tube * np.sin(phi)]) for t in theta]
    )
    faces: list[list[int]] = []
    for i in range(rings if closed else rings - 1):
        a, b = i * n, ((i + 1) % rings) * n
        for j in range(n):
            k = (j + 1) % n
            faces += [[a + j, b + j, b + k], [a + j, b + k, a + k]]
    if not closed:
        ends = [radius * np.array([np.cos(t), np.sin(t), 0.0]) for t in (theta[0], theta[-1])]
        c0, c1 = len(vertices), len(vertices) + 1
        vertices = np.vstack([vertices, ends])
        last = (rings - 1) * n
        for j in range(n):
            k = (j + 1) % n
            faces += [[c0, j, k], [c1, last + k, last + j]]
    return vertices, np.array(faces, dtype=np.int64)


def _revolve(profile: np.ndarray, sections: int) -> Solid:
    """A closed (radius, z) polygon revolved about the z axis; points on the axis
    (radius 0) stay single vertices so discs and cone tips close without slivers."""
    n = len(profile)
    phi = np.linspace(0.0, 2 * np.pi, sections, endpoint=False)
    index = np.zeros((n, sections), dtype=np.int64)
    chunks: list[np.ndarray] = []
    count = 0
    for i, (r, z) in enumerate(profile):
        if r <= 1e-12:
            chunks.append(np.array([[0.0, 0.0, z]]))
            index[i] = count
        else:
            chunks.append(np.column_stack([r * np.cos(phi), r * np.sin(phi), np.full(sections, z)]))
            index[i] = count + np.arange(sections)
        count += len(chunks[-1])
    j, jn = np.arange(sections), (np.arange(sections) + 1) % sections
    faces: list[np.ndarray] = []
    for i in range(n):
        k = (i + 1) % n
        a, b, c, d = index[i, j], index[i, jn], index[k, jn], index[k, j]
        if profile[i][0] > 1e-12:
            faces.append(np.column_stack([a, b, c]))
        if profile[k][0] > 1e-12:
            faces.append(np.column_stack([a, c, d]))
    return np.vstack(chunks), np.vstack(faces)


def _outward(solid: Solid) -> Solid:
    """``solid`` wound so that its signed volume is positive (normals point out)."""
    v, f = solid
    tri = v[f]
    volume = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6
    return (v, f[:, ::-1].copy()) if volume < 0 else (v, f)


def shape_solid(shape: Shape, sections: int) -> Solid:
    """The shape's closed mesh in its own frame, centred as `Part.at` describes."""
    if isinstance(shape, Box):
        return _box(*shape.size)
    if isinstance(shape, Prism):
        return _outward(_prism(*shape.size))
    if isinstance(shape, Sphere):
        r, angles = shape.radius, np.linspace(0, np.pi, sections // 2 + 1)
        prof = np.column_stack([r * np.sin(angles), -r * np.cos(angles)])
        return _outward(_revolve(prof, sections))
    if isinstance(shape, Torus):
        start, sweep = np.radians(shape.start), np.radians(shape.angle)
        return _outward(_torus(shape.radius, shape.tube_radius, start, sweep, sections))
    h = shape.height / 2
    if isinstance(shape, Cylinder):
        r0 = r1 = shape.radius
    else:
        r0, r1 = shape.bottom_radius, shape.top_radius
    inner = shape.inner_radius
    prof = np.array([(inner, -h), (r0, -h), (r1, h), (inner, h)])
    return _outward(_revolve(prof, sections))


def _rotation(degrees: tuple[float, float, float]) -> np.ndarray:
    """Rotation matrix of extrinsic rotations about x, then y, then z (degrees)."""
    rx, ry, rz = np.radians(degrees)
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    mx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    my = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    mz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return mz @ my @ mx


def part_solids(part: Part, sections: int = 32) -> list[Solid]:
    """Every copy of ``part`` as a closed mesh in the object frame (metres, z up)."""
    v, f = shape_solid(part.shape, sections)
    placed = v @ _rotation(part.rotate).T
    return [(placed + np.asarray(offset), f) for offset in part.offsets()]


def _inside(points: np.ndarray, solid: Solid) -> np.ndarray:
    """True for each point inside the closed ``solid`` (generalized winding number)."""
    v, f = solid
    tri = v[f]
    out = []
    for chunk in np.array_split(points, max(1, len(points) * len(f) // 100_000 + 1)):
        a, b, c = (tri[None, :, i, :] - chunk[:, None, :] for i in range(3))
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        det = np.einsum("ptk,ptk->pt", a, np.cross(b, c))
        den = (
            la * lb * lc
            + np.einsum("ptk,ptk->pt", a, b) * lc
            + np.einsum("ptk,ptk->pt", b, c) * la
            + np.einsum("ptk,ptk->pt", c, a) * lb
        )
        out.append(np.arctan2(det, den).sum(axis=1) / (2 * np.pi) > 0.5)
    return np.concatenate(out)


def _samples(solid: Solid, count: int = 400) -> np.ndarray:
    """The solid's vertices, ``count`` seeded surface points (spread by area) and, for
    solids of few faces (boxes, prisms), the midpoints of their edges."""
    v, f = solid
    tri = v[f]
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    rng = np.random.default_rng(0)
    pick = rng.choice(len(f), size=count, p=area / area.sum())
    u, w = rng.random((2, count))
    flip = u + w > 1
    u[flip], w[flip] = 1 - u[flip], 1 - w[flip]
    t = tri[pick]
    surface = t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + w[:, None] * (t[:, 2] - t[:, 0])
    if len(f) > 200:  # a round solid: its vertices are already dense
        return np.vstack([v, surface])
    mids = (tri + np.roll(tri, -1, axis=1)).reshape(-1, 3) / 2
    return np.vstack([v, mids, surface])


def _distance(points: np.ndarray, solid: Solid) -> float:
    """Smallest distance (metres) from ``points`` to the surface of ``solid``."""
    import trimesh

    v, f = solid
    tri = v[f]
    best = np.inf
    for chunk in np.array_split(points, max(1, len(points) * len(tri) // 200_000 + 1)):
        rows = np.repeat(chunk, len(tri), axis=0)
        near = trimesh.triangles.closest_point(np.tile(tri, (len(chunk), 1, 1)), rows)
        best = min(best, float(np.linalg.norm(near - rows, axis=1).min()))
    return best


def touching(a: Solid, b: Solid, tolerance: float) -> bool:
    """True when solids ``a`` and ``b`` overlap or come within ``tolerance`` metres."""
    lo_a, hi_a, lo_b, hi_b = a[0].min(0), a[0].max(0), b[0].min(0), b[0].max(0)
    if np.any(lo_a > hi_b + tolerance) or np.any(lo_b > hi_a + tolerance):
        return False
    pa, pb = _samples(a), _samples(b)
    if _inside(pa, b).any() or _inside(pb, a).any():
        return True
    return min(_distance(pa, b), _distance(pb, a)) <= tolerance


def ground_problems(solids: list[Named], low: float, tolerance: float) -> list[str]:
    """A sentence per part below the ground, or one if the object floats above it
    (``low``: the lowest point's z, metres; ``tolerance``: metres either way)."""
    below: dict[str, float] = {}
    for name, (v, _) in solids:
        z = float(v[:, 2].min())
        if z < -tolerance:
            below[name] = min(z, below.get(name, z))
    if below:
        return [
            f"Part {name!r} goes down to z = {z:.3f} m, below the ground; raise the object "
            f"by {-z:.3f} m so its lowest point is on z = 0."
            for name, z in below.items()
        ]
    if low > tolerance:
        return [
            f"The object's lowest point is at z = {low:.3f} m, not on the ground; move it down "
            f"by {low:.3f} m so it stands on z = 0."
        ]
    return []


def body_problems(solids: list[Named], contact: float, ground: float) -> list[str]:
    """One sentence per piece not joined to the largest body: solids join when they
    touch or overlap within ``contact`` metres; a piece within ``ground`` metres of
    z = 0 stands, any other floats."""
    n = len(solids)
    parent = list(range(n))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(n):
        for j in range(i + 1, n):
            if root(i) != root(j) and touching(solids[i][1], solids[j][1], contact):
                parent[root(i)] = root(j)
    groups: dict[int, list[int]] = {}
    for i in range(n):
        groups.setdefault(root(i), []).append(i)
    if len(groups) == 1:
        return []
    main = max(groups.values(), key=len)
    problems: dict[str, None] = {}
    for members in groups.values():
        if members is main:
            continue
        names = list(dict.fromkeys(repr(solids[i][0]) for i in members))
        grounded = min(solids[i][1][0][:, 2].min() for i in members) <= ground
        if len(names) == 1:
            who, verb = f"Part {names[0]}", "stands" if grounded else "floats"
            move = "move it until it touches or overlaps"
        else:
            who, verb = f"Parts {', '.join(names)}", "stand" if grounded else "float"
            move = "move them until they touch or overlap"
        problems[
            f"{who} {verb} apart from the rest of the object; {move} a neighbour so the "
            f"object is one body."
        ] = None
    return list(problems)


def build_mesh_from(program: PartProgram, sections: int = 32, source: str = "file-parts") -> Mesh:
    """One `t2a.Mesh` of every part's copies, lifted so its lowest point is on z = 0;
    ``source`` is recorded as the mesh's source."""
    names = list(dict.fromkeys(part.name for part in program.parts))
    vertices: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    face_part: list[np.ndarray] = []
    offset = 0
    for part in program.parts:
        for v, f in part_solids(part, sections):
            vertices.append(v)
            faces.append(f + offset)
            face_part.append(np.full(len(f), names.index(part.name), dtype=np.int32))
            offset += len(v)
    all_v = np.vstack(vertices)
    all_v[:, 2] -= all_v[:, 2].min()
    return Mesh(
        vertices=all_v,
        faces=np.vstack(faces),
        part_names=tuple(names),
        face_part=np.concatenate(face_part),
        up="+z",
        units="m",
        source=source,
    )
