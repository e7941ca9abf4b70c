"""One component of a plan, checked over the turntable's angles and with other grasps.

`check_component` tries the table's current angle first (a turn happens only
when it fails), then the table's other stops (`t2a.Turntable.step`, 15° by
default), smallest turn first. Each angle passes three screens, cheapest
first, before the full motion check (`t2a.robot.pick_place.attempt`):

1. reach (`t2a.robot.screen.reach_failure`): closed-form IK of pre-place and
   place, a fraction of a millisecond; an angle out of reach is never tried
   again, by any grasp;
2. standing still (`t2a.robot.grasps.screen`): IK with every branch and no
   collision at pre-place and place, for any quarter turn of the grasp;
3. the full check, for at most `CheckSettings.max_angle_tries` angles.

At most `CheckSettings.max_angles` angles get the second screen. The first
angle whose full check passes wins. When no angle passes with the centred
grasp, a panel whose centred grasp collides at a place step tries grasp points
off the centre of its outer face and tilted tools
(`t2a.robot.gripper.grasp_candidates`) at the first
`CheckSettings.max_grasp_angles` such angles, at most
`CheckSettings.max_grasp_screens` screened and `max_grasp_tries` checked in
full. A failing component reports the
failure that came nearest to passing (motion over standing still over reach)
and how every angle ended. Angles in rad, lengths in m.

A component taken off the structure (``drop``, `t2a.robot.edit_check`) goes
through the same angles, screens and grasps: they test the arm at its pose in
the structure, which a removal reaches at ``above_pick`` and ``pick``, and a
failure there is named so.
"""

from __future__ import annotations

import math

import numpy as np

from t2a.errors import FeasibilityError
from t2a.models import Component
from t2a.models.feasibility import ComponentCheck, Step
from t2a.robot.context import CheckContext
from t2a.robot.frames import pose_to_matrix, table_turn
from t2a.robot.grasps import Grasp, screen
from t2a.robot.gripper import grasp_candidates, yaw_indices
from t2a.robot.paths import Leg, transit
from t2a.robot.pick_place import Attempt, attempt
from t2a.robot.results import (
    MOTION_FAILS,
    NOT_TRIED,
    OUT_OF_REACH,
    STANDING_HIT,
    StepFailure,
    at_every_angle,
    failed,
    failed_from,
)
from t2a.robot.screen import off_plate, reach_failure
from t2a.robot.state import SceneState

__all__ = ["check_component", "table_angles"]


def _wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def table_angles(stops: tuple[float, ...], table: float) -> list[float]:
    """The table's ``stops`` (rad) in the order they are tried with the table at ``table``:
    the current angle first, then the smallest turn, counter-clockwise before clockwise."""
    return sorted(stops, key=lambda a: (round(abs(_wrap(a - table)), 9), -a))


def check_component(
    ctx: CheckContext,
    i: int,
    comp: Component,
    q_prev: np.ndarray,
    picked: int,
    table: float,
    *,
    search_grasps: bool = True,
    drop: np.ndarray | None = None,
) -> tuple[ComponentCheck, np.ndarray]:
    """Check component ``i`` from joints ``q_prev`` (rad), the table at ``table`` (rad).

    ``picked`` panels are gone from the S1 stack. Out-of-reach poses are not
    retried with other grasps: a few centimetres do not bring them in; a
    candidate grasp that fails the screen is skipped before its motion is
    checked. ``search_grasps=False`` leaves out the off-centre and tilted grasps.
    With ``drop`` (a pose on its stack, build frame) the component, standing in
    the structure, is taken off and put down there (`Attempt`).

    Returns:
        The component's result, and the joints the arm ends at (``q_prev`` when it fails).

    Raises:
        FeasibilityError: the component names the wrong source for its kind.
    """
    if (comp.kind == "structural") != (comp.s == 0):
        raise FeasibilityError(
            f"component {i} is a {comp.kind} picked from source S{comp.s}; cubes come "
            f"from S0 and panels from S1. Fix the plan (t2a.plan_assembly sets this)."
        )
    at_target = ctx.tcp_base(pose_to_matrix(comp.pose))
    removing = drop is not None
    if comp.approach[2] > 0.5:
        return failed(
            i,
            comp,
            "above_pick" if removing else "pre_place",
            f"the approach {np.round(comp.approach, 3).tolist()} comes up from below; the "
            "gripper places only from above or from the side (leave downward faces out)",
            tcp=at_target,
        ), q_prev
    off = off_plate(ctx, comp)
    if off:
        step: Step = "pick" if removing else "place"
        return failed(i, comp, step, off, reachable=True, tcp=at_target), q_prev
    ctx.scene.excuse(ctx.corners.get(i, ()))
    settings = ctx.settings
    angles = table_angles(ctx.stops, table)
    outcomes = dict.fromkeys((OUT_OF_REACH, STANDING_HIT, MOTION_FAILS, NOT_TRIED), 0)
    best: tuple[int, float, ComponentCheck] | None = None  # how near it came, angle, result
    retry: list[float] = []  # angles whose centred grasp collides at a place step
    screened = tried = 0
    centred = Grasp(comp.kind, ctx.lib)
    quarters = [(np.zeros(2), np.zeros(2), k) for k in yaw_indices(comp.kind, ctx.lib)]
    for angle in angles:
        far = _in_structure(reach_failure(ctx, i, angle), removing)
        if far is not None:
            outcomes[OUT_OF_REACH] += 1
            if best is None:
                best = (0, angle, failed_from(i, comp, far))
            continue
        if screened >= settings.max_angles or tried >= settings.max_angle_tries:
            outcomes[NOT_TRIED] += 1
            continue
        screened += 1
        fail = _in_structure(screen(ctx, i, comp, picked, angle, quarters, q_prev), removing)
        if fail is None:
            tried += 1
            att = Attempt(i, comp, picked, centred, table, angle, drop)
            result, q = attempt(ctx, att, q_prev)
            if result.ok:
                stuck = _stranded(ctx, i, comp, picked, result.table_angle, q, removing=removing)
                if stuck is None:
                    return result, q
                result = failed(i, comp, "retreat", stuck, reachable=True, tcp=ctx.tcp_at(q))
            outcomes[MOTION_FAILS] += 1
            rank = 2
        else:
            result = failed_from(i, comp, fail)
            outcomes[STANDING_HIT] += 1
            rank = 1
        if best is None or rank > best[0]:
            best = (rank, angle, result)
        bad = result.failure()
        near = ("above_pick", "pick", "lift") if removing else ("pre_place", "place", "retreat")
        if bad is not None and bad.step in near and bad.reachable:
            retry.append(angle)
    assert best is not None
    wide = max(settings.max_grasp_shift, settings.max_grasp_tilt) > 0
    if comp.kind == "panel" and wide and search_grasps:
        budget = [settings.max_grasp_tries, settings.max_grasp_screens]  # left, all angles
        for angle in retry[: settings.max_grasp_angles]:
            found = _grasp_search(ctx, i, comp, q_prev, picked, table, angle, budget, drop)
            if found is not None:
                return found
    return at_every_angle(best[2], best[1], outcomes), q_prev


