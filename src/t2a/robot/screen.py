"""Cheap screens before the motion check: the plate, the reach, standing still.

The motion check of one component at one table angle
(`t2a.robot.pick_place.attempt`: the pick, the transit, straight lines, every
collision sample) costs a tenth to a third of a second on a plan of a few
hundred parts. A component that cannot be built must not pay it at every
angle, and a plan that cannot be built must say so in seconds. The screens
here cost far less and decide nothing the full check would decide otherwise:

- `off_plate`: a component resting on the plate must stand on it (the
  turntable's round top, or the square plate of a cell without one).
- `reach_failure`: inverse kinematics in closed form
  (`t2a.robot.kinematics.analytic_ik`, about 0.15 ms a pose, no collision
  model) of the pre-place and place poses at one table angle. A pose without
  a joint solution within the limits is out of reach whatever the grasp's
  shift or the path; a turn of the grasp about the TCP axis changes only the
  last joint, so one turn is tried when the TCP lies on the flange axis.
- `screen_plan`: every component of a plan against the plate and against the
  reach at every table angle, grouped by cause into `Finding` values (one line
  each in `FeasibilityReport.summary`, not one per component).

Poses are 4x4 TCP poses in the robot Base frame unless named build; lengths
in m, angles in rad.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from t2a.models import AssemblyPlan, Cell, Component
from t2a.models.feasibility import Finding, Step
from t2a.robot.context import CheckContext
from t2a.robot.frames import held_size, pose_to_matrix
from t2a.robot.grasps import place_frames
from t2a.robot.gripper import yaw_indices
from t2a.robot.kinematics import URArm, analytic_ik
from t2a.robot.results import StepFailure

__all__ = [
    "footprint_reach",
    "off_plate",
    "reach_failure",
    "screen_components",
    "screen_plan",
    "solvable",
]


def footprint_reach(ctx: CheckContext, comp: Component) -> tuple[float, float] | None:
    """How far a component resting on the plate reaches from the plate centre (m).

    Returns ``None`` for a component not resting on the plate (its box above z = 0:
    parts higher up may overhang as the structure holds them); with a turntable
    ``(r, r)``, the radius its footprint reaches; without one the reach along the
    build x and y axes.
    """
    pose = pose_to_matrix(comp.pose)
    half = 0.5 * np.abs(pose[:3, :3]) @ held_size(comp.kind, ctx.lib)
    if pose[2, 3] - half[2] > 1e-3:
        return None
    x, y = abs(pose[0, 3]) + half[0], abs(pose[1, 3]) + half[1]
    if ctx.cell.turntable is not None:
        r = math.hypot(x, y)
        return r, r
    return float(x), float(y)


def _limits(cell: Cell) -> tuple[float, float]:
    """The plate's reach limits (m) matching `footprint_reach`."""
    if cell.turntable is not None:
        return cell.turntable.radius, cell.turntable.radius
    w, d = cell.plate_size
    return w / 2, d / 2


def off_plate(ctx: CheckContext, comp: Component) -> str:
    """Why ``comp`` would stand beside the plate instead of on it ('' when it is on it)."""
    reach = footprint_reach(ctx, comp)
    lim = _limits(ctx.cell)
    if reach is None or (reach[0] <= lim[0] + 1e-6 and reach[1] <= lim[1] + 1e-6):
        return ""
    if ctx.cell.turntable is not None:
        return (
            f"it stands off the plate: its footprint reaches {reach[0]:.3f} m from the "
            f"plate centre, the turntable's top has a radius of {lim[0]} m "
            "(scale or move the structure, or set a larger Turntable.radius)"
        )
    w, d = ctx.cell.plate_size
    return (
        f"it stands off the plate: its footprint reaches ({reach[0]:.3f}, "
        f"{reach[1]:.3f}) m from the plate centre, the plate is {w} x {d} m "
        "(scale or move the structure, or set a larger Cell.plate_size)"
    )


def _yaws(ctx: CheckContext, comp: Component) -> tuple[int, ...]:
    """The grasp's quarter turns whose reach can differ: one when the TCP is on the flange
    axis and the last joint turns a full turn either way (the turn moves only that joint)."""
    x, y, _, rx, ry, _ = (float(v) for v in ctx.cell.gripper.tcp)
    on_axis = max(abs(x), abs(y), abs(rx), abs(ry)) < 1e-12
    arm = ctx.arm
    if on_axis and arm.upper[5] - arm.lower[5] >= 2 * math.pi - 1e-9:
        return (0,)
    return yaw_indices(comp.kind, ctx.lib)


def solvable(arm: URArm, tool0: np.ndarray, ref: np.ndarray) -> bool:
    """Whether ``tool0`` (Base frame) has a closed-form solution within the joint limits."""
    return any(arm.into_limits(q, ref) is not None for q in analytic_ik(arm.params, tool0))


