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
from t2a.models._base import T2AModel

__all__ = ["Violation", "verify_sequence"]

_STEP = NORMALS.astype(np.int64)


class Violation(T2AModel):
    """One thing wrong with a build order, at the step where it happens."""

    step: int = Field(ge=0, description="index of the component in the build order")
    code: str = Field(description="duplicate, pose, unsupported, no-cube, hidden-face, ...")
    component: Component
    message: str


def _name(c: Component) -> str:
    if c.kind == "structural":
        return f"cube at voxel {c.voxel}"
    label = f" (label {c.label})" if c.label is not None else ""
    return f"panel on {c.face} of voxel {c.voxel}{label}"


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
    poses = plan.coordinates
    found: list[tuple[int, str, str]] = []

    def add(mask_or_idx: np.ndarray, code: str, text: str | list[str]) -> None:
        idx = np.flatnonzero(mask_or_idx) if mask_or_idx.dtype == bool else mask_or_idx
        texts = text if isinstance(text, list) else [text] * len(idx)
        for i, msg in zip(idx.tolist(), texts):
            found.append((i, code, f"{_name(comps[i])}: {msg}"))

    cube_idx = np.flatnonzero(~is_panel)
    panel_idx = np.flatnonzero(is_panel)

    # duplicates: keep the first of each, flag the rest
    keep = np.ones(n, bool)
    for idx, key in (
        (cube_idx, voxels[cube_idx]),
        (panel_idx, np.column_stack([voxels[panel_idx], dirs[panel_idx]])),
    ):
        if len(idx):
            _, first = np.unique(key, axis=0, return_index=True)
            dup = np.ones(len(idx), bool)
            dup[first] = False
            keep[idx[dup]] = False
            add(idx[dup], "duplicate", "placed a second time")
    cube_idx = cube_idx[keep[cube_idx]]
    panel_idx = panel_idx[keep[panel_idx]]

    # poses agree with the voxels (one common grid origin)
    if len(cube_idx):
        origins = poses[cube_idx, :3] - e * voxels[cube_idx]
        origin = np.median(origins, axis=0)
        tol = 1e-6 * max(e, 1.0)
        off = np.abs(origins - origin).max(axis=1) > tol
        off |= np.abs(poses[cube_idx, 3:]).max(axis=1) > 1e-9
        add(cube_idx[off], "pose", "pose is not at its voxel's centre without rotation")
        want = origin + e * voxels[panel_idx] + NORMALS[dirs[panel_idx]] * (e + t) / 2
        off = np.abs(poses[panel_idx, :3] - want).max(axis=1) > tol
        add(panel_idx[off], "pose", "pose is not flush on its face, half a thickness out")
        kp_all = voxels[cube_idx, 2] - np.round((poses[cube_idx, 2] - e / 2) / e).astype(np.int64)
        plate_layer = int(np.median(kp_all))
    else:
        plate_layer = 0

    world = World(
        voxels[cube_idx],
        voxels[panel_idx],
        dirs[panel_idx],
        plate_layer=plate_layer,
        pitch=e,
        thickness=t,
        panel_width=max(lib.panel_size),
    )
    cube_step = cube_idx  # world cube i was placed at step cube_idx[i]
    panel_step = panel_idx

    # support of each cube
    cv = voxels[cube_idx]
    on_plate = cv[:, 2] == plate_layer
    touching = np.zeros(len(cube_idx), bool)
    for d in range(6):
        nb = world.cube_at(cv + _STEP[d])
        earlier = (nb >= 0) & (cube_step[np.maximum(nb, 0)] < cube_idx)
        touching |= earlier
    add(
        cube_idx[~(on_plate | touching)],
        "unsupported",
        "rests on nothing placed before it (neither the plate nor a cube face)",
    )

    # each panel after its cube, on an exterior face, approaching against its normal
    if len(panel_idx):
        pv, pd = voxels[panel_idx], dirs[panel_idx]
        own = world.cube_at(pv)
        missing = (own < 0) | (cube_step[np.maximum(own, 0)] > panel_idx)
        add(panel_idx[missing], "no-cube", "placed before the cube it covers, or without it")
        hidden = world.cube_at(pv + _STEP[pd]) >= 0
        add(panel_idx[hidden], "hidden-face", "covers a face that a cube covers")
        want_back = pd  # up panels come down (+z back), others against the normal
        bad = backs[panel_idx] != want_back
        text = [
            f"approach should be {'(0, 0, -1)' if d == UP else tuple(-NORMALS[d])}"
            for d in pd[bad].tolist()
        ]
        add(panel_idx[bad], "approach", text)

    # approach corridors
    movers = np.concatenate([cube_idx, panel_idx])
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
        texts = []
        for kind, step in zip(k[sel].tolist(), s[sel].tolist()):
            if kind in (CUBE, PANEL):
                what = f"the {_name(comps[step])} placed at step {step}"
            else:
                what = "the build plate"
            texts.append(f"approach within the safe height is blocked by {what}")
        add(movers[m[sel]], "blocked", texts)

    found.sort(key=lambda f: f[0])
    return [
        Violation.model_construct(step=i, code=code, component=comps[i], message=msg)
        for i, code, msg in found
    ]
