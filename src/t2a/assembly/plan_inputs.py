"""The checked inputs of a plan: its library, its faces and the faces that get panels.

`plan_context` validates the component library against the grid, checks that
the labeled faces belong to the grid and collects every face the assignment
covers, for `t2a.assembly.sequence`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from t2a.assembly.corridor import World
from t2a.errors import AssignmentError, PlanError
from t2a.models import (
    DIRECTIONS,
    NORMALS,
    Assignment,
    Cell,
    ComponentLibrary,
    LabeledFaces,
    VoxelGrid,
)

__all__ = ["PlanContext", "plan_context"]

_STEP = NORMALS.astype(np.int64)


def _library(grid: VoxelGrid, library: ComponentLibrary | Mapping[str, Any] | None) -> Any:
    pitch = float(grid.pitch)
    if library is None:
        thickness = min(ComponentLibrary().panel_thickness, pitch / 10)
        return ComponentLibrary(
            cube_edge=pitch, panel_size=(pitch, pitch), panel_thickness=thickness
        )
    data = library.model_dump() if isinstance(library, ComponentLibrary) else dict(library)
    try:
        lib = ComponentLibrary.model_validate(data)
    except ValidationError as exc:
        raise PlanError(
            f"the component library is invalid: {exc.errors()[0]['loc']}: "
            f"{exc.errors()[0]['msg']}. Give positive sizes in metres, masses in kg "
            f"and forces in N."
        ) from exc
    if not math.isclose(lib.cube_edge, pitch, rel_tol=1e-6):
        raise PlanError(
            f"the library's cube_edge is {lib.cube_edge} m but the grid's pitch is {pitch} m; "
            f"voxelize with pitch={lib.cube_edge} or pass a library with cube_edge={pitch}"
        )
    if max(lib.panel_size) > pitch * (1 + 1e-6):
        raise PlanError(
            f"panels of {lib.panel_size} m are larger than the {pitch} m voxel face they "
            f"cover and would overlap their neighbours; use panel_size <= cube_edge"
        )
    return lib


def _check_faces(grid: VoxelGrid, faces: LabeledFaces) -> None:
    if tuple(faces.grid_shape) != grid.shape:
        raise PlanError(
            f"the labeled faces belong to a grid of shape {tuple(faces.grid_shape)}, "
            f"not this grid of shape {grid.shape}; label the faces of this grid again"
        )
    if not math.isclose(faces.pitch, grid.pitch, rel_tol=1e-6) or not np.allclose(
        faces.origin, grid.origin, atol=1e-6 * grid.pitch
    ):
        raise PlanError(
            "the labeled faces have another pitch or origin than the grid; "
            "label the faces of this grid again"
        )


def _panel_faces(
    grid: VoxelGrid, faces: LabeledFaces, assignment: Assignment
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Voxel, direction index and label of every face the assignment covers."""
    if assignment.component != "panel":
        raise AssignmentError(
            f"plan_assembly places panels; this assignment is for {assignment.component!r}. "
            f"Assign component='panel'."
        )
    valid = faces.labels
    unknown = sorted(set(assignment.labels) - set(valid))
    if unknown:
        raise AssignmentError(
            f"label(s) {unknown} are not among the labeled faces; valid labels are {valid}"
        )
    cells: list[np.ndarray] = []
    dirs: list[np.ndarray] = []
    labels: list[np.ndarray] = []
    for label in assignment.labels:
        region = faces.region(label)
        cells.append(np.asarray(region.faces, dtype=np.int64))
        d = DIRECTIONS.index(region.direction)
        dirs.append(np.full(len(region.faces), d, dtype=np.int64))
        labels.append(np.full(len(region.faces), label, dtype=np.int64))
    if not cells:
        empty = np.zeros((0, 3), np.int64)
        return empty, np.zeros(0, np.int64), np.zeros(0, np.int64)
    cell = np.concatenate(cells)
    direction = np.concatenate(dirs)
    label_of = np.concatenate(labels)
    # one panel per face even if two regions list it
    keys = np.column_stack([cell, direction])
    _, first = np.unique(keys, axis=0, return_index=True)
    first.sort()
    cell, direction, label_of = cell[first], direction[first], label_of[first]
    occ = grid.occupancy
    shape = np.array(grid.shape)
    inside = ((cell >= 0) & (cell < shape)).all(axis=1)
    front = cell + _STEP[direction]
    ok = inside.copy()
    ok[inside] = occ[tuple(cell[inside].T)]
    front_in = ((front >= 0) & (front < shape)).all(axis=1)
    covered = np.zeros(len(cell), bool)
    sel = ok & front_in
    covered[sel] = occ[tuple(front[sel].T)]
    bad = ~ok | covered
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise PlanError(
            f"label {int(label_of[i])} lists face {DIRECTIONS[direction[i]]} of voxel "
            f"{tuple(int(v) for v in cell[i])}, which is not an exterior face of this grid; "
            f"label the faces of this grid again"
        )
    return cell, direction, label_of


@dataclass
class PlanContext:
    """The checked inputs of one plan and the panel faces of its assignment."""

    grid: VoxelGrid
    library: ComponentLibrary
    cell: Cell
    plate_layer: int
    z_shift: float
    panel_cells: np.ndarray
    panel_dirs: np.ndarray
    panel_labels: np.ndarray

    def world(self, cells: np.ndarray) -> World:
        """The corridor world of ``cells`` (placed cubes) and this plan's panels."""
        return World(
            cells,
            self.panel_cells,
            self.panel_dirs,
            plate_layer=self.plate_layer,
            pitch=float(self.grid.pitch),
            thickness=float(self.library.panel_thickness),
            panel_width=max(self.library.panel_size),
        )


def plan_context(
    grid: VoxelGrid,
    faces: LabeledFaces,
    assignment: Assignment,
    cell: Cell | None,
    library: ComponentLibrary | Mapping[str, Any] | None,
) -> PlanContext:
    """Check the grid, library and faces; collect the faces the assignment covers.

    Raises:
        PlanError: an empty grid, a library that does not fit it, faces of another grid.
        AssignmentError: an assignment that is not for panels, or unknown labels.
    """
    if grid.count == 0:
        raise PlanError(
            "the voxel grid has no occupied cell, so there is nothing to build; "
            "voxelize a non-empty mesh or use a smaller pitch"
        )
    lib = _library(grid, library)
    _check_faces(grid, faces)
    pcells, pdirs, plabels = _panel_faces(grid, faces, assignment)
    ks = np.flatnonzero(grid.occupancy.any(axis=(0, 1)))
    plate_layer = int(ks[0])
    bottom = grid.origin[2] + grid.pitch * (plate_layer - 0.5)
    return PlanContext(
        grid=grid,
        library=lib,
        cell=cell if cell is not None else Cell(),
        plate_layer=plate_layer,
        z_shift=-float(bottom),
        panel_cells=pcells,
        panel_dirs=pdirs,
        panel_labels=plabels,
    )
