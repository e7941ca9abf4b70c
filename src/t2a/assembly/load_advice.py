"""What to change when a structure does not hold a load case: cubes to add, loads to lower.

`advice` reads a `t2a.models.stability.LoadCaseCheck` that failed and says,
from its numbers only:

- **no equilibrium** (margin 0): where the loads and the weight press on the
  plate against the footprint of the cubes on it, or that the horizontal
  push beats the plate's friction, or that the loads lift the structure;
- **a panel's magnets** are the weakest: which load that panel carries, and
  how much of it holds;
- **a cube-cube face** is the weakest: at an overhang (cubes with no column
  under them), the column of cubes to add under the overhang's side of that
  face, down to the plate; else the face to reinforce.

Every "holds" is proven, not estimated: the least utilization ``u(b)`` of
the stability program is convex and positively homogeneous in its load ``b``,
so with ``u_g`` under gravity alone (``1 / gravity_margin``) and ``u_1`` under
the case (``1 / margin``), the loads scaled by
``λ = (1 - u_g) / (u_1 - u_g)`` hold with gravity unchanged. The same holds
for the loads on one panel together (with that panel's connection's ``u_1``),
since a panel hangs on its one connection alone.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from t2a.assembly.loads import load_vector
from t2a.assembly.stability_program import find_overhangs
from t2a.models import DIRECTIONS, NORMALS, AssemblyPlan
from t2a.models.loads import Load
from t2a.models.stability import ConnectionLoad, LoadCaseCheck

__all__ = ["advice", "plate_layer", "safe_factor", "with_advice"]

Voxel = tuple[int, int, int]


def safe_factor(utilization: float, gravity_utilization: float) -> float:
    """The factor on the loads (gravity unchanged) proven to hold, from two utilizations.

    Args:
        utilization: the utilization under gravity and the loads (``1 / margin``), or an
            upper bound of it.
        gravity_utilization: the utilization under gravity alone, or an upper bound.

    Returns:
        ``(1 - u_g) / (u - u_g)``, at most 1; 0 when gravity alone is too much.
    """
    if gravity_utilization >= 1:
        return 0.0
    if utilization <= 1:
        return 1.0
    return (1 - gravity_utilization) / (utilization - gravity_utilization)


def plate_layer(plan: AssemblyPlan) -> int:
    """The voxel layer ``k`` whose cubes rest on the plate (z = 0 in the build frame)."""
    e = plan.library.cube_edge
    cubes = np.flatnonzero(plan.types == 0)
    k = np.array([plan.components[i].voxel[2] for i in cubes])
    bottom = plan.coordinates[cubes, 2] - e / 2
    return int(np.median(k - np.round(bottom / e)))


def advice(
    plan: AssemblyPlan,
    check: LoadCaseCheck,
    *,
    gravity_margin: float,
    gravity: float | None = None,
) -> str:
    """What to change so that ``plan`` holds the load case of ``check``; "" when it holds.

    Args:
        plan: the plan the check was made on.
        check: one load case of `t2a.check_stability` (``report.load_cases``).
        gravity_margin: the finished structure's margin under gravity alone
            (``report.margin``; a lower bound is fine).
        gravity: m/s², as given to `t2a.check_stability` (default its ``GRAVITY``).

    Returns:
        Sentences joined by "; ", starting with "to hold ...", or "".
    """
    if check.stable:
        return ""
    if check.margin == 0:
        if gravity is None:
            from t2a.assembly.stability import GRAVITY

            gravity = GRAVITY
        return f"to hold {check.name}: " + _no_equilibrium(plan, check, gravity)
    if gravity_margin < 1:
        return (
            f"to hold {check.name}, the structure must first stand under its own weight "
            f"(it withstands only {gravity_margin:.2f} × gravity)"
        )
    weakest = check.weakest
    if weakest is None:
        return ""
    u_g = 0.0 if math.isinf(gravity_margin) else 1.0 / gravity_margin
    parts = []
    if weakest.kind == "cube-panel":
        parts.append(_panel(plan, check, weakest, u_g))
    else:
        parts.append(_face(plan, check, weakest))
    factor = safe_factor(1.0 / check.margin, u_g)
    scaled = ", ".join(
        f"{load.name or 'load'} {_n(factor * _size(load), down=True)}" for load in check.loads
    )
    parts.append(f"at {math.floor(100 * factor)}% of its loads ({scaled}) the structure holds")
    return f"to hold {check.name}: " + "; ".join(p for p in parts if p)


def with_advice(
    plan: AssemblyPlan,
    check: LoadCaseCheck,
    *,
    gravity_margin: float,
    gravity: float | None = None,
) -> LoadCaseCheck:
    """``check`` with its `advice` appended to its message (unchanged when it holds)."""
    text = advice(plan, check, gravity_margin=gravity_margin, gravity=gravity)
    if not text:
        return check
    return check.model_copy(update={"message": f"{check.message}; {text}"})


def _size(load: Load) -> float:
    return float(np.linalg.norm(load.force))


def _n(newtons: float, *, down: bool = False) -> str:
    """A force for a sentence: three significant digits, whole newtons from 100 N.

    ``down``: rounded towards zero, for a force that holds (never more than proven).
    """
    if newtons == 0 or not down:
        return f"{newtons:.0f} N" if abs(newtons) >= 100 else f"{newtons:.3g} N"
    unit = 10.0 ** min(0, math.floor(math.log10(abs(newtons))) - 2)
    text = f"{math.trunc(newtons / unit + 1e-9) * unit:.{max(0, -round(math.log10(unit)))}f}"
    return (text.rstrip("0").rstrip(".") if "." in text else text) + " N"


def _panel(plan: AssemblyPlan, check: LoadCaseCheck, weakest: ConnectionLoad, u_g: float) -> str:
    step = weakest.second
    panel = plan.components[step]
    where = f"the panel on face {panel.face} of voxel {panel.voxel}"
    used = f"{weakest.utilization:.0%} of its magnets' capacity ({weakest.mode})"
    on_it: list[tuple[Load, float]] = []
    for load in check.loads:
        force = -load_vector(plan, [load], 0.0)[6 * step : 6 * step + 3]
        if np.linalg.norm(force) > 1e-9:
            on_it.append((load, float(np.linalg.norm(force))))
    if not on_it:
        return f"{where} works hardest, at {used}"
    factor = safe_factor(weakest.utilization, u_g)
    carried = " and ".join(
        f"{_n(share)} of {load.name or 'a load'}"
        + (f" (its share of {_n(_size(load))})" if share < _size(load) - 1e-6 else "")
        for load, share in on_it
    )
    lower = ", ".join(
        f"{load.name or 'the load'} to {_n(factor * _size(load), down=True)}" for load, _ in on_it
    )
    spread = " or spread it over more panels" if any(load.labels for load, _ in on_it) else ""
    return (
        f"{where} carries {carried} and needs {used}: it holds {math.floor(100 * factor)}% "
        f"of that ({_n(factor * sum(share for _, share in on_it), down=True)}), "
        f"so lower {lower}{spread}"
    )


def _face(plan: AssemblyPlan, check: LoadCaseCheck, weakest: ConnectionLoad) -> str:
    a, b = weakest.voxels
    face = (
        f"the face between voxels {a} and {b} is the weakest "
        f"({weakest.mode}, {weakest.utilization:.0%} of its magnets' capacity)"
    )
    kp = plate_layer(plan)
    overhang = next(
        (set(o.voxels) for o in find_overhangs(plan, kp) if a in o.voxels or b in o.voxels), None
    )
    if overhang is None:
        return (
            face + f"; both cubes stand on columns to the plate: reinforce around it "
            f"(cubes beside voxels {a} and {b}) or lower the loads"
        )
    cubes = {c.voxel for c in plan.components if c.t == 0}
    depth = _depth_in(overhang, cubes)
    hanging = [v for v in (a, b) if v in overhang]
    target = max(hanging, key=lambda v: depth[v])
    out = (
        face
        + f", on an overhang of {len(overhang)} cube(s) held only by magnets: "
        + _column(plan, target, kp, cubes)
    )
    loaded = _loaded_voxels(plan, check) & overhang
    if loaded:
        far = max(sorted(loaded), key=lambda v: depth[v])
        if far != target and depth[far] > depth[target]:
            out += (
                f"; the loads also act on the overhang as far as voxel {far}, "
                f"{depth[far]} cube(s) from its support: " + _column(plan, far, kp, cubes)
            )
    return out


def _depth_in(overhang: set[Voxel], cubes: set[Voxel]) -> dict[Voxel, int]:
    """Per overhang cube, how many cubes away it is from a supported cube (1: touches one)."""
    steps = [tuple(int(v) for v in n) for n in NORMALS.astype(int)]
    depth: dict[Voxel, int] = {}
    queue: deque[Voxel] = deque()
    for v in overhang:
        near = ((v[0] + d[0], v[1] + d[1], v[2] + d[2]) for d in steps)
        if any(n in cubes and n not in overhang for n in near):
            depth[v] = 1
            queue.append(v)
    while queue:
        v = queue.popleft()
        for d in steps:
            n = (v[0] + d[0], v[1] + d[1], v[2] + d[2])
            if n in overhang and n not in depth:
                depth[n] = depth[v] + 1
                queue.append(n)
    return {v: depth.get(v, len(overhang)) for v in overhang}


def _column(plan: AssemblyPlan, top: Voxel, kp: int, cubes: set[Voxel]) -> str:
    """ "add a column of n cubes under voxel ... down to the plate", with what is in the way."""
    i, j, k = top
    missing = [(i, j, z) for z in range(k - 1, kp - 1, -1) if (i, j, z) not in cubes]
    covered = {
        tuple(int(v) for v in np.add(c.voxel, NORMALS[DIRECTIONS.index(c.face)]).astype(int))
        for c in plan.components
        if c.t == 1 and c.face is not None
    }
    blocked = [v for v in missing if v in covered]
    if len(missing) == 1:
        span = f"voxel {missing[0]}"
    elif len(missing) == missing[0][2] - missing[-1][2] + 1:  # no cube in between
        span = f"voxels {missing[0]} to {missing[-1]}"
    else:
        span = "voxels " + ", ".join(map(str, missing))
    text = f"add a column of {len(missing)} cube(s) under voxel {top} down to the plate ({span})"
    if blocked:
        text += f", moving the panels that cover voxel(s) {', '.join(map(str, blocked))}"
    return text


def _loaded_voxels(plan: AssemblyPlan, check: LoadCaseCheck) -> set[Voxel]:
    """Voxels of the cubes the case's loads act on (a panel's load: its cube's voxel)."""
    forces = -load_vector(plan, check.loads, 0.0).reshape(-1, 6)[:, :3]
    return {plan.components[i].voxel for i in np.flatnonzero(np.linalg.norm(forces, axis=1) > 1e-9)}


