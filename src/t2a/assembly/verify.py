"""`verify_sequence`: everything that makes a build order unsound, step by step.

A plan is checked from its components alone (voxel, face, pose, approach), so
a plan read back from ``plan.json`` or edited by hand is checked the same way
as a fresh one. The checks:

- ``duplicate``: a cube at a voxel, or a panel on a face, more than once;
- ``pose``: a pose that does not sit where its voxel (and face) say;
- ``unsupported``: a cube placed neither on the plate nor face to face
  against a cube placed before it;
- ``no-cube``: a panel placed before (or without) the cube it covers;
- ``hidden-face``: a panel on a face that a cube covers;
- ``approach``: a panel whose approach is not against its face normal
  (or down, for an upward face);
- ``blocked``: a component whose approach corridor (`t2a.assembly.corridor`)
  holds a cube, a panel or the plate already there at its step.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from t2a.assembly.components import UP, direction_index
from t2a.assembly.corridor import CUBE, PANEL, World, corridor_blockers
from t2a.models import DIRECTIONS, NORMALS, AssemblyPlan, Component
from t2a.models.base import T2AModel

__all__ = ["Violation", "describe", "verify_sequence"]

_STEP = NORMALS.astype(np.int64)


class Violation(T2AModel):
    """One thing wrong with a build order, at the step where it happens."""

    step: int = Field(ge=0, description="index of the component in the build order")
    code: str = Field(description="duplicate, pose, unsupported, no-cube, hidden-face, ...")
    component: Component
    message: str
    blocker: int | None = Field(
        default=None,
        description="step of the component in the way (code 'blocked'; None for the plate)",
    )


def describe(c: Component) -> str:
    """A component as messages name it: "cube at voxel (1, 0, 2)", "panel on +z of voxel
    (1, 0, 2) (label 4)"."""
    if c.kind == "structural":
        return f"cube at voxel {c.voxel}"
    label = f" (label {c.label})" if c.label is not None else ""
    return f"panel on {c.face} of voxel {c.voxel}{label}"


class _Found:
    """The violations found so far, as (step, code, message)."""

    def __init__(self, comps: tuple[Component, ...]) -> None:
        self.comps = comps
        self.items: list[tuple[int, str, str, int | None]] = []

    def add(
        self,
        mask_or_idx: np.ndarray,
        code: str,
        text: str | list[str],
        blockers: list[int | None] | None = None,
    ) -> None:
        idx = np.flatnonzero(mask_or_idx) if mask_or_idx.dtype == bool else mask_or_idx
        texts = text if isinstance(text, list) else [text] * len(idx)
        by = blockers if blockers is not None else [None] * len(idx)
        for i, msg, b in zip(idx.tolist(), texts, by):
            self.items.append((i, code, f"{describe(self.comps[i])}: {msg}", b))


def verify_sequence(plan: AssemblyPlan) -> list[Violation]:
    """Check a plan's build order; an empty list means it is sound.

    Args:
        plan: the plan to check (its library gives sizes, its cell the safe height).

    Returns:
        The violations, ordered by step.
    """
    comps = plan.components
    n = len(comps)
    if n == 0:
        return []
    lib = plan.library
    e, t = float(lib.cube_edge), float(lib.panel_thickness)
    h = float(plan.cell.safe_height)
    is_panel = plan.types == 1
    voxels = np.array([c.voxel for c in comps], dtype=np.int64)
    dirs = np.array([DIRECTIONS.index(c.face) if c.face else -1 for c in comps], dtype=np.int64)
    backs = np.array([direction_index(-c.approach) for c in comps], dtype=np.int64)
    found = _Found(comps)
    cube_idx, panel_idx = _duplicates(
        found, voxels, dirs, np.flatnonzero(~is_panel), np.flatnonzero(is_panel)
    )
    plate_layer = _poses(found, plan.coordinates, voxels, dirs, cube_idx, panel_idx, e, t)
    world = World(
        voxels[cube_idx],
        voxels[panel_idx],
        dirs[panel_idx],
        plate_layer=plate_layer,
        pitch=e,
        thickness=t,
        panel_width=max(lib.panel_size),
    )
    # world cube i was placed at step cube_idx[i], world panel j at panel_idx[j]
    _support(found, world, voxels, cube_idx, plate_layer)
    _panels(found, world, voxels, dirs, backs, cube_idx, panel_idx)
    _corridors(found, world, voxels, backs, is_panel, cube_idx, panel_idx, h)
    found.items.sort(key=lambda f: f[0])
    return [
        Violation.model_construct(step=i, code=code, component=comps[i], message=msg, blocker=b)
        for i, code, msg, b in found.items
    ]


