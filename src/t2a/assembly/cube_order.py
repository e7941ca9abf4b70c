"""Cube order: layer by layer, group by group, each cube once it is supported.

Within a layer the 4-connected groups of cubes are visited nearest-first from
where the robot last placed a cube; inside a group cubes go in serpentine order
(rows along x, alternating, reversed on every other layer), but a cube is only
placed once it rests on the plate, on a placed cube, or touches a placed cube
face to face. A group with nothing under it waits until a cube above or beside
it is placed (a part hanging from above); `cube_backs` then sends such a cube
in sideways when its way down is blocked.
"""

from __future__ import annotations

import heapq
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from t2a.assembly.components import UP
from t2a.assembly.corridor import CUBE, PANEL, Blockers, corridor_blockers
from t2a.assembly.plan_inputs import PlanContext
from t2a.errors import PlanError
from t2a.models import NORMALS

__all__ = ["CubeOrder", "cube_backs", "order_cubes", "same_layer_precedence"]


@dataclass
class CubeOrder:
    """Cubes in build order, with the group each was placed with and its approach."""

    cells: np.ndarray  # (n, 3) voxel indices in build order
    blocks: np.ndarray  # (n,) id of the connected group each cube was placed with
    backs: np.ndarray  # (n,) direction index against each cube's approach


def _serpentine(i: np.ndarray, j: np.ndarray, k: int, nx: int) -> np.ndarray:
    key = j * nx + np.where(j % 2 == 0, i, nx - 1 - i)
    return key if k % 2 == 0 else (nx * (j.max(initial=0) + 1) - key)


def _group_rank(
    below: np.ndarray,
    group: np.ndarray,
    n_groups: int,
    serp: np.ndarray,
    ii: np.ndarray,
    jj: np.ndarray,
    last: np.ndarray,
) -> np.ndarray:
    """Visiting rank of each group of a layer: nearest-first from ``last``.

    A group is reached at its first serpentine cube resting on something placed
    (``below``), or at its first cube when nothing in the layer rests on anything.
    """
    anchor = np.full((n_groups, 2), np.inf)
    best = np.full(n_groups, np.iinfo(np.int64).max)
    for idx in np.flatnonzero(below) if below.any() else range(len(below)):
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
    return rank


class _Placer:
    """Places cubes once supported, in key order, after the cubes they must follow."""

    def __init__(self, occ: np.ndarray, plate_layer: int, before: Mapping[int, list[int]]) -> None:
        shape = occ.shape
        strides = (shape[1] * shape[2], shape[2], 1)
        self.layers = shape[2]
        self.plate_layer = plate_layer
        self.before = before
        self.offsets = (strides[0], -strides[0], strides[1], -strides[1], 1, -1)
        self.flat_occ = occ.ravel()
        self.placed = np.zeros(self.flat_occ.size, bool)
        self.waiting_for = np.zeros(self.flat_occ.size, np.int32)  # unplaced predecessors
        for src, succs in before.items():
            for s in succs:
                if s != src:
                    self.waiting_for[s] += 1
        self.order: list[int] = []
        self.groups: list[int] = []

    def supported(self, c: int) -> bool:
        """On the plate, or face to face with a placed cube."""
        return c % self.layers == self.plate_layer or any(self.placed[c + o] for o in self.offsets)

    def run(self, cells: list[int], keys: dict[int, int], group_of: dict[int, int]) -> list[int]:
        """Place what can be supported among `cells`; return the cells left unsupported."""
        placed, waiting_for, before = self.placed, self.waiting_for, self.before
        order, groups, flat_occ, offsets = self.order, self.groups, self.flat_occ, self.offsets
        supported = self.supported

        in_batch = set(cells)
        pushed: set[int] = set()
        heap: list[tuple[int, int]] = []
        stalled: list[tuple[int, int]] = []  # supported but waiting for predecessors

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


def order_cubes(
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
    placer = _Placer(occ, plate_layer, before)
    placed, order, groups, run = placer.placed, placer.order, placer.groups, placer.run
    pending: list[tuple[int, int]] = []  # (cell, group) of cubes still unsupported
    last = np.zeros(2)
    next_group = 0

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
        rank = _group_rank(below, group, n_groups, serp, ii, jj, last)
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


def cube_backs(cells: np.ndarray, ctx: PlanContext) -> np.ndarray:
    """Approach of each cube (index against it): down, or sideways when down is blocked.

    Down is blocked by a cube placed earlier (a part hanging from above). A
    sideways corridor, outward from the structure's centre first, must then be
    free of earlier cubes and the plate, and preferably of every panel (panels are
    ordered later and might go on first); failing that, panels in the way are
    made to wait for the cube (`t2a.assembly.panel_order.panels_after_cubes`).
    """
    world = ctx.world(cells)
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
        # (`t2a.assembly.panel_order.panels_after_cubes`), as they never go on before their own cube
        waits = [b for b in sides if not (found[b].kind != PANEL).any()]
        if clear or waits:
            backs[i] = (clear or waits)[0]
    return backs


def same_layer_precedence(
    ctx: PlanContext, world_cells: np.ndarray, shape: np.ndarray
) -> dict[int, list[int]]:
    """Cube -> cubes of its layer that would block one of its panels (padded flat indices)."""
    if len(ctx.panel_cells) == 0:
        return {}
    world = ctx.world(world_cells)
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
