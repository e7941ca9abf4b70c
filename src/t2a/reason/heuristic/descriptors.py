"""Geometric descriptors of labeled regions: what the heuristic sees instead of a picture.

Every descriptor comes from geometry alone: region directions, member faces,
planes and areas, and the voxel occupancy when a grid is at hand (without
one, the voxels behind the faces stand in for it). Part names are never read.

All lengths are metres in the build frame (z up); heights are measured from
the lowest face of the object. Arrays are indexed like ``faces.regions``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from t2a.errors import AssignmentError
from t2a.models import LabeledFaces, VoxelGrid
from t2a.models.directions import DIRECTIONS, NORMALS

__all__ = ["Descriptors", "describe"]

UP, DOWN = DIRECTIONS.index("+z"), DIRECTIONS.index("-z")


@dataclass(frozen=True)
class Descriptors:
    """Per-region geometric descriptors of one `LabeledFaces`.

    Attributes:
        label: (n,) region label, 0 where the region has none (unreachable).
        direction: (n,) index into `t2a.models.directions.DIRECTIONS`.
        area: (n,) square metres.
        centroid: (n, 3) metres.
        z_min: (n,) lowest point of the region above the object's bottom, metres.
        z_max: (n,) highest point of the region above the object's bottom, metres.
        height: height of the whole object, metres.
        axis: (2,) x, y of the object's vertical axis (centre of its bounding box), metres.
        radial: (n,) mean horizontal distance of the region's faces from the axis, metres.
        outward: (n,) for vertical regions, the mean cosine between the face normal
            and the horizontal direction away from the axis (1: faces straight out,
            -1: faces the axis); 0 for horizontal regions.
        width: (n,) side of the largest square of faces inside the region, in cubes
            (1 for a strip or ring one cube wide).
        fill: (n,) fraction of the region's bounding rectangle (in its plane) that its
            faces cover: 1 for a rectangle, small for a ring or a frame.
        enclosed: (n,) for upward regions, the fraction of faces walled in on all four
            horizontal sides just above them (a floor inside walls is 1); 0 otherwise.
        exposed: (n,) fraction of faces whose straight line along the normal never
            meets the object again (the outside of the object is 1).
        rise: (n,) for upward regions, how high the object stands above the region's
            edge on the side where it stands highest (the back behind a seat, posts
            and a rail or a solid board), metres above the region's plane, measured
            over the edge's faces and the columns just beyond them; 0 when nothing
            stands above any edge, and for other regions. The rise on a side is the
            height reached along at least 40% of the region's edge on that side.
        rise_side: (n,) index into `DIRECTIONS` (``+x``, ``-x``, ``+y``, ``-y``) of the side
            of that highest rise, seen from the region; -1 when ``rise`` is 0.
        held: (n,) for upward regions, how high the object stands above the region's
            edge on both of two opposite sides (the lower of the two rises, on the
            pair of sides where it is highest): a rung between two rails; metres,
            0 for other regions.
        mirror_x: (n,) index of the region mirrored across the plane x = axis x, or -1.
        mirror_y: (n,) index of the region mirrored across the plane y = axis y, or -1.
        layer_radius: (nz,) widest horizontal distance from the axis of the object's
            cubes in each layer of cubes, metres (0 for an empty layer).
        layer_z: (nz,) height of each layer's centre above the object's bottom, metres.
        layers: (n, 2) lowest and highest layer index each region's faces touch.
        extent: (n, 3) how many cubes each region's faces span along x, y and z
            (1 across its own plane): a strip across x is ``(k, 1, 1)``.
        footprint: area the object covers on the ground seen from above, m².
        size: (3,) the object's extent along x, y, z, metres.
        pitch: cube edge, metres.
    """

    label: np.ndarray
    direction: np.ndarray
    area: np.ndarray
    centroid: np.ndarray
    z_min: np.ndarray
    z_max: np.ndarray
    height: float
    axis: np.ndarray
    radial: np.ndarray
    outward: np.ndarray
    width: np.ndarray
    fill: np.ndarray
    enclosed: np.ndarray
    exposed: np.ndarray
    rise: np.ndarray
    rise_side: np.ndarray
    held: np.ndarray
    mirror_x: np.ndarray
    mirror_y: np.ndarray
    layer_radius: np.ndarray
    layer_z: np.ndarray
    layers: np.ndarray
    extent: np.ndarray
    footprint: float
    size: np.ndarray
    pitch: float

    @property
    def count(self) -> int:
        """Number of regions."""
        return len(self.label)

    @property
    def up(self) -> np.ndarray:
        """(n,) True for upward-facing regions."""
        return self.direction == UP

    @property
    def vertical(self) -> np.ndarray:
        """(n,) True for regions facing sideways (±x, ±y)."""
        return self.direction < UP

    @property
    def labeled(self) -> np.ndarray:
        """(n,) True for regions with a label."""
        return self.label > 0

    @property
    def z_mid(self) -> np.ndarray:
        """(n,) height of each region's middle above the object's bottom, metres."""
        return 0.5 * (self.z_min + self.z_max)

    @property
    def band(self) -> np.ndarray:
        """(n,) the region's middle height as a fraction of the object's height (0..1)."""
        return self.z_mid / max(self.height, self.pitch)

    def describe(self, i: int) -> str:
        """One line a person can read about region ``i``."""
        kind = {UP: "upward"}.get(int(self.direction[i]), "sideways")
        where = f"at {self.z_mid[i]:.2f} m ({100 * self.band[i]:.0f}% of the height)"
        if self.vertical[i]:
            where = f"from {self.z_min[i]:.2f} to {self.z_max[i]:.2f} m"
        label = f"label {int(self.label[i])}" if self.label[i] else "unlabeled region"
        return (
            f"{label}: {kind} ({DIRECTIONS[int(self.direction[i])]}) {where}, {self.area[i]:.3f} m²"
        )


def _occupancy(faces: LabeledFaces, grid: VoxelGrid | None) -> np.ndarray:
    shape = tuple(int(n) for n in faces.grid_shape)
    if grid is not None and grid.shape == shape:
        return np.asarray(grid.occupancy, dtype=bool)
    occ = np.zeros(shape, dtype=bool)
    for r in faces.regions:
        idx = np.asarray(r.faces)
        occ[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    return occ


def _before_after(occ: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Whether any occupied cell lies strictly before / after each cell along ``axis``."""
    acc = np.logical_or.accumulate(occ, axis=axis)
    before = np.zeros_like(occ)
    after = np.zeros_like(occ)
    sl_dst = [slice(None)] * 3
    sl_src = [slice(None)] * 3
    sl_dst[axis], sl_src[axis] = slice(1, None), slice(None, -1)
    before[tuple(sl_dst)] = acc[tuple(sl_src)]
    rev = np.flip(np.logical_or.accumulate(np.flip(occ, axis=axis), axis=axis), axis=axis)
    after[tuple(sl_src)] = rev[tuple(sl_dst)]
    return before, after