def _duplicates(
    found: _Found, voxels: np.ndarray, dirs: np.ndarray, cube_idx: np.ndarray, panel_idx: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Flag repeated cubes and panels; return the steps of the first of each."""
    keep = np.ones(len(voxels), bool)
    for idx, key in (
        (cube_idx, voxels[cube_idx]),
        (panel_idx, np.column_stack([voxels[panel_idx], dirs[panel_idx]])),
    ):
        if len(idx):
            _, first = np.unique(key, axis=0, return_index=True)
            dup = np.ones(len(idx), bool)
            dup[first] = False
            keep[idx[dup]] = False
            found.add(idx[dup], "duplicate", "placed a second time")
    return cube_idx[keep[cube_idx]], panel_idx[keep[panel_idx]]


def _poses(
    found: _Found,
    poses: np.ndarray,
    voxels: np.ndarray,
    dirs: np.ndarray,
    cube_idx: np.ndarray,
    panel_idx: np.ndarray,
    e: float,
    t: float,
) -> int:
    """Flag poses off their voxels (one common grid origin); return the plate layer."""
    if not len(cube_idx):
        return 0
    origins = poses[cube_idx, :3] - e * voxels[cube_idx]
    origin = np.median(origins, axis=0)
    tol = 1e-6 * max(e, 1.0)
    off = np.abs(origins - origin).max(axis=1) > tol
    off |= np.abs(poses[cube_idx, 3:]).max(axis=1) > 1e-9
    found.add(cube_idx[off], "pose", "pose is not at its voxel's centre without rotation")
    want = origin + e * voxels[panel_idx] + NORMALS[dirs[panel_idx]] * (e + t) / 2
    off = np.abs(poses[panel_idx, :3] - want).max(axis=1) > tol
    found.add(panel_idx[off], "pose", "pose is not flush on its face, half a thickness out")
    kp_all = voxels[cube_idx, 2] - np.round((poses[cube_idx, 2] - e / 2) / e).astype(np.int64)
    return int(np.median(kp_all))


def _support(
    found: _Found, world: World, voxels: np.ndarray, cube_idx: np.ndarray, plate_layer: int
) -> None:
    """Flag cubes resting neither on the plate nor on a cube placed before them."""
    cv = voxels[cube_idx]
    on_plate = cv[:, 2] == plate_layer
    touching = np.zeros(len(cube_idx), bool)
    for d in range(6):
        nb = world.cube_at(cv + _STEP[d])
        earlier = (nb >= 0) & (cube_idx[np.maximum(nb, 0)] < cube_idx)
        touching |= earlier
    found.add(
        cube_idx[~(on_plate | touching)],
        "unsupported",
        "rests on nothing placed before it (neither the plate nor a cube face)",
    )


def _panels(
    found: _Found,
    world: World,
    voxels: np.ndarray,
    dirs: np.ndarray,
    backs: np.ndarray,
    cube_idx: np.ndarray,
    panel_idx: np.ndarray,
) -> None:
    """Flag panels before their cube, on covered faces, or approaching off their normal."""
    if not len(panel_idx):
        return
    pv, pd = voxels[panel_idx], dirs[panel_idx]
    own = world.cube_at(pv)
    missing = (own < 0) | (cube_idx[np.maximum(own, 0)] > panel_idx)
    found.add(panel_idx[missing], "no-cube", "placed before the cube it covers, or without it")
    hidden = world.cube_at(pv + _STEP[pd]) >= 0
    found.add(panel_idx[hidden], "hidden-face", "covers a face that a cube covers")
    want_back = pd  # up panels come down (+z back), others against the normal
    bad = backs[panel_idx] != want_back
    text = [
        f"approach should be {'(0, 0, -1)' if d == UP else tuple(-NORMALS[d])}"
        for d in pd[bad].tolist()
    ]
    found.add(panel_idx[bad], "approach", text)


def _corridors(
    found: _Found,
    world: World,
    voxels: np.ndarray,
    backs: np.ndarray,
    is_panel: np.ndarray,
    cube_step: np.ndarray,
    panel_step: np.ndarray,
    h: float,
) -> None:
    """Flag components whose approach corridor holds something placed earlier."""
    movers = np.concatenate([cube_step, panel_step])
    starts = voxels[movers]
    hits = corridor_blockers(world, starts, backs[movers], is_panel[movers], h)
    step_of = np.where(
        hits.kind == CUBE,
        cube_step[np.clip(hits.index, 0, max(len(cube_step) - 1, 0))] if len(cube_step) else -1,
        np.where(
            hits.kind == PANEL,
            panel_step[np.clip(hits.index, 0, max(len(panel_step) - 1, 0))]
            if len(panel_step)
            else -1,
            -1,
        ),
    )
    mover_step = movers[hits.mover]
    early = step_of < mover_step
    if early.any():
        m, k, s = hits.mover[early], hits.kind[early], step_of[early]
        order = np.lexsort((s, m))
        first = np.ones(len(order), bool)
        first[1:] = m[order][1:] != m[order][:-1]
        sel = order[first]
        texts: list[str] = []
        by: list[int | None] = []
        for kind, step in zip(k[sel].tolist(), s[sel].tolist()):
            if kind in (CUBE, PANEL):
                what = f"the {describe(found.comps[step])} placed at step {step}"
            else:
                what = "the build plate"
            texts.append(f"approach within the safe height is blocked by {what}")
            by.append(step if kind in (CUBE, PANEL) else None)
        found.add(movers[m[sel]], "blocked", texts, by)