def _no_equilibrium(plan: AssemblyPlan, check: LoadCaseCheck, gravity: float) -> str:
    """Why nothing balances: the loads lift it, it slides, or it tips past its footprint."""
    lib = plan.library
    e = lib.cube_edge
    applied = -load_vector(plan, check.loads, gravity).reshape(-1, 6)
    centres = plan.coordinates[:, :3]
    force = applied[:, :3].sum(axis=0)
    moment = (np.cross(centres, applied[:, :3]) + applied[:, 3:]).sum(axis=0)
    if force[2] >= -1e-9:
        return f"the loads lift it off the plate (net {_n(force[2])} upward): lower them"
    press = -float(force[2])
    push = float(np.hypot(force[0], force[1]))
    reasons = []
    if push > lib.friction * press:
        reasons.append(
            f"it slides on the plate: the horizontal push of {_n(push)} is more than the "
            f"plate's friction holds ({lib.friction:g} × {_n(press)} = "
            f"{_n(lib.friction * press)}); lower the horizontal loads or make it heavier"
        )
    kp = plate_layer(plan)
    base = np.array(
        [i for i, c in enumerate(plan.components) if c.t == 0 and c.voxel[2] == kp], dtype=int
    )
    z0 = float(centres[base, 2].min() - e / 2)
    # the point of the plate the resultant's line of action passes through
    at = np.array([(z0 * force[0] - moment[1]) / force[2], (moment[0] + z0 * force[1]) / force[2]])
    corners = centres[base, None, :2] + e / 2 * np.array([[-1, -1], [-1, 1], [1, -1], [1, 1]])
    corners = corners.reshape(-1, 2)
    if not _inside(at, corners):
        # rounded for the sentence; + 0.0: no -0.00
        lo, hi, at = (np.round(v, 2) + 0.0 for v in (corners.min(0), corners.max(0), at))
        reasons.append(
            f"it tips: its weight and the loads press on the plate at "
            f"({at[0]:.2f}, {at[1]:.2f}) m, outside the footprint of its cubes on the plate "
            f"(x {lo[0]:.2f} to {hi[0]:.2f} m, y {lo[1]:.2f} to {hi[1]:.2f} m); widen the base "
            f"with cubes on the plate towards that point, or lower the loads"
        )
    if not reasons:
        reasons.append(
            "the plate's contact and friction cannot balance the loads, though neither "
            "sliding nor tipping alone explains it: lower the loads"
        )
    return "; ".join(reasons)


def _inside(point: np.ndarray, corners: np.ndarray) -> bool:
    """Whether a plate point lies in the convex hull of the footprint's corners (metres)."""
    from scipy.spatial import Delaunay

    return bool(Delaunay(corners).find_simplex(point[None, :])[0] >= 0)
