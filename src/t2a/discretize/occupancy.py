"""Surface occupancy: which grid cells the mesh surface passes through, and their parts.

A cell is occupied when a surface sample (see `t2a.discretize.sampling`) falls
inside it. Samples are at most a third of the pitch apart, so any piece of
surface that crosses a cell over more than about 0.4 pitch marks it, and a
sheet of any thickness (a 1 cm tabletop, a lampshade shell) marks at least one
layer.

Faces that lie exactly on a grid plane (a box whose sides are whole multiples
of the pitch) touch two cells, one on each side. Such a face marks no new cell
when either side is already occupied by other samples. Otherwise, with both
sides of every such face and all other marked cells taken as walls, it goes

1. away from the side that touches the outside (the empty cells connected to
   the exterior of the grid) through a face no on-plane face lies on, when
   only one side does (a cell next to the outside across an on-plane face is
   walled off from it, not open to it). A side that has lost every pair it
   was in is then known to be empty and stops being a wall, so the outside
   reaches further in (down a tunnel) in the next round;
2. else to the side its triangles' normals point away from (one vote per
   triangle, whatever its number of samples);
3. else (a double-sided sheet: no vote) to the side whose next cell along the
   axis is marked while the other's is not, and failing that the lower side.

Every decision is taken once per pair of cells, so a double-sided sheet is not
made two cells thick, and the winding matters only when the shape cannot
tell.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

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
        walls = occupied.copy()
        walls[p_low[free]] = True
        walls[p_high[free]] = True
        done, by_outside = _decide_by_outside(
            walls, occupied, p_low, p_high, p_axis, free, tuple(shape)
        )
        pick_high |= by_outside
        rest = free & ~done
        # 2. the winding of the triangles (one vote per triangle)
        pick_high |= rest & (vote < 0)
        # 3. a double-sided sheet (no vote): the side whose next cell along the
        #    axis is marked while the other's is not (the solid side of a slab)
        tie = rest & (vote == 0)
        if tie.any():
            coord_low = (p_low // p_step) % shape[p_axis]
            has_low = coord_low > 0
            has_high = coord_low + 1 < shape[p_axis] - 1
            beyond_low = np.zeros(len(pairs), dtype=bool)
            beyond_high = np.zeros(len(pairs), dtype=bool)
            beyond_low[has_low] = walls[(p_low - p_step)[has_low]]
            beyond_high[has_high] = walls[(p_high + p_step)[has_high]]
            pick_high |= tie & beyond_high & ~beyond_low
    chosen_pair = np.where(pick_high, p_high, p_low)
    occupied[chosen_pair] = True
    return chosen_pair[inverse]


#: Most rounds of `_decide_by_outside` (each one labels the grid once).
OUTSIDE_ROUNDS = 8


def _decide_by_outside(
    walls: np.ndarray,
    occupied: np.ndarray,
    p_low: np.ndarray,
    p_high: np.ndarray,
    p_axis: np.ndarray,
    free: np.ndarray,
    shape: tuple[int, ...],
) -> tuple[np.ndarray, np.ndarray]:
    """Decide free pairs by which side touches the outside; returns (decided, pick high).

    A side touches the outside when, across a face that no pair's on-plane
    face lies on, its neighbour is outside the grid or an empty cell connected
    to the grid's exterior, with every marked cell and both sides of every
    undecided pair taken as walls. (A cell next to the outside across an
    on-plane face is on the far side of the surface from it: that contact says
    nothing about its other pairs.) A pair where exactly one side touches it
    goes to the other side. A cell that has lost every pair it was in is then
    known to be empty: it stops being a wall, which lets the outside reach
    further in (down a tunnel) in the next round.

    Args:
        walls: flat bool grid of the cells taken as walls (updated in place).
        occupied: flat occupancy from the off-plane samples.
        p_low, p_high: flat cells on the low and high side of each pair.
        p_axis: axis of each pair's plane.
        free: pairs still to decide.
        shape: grid shape.
    """
    covered = np.zeros((3, len(walls)), dtype=bool)
    covered[p_axis, p_low] = True
    open_faces = [
        np.pad(~covered[axis].reshape(shape), 1, constant_values=True) for axis in range(3)
    ]
    done = np.zeros(len(p_low), dtype=bool)
    pick_high = np.zeros(len(p_low), dtype=bool)
    for _ in range(OUTSIDE_ROUNDS):
        outer = _touches_outside(walls.reshape(shape), open_faces).ravel()
        out_low, out_high = outer[p_low], outer[p_high]
        open_pair = free & ~done
        new_high = open_pair & out_low & ~out_high
        new_low = open_pair & out_high & ~out_low
        if not (new_high | new_low).any():
            break
        done |= new_high | new_low
        pick_high |= new_high
        kept = np.zeros(len(walls), dtype=bool)
        pending = free & ~done
        kept[p_low[pending]] = True
        kept[p_high[pending]] = True
        kept[p_high[done & pick_high]] = True
        kept[p_low[done & ~pick_high]] = True
        walls &= occupied | kept
    return done, pick_high


def _touches_outside(walls: np.ndarray, open_faces: list[np.ndarray]) -> np.ndarray:
    """Bool grid: cells with a face-neighbour outside the grid or in the outside region.

    The outside region is the set of cells not in ``walls`` connected through
    shared faces to the exterior of the grid. Only open faces count:
    ``open_faces[axis]``, padded by one cell on every side like the labelled
    grid, is True at a cell whose face towards its +``axis`` neighbour has no
    on-plane face on it.
    """
    free = np.pad(~walls, 1, constant_values=True)
    labels, _ = ndimage.label(free, structure=ndimage.generate_binary_structure(3, 1))
    outside = labels == labels[0, 0, 0]
    inner = (slice(1, -1),) * 3
    touch = np.zeros(walls.shape, dtype=bool)
    for axis in range(3):
        for step in (-1, 1):
            index = list(inner)
            index[axis] = slice(1 + step, outside.shape[axis] - 1 + step)
            neighbour = tuple(index)
            # the face between a cell and its neighbour is stored at the lower of the two
            face = inner if step == 1 else neighbour
            touch |= outside[neighbour] & open_faces[axis][face]
    return touch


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
