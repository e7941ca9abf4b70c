"""Surface occupancy: which grid cells the mesh surface passes through, and their parts.

A cell is occupied when a surface sample (see `t2a.discretize.sampling`) falls
inside it; samples are at most a third of the pitch apart, so any piece of surface
that crosses a cell over more than about 0.4 pitch marks it, and a
sheet of any thickness (a 1 cm tabletop, a lampshade shell) marks at least one
layer.

Faces that lie exactly on a grid plane (a box whose sides are whole multiples
of the pitch) touch two cells, one on each side. Such a face marks no new cell
when either side is already occupied by other samples; otherwise it goes to the
side whose far neighbour along the face normal is marked by the surface while
the other side's is not (the solid side of a slab), and, when that does not
decide, to the side its triangles' normals point away from (their summed sign;
the lower side on a tie). Every such decision is taken once per pair of cells,
so a double-sided sheet is not made two cells thick.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.discretize.convert import Triangles
from t2a.discretize.placement import TOLERANCE, GridPlacement
from t2a.discretize.sampling import sample_surface

__all__ = ["SurfaceCells", "surface_cells"]

#: Sample spacing as a fraction of the pitch.
SPACING = 1 / 3


@dataclass(frozen=True)
class SurfaceCells:
    """Result of `surface_cells`.

    Attributes:
        occupied: flat (C-order) bool array over the grid's cells.
        part: flat int16 array, index into the mesh's part names of the part
            with most samples in the cell, -1 where no named sample fell.
        samples: number of surface samples taken.
    """

    occupied: np.ndarray
    part: np.ndarray | None
    samples: int


def surface_cells(
    tris: Triangles,
    face_part: np.ndarray | None,
    n_parts: int,
    placement: GridPlacement,
    *,
    spacing: float = SPACING,
) -> SurfaceCells:
    """Mark the cells of ``placement`` that the triangles ``tri`` pass through.

    Args:
        tris: the triangles (metres, build frame).
        face_part: (m,) part index of each triangle (-1 for none), or None.
        n_parts: number of part names.
        placement: the grid.
        spacing: sample spacing as a fraction of the pitch.
    """
    pitch = placement.pitch
    lower = placement.lower
    shape = np.array(placement.shape)
    strides = np.array([shape[1] * shape[2], shape[2], 1], dtype=np.int64)
    ncells = placement.cells

    # Triangles lying in an interior grid plane: their axis (or -1), plane index, normal sign.
    m = len(tris)
    plane_axis = np.full(m, -1, dtype=np.int64)
    plane_index = np.zeros(m, dtype=np.int64)
    normal_sign = np.zeros(m, dtype=np.int64)
    cross = np.abs(tris.cross)
    total = cross.sum(axis=0)
    for axis in range(3):
        flat = np.flatnonzero(cross[axis] >= (1 - 1e-9) * total)
        if len(flat) == 0:
            continue
        ta = (tris.corners[:, axis, flat] - lower[axis]) / pitch
        k = np.rint(ta[0])
        on = (np.abs(ta - k) < TOLERANCE).all(axis=0) & (k > 0) & (k < shape[axis])
        rows = flat[on]
        plane_axis[rows] = axis
        plane_index[rows] = k[on].astype(np.int64)
        normal_sign[rows] = np.sign(tris.cross[axis, rows]).astype(np.int64)
    any_on_plane = bool((plane_axis >= 0).any())

    occupied = np.zeros(ncells, dtype=bool)
    with_parts = face_part is not None and n_parts > 0
    flat_chunks: list[np.ndarray] = []
    part_chunks: list[np.ndarray] = []
    amb_high: list[np.ndarray] = []
    amb_axis: list[np.ndarray] = []
    amb_owner: list[np.ndarray] = []
    count = 0
    scale = 1.0 / pitch
    top = shape - 1
    for pts, chunk_owner in sample_surface(tris.corners, spacing * pitch):
        owner = np.arange(m) if chunk_owner is None else chunk_owner
        count += pts.shape[1]
        idx = np.empty(pts.shape, dtype=np.int64)
        for axis in range(3):
            cell = (pts[axis] - lower[axis]) * scale
            np.clip(cell, 0, top[axis], out=cell)
            idx[axis] = cell  # truncation == floor for values >= 0
        if any_on_plane:
            sample_axis = plane_axis[owner]
            amb = sample_axis >= 0
            if amb.any():
                rows = np.flatnonzero(amb)
                idx[sample_axis[rows], rows] = plane_index[owner[rows]]
                amb_high.append(_flat(idx[:, rows], strides))
                amb_axis.append(sample_axis[rows])
                amb_owner.append(owner[rows])
                keep = ~amb
                idx, owner = idx[:, keep], owner[keep]
        flat = _flat(idx, strides)
        occupied[flat] = True
        if with_parts:
            flat_chunks.append(flat)
            part_chunks.append(owner)

    if amb_high:
        on_owner = np.concatenate(amb_owner)
        chosen = _resolve_plane_faces(
            occupied,
            np.concatenate(amb_high),
            np.concatenate(amb_axis),
            on_owner,
            normal_sign,
            shape,
            strides,
        )
        if with_parts:
            flat_chunks.append(chosen)
            part_chunks.append(on_owner)

    part = None
    if with_parts:
        assert face_part is not None
        flat = np.concatenate(flat_chunks) if flat_chunks else np.zeros(0, np.int64)
        owner_all = np.concatenate(part_chunks) if part_chunks else np.zeros(0, np.int64)
        part = _majority_part(occupied, flat, face_part[owner_all], n_parts)
    return SurfaceCells(occupied=occupied, part=part, samples=count)


def _resolve_plane_faces(
    occupied: np.ndarray,
    high: np.ndarray,
    axis: np.ndarray,
    owner: np.ndarray,
    sign_of: np.ndarray,
    shape: np.ndarray,
    strides: np.ndarray,
) -> np.ndarray:
    """Decide the side of each on-plane sample (see the module docstring); marks ``occupied``.

    Args:
        occupied: flat occupancy from the other samples (updated in place).
        high: flat cell on the high side of each on-plane sample.
        axis: axis of each sample's plane.
        owner: triangle of each sample.
        sign_of: per triangle, the sign of its normal along its plane's axis.
        shape: grid shape.
        strides: C-order strides of the flat index.

    Returns:
        The flat cell each sample went to.
    """
    step = strides[axis]
    low = high - step
    key = low * 3 + axis
    pairs, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    p_low = low[first]
    p_axis = axis[first]
    p_step = strides[p_axis]
    p_high = p_low + p_step
    # one vote per triangle and pair, whatever its number of samples there
    base = int(owner.max()) + 1
    votes = np.unique(inverse.astype(np.int64) * base + owner)
    vote = np.bincount(votes // base, weights=sign_of[votes % base], minlength=len(pairs))

    low_taken = occupied[p_low]
    high_taken = occupied[p_high]
    decided = low_taken | high_taken
    pick_high = ~low_taken & high_taken

    free = ~decided
    if free.any():
        marked = occupied.copy()
        marked[p_low[free]] = True
        marked[p_high[free]] = True
        coord_low = (p_low // p_step) % shape[p_axis]
        coord_high = coord_low + 1
        has_beyond_low = coord_low > 0
        has_beyond_high = coord_high < shape[p_axis] - 1
        beyond_low = np.zeros(len(pairs), dtype=bool)
        beyond_high = np.zeros(len(pairs), dtype=bool)
        beyond_low[has_beyond_low] = marked[(p_low - p_step)[has_beyond_low]]
        beyond_high[has_beyond_high] = marked[(p_high + p_step)[has_beyond_high]]
        geometric_high = beyond_high & ~beyond_low
        geometric_low = beyond_low & ~beyond_high
        winding_high = ~geometric_low & ~geometric_high & (vote < 0)
        pick_high = pick_high | (free & (geometric_high | winding_high))
    chosen_pair = np.where(pick_high, p_high, p_low)
    occupied[chosen_pair] = True
    return chosen_pair[inverse]


def _majority_part(
    occupied: np.ndarray, flat: np.ndarray, part: np.ndarray, n_parts: int
) -> np.ndarray:
    """Per cell, the part index with most samples (ties: the lower index); -1 where none."""
    out = np.full(occupied.shape, -1, dtype=np.int16)
    named = part >= 0
    flat, part = flat[named], part[named].astype(np.int64)
    if len(flat) == 0:
        return out
    cells = np.flatnonzero(occupied)
    compact = np.searchsorted(cells, flat)
    counts = np.bincount(compact * n_parts + part, minlength=len(cells) * n_parts)
    counts = counts.reshape(len(cells), n_parts)
    best = counts.argmax(axis=1)
    has = counts[np.arange(len(cells)), best] > 0
    out[cells[has]] = best[has].astype(np.int16)
    return out


def _flat(idx: np.ndarray, strides: np.ndarray) -> np.ndarray:
    """C-order flat index of (3, k) cell indices."""
    return idx[0] * strides[0] + idx[1] * strides[1] + idx[2] * strides[2]
