"""`plan_assembly`: cubes and panels in a supported, bottom-to-top build order.

The order follows the paper's rule (bottom to top, physically connected
components consecutively) and makes it checkable:

1. **Cubes, layer by layer.** Within a layer the 4-connected groups of cubes
   are visited nearest-first from where the robot last placed a cube; inside a
   group cubes go in serpentine order (rows along x, alternating, reversed on
   every other layer), but a cube is only placed once it is *supported*: it
   rests on the plate, on a placed cube, or touches a placed cube face to face.
   A group with nothing under it waits until a cube above or beside it is
   placed (a part hanging from above); such a cube arrives sideways when its
   way down is blocked.
2. **Panels.** A panel comes after the cube it covers, at the end of that
   cube's group, but earlier if a later cube or panel would block its
   approach corridor (`t2a.assembly.corridor`); a cube that would block a
   panel of its own layer waits for that panel's cube.

Everything that touches every component is vectorized or a single pass with a
heap, so tens of thousands of components plan in well under a second or two.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError
from scipy import ndimage

from t2a.assembly.components import (
    CUBE_APPROACH,
    PANEL_ROTVECS,
    UP,
    make_component,
    panel_approach,
)
from t2a.assembly.corridor import CUBE, PANEL, Blockers, World, corridor_blockers
from t2a.errors import AssignmentError, PlanError
from t2a.models import (
    DIRECTIONS,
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

_STEP = NORMALS.astype(np.int64)


# --------------------------------------------------------------------------- inputs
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


# --------------------------------------------------------------------------- cube order
@dataclass
class _CubeOrder:
    cells: np.ndarray  # (n, 3) voxel indices in build order
    blocks: np.ndarray  # (n,) id of the connected group each cube was placed with
    backs: np.ndarray  # (n,) direction index against each cube's approach


def _serpentine(i: np.ndarray, j: np.ndarray, k: int, nx: int) -> np.ndarray:
    key = j * nx + np.where(j % 2 == 0, i, nx - 1 - i)
    return key if k % 2 == 0 else (nx * (j.max(initial=0) + 1) - key)


def _order_cubes(
    occ: np.ndarray, plate_layer: int, before: Mapping[int, list[int]]
) -> tuple[list[int], list[int], np.ndarray]:
    """Flat (padded-grid) indices of the cubes in build order, and their group ids.

    Args:
        occ: occupancy padded by one empty cell on every side.
        plate_layer: padded layer index resting on the plate.
        before: cube -> cubes that must come after it (a panel on it needs them later).
    """
    shape = occ.shape
    nx = shape[0]
    strides = (shape[1] * shape[2], shape[2], 1)
    offsets = (strides[0], -strides[0], strides[1], -strides[1], 1, -1)
    flat_occ = occ.ravel()
    placed = np.zeros(flat_occ.size, bool)
    waiting_for = np.zeros(flat_occ.size, np.int32)  # unplaced predecessors
    for src, succs in before.items():
        for s in succs:
            if s != src:
                waiting_for[s] += 1
    order: list[int] = []
    groups: list[int] = []
    pending: list[tuple[int, int]] = []  # (cell, group) of cubes still unsupported
    last = np.zeros(2)
    next_group = 0

    def run(cells: list[int], keys: dict[int, int], group_of: dict[int, int]) -> list[int]:
        """Place what can be supported among `cells`; return the cells left unsupported."""
        in_batch = set(cells)
        pushed: set[int] = set()
        heap: list[tuple[int, int]] = []
        stalled: list[tuple[int, int]] = []  # supported but waiting for predecessors

        def supported(c: int) -> bool:
            return c % shape[2] == plate_layer or any(placed[c + o] for o in offsets)

        def offer(c: int) -> None:
            if c in pushed or placed[c]:
                return
            if waiting_for[c] > 0:
                heapq.heappush(stalled, (keys[c], c))
                return
            pushed.add(c)
            heapq.heappush(heap, (keys[c], c))

        for c in cells:
            if supported(c):
                offer(c)
        while True:
            while heap:
                _, c = heapq.heappop(heap)
                placed[c] = True
                order.append(c)
                groups.append(group_of[c])
                for s in before.get(c, ()):
                    waiting_for[s] -= 1
                    if waiting_for[s] == 0 and s in in_batch and supported(s):
                        offer(s)
                for o in offsets:
                    nb = c + o
                    if flat_occ[nb] and nb in in_batch:
                        offer(nb)
            # stuck: a cube waits for a predecessor that cannot come first (a cycle)
            while stalled and (placed[stalled[0][1]] or stalled[0][1] in pushed):
                heapq.heappop(stalled)
            if not stalled:
                break
            _, c = heapq.heappop(stalled)
            waiting_for[c] = 0
            offer(c)
        return [c for c in cells if not placed[c]]

    for k in range(shape[2]):
        layer = occ[:, :, k]
        if not layer.any():
            continue
        labels, n_groups = ndimage.label(layer)
        ii, jj = np.nonzero(layer)
        serp = _serpentine(ii, jj, k, nx)
        flat = ii * strides[0] + jj * strides[1] + k
        group = labels[ii, jj] - 1
        # visit groups nearest-first from the last placed cube
        below = placed[flat - 1] | (k == plate_layer)
        anchor = np.full((n_groups, 2), np.inf)
        best = np.full(n_groups, np.iinfo(np.int64).max)
        for idx in np.flatnonzero(below) if below.any() else range(len(flat)):
            g = group[idx]
            if serp[idx] < best[g]:
                best[g] = serp[idx]
                anchor[g] = (ii[idx], jj[idx])
        rank = np.empty(n_groups, np.int64)
        todo = np.ones(n_groups, bool)
        here = last
        for r in range(n_groups):
            d = np.where(todo, np.hypot(*(anchor - here).T), np.inf)
            d = np.where(np.isnan(d), np.inf, d)
            g = int(np.argmin(d)) if np.isfinite(d).any() else int(np.flatnonzero(todo)[0])
            rank[g] = r
            todo[g] = False
            if np.isfinite(anchor[g]).all():
                here = anchor[g]
        span = int(serp.max()) + 1
        key_arr = rank[group] * span + serp
        keys = dict(zip(flat.tolist(), key_arr.tolist()))
        group_of = dict(zip(flat.tolist(), (group + next_group).tolist()))
        next_group += n_groups
        left = run(flat.tolist(), keys, group_of)
        pending.extend((c, group_of[c]) for c in left)
        if order:
            c = order[-1]
            last = np.array([c // strides[0], (c // strides[1]) % shape[1]], float)
        # parts hanging from what was just placed
        while pending:
            cells = [c for c, _ in pending]
            pkeys = {c: i for i, c in enumerate(cells)}
            pgroups = dict(pending)
            left = run(cells, pkeys, pgroups)
            if len(left) == len(cells):
                break
            pending = [(c, pgroups[c]) for c in left]
    if pending:
        cells = np.array(np.unravel_index([c for c, _ in pending[:5]], shape)).T - 1
        raise PlanError(
            f"{len(pending)} cube(s) touch nothing that rests on the plate, e.g. at voxels "
            f"{[tuple(int(v) for v in c) for c in cells]}; drop floating islands when "
            f"voxelizing or join them to the object"
        )
    return order, groups, np.array(shape)


# --------------------------------------------------------------------------- panels
def _schedule_panels(
    n_cubes: int,
    cube_rank_of_panel: np.ndarray,
    block_of_cube: np.ndarray,
    blocker_cube: dict[int, list[int]],
    must_precede: dict[int, list[int]],
    after_cubes: dict[int, list[int]] | None = None,
) -> list[tuple[int, int]]:
    """Interleave panels with the cube order: ``[(0, cube_rank) | (1, panel), ...]``."""
    panels_of: dict[int, list[int]] = {}
    for p in np.argsort(cube_rank_of_panel, kind="stable").tolist():
        panels_of.setdefault(int(cube_rank_of_panel[p]), []).append(p)
    state = np.zeros(len(cube_rank_of_panel), np.int8)  # 0 waiting, 1 ready, 2 emitting, 3 done
    seq: list[tuple[int, int]] = []
    ready: list[int] = []

    def emit(p: int) -> None:
        stack = [(p, iter(must_precede.get(p, ())))]
        state[p] = 2
        while stack:
            top, deps = stack[-1]
            for q in deps:
                if state[q] == 1:
                    state[q] = 2
                    stack.append((q, iter(must_precede.get(q, ()))))
                    break
            else:
                stack.pop()
                seq.append((1, top))
                state[top] = 3

    later = after_cubes or {}
    placed = -1

    def can_wait_for(p: int) -> bool:
        """True while something ``p`` would block is still to come."""
        return any(state[q] == 0 for q in must_precede.get(p, ())) or any(
            c > placed for c in later.get(p, ())
        )

    for r in range(n_cubes):
        placed = r
        for p in blocker_cube.get(r, ()):
            if state[p] == 1:
                emit(p)  # the next cube would block it: now or never
        seq.append((0, r))
        for p in panels_of.get(r, ()):
            state[p] = 1
            ready.append(p)
        if r == n_cubes - 1 or block_of_cube[r + 1] != block_of_cube[r]:
            for p in ready:
                if state[p] == 1 and not can_wait_for(p):
                    emit(p)
            ready = [p for p in ready if state[p] == 1]
    for p in ready:
        if state[p] == 1:
            emit(p)
    return seq


@dataclass
class _Context:
    grid: VoxelGrid
    library: ComponentLibrary
    cell: Cell
    plate_layer: int
    z_shift: float
    panel_cells: np.ndarray
    panel_dirs: np.ndarray
    panel_labels: np.ndarray


def _context(
    grid: VoxelGrid,
    faces: LabeledFaces,
    assignment: Assignment,
    cell: Cell | None,
    library: ComponentLibrary | Mapping[str, Any] | None,
) -> _Context:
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
    return _Context(
        grid=grid,
        library=lib,
        cell=cell if cell is not None else Cell(),
        plate_layer=plate_layer,
        z_shift=-float(bottom),
        panel_cells=pcells,
        panel_dirs=pdirs,
        panel_labels=plabels,
    )


def _assemble(
    ctx: _Context, cubes: _CubeOrder, *, prompt: str | None, labels: tuple[int, ...]
) -> AssemblyPlan:
    lib, grid = ctx.library, ctx.grid
    pitch, t = float(grid.pitch), float(lib.panel_thickness)
    h = float(ctx.cell.safe_height)
    world = World(
        cubes.cells,
        ctx.panel_cells,
        ctx.panel_dirs,
        plate_layer=ctx.plate_layer,
        pitch=pitch,
        thickness=t,
        panel_width=max(lib.panel_size),
    )
    n_cubes = len(cubes.cells)
    rank_of_cube = np.arange(n_cubes)  # world cube index == build rank
    lookup = world.cube_at(ctx.panel_cells)
    if (lookup < 0).any():
        raise PlanError("a panel's cube is missing from the cube order")  # pragma: no cover
    cube_rank_of_panel = rank_of_cube[lookup]
    hits = corridor_blockers(
        world, ctx.panel_cells, ctx.panel_dirs, np.ones(len(ctx.panel_dirs), bool), h
    )
    blocker_cube: dict[int, list[int]] = {}
    must_precede: dict[int, list[int]] = {}
    for mover, kind, index in zip(hits.mover.tolist(), hits.kind.tolist(), hits.index.tolist()):
        if kind == CUBE:
            blocker_cube.setdefault(index, []).append(mover)
        elif kind == PANEL:
            must_precede.setdefault(index, []).append(mover)
    seq = _schedule_panels(
        n_cubes,
        cube_rank_of_panel,
        cubes.blocks,
        blocker_cube,
        must_precede,
        _panels_after_cubes(ctx, cubes, world),
    )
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
    cube_backs = cubes.backs[np.where(is_panel, 0, idx)]
    approaches = np.where(
        is_panel[:, None],
        approach_of_dir[dirs],
        np.where((cube_backs == UP)[:, None], CUBE_APPROACH, -NORMALS[cube_backs]),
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
    return AssemblyPlan.model_construct(
        components=tuple(components),
        library=lib,
        cell=ctx.cell,
        prompt=prompt,
        labels=labels,
    )


def _cube_backs(cells: np.ndarray, ctx: _Context) -> np.ndarray:
    """Approach of each cube (index against it): down, or sideways when down is blocked.

    Down is blocked by a cube placed earlier (a part hanging from above). A
    sideways corridor, outward from the structure's centre first, must then be
    free of earlier cubes and the plate, and preferably of every panel (panels are
    ordered later and might go on first); failing that, panels in the way are
    made to wait for the cube (`_panels_after_cubes`).
    """
    lib = ctx.library
    world = World(
        cells,
        ctx.panel_cells,
        ctx.panel_dirs,
        plate_layer=ctx.plate_layer,
        pitch=float(ctx.grid.pitch),
        thickness=float(lib.panel_thickness),
        panel_width=max(lib.panel_size),
    )
    h = float(ctx.cell.safe_height)
    n = len(cells)
    backs = np.full(n, UP, np.int64)

    def blocked(hits: Blockers, rank: np.ndarray) -> np.ndarray:
        return (hits.kind != CUBE) | (hits.index < rank[hits.mover])

    hits = corridor_blockers(world, cells, backs, np.zeros(n, bool), h)
    stuck = np.zeros(n, bool)
    by_cube = (hits.kind == CUBE) & (hits.index < hits.mover)
    stuck[hits.mover[by_cube]] = True
    centre = cells[:, :2].mean(axis=0) if n else np.zeros(2)
    for i in np.flatnonzero(stuck).tolist():
        # outward first: the arm reaches the outside of the structure, not its inside
        out = cells[i, :2] - centre
        sides = sorted((0, 1, 2, 3), key=lambda b: -float(NORMALS[b, :2] @ out))
        found = {
            b: corridor_blockers(world, cells[i : i + 1], np.array([b]), np.zeros(1, bool), h)
            for b in sides
        }
        clear = [b for b in sides if not blocked(found[b], np.array([i])).any()]
        # else a side where only panels are in the way: they wait for this cube
        # (`_panels_after_cubes`), as they never go on before their own cube
        waits = [b for b in sides if not (found[b].kind != PANEL).any()]
        if clear or waits:
            backs[i] = (clear or waits)[0]
    return backs


def _panels_after_cubes(ctx: _Context, cubes: _CubeOrder, world: World) -> dict[int, list[int]]:
    """Panel -> ranks of the cubes whose approach corridor it lies in (it should wait)."""
    n = len(cubes.cells)
    hits = corridor_blockers(
        world, cubes.cells, cubes.backs, np.zeros(n, bool), ctx.cell.safe_height
    )
    out: dict[int, list[int]] = {}
    sel = hits.kind == PANEL
    for mover, index in zip(hits.mover[sel].tolist(), hits.index[sel].tolist()):
        out.setdefault(index, []).append(mover)
    return out


def _same_layer_precedence(
    ctx: _Context, world_cells: np.ndarray, shape: np.ndarray
) -> dict[int, list[int]]:
    """Cube -> cubes of its layer that would block one of its panels (padded flat indices)."""
    if len(ctx.panel_cells) == 0:
        return {}
    lib = ctx.library
    world = World(
        world_cells,
        ctx.panel_cells,
        ctx.panel_dirs,
        plate_layer=ctx.plate_layer,
        pitch=float(ctx.grid.pitch),
        thickness=float(lib.panel_thickness),
        panel_width=max(lib.panel_size),
    )
    hits = corridor_blockers(
        world,
        ctx.panel_cells,
        ctx.panel_dirs,
        np.ones(len(ctx.panel_dirs), bool),
        float(ctx.cell.safe_height),
    )
    sel = hits.kind == CUBE
    src = ctx.panel_cells[hits.mover[sel]]
    dst = world_cells[hits.index[sel]]
    same = src[:, 2] == dst[:, 2]
    strides = np.array([shape[1] * shape[2], shape[2], 1])
    a = ((src[same] + 1) * strides).sum(axis=1)
    b = ((dst[same] + 1) * strides).sum(axis=1)
    before: dict[int, list[int]] = {}
    for s, d in zip(a.tolist(), b.tolist()):
        before.setdefault(s, []).append(d)
    return before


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
    ctx = _context(grid, faces, assignment, cell, library)
    occ = np.pad(grid.occupancy, 1)
    cells_sorted = grid.indices
    before = _same_layer_precedence(ctx, cells_sorted, np.array(occ.shape))
    order, groups, shape = _order_cubes(occ, ctx.plate_layer + 1, before)
    cells = np.array(np.unravel_index(order, tuple(shape))).T.astype(np.int64) - 1
    cubes = _CubeOrder(cells=cells, blocks=np.array(groups), backs=np.zeros(0))
    cubes.backs = _cube_backs(cells, ctx)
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
    ctx = _context(grid, faces, assignment, plan.cell, plan.library)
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
        _CubeOrder(cells=cells, blocks=blocks, backs=backs),
        prompt=assignment.prompt,
        labels=assignment.labels,
    )
    # keep the cubes' own objects (poses exactly as they were)
    it = iter(cubes)
    components = tuple(next(it) if c.kind == "structural" else c for c in new.components)
    return new.model_copy(update={"components": components})
