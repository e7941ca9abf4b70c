"""Where a `t2a.Load` acts: the bodies of a plan that carry it, as a load vector.

`load_vector` turns gravity and any loads into the right-hand side of the
stability program's equilibrium rows: for each body (build step) six numbers,
the force (N) and the moment about the body's centre (N·m) that its
connections must balance, in the build frame. A point load goes to the
component whose box holds the point (a panel before the cube it covers, when
the point is on both); a spread load is shared evenly by the panels of its
labels, each at its centre.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from t2a.assembly.components import component_boxes
from t2a.errors import PlanError
from t2a.models import AssemblyPlan
from t2a.models.loads import Load, LoadCase

__all__ = ["POINT_TOLERANCE", "as_cases", "gravity_vector", "load_vector"]

#: A point within this distance of a component's box is held by it (m).
POINT_TOLERANCE = 1e-3


def as_cases(loads: Iterable[Load | LoadCase] | None) -> tuple[LoadCase, ...]:
    """The load cases to check: each `LoadCase` as it is, loose `Load` s together as one."""
    if loads is None:
        return ()
    cases: list[LoadCase] = []
    loose: list[Load] = []
    for item in loads:
        if isinstance(item, LoadCase):
            cases.append(item)
        elif isinstance(item, Load):
            loose.append(item)
        else:
            raise PlanError(
                f"loads must be t2a.Load or t2a.LoadCase values, got {type(item).__name__}"
            )
    if loose:
        cases.insert(0, LoadCase(name="loads", loads=tuple(loose)))
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        raise PlanError(f"load case names must differ, got {names}")
    return tuple(cases)


def gravity_vector(plan: AssemblyPlan, gravity: float) -> np.ndarray:
    """(6 n,) the weight of every component, as its connections must balance it."""
    lib = plan.library
    mass = np.where(plan.types == 0, lib.cube_mass, lib.panel_mass)
    out = np.zeros(6 * len(plan.components))
    out[2::6] = mass * gravity
    return out


def load_vector(plan: AssemblyPlan, loads: Sequence[Load], gravity: float) -> np.ndarray:
    """(6 n,) gravity and ``loads``: per body the force and moment its connections balance.

    Raises:
        PlanError: a point no component holds, or labels without a panel in the plan.
    """
    out = gravity_vector(plan, gravity)
    centres = plan.coordinates[:, :3]
    boxes = component_boxes(plan) if any(load.at is not None for load in loads) else None
    for load in loads:
        force = np.asarray(load.force, float)
        if load.at is not None:
            assert boxes is not None
            bodies = np.array([_holder(plan, np.asarray(load.at, float), load, boxes)])
            points = np.asarray([load.at], float)
        else:
            bodies = _panels_of(plan, load)
            points = centres[bodies]
        share = force / len(bodies)
        for body, point in zip(bodies, points, strict=True):
            out[6 * body : 6 * body + 3] -= share
            out[6 * body + 3 : 6 * body + 6] -= np.cross(point - centres[body], share)
    return out


def _holder(
    plan: AssemblyPlan,
    point: np.ndarray,
    load: Load,
    boxes: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> int:
    lo, hi, is_panel = boxes
    gap = np.linalg.norm(np.maximum(lo - point, 0) + np.maximum(point - hi, 0), axis=1)
    near = np.flatnonzero(gap <= POINT_TOLERANCE)
    if len(near) == 0:
        best = int(np.argmin(gap))
        raise PlanError(
            f"no component holds the point {tuple(round(float(v), 4) for v in point)} m of "
            f"load {load.name or load.describe()!r}; the nearest (step {best}, voxel "
            f"{plan.components[best].voxel}) is {gap[best]:.3f} m away. Give a point on the "
            f"structure, in metres in the build frame"
        )
    # a panel carries what rests on it; then the nearest box
    return int(near[np.lexsort((gap[near], ~is_panel[near]))[0]])


def _panels_of(plan: AssemblyPlan, load: Load) -> np.ndarray:
    wanted = set(load.labels)
    bodies = np.array(
        [i for i, c in enumerate(plan.components) if c.t == 1 and c.label in wanted], dtype=int
    )
    if len(bodies) == 0:
        have = sorted({c.label for c in plan.components if c.t == 1 and c.label is not None})
        raise PlanError(
            f"load {load.name or load.describe()!r} is spread over label(s) "
            f"{', '.join(map(str, load.labels))}, which carry no panel in this plan; labels "
            f"with panels: {', '.join(map(str, have)) or 'none'}"
        )
    return bodies
