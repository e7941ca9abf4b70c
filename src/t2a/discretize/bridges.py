"""Edge-only contacts closed: cubes join by faces, so two meeting along an edge get a bridge.

Magnets join cubes face to face. Two cubes that touch only along an edge (a
diagonal step of a round or sloped surface, with both cells beside them empty)
hold nothing together, and a top-gripped cube cannot be slid under the one it
would hang from. `bridge_edges` occupies one of the two empty cells of every
such step:

- on a slope (the step rises from one layer to the next), the cell under the
  upper cube, so that it rests on something;
- within a layer, the cell with more occupied face neighbours, and on a tie the
  one nearer the layer's centre (inside a ring, not outside it).

Each pass is vectorized over the grid; passes repeat until no step is left
(a bridge can make a new one), at most ``max_passes`` times.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

__all__ = ["bridge_edges"]

_FACES = ndimage.generate_binary_structure(3, 1)
_FACES[1, 1, 1] = False


def _shift(a: np.ndarray, offset: tuple[int, ...]) -> np.ndarray:
    """``a`` moved by ``offset`` cells (out = a[i - offset]), zero-filled."""
    out = np.zeros_like(a)
    src = tuple(slice(max(-o, 0), a.shape[k] - max(o, 0)) for k, o in enumerate(offset))
    dst = tuple(slice(max(o, 0), a.shape[k] - max(-o, 0)) for k, o in enumerate(offset))
    out[dst] = a[src]
    return out


def _steps(occ: np.ndarray, u: tuple[int, int, int], v: tuple[int, int, int]) -> np.ndarray:
    """Cells ``c`` with ``c`` and ``c + u + v`` occupied and ``c + u``, ``c + v`` empty."""
    uv = tuple(a + b for a, b in zip(u, v))
    far = _shift(occ, tuple(-x for x in uv))  # occ[c + u + v]
    at_u = _shift(occ, tuple(-x for x in u))
    at_v = _shift(occ, tuple(-x for x in v))
    return occ & far & ~at_u & ~at_v


def bridge_edges(occupancy: np.ndarray, *, max_passes: int = 8) -> tuple[np.ndarray, int]:
    """The occupancy with every edge-only contact bridged, and the number of cubes added.

    Args:
        occupancy: (nx, ny, nz) bool grid, z up (layer 0 on the plate).
        max_passes: bound on the repeated passes.

    Returns:
        ``(occupancy, added)``: a new grid (the input is not changed).
    """
    occ = np.asarray(occupancy, dtype=bool).copy()
    added = 0
    for _ in range(max_passes):
        before = int(occ.sum())
        # slopes: a step between layers in the xz or yz plane; the cell under the upper cube
        for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)):
            up = (0, 0, 1)
            low = _steps(occ, d, up)  # c low, c + d + up high
            occ |= _shift(low, d)  # c + d: under the upper cube
        # within a layer: the bridge with more face neighbours, else the one nearer the centre
        neighbours = ndimage.convolve(occ.astype(np.int8), _FACES.astype(np.int8), mode="constant")
        layers = occ.any(axis=(0, 1))
        centre = np.zeros((occ.shape[2], 2))
        for k in np.flatnonzero(layers):
            centre[k] = np.argwhere(occ[:, :, k]).mean(axis=0)
        for u, v in (((1, 0, 0), (0, 1, 0)), ((1, 0, 0), (0, -1, 0))):
            cells = np.argwhere(_steps(occ, u, v))
            if not len(cells):
                continue
            a, b = cells + np.array(u), cells + np.array(v)
            score_a = neighbours[tuple(a.T)].astype(float)
            score_b = neighbours[tuple(b.T)].astype(float)
            mid = centre[cells[:, 2]]
            dist_a = np.hypot(a[:, 0] - mid[:, 0], a[:, 1] - mid[:, 1])
            dist_b = np.hypot(b[:, 0] - mid[:, 0], b[:, 1] - mid[:, 1])
            pick_a = (score_a > score_b) | ((score_a == score_b) & (dist_a <= dist_b))
            chosen = np.where(pick_a[:, None], a, b)
            occ[tuple(chosen.T)] = True
        grown = int(occ.sum()) - before
        added += grown
        if not grown:
            break
    return occ, added