def _square_widths(idx: np.ndarray, d: int, shape: tuple[int, ...]) -> np.ndarray:
    """Per face pointing in direction ``d``: side (in cubes) of the largest square of
    same-plane faces around it that contains it at its most central, by a chessboard
    distance transform of the faces' plane masks at twice the resolution."""
    ax = d // 2
    ip = [a for a in range(3) if a != ax]
    lo = idx.min(axis=0)
    rel = idx - lo
    size = rel.max(axis=0) + 1
    up_shape = [int(v) for v in size]
    for a in ip:
        up_shape[a] = 2 * int(size[a]) + 2
    mask = np.zeros(up_shape, dtype=bool)
    for dx in range(2):
        for dy in range(2):
            pos = rel.copy()
            pos[:, ip[0]] = 2 * rel[:, ip[0]] + 1 + dx
            pos[:, ip[1]] = 2 * rel[:, ip[1]] + 1 + dy
            mask[pos[:, 0], pos[:, 1], pos[:, 2]] = True
    struct = np.zeros((3, 3, 3), dtype=bool)
    sl: list[slice | int] = [slice(None)] * 3
    sl[ax] = 1
    struct[tuple(sl)] = True
    dist = ndimage.distance_transform_cdt(mask, metric=struct)
    best = np.zeros(len(idx), dtype=np.int64)
    for dx in range(2):
        for dy in range(2):
            pos = rel.copy()
            pos[:, ip[0]] = 2 * rel[:, ip[0]] + 1 + dx
            pos[:, ip[1]] = 2 * rel[:, ip[1]] + 1 + dy
            best = np.maximum(best, dist[pos[:, 0], pos[:, 1], pos[:, 2]])
    return best


