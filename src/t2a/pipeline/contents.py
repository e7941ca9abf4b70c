"""A vessel's contents: its inner volume, and the forces of what fills it.

`inner_volume` finds the empty cells of a `t2a.VoxelGrid` that hold contents;
`contents_loads` turns them into point `t2a.Load` s: the hydrostatic pressure
``density * g * depth`` on every cube face around the contents, at the face's
centre (metres, build frame), pushing out of the contents. The vertical
forces sum to the contents' weight exactly, the horizontal ones to zero; each
face's force acts at its centre rather than at its centre of pressure (a
sixth of a cube lower at most), which moves the moments by a few percent.
"""

from __future__ import annotations

import numpy as np

from t2a.models import VoxelGrid
from t2a.models.loads import Load

__all__ = ["contents_loads", "inner_volume"]

_NAMES = {0: "contents against a wall", 1: "contents under a ceiling", -1: "contents on the floor"}


def inner_volume(occupancy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The empty cells a vessel holds contents in, and the contents' level over each.

    A cell holds contents when, in its layer, it is walled in on every side
    (not 4-connected through empty cells to outside the grid) and every cell
    of its walled-in patch stands on a cube or on contents. The contents of
    each connected volume fill it up to its lowest open top (or to its ceiling).

    Args:
        occupancy: (nx, ny, nz) cubes of a `t2a.VoxelGrid`, indexed x, y, z.

    Returns:
        ``(cavity, level)``: (nx, ny, nz) bool, the cells of contents; and float,
        the contents' surface over each of them on the grid's z index (cell k
        spans k - 0.5 to k + 0.5), NaN elsewhere.
    """
    from scipy import ndimage

    occ = np.asarray(occupancy, bool)
    cavity = np.zeros_like(occ)
    for k in range(occ.shape[2]):
        patches, _ = ndimage.label(np.pad(~occ[:, :, k], 1, constant_values=True))
        inner = (patches != patches[0, 0])[1:-1, 1:-1] & ~occ[:, :, k]
        below = occ[:, :, k - 1] | cavity[:, :, k - 1] if k else np.zeros_like(inner)
        held = patches[1:-1, 1:-1]
        cavity[:, :, k] = inner & ~np.isin(held, held[inner & ~below])  # no patch leaks
    level = np.full(occ.shape, np.nan)
    volumes, count = ndimage.label(cavity)
    above = np.concatenate([occ[:, :, 1:] | cavity[:, :, 1:], np.zeros_like(occ[:, :, :1])], 2)
    z = np.broadcast_to(np.arange(occ.shape[2]), occ.shape)
    for v in range(1, count + 1):
        cells = volumes == v
        open_top = cells & ~above
        top = (z[open_top].min() if open_top.any() else z[cells].max()) + 0.5
        cavity[cells & (z + 0.5 > top)] = False  # what would spill over the lowest open top
        level[cells & (z + 0.5 <= top)] = top
    return cavity, level


def contents_loads(
    grid: VoxelGrid, density: float, *, wall_pressure: bool = True, gravity: float | None = None
) -> tuple[Load, ...]:
    """Point loads of the contents filling ``grid``'s inner volume (`inner_volume`).

    Args:
        grid: the structural cubes (build frame before any placement, metres).
        density: of the contents, kg/m³.
        wall_pressure: the pressure on every face around the contents; False:
            only the floor, each floor face carrying the column of contents above it.
        gravity: m/s²; None: `t2a.assembly.stability.GRAVITY`, as `t2a.check_stability`
            weighs the structure.

    Returns:
        One `t2a.Load` per cube face touching the contents, at the face's centre,
        in newtons; none when the grid holds no contents.
    """
    from t2a.assembly.stability import GRAVITY

    occ, p = np.asarray(grid.occupancy, bool), grid.pitch
    cavity, level = inner_volume(occ)
    cell_weight = density * (GRAVITY if gravity is None else gravity) * p**3  # N per cell
    cells = np.argwhere(cavity)
    loads: list[Load] = []
    for e in (*np.eye(3, dtype=int), *-np.eye(3, dtype=int)):
        if not wall_pressure and e[2] != -1:
            continue
        n = cells + e
        inside = np.all((n >= 0) & (n < occ.shape), axis=1)
        touching = np.zeros(len(cells), bool)
        touching[inside] = occ[tuple(n[inside].T)]
        for c in cells[touching]:
            if wall_pressure:  # depth of the face's centre, in cells
                force = cell_weight * (level[tuple(c)] - (c[2] + 0.5 * e[2]))
            else:
                col = cavity[c[0], c[1], c[2] :]
                force = cell_weight * (len(col) if col.all() else int(np.argmin(col)))
            if force > 0:
                x, y, z = (float(v) for v in grid.origin + p * (c + 0.5 * e))
                fx, fy, fz = (float(v) for v in force * e)
                loads.append(Load(force=(fx, fy, fz), at=(x, y, z), name=_NAMES[int(e[2])]))
    return tuple(loads)