def _in_structure(fail: StepFailure | None, removing: bool) -> StepFailure | None:
    """A screen's failure at the pose in the structure, named for the step that goes there:
    ``pre_place`` and ``place`` when building, ``above_pick`` and ``pick`` when taking off."""
    if fail is None or not removing:
        return fail
    step: Step = "above_pick" if fail.step == "pre_place" else "pick"
    reason = fail.reason.replace("at pre-place", "above the part").replace(
        "at place", "at the part"
    )
    return StepFailure(step, reason, fail.tcp, reachable=fail.reachable)


def _stranded(
    ctx: CheckContext,
    i: int,
    comp: Component,
    picked: int,
    angle: float,
    q: np.ndarray,
    *,
    removing: bool = False,
) -> str | None:
    """Why the arm cannot go on from joints ``q`` (rad) after placing component ``i``
    (or, ``removing``, after putting it down on its stack), or None.

    Only an arm that ends with its upper arm below the shoulder's horizontal
    (shoulder lift, wrapped, in (0, pi) rad) is tested, by the transit back to the
    cell's home joints with the component in place and the table at ``angle``
    (rad): from such a fold the moves to the sources can sweep the arm through
    the S1 stack or the plate, and the next components would all start there.
    """
    lift = math.remainder(float(q[1]), 2 * math.pi)
    if not 0.0 < lift < math.pi:
        return None
    home = np.asarray(ctx.cell.home_q, float)
    placed = i if removing else i + 1
    stack = picked + (comp.s == 1) * (-1 if removing else 1)
    state = SceneState(placed=placed, stack_picked=stack, table=angle)
    try:
        transit(
            ctx,
            state,
            Leg("home", -1, False, angle),
            q,
            ctx.tcp_at(q),
            home,
            ctx.tcp_at(home),
            ctx.tops[placed],
        )
    except StepFailure as f:
        return (
            f"the arm ends folded below the shoulder (shoulder lift {lift:.2f} rad) and "
            f"cannot leave: {f.reason}"
        )
    return None


def _grasp_search(
    ctx: CheckContext,
    i: int,
    comp: Component,
    q_prev: np.ndarray,
    picked: int,
    table: float,
    angle: float,
    budget: list[int],
    drop: np.ndarray | None,
) -> tuple[ComponentCheck, np.ndarray] | None:
    """The first off-centre or tilted grasp of a panel that passes at ``angle``, if any.

    The table stands at ``table`` before the attempt; ``drop`` as for
    `check_component`. ``budget`` holds the number of full checks and of
    screens still allowed; each one spends one.
    """
    pose = table_turn(angle) @ pose_to_matrix(comp.pose)
    to_robot = ctx.base[:3, 3] - pose[:3, 3]
    to_robot[2] = 0.0
    norm = float(np.linalg.norm(to_robot))
    away = to_robot / norm if norm > 1e-9 else None
    settings = ctx.settings
    for shift, tilt in grasp_candidates(
        ctx.lib, pose[:3, :3], settings.max_grasp_shift, settings.max_grasp_tilt, away
    ):
        for k in yaw_indices(comp.kind, ctx.lib):
            if budget[0] <= 0 or budget[1] <= 0:
                return None
            budget[1] -= 1
            if screen(ctx, i, comp, picked, angle, [(shift, tilt, k)], q_prev) is not None:
                continue
            budget[0] -= 1
            grasp = Grasp(comp.kind, ctx.lib, shift, tilt, yaw_place=k)
            alt, q_alt = attempt(ctx, Attempt(i, comp, picked, grasp, table, angle, drop), q_prev)
            if alt.ok:
                return alt, q_alt
    return None
