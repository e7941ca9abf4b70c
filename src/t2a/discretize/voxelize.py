"""`voxelize`: a mesh into structural cubes, one occupied grid cell per cube.

The occupancy rule (documented in ``docs/discretize.md``):

0. With a cube budget, the count is estimated from the mesh's area, volume
   and bounding box first (`t2a.discretize.budget`): a mesh far over the
   budget is refused before any grid is made, with a size or pitch that fits.
1. The grid is placed by `t2a.discretize.placement` (bottom layer on the
   mesh's lowest point, centred in x and y on the bounding box centre).
2. Every cell the surface passes through is occupied (dense vectorized surface
   sampling, `t2a.discretize.occupancy`): thin features stay at least one
   cube thick, open meshes work, and the result does not depend on the
   triangulation.
3. Closed interiors are filled (`scipy.ndimage.binary_fill_holes`): every
   empty cell that the occupied cells enclose becomes a cube; then edge-only
   contacts are bridged (`t2a.discretize.bridges`): cubes join by their faces.
4. Loose islands are dropped, joined or kept (`t2a.discretize.islands`),
   with a `t2a.T2AWarning` saying how many cubes they held.
5. The grid is cropped to the occupied cells (keeping layer 0).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from scipy import ndimage

from t2a.discretize.bridges import bridge_edges
from t2a.discretize.budget import ADVICE, MARGIN, Estimate, over_budget
from t2a.discretize.convert import as_mesh, triangles
from t2a.discretize.islands import IslandMode, resolve_islands
from t2a.discretize.occupancy import surface_cells
from t2a.discretize.placement import TOLERANCE, place_grid
from t2a.errors import DiscretizationError, T2AWarning
from t2a.models import Mesh, VoxelGrid

__all__ = ["DEFAULT_MAX_CUBES", "MAX_GRID_CELLS", "voxelize"]

#: Default cube budget of `voxelize`.
DEFAULT_MAX_CUBES = 100_000

#: Largest bounding grid `voxelize` will allocate (cells), whatever the budget.
MAX_GRID_CELLS = 1 << 27

_ISLAND_MODES = ("drop", "join", "keep")


def voxelize(
    mesh: Mesh | Any,
    pitch: float,
    *,
    max_cubes: int | None = DEFAULT_MAX_CUBES,
    islands: IslandMode = "drop",
    fill: bool = True,
    bridge: bool = True,
) -> VoxelGrid:
    """Turn a mesh into structural cubes of edge ``pitch``.

    The mesh is used as given, in the build frame (metres, z up): call
    `t2a.normalize` first so that it stands on z = 0, centred on the origin.

    Args:
        mesh: a `t2a.Mesh` with ``up="+z"`` and ``units="m"``, or a
            `trimesh.Trimesh` / `trimesh.Scene` (taken as z-up metres).
        pitch: cube edge, metres.
        max_cubes: the cube budget; None for no budget.
        islands: what to do with cubes not face-connected to the structure
            standing on the ground: ``"drop"`` them (default), ``"join"`` them
            with bridges of cubes, or ``"keep"`` them.
        fill: fill closed interiors (default True); False keeps only the cells
            the surface passes through.
        bridge: close edge-only contacts (default True): two cubes that touch
            only along an edge get a cube between them (`t2a.discretize.bridges`),
            since magnets join faces; False keeps the surface cells as they are.

    Returns:
        A `VoxelGrid` whose cell (0, 0, 0) rests on the mesh's lowest point,
        with per-cell part names when the mesh has part names.

    Raises:
        MeshError: empty mesh, all faces degenerate, non-finite vertices.
        DiscretizationError: bad pitch or options, a mesh not in the build
            frame, a pitch larger than the object in every dimension, no cube,
            or more cubes than ``max_cubes`` (refused before the grid is made when
            the estimate is far over; the message says what size or pitch fits).
    """
    m = as_mesh(mesh)
    pitch = _check_pitch(pitch)
    if islands not in _ISLAND_MODES:
        raise DiscretizationError(
            f"islands must be one of {', '.join(map(repr, _ISLAND_MODES))}, got {islands!r}"
        )
    if max_cubes is not None and (not isinstance(max_cubes, int) or max_cubes < 1):
        raise DiscretizationError(
            f"max_cubes must be a positive integer or None, got {max_cubes!r}"
        )
    if m.up != "+z" or m.units != "m":
        raise DiscretizationError(
            f"the mesh is {m.up}-up in {m.units}; voxelize works in the build frame "
            "(z up, metres): call t2a.normalize(mesh) first"
        )
    tris = triangles(m)
    lo, hi = tris.lo, tris.hi
    extent = hi - lo
    if (extent < pitch * (1 - TOLERANCE)).all():
        raise DiscretizationError(
            f"the pitch {pitch:g} m is larger than the object "
            f"({extent[0]:.3g} × {extent[1]:.3g} × {extent[2]:.3g} m) in every dimension; "
            f"use a pitch of at most {extent.max():.3g} m, or scale the mesh up "
            "(t2a.normalize(mesh, height=...))"
        )
    estimate = Estimate(tris, pitch)
    across = float(extent.max()) / pitch
    size = f"{across:.0f} cubes across, {extent[0]:.3g} × {extent[1]:.3g} × {extent[2]:.3g} m"
    _refuse_early(estimate, max_cubes, size)
    placement = place_grid(lo, hi, pitch)

    face_part = None if m.face_part is None else m.face_part[tris.keep]
    n_parts = len(m.part_names) if face_part is not None and (face_part >= 0).any() else 0
    surface = surface_cells(tris, face_part, n_parts, placement)
    occupancy = surface.occupied.reshape(placement.shape)
    if fill:
        occupancy = ndimage.binary_fill_holes(occupancy)
    if bridge:
        occupancy, _ = bridge_edges(occupancy)
    if not occupancy.any():
        raise DiscretizationError(
            "the mesh yields no cube at this pitch; use a smaller pitch or check the mesh"
        )
    occupancy, report = resolve_islands(occupancy, islands)
    if report.islands:
        warnings.warn(report.message(), T2AWarning, stacklevel=2)

    count = int(occupancy.sum())
    if max_cubes is not None and count > max_cubes:
        scale = estimate.fitting_scale(ADVICE * max_cubes, count=count)
        raise DiscretizationError(
            f"the mesh becomes {count} cubes at a pitch of {pitch:g} m ({size}), over the "
            f"budget of {max_cubes}; {over_budget(estimate, scale)}; or raise max_cubes"
        )

    voxel_part = None
    part_names: tuple[str, ...] = ()
    if surface.part is not None and n_parts:
        voxel_part = _spread_parts(surface.part.reshape(placement.shape), occupancy)
        part_names = m.part_names

    lo_idx, hi_idx = _occupied_box(occupancy)
    crop = tuple(slice(a, b) for a, b in zip(lo_idx, hi_idx))
    occupancy = occupancy[crop]
    if voxel_part is not None:
        voxel_part = voxel_part[crop]
    origin = placement.origin + pitch * np.asarray(lo_idx, dtype=float)
    return VoxelGrid(
        occupancy=occupancy,
        origin=origin,
        pitch=pitch,
        part_names=part_names,
        voxel_part=voxel_part,
    )


def _check_pitch(pitch: Any) -> float:
    try:
        value = float(pitch)
    except (TypeError, ValueError):
        raise DiscretizationError(f"pitch must be a length in metres, got {pitch!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise DiscretizationError(
            f"pitch must be a positive finite length in metres (the cube edge), got {pitch!r}"
        )
    return value


def _refuse_early(estimate: Estimate, max_cubes: int | None, size: str) -> None:
    """Refuse, before any grid is made, a mesh far over the budget or the grid limit."""
    pitch = estimate.pitch
    if max_cubes is not None:
        limit = MARGIN * max_cubes
        if estimate.box_cells() > limit and estimate.cubes() > limit:
            fit = over_budget(estimate, estimate.fitting_scale(ADVICE * max_cubes))
            raise DiscretizationError(
                f"the mesh would become about {_round2(estimate.cubes()):,.0f} cubes at a "
                f"pitch of {pitch:g} m ({size}), far over the budget of {max_cubes}; {fit}; "
                f"or raise max_cubes"
            )
    if estimate.box_cells() > MAX_GRID_CELLS:
        fit = over_budget(estimate, estimate.fitting_scale(MAX_GRID_CELLS, box=True))
        raise DiscretizationError(
            f"a pitch of {pitch:g} m needs a grid of about {_round2(estimate.box_cells()):.3g} "
            f"cells for this object ({size}), more than the {MAX_GRID_CELLS} t2a allocates; {fit}"
        )


def _spread_parts(part: np.ndarray, occupancy: np.ndarray) -> np.ndarray:
    """Per-cell parts: sampled cells keep theirs, others take their nearest named cell's."""
    out = np.where(occupancy, part, -1).astype(np.int16)
    named = out >= 0
    missing = occupancy & ~named
    if named.any() and missing.any():
        nearest = ndimage.distance_transform_edt(
            ~named, return_distances=False, return_indices=True
        )
        where = np.nonzero(missing)
        out[where] = out[tuple(n[where] for n in nearest)]
    return out


def _occupied_box(occupancy: np.ndarray) -> tuple[list[int], list[int]]:
    """Lower (inclusive) and upper (exclusive) cell index of the occupied cells; z from 0."""
    lo, hi = [], []
    for axis in range(3):
        other = tuple(a for a in range(3) if a != axis)
        used = np.flatnonzero(occupancy.any(axis=other))
        lo.append(int(used[0]) if axis < 2 else 0)
        hi.append(int(used[-1]) + 1)
    return lo, hi


def _round2(value: float) -> float:
    """``value`` rounded to two significant digits (for "about" counts)."""
    if value <= 0 or not math.isfinite(value):
        return value
    return float(f"{value:.2g}")
