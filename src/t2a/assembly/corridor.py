"""Approach corridors: what stands in the way of a component moving into place.

A component arrives along its approach direction from ``safe_height`` away
(the cell's ``h_safe``, as in the paper's Algorithm 1). Working in voxel cells
of edge ``p``, the corridor of a component whose own voxel is ``v`` and whose
"back" direction (against the approach) is ``b`` is the cells ``v + m b`` for
``m = 1, 2, ...``; cell ``m`` spans distances ``[(m - 1) p, m p]`` from the
component's leading face. A cube sweeps ``[0, h_safe]``; a panel of thickness
``t`` sweeps ``[0, h_safe + t]``. In that sweep:

- a **cube** in a corridor cell blocks;
- the **plate** blocks (cells below the plate layer);
- a **panel facing the mover** (on the far side of a corridor cell, pointing
  back at it) blocks where its slab ``[m p - t, m p]`` enters the sweep;
- a **side panel** (on a cube beside the corridor, pointing into it) blocks
  a moving cube, and a moving panel when the panel is wider than
  ``p - 2 t`` — except in the panel's own cell ``m = 1``: there the two
  panels meet at an inside corner, an overlap of one thickness that exists
  in the finished object whatever the order, so it is not a sequencing fault.

Lookups are vectorized: cells become integer keys searched in sorted arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.models import NORMALS

__all__ = ["CUBE", "PANEL", "PLATE", "Blockers", "World", "corridor_blockers"]

CUBE, PANEL, PLATE = 0, 1, 2

_STEP = NORMALS.astype(np.int64)


class World:
    """The cubes and panels of a structure, indexed for cell lookups.

    Args:
        cube_cells: (nc, 3) voxel indices of the cubes.
        panel_cells: (np, 3) voxel index of the cube each panel is on.
        panel_dirs: (np,) direction index of each panel's face.
        plate_layer: voxel layer ``k`` resting on the plate (cells below are plate).
        pitch: cube edge, metres.
        thickness: panel thickness, metres.
        panel_width: the panel's larger side, metres.
    """

    def __init__(
        self,
        cube_cells: np.ndarray,
        panel_cells: np.ndarray,
        panel_dirs: np.ndarray,
        *,
        plate_layer: int,
        pitch: float,
        thickness: float,
        panel_width: float,
    ) -> None:
        self.cube_cells = np.asarray(cube_cells, dtype=np.int64).reshape(-1, 3)
        self.panel_cells = np.asarray(panel_cells, dtype=np.int64).reshape(-1, 3)
        self.panel_dirs = np.asarray(panel_dirs, dtype=np.int64).reshape(-1)
        self.plate_layer = int(plate_layer)
        self.pitch = float(pitch)
        self.thickness = float(thickness)
        self.panel_width = float(panel_width)
        cells = np.concatenate([self.cube_cells, self.panel_cells])
        lo = cells.min(axis=0) if len(cells) else np.zeros(3, np.int64)
        self._lo = lo - 64
        cube_keys = self._key(self.cube_cells)
        order = np.argsort(cube_keys, kind="stable")
        self._cube_keys, self._cube_ids = cube_keys[order], order
        slabs = self.panel_cells + _STEP[self.panel_dirs]
        pkeys = self._key(slabs) * 6 + self.panel_dirs
        order = np.argsort(pkeys, kind="stable")
        self._panel_keys, self._panel_ids = pkeys[order], order

    def _key(self, cells: np.ndarray) -> np.ndarray:
        rel = np.asarray(cells, dtype=np.int64).reshape(-1, 3) - self._lo
        return (rel[:, 0] << 42) + (rel[:, 1] << 21) + rel[:, 2]

    @staticmethod
    def _find(keys: np.ndarray, ids: np.ndarray, query: np.ndarray) -> np.ndarray:
        if len(keys) == 0:
            return np.full(len(query), -1, dtype=np.int64)
        pos = np.searchsorted(keys, query)
        pos = np.minimum(pos, len(keys) - 1)
        return np.where(keys[pos] == query, ids[pos], -1)

    def cube_at(self, cells: np.ndarray) -> np.ndarray:
        """Index of the cube in each cell, or -1."""
        return self._find(self._cube_keys, self._cube_ids, self._key(cells))

    def panel_in(self, cells: np.ndarray, dirs: np.ndarray) -> np.ndarray:
        """Index of the panel lying in each cell with each face direction, or -1.

        A panel on the face ``d`` of voxel ``v`` lies in cell ``v + normal(d)``.
        """
        keys = self._key(cells) * 6 + np.asarray(dirs, dtype=np.int64)
        return self._find(self._panel_keys, self._panel_ids, keys)


@dataclass(frozen=True)
class Blockers:
    """Pairs (mover, blocker): ``kind`` is `CUBE`, `PANEL` or `PLATE` (index -1)."""

    mover: np.ndarray
    kind: np.ndarray
    index: np.ndarray


def corridor_blockers(
    world: World,
    starts: np.ndarray,
    backs: np.ndarray,
    is_panel: np.ndarray,
    safe_height: float,
) -> Blockers:
    """Everything in `world` that lies in the approach corridor of each mover.

    Args:
        world: the structure (a blocker only counts if it is placed first;
            callers compare build steps).
        starts: (n, 3) voxel index of each mover (a panel: the cube it is on).
        backs: (n,) direction index against each mover's approach.
        is_panel: (n,) True for panels, False for cubes.
        safe_height: the approach length ``h_safe``, metres.

    Returns:
        Every (mover, blocker) pair; a blocker may appear for several movers.
    """
    starts = np.asarray(starts, dtype=np.int64).reshape(-1, 3)
    backs = np.asarray(backs, dtype=np.int64)
    is_panel = np.asarray(is_panel, dtype=bool)
    p, t = world.pitch, world.thickness
    eps = 1e-9 * p
    sweep = np.where(is_panel, safe_height + t, safe_height)
    intrusive = world.panel_width > p - 2 * t + eps
    none = np.zeros(0, np.int64)
    movers, kinds, indices = [none], [none], [none]
    n_cells = int(np.floor((sweep.max(initial=0.0) - eps) / p)) + 1
    arange = np.arange(len(starts))
    for m in range(1, n_cells + 1):
        cells = starts + m * _STEP[backs]
        inside = (m - 1) * p < sweep - eps
        # cubes and the plate
        found = world.cube_at(cells)
        hit = inside & (found >= 0)
        movers.append(arange[hit])
        kinds.append(np.full(int(hit.sum()), CUBE))
        indices.append(found[hit])
        plate = inside & (cells[:, 2] < world.plate_layer)
        movers.append(arange[plate])
        kinds.append(np.full(int(plate.sum()), PLATE))
        indices.append(np.full(int(plate.sum()), -1))
        # a panel facing the mover across this cell
        facing = m * p - t < sweep - eps
        found = world.panel_in(cells, backs ^ 1)
        hit = facing & (found >= 0)
        movers.append(arange[hit])
        kinds.append(np.full(int(hit.sum()), PANEL))
        indices.append(found[hit])
        # panels on cubes beside the corridor, pointing into it
        side_ok = inside & np.where(is_panel, (m >= 2) & intrusive, True)
        for offset in (2, 4):
            side = (backs // 2 * 2 + offset) % 6
            for d in (side, side + 1):
                found = world.panel_in(cells, d)
                hit = side_ok & (found >= 0)
                movers.append(arange[hit])
                kinds.append(np.full(int(hit.sum()), PANEL))
                indices.append(found[hit])
    return Blockers(
        mover=np.concatenate(movers).astype(np.int64),
        kind=np.concatenate(kinds).astype(np.int64),
        index=np.concatenate(indices).astype(np.int64),
    )