@dataclass(frozen=True)
class _Body:
    """Measures of the whole object (see `Descriptors` for units)."""

    occupied: np.ndarray
    axis: np.ndarray
    bottom: float
    height: float
    footprint: float
    layer_radius: np.ndarray
    layer_z: np.ndarray


def _body(faces: LabeledFaces, occ: np.ndarray) -> _Body:
    """The object's occupied cubes, vertical axis, bottom, height, footprint and
    the radius of each layer of cubes."""
    pitch = float(faces.pitch)
    origin = np.asarray(faces.origin, dtype=float)
    occupied = np.argwhere(occ)
    if len(occupied) == 0:
        occupied = np.concatenate([np.asarray(r.faces) for r in faces.regions])
    centres = origin + pitch * occupied
    lo_xy, hi_xy = centres[:, :2].min(axis=0), centres[:, :2].max(axis=0)
    axis_xy = 0.5 * (lo_xy + hi_xy)
    bottom = float(origin[2] + pitch * (occupied[:, 2].min() - 0.5))
    nz = occ.shape[2]
    layer_radius = np.zeros(nz)
    horiz = np.linalg.norm(centres[:, :2] - axis_xy, axis=1) + 0.5 * pitch
    np.maximum.at(layer_radius, occupied[:, 2], horiz)
    return _Body(
        occupied=occupied,
        axis=axis_xy,
        bottom=bottom,
        height=float(pitch * (occupied[:, 2].max() - occupied[:, 2].min() + 1)),
        footprint=float(len(np.unique(occupied[:, :2], axis=0)) * pitch * pitch),
        layer_radius=layer_radius,
        layer_z=origin[2] + pitch * np.arange(nz) - bottom,
    )


