"""`check_plan`: prove, before anyone presses play, that the robot can build a plan.

For every component, in build order, the six steps of the paper's algorithm
(above pick, pick, lift, pre-place, place, retreat) are solved with IK, each
seeded from the previous solution so the arm stays close to where it was; the
grasp may turn by quarter turns about the TCP axis (the parts are symmetric) and
the turn the arm reaches with the least joint motion that passes the checks is
kept. Every motion is then sampled as it will run (joint-space straight line for
transit moves, straight TCP line for approach and retreat) and checked for
collisions of the arm, gripper and held component with the plate, the sources
and the components already placed. Ruckig times each segment.

With a turntable (`t2a.Turntable`, the default cell has one, stopping every
15°) a component the arm cannot place at the table's current angle is tried at
the table's other stops, smallest turn first: the table turns after the lift,
while the arm waits above the source holding the part, and the turn's sweep of
the structure is checked against the arm. When the S1 stack runs empty the
operator refills it (`Cell.s1_refill_input`).

Before any motion, cheap screens (`t2a.robot.screen`) fail the components
that rest beside the plate or that no table angle brings within reach; they
are grouped by cause in `FeasibilityReport.findings` (one summary line each)
and cost no motion check. The rest are checked in full, each angle screened
first, so a failing component costs about as much as a passing one.

This module runs the plan in build order and returns the report; the work is
in `t2a.robot.component` (one component over the table's angles),
`t2a.robot.pick_place` (one grasp), `t2a.robot.grasps`, `t2a.robot.paths`
and `t2a.robot.results`, over the fixed `t2a.robot.context.CheckContext`.
"""

from __future__ import annotations

import numpy as np

from t2a.errors import FeasibilityError
from t2a.models import AssemblyPlan, Cell
from t2a.models.feasibility import ComponentCheck, FeasibilityReport, MotionLimits, Segment
from t2a.robot.component import check_component
from t2a.robot.context import CheckContext, CheckSettings
from t2a.robot.gripper import MAX_GRASP_SHIFT, MAX_GRASP_TILT
from t2a.robot.kinematics import URArm
from t2a.robot.motion import motion_limits
from t2a.robot.paths import Leg, transit
from t2a.robot.report import plan_digest
from t2a.robot.results import OUT_OF_REACH, StepFailure, at_every_angle, failed_from
from t2a.robot.screen import screen_components
from t2a.robot.state import SceneState

__all__ = ["check_plan"]


def check_plan(
    plan: AssemblyPlan,
    cell: Cell | None = None,
    *,
    arm: URArm | None = None,
    speed: float = 0.5,
    limits: MotionLimits | None = None,
    margin: float = 0.001,
    resolution: float = 0.01,
    gripper_time: float = 0.5,
    search_placement: bool = False,
    max_grasp_shift: float = MAX_GRASP_SHIFT,
    max_grasp_tilt: float = MAX_GRASP_TILT,
) -> FeasibilityReport:
    """Check every step of every component of ``plan`` in ``cell``.

    Components are placed with the turntable at the angle they need (the current
    one when it works: `ComponentCheck.table_angle`, turn segments in the motion);
    a component resting on the plate must stand on it.

    Args:
        plan: the assembly plan (build frame).
        cell: the robot cell; default ``plan.cell``.
        arm: the arm model; default the cell's robot (``URArm(cell.robot)``).
        speed: fraction of the joint speed limits to plan transit moves with.
        limits: explicit motion limits (overrides ``speed``).
        margin: shrink of component boxes per side (m), so flush contact is not a collision.
        resolution: largest distance (m) any point of the arm moves between collision
            samples on transit moves, and the IK point spacing on straight moves.
        gripper_time: seconds per gripper close or open, added to the cycle times.
        search_placement: first move the structure on the plate (x, y, yaw) to where
            the most components are reachable (`t2a.robot.placement.search_placement`).
        max_grasp_shift: how far a panel's grasp may move off the centre of its outer
            face when the centred grasp fails at place, as a fraction of the panel side
            per in-plane axis (what its gripping openings allow; 0 keeps every grasp
            centred). The shift chosen is in `ComponentCheck.grasp_shift`.
        max_grasp_tilt: how far (rad) the tool may tilt off a vertical panel's normal,
            coming down onto it, in the same search (0 keeps it square); the tilt
            chosen is in `ComponentCheck.grasp_tilt`.

    Returns:
        A `FeasibilityReport`: per component and step reachable, collision-free and
        why not, plus the checked motion. Infeasible plans are reported, not raised;
        call ``report.raise_if_infeasible()`` to turn failures into an error.

    Raises:
        FeasibilityError: the cell itself is unusable (home outside the limits or in
            collision) or a component names the wrong source.
    """
    cell = cell or plan.cell
    arm = arm or URArm(cell.robot)
    limits = limits or motion_limits(arm.params, speed=speed)
    settings = CheckSettings(
        margin=margin,
        resolution=resolution,
        gripper_time=gripper_time,
        max_grasp_shift=max_grasp_shift,
        max_grasp_tilt=max_grasp_tilt,
    )
    digest = plan_digest(plan)  # of the plan as given: the one the executors get
    offset = (0.0, 0.0, 0.0)
    if search_placement:
        from t2a.robot.placement import apply_placement
        from t2a.robot.placement import search_placement as _search

        found = _search(plan, cell, arm=arm)
        plan = apply_placement(plan, found.x, found.y, found.yaw)
        offset = (found.x, found.y, found.yaw)
    ctx = CheckContext(plan, cell, arm, limits, settings)
    home = _checked_home(ctx)
    hopeless, findings = screen_components(ctx)
    comps, q, picked, table = _build(ctx, home, hopeless)
    final, final_reason = _return_home(ctx, q, home, picked, table)
    ok = not final_reason and all(c.ok for c in comps)
    total = sum(c.cycle_time for c in comps) + sum(s.duration for s in final)
    return FeasibilityReport(
        robot=arm.params.name,
        ok=ok,
        home=home,
        tcp=cell.gripper.tcp,
        components=tuple(comps),
        final=final,
        limits=limits,
        gripper_time=gripper_time,
        margin=margin,
        resolution=resolution,
        placement=offset,
        total_time=total,
        final_reason=final_reason,
        plan_digest=digest,
        findings=findings,
    )