def reach_failure(ctx: CheckContext, i: int, angle: float) -> StepFailure | None:
    """Why the centred grasp of component ``i`` is out of reach with the table at ``angle``.

    ``angle`` in rad. ``None`` when some quarter turn reaches both pre-place and
    place; else the failure (``reachable=False``) of the first pose no turn reaches.
    """
    comp = ctx.plan.components[i]
    target, back = place_frames(ctx, comp, angle, ctx.poses[i])
    home = np.asarray(ctx.cell.home_q, float)
    first: StepFailure | None = None
    for k in _yaws(ctx, comp):
        g = ctx.centred[comp.kind][k]
        poses: tuple[tuple[Step, np.ndarray], ...] = (
            ("pre_place", ctx.tcp_base(back @ target @ g)),
            ("place", ctx.tcp_base(target @ g)),
        )
        for step, t in poses:
            if not solvable(ctx.arm, t @ ctx.tcp_inv, home):
                first = first or StepFailure(step, ctx.unreachable(t), t, reachable=False)
                break
        else:
            return None
    return first


def screen_components(
    ctx: CheckContext, indices: Sequence[int] | None = None
) -> tuple[dict[int, StepFailure], tuple[Finding, ...]]:
    """The components (all, or ``indices``) that fail before any motion is checked.

    A component fails when it rests beside the plate, or when no table angle
    (`CheckContext.stops`) brings its pre-place and place within reach.

    Returns:
        ``{index: failure}`` (for one out of reach, at the first stop) and the
        findings grouping them by cause, one per cause.
    """
    out: dict[int, StepFailure] = {}
    off: list[tuple[int, float]] = []
    far: list[int] = []
    comps = ctx.plan.components
    for i in range(len(comps)) if indices is None else indices:
        comp = comps[i]
        why = off_plate(ctx, comp)
        if why:
            reach = footprint_reach(ctx, comp)
            assert reach is not None
            off.append((i, max(reach)))
            out[i] = StepFailure("place", why, ctx.tcp_base(ctx.poses[i]))
            continue
        first: StepFailure | None = None
        for angle in ctx.stops:
            fail = reach_failure(ctx, i, angle)
            if fail is None:
                break
            first = first or fail
        else:
            assert first is not None
            far.append(i)
            out[i] = first
    findings = []
    if off:
        findings.append(_off_finding(ctx.cell, off))
    if far:
        findings.append(_far_finding(ctx, far))
    return out, tuple(findings)


def _off_finding(cell: Cell, off: list[tuple[int, float]]) -> Finding:
    n, widest = len(off), max(r for _, r in off)
    if cell.turntable is not None:
        where = f"off the turntable's top ({cell.turntable.radius} m radius)"
        fix = "set a larger Turntable.radius"
    else:
        w, d = cell.plate_size
        where = f"off the {w} x {d} m plate"
        fix = "set a larger Cell.plate_size"
    return Finding(
        cause="off_plate",
        components=tuple(i for i, _ in off),
        message=f"{n} component(s) rest {where}: the structure's footprint reaches "
        f"{widest:.2f} m from the plate centre; scale the structure down, move it on the "
        f"plate (check_plan(..., search_placement=True)) or {fix}",
    )


def _far_finding(ctx: CheckContext, far: list[int]) -> Finding:
    comps = ctx.plan.components
    top = max(float(comps[i].pose[2]) for i in far)
    dist = [float(np.hypot(*(ctx.base_inv @ ctx.poses[i])[:2, 3])) for i in far]
    turning = "at every turntable angle" if len(ctx.stops) > 1 else "from the fixed plate"
    return Finding(
        cause="out_of_reach",
        components=tuple(far),
        message=f"{len(far)} component(s) are out of the arm's reach {turning} (no joint "
        f"solution at pre-place or place; the highest at z = {top:.2f} m, up to "
        f"{max(dist):.2f} m from the base axis at angle 0; {ctx.arm.params.name} reach "
        f"{ctx.arm.params.reach} m to the flange): build the object lower or smaller, or "
        "move the robot closer (Cell.base_pose)",
    )


def screen_plan(
    plan: AssemblyPlan, cell: Cell | None = None, *, arm: URArm | None = None
) -> tuple[Finding, ...]:
    """What the cheap screens find wrong with ``plan`` in ``cell``, in well under a second
    for a plan of hundreds of components: no collision model, no motion.

    An empty tuple does not prove the plan buildable (`t2a.check_plan` does);
    a finding proves that the components it names cannot be built as planned.

    Args:
        plan: the plan (build frame).
        cell: the robot cell; default ``plan.cell``.
        arm: the arm model; default the cell's robot.
    """
    from t2a.robot.context import CheckSettings
    from t2a.robot.motion import motion_limits

    cell = cell or plan.cell
    arm = arm or URArm(cell.robot)
    ctx = CheckContext(plan, cell, arm, motion_limits(arm.params), CheckSettings())
    return screen_components(ctx)[1]