def _face_flags(
    idx: np.ndarray,
    fdir: np.ndarray,
    occ: np.ndarray,
    before: list[tuple[np.ndarray, np.ndarray]],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per face: whether an occupied cube lies ahead along its normal (blocked), the
    side of the largest square of faces around it (`_square_widths`, cubes), and,
    for an upward face, whether occupied cubes wall it in on all four sides (walled)."""
    blocked = np.zeros(len(idx), dtype=bool)
    width = np.zeros(len(idx), dtype=np.int64)
    for dd in range(6):
        sel = fdir == dd
        if not sel.any():
            continue
        b, a = before[dd // 2]
        ahead = a if dd % 2 == 0 else b
        f = idx[sel]
        blocked[sel] = ahead[f[:, 0], f[:, 1], f[:, 2]]
        width[sel] = _square_widths(f, dd, occ.shape)
    walled = np.zeros(len(idx), dtype=bool)
    up = np.flatnonzero(fdir == UP)
    above = idx[up] + np.array([0, 0, 1])
    inside = above[:, 2] < occ.shape[2]
    ii, jj, kk = above[inside].T
    walled[up[inside]] = (
        before[0][0][ii, jj, kk]
        & before[0][1][ii, jj, kk]
        & before[1][0][ii, jj, kk]
        & before[1][1][ii, jj, kk]
    )
    return blocked, width, walled


def describe(faces: LabeledFaces, grid: VoxelGrid | None = None) -> Descriptors:
    """Compute the descriptors of every region of ``faces``.

    Args:
        faces: the labeled faces.
        grid: the voxel grid they were made from; without it the voxels behind
            the faces stand in for the occupancy (enough for every descriptor
            except enclosure by hidden interior cubes).

    Raises:
        AssignmentError: ``faces`` has no regions.
    """
    regions = faces.regions
    if not regions:
        raise AssignmentError(
            "these labeled faces have no regions; label a voxel grid with t2a.label_faces first"
        )
    pitch = float(faces.pitch)
    origin = np.asarray(faces.origin, dtype=float)
    occ = _occupancy(faces, grid)
    n = len(regions)
    direction = np.array([DIRECTIONS.index(r.direction) for r in regions])
    label = np.array([r.label or 0 for r in regions])
    area = np.array([r.area for r in regions], dtype=float)
    centroid = np.array([r.centroid for r in regions], dtype=float).reshape(n, 3)

    body = _body(faces, occ)
    axis_xy, bottom = body.axis, body.bottom

    before = [_before_after(occ, a) for a in range(3)]
    sizes = np.array([len(r.faces) for r in regions])
    idx = np.concatenate([np.asarray(r.faces, dtype=np.int64) for r in regions])
    rid = np.repeat(np.arange(n), sizes)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    fdir = direction[rid]
    normal = NORMALS[fdir]
    centre = origin + pitch * idx + 0.5 * pitch * normal
    side = fdir < UP

    def mean(x: np.ndarray) -> np.ndarray:
        return np.add.reduceat(x.astype(float), starts) / sizes

    zc = centre[:, 2] - bottom
    z_min = np.minimum.reduceat(np.where(side, zc - 0.5 * pitch, zc), starts)
    z_max = np.maximum.reduceat(np.where(side, zc + 0.5 * pitch, zc), starts)
    offset = centre[:, :2] - axis_xy
    dist = np.linalg.norm(offset, axis=1)
    radial = mean(dist)
    away = offset / np.maximum(dist, 1e-9)[:, None]
    cos = np.where(side & (dist > 1e-9), np.einsum("ij,ij->i", away, normal[:, :2]), 0.0)
    outward = mean(cos)
    blocked, width_f, walled = _face_flags(idx, fdir, occ, before)
    exposed = 1.0 - mean(blocked)
    span = np.maximum.reduceat(idx, starts) - np.minimum.reduceat(idx, starts) + 1
    rect = np.prod(span, axis=1) // span[np.arange(n), direction // 2]
    fill = sizes / rect
    width = np.maximum.reduceat(width_f, starts)
    enclosed = mean(walled)
    layers = np.stack(
        [np.minimum.reduceat(idx[:, 2], starts), np.maximum.reduceat(idx[:, 2], starts)], axis=1
    )

    rise, rise_side, held = _rises(idx, fdir, rid, n, occ)
    mirror_x = _mirrors(direction, centroid, area, axis_xy, 0, pitch)
    mirror_y = _mirrors(direction, centroid, area, axis_xy, 1, pitch)
    return Descriptors(
        label=label,
        direction=direction,
        area=area,
        centroid=centroid,
        z_min=z_min,
        z_max=z_max,
        height=body.height,
        axis=axis_xy,
        radial=radial,
        outward=outward,
        width=width,
        fill=fill,
        enclosed=enclosed,
        exposed=exposed,
        rise=pitch * rise,
        rise_side=rise_side,
        held=pitch * held,
        mirror_x=mirror_x,
        mirror_y=mirror_y,
        layer_radius=body.layer_radius,
        layer_z=body.layer_z,
        layers=layers,
        extent=span,
        footprint=body.footprint,
        size=pitch * (body.occupied.max(axis=0) - body.occupied.min(axis=0) + 1),
        pitch=pitch,
    )


#: Share of a region's edge on one side that must rise for the side to count.
_RISE_SHARE = 0.4


def _rises(
    idx: np.ndarray, fdir: np.ndarray, rid: np.ndarray, n: int, occ: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per region: the rise (cubes) along its upward faces' edge on its highest side,
    that side's direction index (-1 for none), and the rise held on both of two
    opposite sides; see `Descriptors.rise` and `Descriptors.held`.

    For an upward face on the region's edge towards a horizontal side, the rise is
    how many layers above the face the highest cube of its own column or of the
    column beside it on that side stands (a back may be a frame of posts and a top
    rail, and may overhang the seat's edge). A side's rise is the
    ``1 - _RISE_SHARE`` quantile of its edge faces' rises (reached along at least
    that share of the edge)."""
    nx, ny, nz = occ.shape
    # Highest occupied layer at or above each cell of each column (-1 for none).
    layer = np.where(occ, np.arange(nz)[None, None, :], -1)
    highest = np.full((nx, ny, nz + 1), -1, dtype=np.int64)
    highest[:, :, :nz] = np.flip(np.maximum.accumulate(np.flip(layer, axis=2), axis=2), axis=2)
    up = np.flatnonzero(fdir == UP)
    f, owner_id = idx[up], rid[up]
    owner = -np.ones(occ.shape, dtype=np.int64)
    owner[f[:, 0], f[:, 1], f[:, 2]] = owner_id
    own = highest[f[:, 0], f[:, 1], f[:, 2] + 1]
    per_side = np.zeros((4, n))
    for dd in range(4):
        nb = f + NORMALS[dd].astype(np.int64)
        inside = (nb[:, 0] >= 0) & (nb[:, 0] < nx) & (nb[:, 1] >= 0) & (nb[:, 1] < ny)
        nb = np.where(inside[:, None], nb, 0)
        edge = ~inside | (owner[nb[:, 0], nb[:, 1], nb[:, 2]] != owner_id)
        beside = np.where(inside, highest[nb[:, 0], nb[:, 1], nb[:, 2] + 1], -1)
        rise = np.maximum(np.maximum(own, beside) - f[:, 2], 0)[edge]
        who = owner_id[edge]
        # Per region, the quantile of its edge's rises ("lower" interpolation).
        order = np.lexsort((rise, who))
        regions, start, count = np.unique(who[order], return_index=True, return_counts=True)
        pick = start + np.floor((count - 1) * (1 - _RISE_SHARE)).astype(np.int64)
        per_side[dd, regions] = rise[order][pick]
    best = per_side.max(axis=0)
    side = np.where(best > 0, per_side.argmax(axis=0), -1)
    held = np.maximum(per_side[0:2].min(axis=0), per_side[2:4].min(axis=0))
    return best, side, held


def _mirrors(
    direction: np.ndarray,
    centroid: np.ndarray,
    area: np.ndarray,
    axis_xy: np.ndarray,
    axis: int,
    pitch: float,
) -> np.ndarray:
    """Index of each region's mirror image across the vertical plane through the axis."""
    flipped = direction.copy()
    along = direction // 2 == axis
    flipped[along] = direction[along] ^ 1
    mirrored = centroid.copy()
    mirrored[:, axis] = 2 * axis_xy[axis] - centroid[:, axis]
    k = min(8, len(centroid))
    dist, near = cKDTree(centroid).query(mirrored, k=k, distance_upper_bound=0.75 * pitch)
    dist, near = dist.reshape(len(centroid), k), near.reshape(len(centroid), k)
    found = near < len(centroid)
    cand = np.where(found, near, 0)
    ok = (
        found
        & (direction[cand] == flipped[:, None])
        & (np.abs(area[cand] - area[:, None]) <= 0.25 * np.maximum(area[cand], area[:, None]))
    )
    first = np.where(ok, dist, np.inf).argmin(axis=1)
    best = cand[np.arange(len(centroid)), first]
    return np.where(ok.any(axis=1), best, -1)