def _checked_home(ctx: CheckContext) -> np.ndarray:
    """The cell's home joints (rad), refused outside the limits or in collision.

    Raises:
        FeasibilityError: home is outside the joint limits or collides.
    """
    arm, home = ctx.arm, np.asarray(ctx.cell.home_q, float)
    if not arm.within_limits(home):
        raise FeasibilityError(
            f"the cell's home configuration {np.round(home, 3).tolist()} rad is outside the "
            f"{arm.params.name} joint limits; set Cell.home_q within them"
        )
    ctx.scene.set_state(SceneState())
    hits = ctx.scene.collisions(home)
    if hits:
        raise FeasibilityError(
            f"the cell's home configuration collides ({hits[0]}); choose another Cell.home_q"
        )
    return home


def _build(
    ctx: CheckContext, home: np.ndarray, hopeless: dict[int, StepFailure]
) -> tuple[list[ComponentCheck], np.ndarray, int, float]:
    """Every component in build order from ``home``; those in ``hopeless`` (failed by
    the screens, `t2a.robot.screen.screen_components`) fail at once.

    Returns:
        The results, the joints (rad) the arm ends at, the panels taken from the S1
        stack since its last refill, and the turntable's final angle (rad).
    """
    cell = ctx.cell
    q, picked, table = home, 0, 0.0
    searched = 0  # failing panels that got the grasp search
    comps = []
    for i, comp in enumerate(ctx.plan.components):
        refill = comp.s == 1 and picked >= cell.s1_count and cell.s1_refill_input is not None
        if refill:  # the operator refills the stack before this pick
            picked = 0
        if i in hopeless:
            fail = hopeless[i]
            result = failed_from(i, comp, fail)
            if not fail.reachable:
                n = len(ctx.stops)
                result = at_every_angle(result, ctx.stops[0], {OUT_OF_REACH: n})
        else:
            search = searched < ctx.settings.max_grasp_searches
            result, q = check_component(ctx, i, comp, q, picked, table, search_grasps=search)
            searched += comp.kind == "panel" and not result.ok
        if refill:
            result = result.model_copy(update={"refill": True})
        if result.ok:
            table = result.table_angle
        # a failing component is skipped by forced programs: the stack keeps its panel
        picked += comp.s == 1 and result.ok
        comps.append(result)
    return comps, q, picked, table


def _return_home(
    ctx: CheckContext, q: np.ndarray, home: np.ndarray, picked: int, table: float
) -> tuple[tuple[Segment, ...], str]:
    """The way back from joints ``q`` to ``home`` (rad) after the build, and why it fails
    ('' when it does not); the table stands at ``table`` (rad)."""
    if np.allclose(q, home):
        return (), ""
    state = SceneState(placed=len(ctx.plan.components), stack_picked=picked, table=table)
    leg = Leg("home", -1, False, table)
    try:
        segs, _ = transit(ctx, state, leg, q, ctx.tcp_at(q), home, ctx.tcp_at(home), ctx.tops[-1])
    except StepFailure as f:
        return (), f"the way back home: {f.reason}"
    return tuple(segs), ""
