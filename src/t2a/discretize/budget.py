"""The cube budget of `t2a.voxelize`: an estimate before any grid exists, and advice that fits.

Voxelizing a mesh that is hundreds of cubes across takes seconds to minutes and
gigabytes before the count can be compared with the budget. So the count is
estimated first, from numbers that cost one pass over the triangles:

- the surface: a sheet crosses about ``area / pitch²`` cells, and most surfaces
  of real objects are the two sides of a wall one cube thick, so the surface
  term is ``area / (2 pitch²)``;
- the volume: a closed mesh (every edge shared by an even number of
  triangles, coincident corners merged) gets its inside filled, ``volume /
  pitch³`` more cells; an open mesh (polygon soup, a bowl without thickness)
  gets no volume term, since its inside is not filled;
- never more than the cells of its bounding box.

On the parametric objects the estimate is within about a third of the real
count. `voxelize` refuses early only when the estimate is over `MARGIN` times
the budget; in between it voxelizes and compares the real count.

The advice says how much smaller the object must be (cubes across, height) or,
at its size, how large a cube, found by scaling the same estimate (calibrated
to the real count when that is known) to `ADVICE` of the budget.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from t2a.discretize.convert import Triangles

__all__ = ["ADVICE", "MARGIN", "Estimate", "over_budget"]

#: `voxelize` refuses before making the grid when the estimate exceeds the budget this many times.
MARGIN = 3.0

#: The advice aims at this fraction of the budget: counts do not follow the estimate exactly.
ADVICE = 0.8


class Estimate:
    """The estimated cube count of a mesh at any scale, from its area, volume and box.

    Args:
        tris: the mesh's triangles (metres).
        pitch: the cube edge (metres).
    """

    def __init__(self, tris: Triangles, pitch: float) -> None:
        self.tris = tris
        self.pitch = float(pitch)
        self.extent = np.asarray(tris.hi - tris.lo, dtype=float)

    @cached_property
    def area(self) -> float:
        """Surface area (m²)."""
        cross = self.tris.cross
        return 0.5 * float(np.sqrt((cross * cross).sum(axis=0)).sum())

    @cached_property
    def volume(self) -> float:
        """Enclosed volume (m³) of a closed mesh, at most its box's; 0 for an open mesh."""
        if not _is_closed(self.tris):
            return 0.0
        signed = float((self.tris.corners[0] * self.tris.cross).sum()) / 6.0
        return min(abs(signed), float(np.prod(self.extent)))

    def cubes(self, scale: float = 1.0) -> float:
        """Estimated cubes when the object is scaled by ``scale`` (the pitch kept)."""
        p = self.pitch
        inside = self.volume * scale**3 / p**3 + self.area * scale**2 / (2 * p * p)
        return min(inside, self.box_cells(scale))

    def box_cells(self, scale: float = 1.0) -> float:
        """Cells of the bounding grid at ``scale``, as a float (so it cannot overflow)."""
        n = np.maximum(1.0, np.ceil(self.extent * scale / self.pitch - 1e-6))
        return float(np.prod(n))

    def fitting_scale(
        self, limit: float, *, count: float | None = None, box: bool = False
    ) -> float:
        """The largest scale (at most 1) at which the estimate stays within ``limit``.

        Args:
            limit: the budget (cubes, or grid cells with ``box``).
            count: the real count at scale 1, when known: the estimate is calibrated to it.
            box: bound the bounding grid's cells instead of the cubes.
        """
        measure = self.box_cells if box else self.cubes
        ratio = 1.0 if count is None or box else count / max(self.cubes(), 1e-300)
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = (lo + hi) / 2
            if measure(mid) * ratio <= limit:
                lo = mid
            else:
                hi = mid
        return lo


def over_budget(estimate: Estimate, scale: float) -> str:
    """Advice for an object that fits when scaled by ``scale``: smaller, or larger cubes.

    Phrased for both the API and `t2a run`, where ``--cubes`` sets the size in
    cubes (so a larger pitch alone makes the object larger too) and
    ``--height`` the size in metres.
    """
    p = estimate.pitch
    across = float(estimate.extent.max()) / p
    fit_across = max(1, math.floor(across * scale + 1e-9))
    tall = float(estimate.extent[2])
    fit_tall = _nice_down(tall * fit_across / across)
    fit_pitch = _nice_up(p * across / fit_across)
    return (
        f"it fits at about {fit_across} cubes across: make it smaller (--cubes {fit_across}, "
        f"or --height {fit_tall:g}; t2a.normalize(mesh, height={fit_tall:g})), or keep its "
        f"size ({tall:.3g} m tall) with a pitch of at least {fit_pitch:g} m "
        f"(--height {tall:.3g} --pitch {fit_pitch:g})"
    )


def _is_closed(tris: Triangles) -> bool:
    """True when every edge is shared by an even number of triangles (corners merged by
    position: an STL's unshared corners count as shared)."""
    corners = tris.corners + 0.0  # -0.0 and 0.0 are one position
    bits = np.ascontiguousarray(corners).view(np.uint64)  # (3 corners, 3 coords, m)
    with np.errstate(over="ignore"):
        key = (
            bits[:, 0] * np.uint64(0x9E3779B97F4A7C15)
            ^ bits[:, 1] * np.uint64(0xC2B2AE3D27D4EB4F)
            ^ bits[:, 2] * np.uint64(0x165667B19E3779F9)
        )  # (3, m): one hash per corner
        a = np.concatenate([key[0], key[1], key[2]])
        b = np.concatenate([key[1], key[2], key[0]])
        edge = np.minimum(a, b) * np.uint64(0xFF51AFD7ED558CCD) ^ np.maximum(a, b)
    _, counts = np.unique(edge, return_counts=True)
    return bool((counts % 2 == 0).all())


def _nice_up(value: float) -> float:
    """``value`` rounded up to two significant digits."""
    if value <= 0 or not math.isfinite(value):
        return value
    scale = 10.0 ** (1 - math.floor(math.log10(value)))
    return math.ceil(value * scale - 1e-9) / scale


def _nice_down(value: float) -> float:
    """``value`` rounded down to two significant digits."""
    if value <= 0 or not math.isfinite(value):
        return value
    scale = 10.0 ** (1 - math.floor(math.log10(value)))
    return math.floor(value * scale + 1e-9) / scale
