"""`plan_assembly`: cubes and panels in a supported, bottom-to-top build order.

The order follows the paper's rule (bottom to top, physically connected
components consecutively) and makes it checkable:

1. **Cubes, layer by layer** (`t2a.assembly.cube_order`). Within a layer the
   4-connected groups of cubes are visited nearest-first from where the robot
   last placed a cube; inside a group cubes go in serpentine order (rows along
   x, alternating, reversed on every other layer), but a cube is only placed
   once it is *supported*: it rests on the plate, on a placed cube, or touches
   a placed cube face to face. A group with nothing under it waits until a
   cube above or beside it is placed (a part hanging from above); such a cube
   arrives sideways when its way down is blocked.
2. **Panels** (`t2a.assembly.panel_order`). A panel comes after the cube it
   covers, at the end of that cube's group, but earlier if a later cube or
   panel would block its approach corridor (`t2a.assembly.corridor`); a cube
   that would block a panel of its own layer waits for that panel's cube.

This module checks the inputs (`t2a.assembly.plan_inputs`), runs both orders
and turns them into components with poses and approaches.

Everything that touches every component is vectorized or a single pass with a
heap, so tens of thousands of components plan in well under a second or two.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy import ndimage

from t2a.assembly.components import (
    CUBE_APPROACH,
    PANEL_ROTVECS,
    UP,
    make_component,
    panel_approach,
)
from t2a.assembly.cube_order import CubeOrder, cube_backs, order_cubes, same_layer_precedence
from t2a.assembly.panel_order import panel_sequence
from t2a.assembly.plan_inputs import PlanContext, plan_context
from t2a.errors import PlanError
from t2a.models import (
    NORMALS,
    AssemblyPlan,
    Assignment,
    Cell,
    Component,
    ComponentLibrary,
    LabeledFaces,
    VoxelGrid,
)

__all__ = ["plan_assembly", "replan_panels"]


def _assemble(
    ctx: PlanContext, cubes: CubeOrder, *, prompt: str | None, labels: tuple[int, ...]
) -> AssemblyPlan:
    lib = ctx.library
    world = ctx.world(cubes.cells)
    seq = panel_sequence(ctx, cubes, world)
    return AssemblyPlan.model_construct(
        components=tuple(_components(ctx, cubes, seq)),
        library=lib,
        cell=ctx.cell,
        prompt=prompt,
        labels=labels,
    )


def _components(ctx: PlanContext, cubes: CubeOrder, seq: list[tuple[int, int]]) -> list[Component]:
    """The components of a build order, every pose and approach computed at once."""
    grid = ctx.grid
    pitch, t = float(grid.pitch), float(ctx.library.panel_thickness)
    shift = np.array([0.0, 0.0, ctx.z_shift])
    order = np.array(seq, dtype=np.int64).reshape(-1, 2)
    is_panel = order[:, 0] == 1
    idx = order[:, 1]
    n = len(order)
    # every pose and approach at once; components hold read-only row views
    voxels = cubes.cells[np.where(is_panel, 0, idx)].copy()
    dirs = np.full(n, UP)
    if is_panel.any():
        voxels[is_panel] = ctx.panel_cells[idx[is_panel]]
        dirs[is_panel] = ctx.panel_dirs[idx[is_panel]]
    poses = np.zeros((n, 6))
    poses[:, :3] = grid.origin + pitch * voxels + shift
    poses[is_panel, :3] += NORMALS[dirs[is_panel]] * (pitch + t) / 2
    poses[is_panel, 3:] = PANEL_ROTVECS[dirs[is_panel]]
    approach_of_dir = np.stack([panel_approach(d) for d in range(6)])
    backs = cubes.backs[np.where(is_panel, 0, idx)]
    approaches = np.where(
        is_panel[:, None],
        approach_of_dir[dirs],
        np.where((backs == UP)[:, None], CUBE_APPROACH, -NORMALS[backs]),
    )
    poses.setflags(write=False)
    approaches.setflags(write=False)
    labels_of: list[int | None] = [None] * n
    if is_panel.any():
        for i, label in zip(np.flatnonzero(is_panel).tolist(), ctx.panel_labels[idx[is_panel]]):
            labels_of[i] = int(label)
    components: list[Component] = []
    for i, (panel, vox, d, label) in enumerate(
        zip(is_panel.tolist(), voxels.tolist(), dirs.tolist(), labels_of)
    ):
        components.append(
            make_component(
                "panel" if panel else "structural",
                poses[i],
                approaches[i],
                (vox[0], vox[1], vox[2]),
                face=d if panel else None,
                label=label if panel else None,
            )
        )
    return components


def plan_assembly(
    grid: VoxelGrid,
    faces: LabeledFaces,
    assignment: Assignment,
    *,
    cell: Cell | None = None,
    library: ComponentLibrary | Mapping[str, Any] | None = None,
) -> AssemblyPlan:
    """Turn a voxel grid and a panel assignment into an ordered `AssemblyPlan`.

    One structural cube goes at each occupied voxel (pose at the voxel centre);
    one panel on each voxel face of each assigned region, flush with the face
    and offset outward by half its thickness (see `t2a.assembly.components`
    for the frame convention). The lowest layer rests on the plate: poses are
    the grid's centres moved in z so that its bottom is at z = 0.

    Args:
        grid: the structural cubes (pitch = cube edge, metres).
        faces: the labeled exterior faces of ``grid``.
        assignment: the labels that get panels.
        cell: the robot cell (its ``safe_height`` sets the approach corridor);
            the default `Cell` when omitted.
        library: component sizes, masses and magnets; by default the standard
            library scaled to the grid (cube edge and panel side = pitch).

    Returns:
        The plan, components in build order, recording library, cell, prompt
        and labels.

    Raises:
        PlanError: an empty grid, a library that does not fit the grid or has
            non-positive sizes, faces from another grid, cubes touching nothing
            that rests on the plate.
        AssignmentError: labels that are not among the labeled faces.
    """
    ctx = plan_context(grid, faces, assignment, cell, library)
    occ = np.pad(grid.occupancy, 1)
    cells_sorted = grid.indices
    before = same_layer_precedence(ctx, cells_sorted, np.array(occ.shape))
    order, groups, shape = order_cubes(occ, ctx.plate_layer + 1, before)
    cells = np.array(np.unravel_index(order, tuple(shape))).T.astype(np.int64) - 1
    cubes = CubeOrder(cells=cells, blocks=np.array(groups), backs=np.zeros(0))
    cubes.backs = cube_backs(cells, ctx)
    return _assemble(ctx, cubes, prompt=assignment.prompt, labels=assignment.labels)


def replan_panels(
    plan: AssemblyPlan, grid: VoxelGrid, faces: LabeledFaces, assignment: Assignment
) -> AssemblyPlan:
    """Re-plan the panels of a new assignment, keeping the plan's cubes as they are.

    The cubes keep their poses, approaches and order; only the panels are
    placed anew (after their cube, before anything that would block them).

    Args:
        plan: a plan made by `plan_assembly` for ``grid``.
        grid: the grid the plan was made from.
        faces: its labeled faces.
        assignment: the new assignment (for example after feedback).

    Raises:
        PlanError: the plan's cubes are not the grid's.
        AssignmentError: labels that are not among the labeled faces.
    """
    ctx = plan_context(grid, faces, assignment, plan.cell, plan.library)
    cubes = [c for c in plan.components if c.kind == "structural"]
    cells = np.array([c.voxel for c in cubes], dtype=np.int64).reshape(-1, 3)
    grid_cells = grid.indices
    same = len(cells) == len(grid_cells) and np.array_equal(
        np.unique(cells, axis=0), grid_cells[np.lexsort(grid_cells.T[::-1])]
    )
    if not same:
        raise PlanError(
            f"the plan has {len(cells)} cubes that are not the {len(grid_cells)} occupied "
            f"voxels of this grid; call plan_assembly for a new grid"
        )
    # the groups the cubes were placed in: same layer and 4-connected, consecutively
    group = np.zeros(grid.shape, np.int64)
    offset = 0
    for k in range(grid.shape[2]):
        labels, n = ndimage.label(grid.occupancy[:, :, k])
        group[:, :, k] = np.where(labels > 0, labels + offset, 0)
        offset += n
    g = group[tuple(cells.T)]
    blocks = np.concatenate([[0], np.cumsum(g[1:] != g[:-1])])
    backs = np.array(
        [int(np.argmax(NORMALS @ -np.asarray(c.approach))) for c in cubes], dtype=np.int64
    )
    new = _assemble(
        ctx,
        CubeOrder(cells=cells, blocks=blocks, backs=backs),
        prompt=assignment.prompt,
        labels=assignment.labels,
    )
    # keep the cubes' own objects (poses exactly as they were)
    it = iter(cubes)
    components = tuple(next(it) if c.kind == "structural" else c for c in new.components)
    return new.model_copy(update={"components": components})
