"""Panel order: each panel after its cube, before anything that would block it.

A panel comes after the cube it covers, at the end of that cube's group, but
earlier if a later cube or panel would block its approach corridor
(`t2a.assembly.corridor`), and after the cubes whose corridor it lies in.
"""

from __future__ import annotations

import numpy as np

from t2a.assembly.corridor import CUBE, PANEL, World, corridor_blockers
from t2a.assembly.cube_order import CubeOrder
from t2a.assembly.plan_inputs import PlanContext
from t2a.errors import PlanError

__all__ = ["panel_sequence", "panels_after_cubes", "schedule_panels"]


def schedule_panels(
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


def panels_after_cubes(ctx: PlanContext, cubes: CubeOrder, world: World) -> dict[int, list[int]]:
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


def panel_sequence(ctx: PlanContext, cubes: CubeOrder, world: World) -> list[tuple[int, int]]:
    """The build order of cubes and panels: ``[(0, cube_rank) | (1, panel), ...]``."""
    n_cubes = len(cubes.cells)
    rank_of_cube = np.arange(n_cubes)  # world cube index == build rank
    lookup = world.cube_at(ctx.panel_cells)
    if (lookup < 0).any():
        raise PlanError("a panel's cube is missing from the cube order")  # pragma: no cover
    cube_rank_of_panel = rank_of_cube[lookup]
    h = float(ctx.cell.safe_height)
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
    return schedule_panels(
        n_cubes,
        cube_rank_of_panel,
        cubes.blocks,
        blocker_cube,
        must_precede,
        panels_after_cubes(ctx, cubes, world),
    )
