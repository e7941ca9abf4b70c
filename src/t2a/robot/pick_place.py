"""One component, one grasp, one table angle: the pick, the table's turn, the place.

`attempt` chains three steps that each return a small value or raise
`t2a.robot.results.StepFailure`: `pick` (to above the source, down, lift:
`Picked`), `turn` (the table turns while the arm waits above the source with
the part) and `place` (to pre-place, along the approach, back: `Placed`).
Each check says the scene it runs in (`SceneState`). Poses are 4x4 TCP poses
in the robot Base frame unless named build; joints in rad; angles in rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from t2a.models import Component
from t2a.models.feasibility import ComponentCheck, MotionStepCheck, Segment
from t2a.robot.context import CheckContext
from t2a.robot.frames import matrix_to_pose, pose_to_matrix
from t2a.robot.grasps import Grasp, candidates, place_frames
from t2a.robot.gripper import yaw_indices
from t2a.robot.paths import Leg, collide_path, line, there_and_back, transit
from t2a.robot.results import StepFailure, failed, failed_from, passed
from t2a.robot.state import SceneState

__all__ = ["Attempt", "Picked", "Placed", "attempt", "pick", "place", "turn"]


@dataclass(frozen=True, eq=False)
class Attempt:
    """What is tried: component ``index`` with ``grasp``, picked at ``table_from`` and
    placed at ``table_to`` (turntable angles, rad), ``picked`` panels gone from S1."""

    index: int
    comp: Component
    picked: int
    grasp: Grasp
    table_from: float
    table_to: float

    def before_pick(self) -> SceneState:
        """The scene on the way to the source: the part waits there."""
        return SceneState(placed=self.index, stack_picked=self.picked, table=self.table_from)

    def holding(self, hold: tuple[str, np.ndarray], table: float) -> SceneState:
        """The scene with the part in the gripper (``hold``: kind, part in the TCP frame)."""
        s = self.comp.s
        return SceneState.of(
            placed=self.index,
            holding=hold,
            source_parts=(s != 0, s != 1),
            stack_picked=self.picked + (s == 1),
            table=table,
        )

    def after_place(self) -> SceneState:
        """The scene with the part placed and the gripper empty."""
        s = self.comp.s
        return SceneState(
            placed=self.index + 1,
            source_parts=(s != 0, s != 1),
            stack_picked=self.picked + (s == 1),
            table=self.table_to,
        )


@dataclass(frozen=True, eq=False)
class Picked:
    """A pick that passed: the quarter turn, the part held, the arm above the source.

    Attributes:
        yaw: the grasp's quarter turn at the pick.
        hold: the part's kind and its pose in the TCP frame (4x4).
        t_above: the TCP above the source; ``q_above`` the joints there.
        segments: to above the source, down, and the lift.
        steps: ``above_pick``, ``pick`` and ``lift``, passed.
    """

    yaw: int
    hold: tuple[str, np.ndarray]
    t_above: np.ndarray
    q_above: np.ndarray
    segments: tuple[Segment, ...]
    steps: tuple[MotionStepCheck, ...]


@dataclass(frozen=True, eq=False)
class Placed:
    """A place that passed: the quarter turn, the joints at pre-place, the motion.

    Attributes:
        yaw: the grasp's quarter turn at the place.
        q_pre: the joints (rad) at pre-place, where the arm ends.
        segments: to pre-place, the approach and the retreat.
        steps: ``pre_place``, ``place`` and ``retreat``, passed.
    """

    yaw: int
    q_pre: np.ndarray
    segments: tuple[Segment, ...]
    steps: tuple[MotionStepCheck, ...]


def pick(ctx: CheckContext, att: Attempt, q_prev: np.ndarray) -> Picked:
    """To above the source from joints ``q_prev``, down onto the part, and lift it.

    The quarter turn with the least joint motion that passes wins.

    Raises:
        StepFailure: the first failure, when no quarter turn passes.
    """
    i, comp, lib = att.index, att.comp, ctx.lib
    source = pose_to_matrix(ctx.cell.pick_pose(comp.s, att.picked, lib.panel_thickness))
    up = np.eye(4)
    up[2, 3] = ctx.cell.safe_height
    tries = candidates(ctx, att.grasp.at_pick, yaw_indices(comp.kind, lib), source, up, q_prev)
    first: StepFailure | None = None
    for c in tries:
        if c.q is None:
            first = first or StepFailure(
                "above_pick", ctx.unreachable(c.before), c.before, reachable=False
            )
            continue
        t_above, t_pick = c.before, c.at
        hold = ("structural" if comp.s == 0 else "panel", np.linalg.inv(att.grasp.at_pick(c.yaw)))
        table = att.table_from
        try:
            into, q_above = transit(
                ctx,
                att.before_pick(),
                Leg("above_pick", i, False, table),
                q_prev,
                ctx.tcp_at(q_prev),
                c.q,
                t_above,
                ctx.tops[i],
            )
            down, length, speed = line(ctx, q_above, t_above, t_pick, "pick")
            collide_path(ctx, att.before_pick(), down, "pick", dense=False, tcp=t_pick)
            lift = att.holding(hold, table)
            collide_path(ctx, lift, down[::-1], "lift", dense=False, tcp=t_above)
        except StepFailure as f:
            first = first or f
            continue
        segments = (
            *into,
            *there_and_back(
                ctx,
                Leg("pick", i, False, table),
                Leg("lift", i, True, table),
                down,
                t_above,
                t_pick,
                length,
                speed,
            ),
        )
        steps = (
            passed("above_pick", t_above, q_above),
            passed("pick", t_pick, down[-1]),
            passed("lift", t_above, q_above),
        )
        return Picked(c.yaw, hold, t_above, q_above, segments, steps)
    assert first is not None
    raise first


def turn(ctx: CheckContext, att: Attempt, picked: Picked) -> Segment | None:
    """The table's turn from ``table_from`` to ``table_to``, the arm waiting above the
    source with the part; ``None`` when the angles are the same.

    Raises:
        StepFailure: the turn sweeps the structure into the arm (at ``pre_place``).
    """
    start, end = att.table_from, att.table_to
    if end == start:
        return None
    table = ctx.cell.turntable
    assert table is not None
    ctx.scene.set_state(att.holding(picked.hold, start))
    hits = ctx.scene.turn_collisions(picked.q_above, start, end, ctx.settings.resolution)
    if hits:
        raise StepFailure(
            "pre_place",
            f"the turntable's turn from {math.degrees(start):.0f} to "
            f"{math.degrees(end):.0f} deg sweeps the structure into the arm "
            f"waiting above the source: {hits[0]}",
            picked.t_above,
        )
    return Segment(
        kind="turn",
        step="pre_place",
        component=att.index,
        holding=True,
        path=np.array([picked.q_above, picked.q_above]),
        tcp_start=matrix_to_pose(picked.t_above),
        tcp_end=matrix_to_pose(picked.t_above),
        duration=table.turn_duration(start, end),
        table=(start, end),
    )


def place(ctx: CheckContext, att: Attempt, picked: Picked) -> Placed:
    """From above the source to pre-place, along the approach onto the target, and back.

    The approach and retreat are checked before the transit: they are cheap and
    fail more often. When the transit reaches pre-place with the base turned a
    full turn, the approach is checked again from there.

    Raises:
        StepFailure: the first failure, when no quarter turn passes.
    """
    i, comp, angle = att.index, att.comp, att.table_to
    target, back = place_frames(ctx, comp, angle)
    yaws = (
        yaw_indices(comp.kind, ctx.lib) if att.grasp.yaw_place is None else (att.grasp.yaw_place,)
    )
    tries = candidates(ctx, att.grasp.at_place, yaws, target, back, picked.q_above)
    carrying = att.holding(picked.hold, angle)
    first: StepFailure | None = None
    for c in tries:
        if c.q is None:
            first = first or StepFailure(
                "pre_place", ctx.unreachable(c.before), c.before, reachable=False
            )
            continue
        t_pre, t_place, q_pre = c.before, c.at, c.q
        try:
            approach, length, speed = _approach(ctx, att, carrying, q_pre, t_pre, t_place)
            over, q_goal = transit(
                ctx,
                carrying,
                Leg("pre_place", i, True, angle),
                picked.q_above,
                picked.t_above,
                q_pre,
                t_pre,
                ctx.tops[i],
            )
            if not np.allclose(q_goal, q_pre):  # reached with the base turned a full turn
                q_pre = q_goal
                approach, length, speed = _approach(ctx, att, carrying, q_pre, t_pre, t_place)
        except StepFailure as f:
            first = first or f
            continue
        segments = (
            *over,
            *there_and_back(
                ctx,
                Leg("place", i, True, angle),
                Leg("retreat", i, False, angle),
                approach,
                t_pre,
                t_place,
                length,
                speed,
            ),
        )
        steps = (
            passed("pre_place", t_pre, q_pre),
            passed("place", t_place, approach[-1]),
            passed("retreat", t_pre, q_pre),
        )
        return Placed(c.yaw, q_pre, segments, steps)
    assert first is not None
    raise first


def _approach(
    ctx: CheckContext,
    att: Attempt,
    carrying: SceneState,
    q_pre: np.ndarray,
    t_pre: np.ndarray,
    t_place: np.ndarray,
) -> tuple[np.ndarray, float, float]:
    """The straight approach from pre-place, checked holding the part and back without it."""
    ctx.scene.set_state(carrying)
    if ctx.scene.collisions(q_pre):  # standing at pre-place: no path can help
        raise StepFailure("pre_place", f"collision: {ctx.scene.collisions(q_pre)[0]}", t_pre)
    approach, length, speed = line(ctx, q_pre, t_pre, t_place, "place")
    collide_path(ctx, carrying, approach, "place", dense=False, tcp=t_place)
    collide_path(ctx, att.after_place(), approach[::-1], "retreat", dense=False, tcp=t_pre)
    return approach, length, speed


def attempt(
    ctx: CheckContext, att: Attempt, q_prev: np.ndarray
) -> tuple[ComponentCheck, np.ndarray]:
    """Pick, turn and place; the component's result and the joints (rad) the arm ends at.

    A failing attempt leaves the arm where it was (``q_prev``).
    """
    i, comp, grasp = att.index, att.comp, att.grasp
    cell = ctx.cell
    if comp.s == 1 and att.picked >= cell.s1_count:
        return failed(
            i,
            comp,
            "above_pick",
            f"the S1 panel stack is empty after {cell.s1_count} panels and the cell "
            "has no refill (set Cell.s1_refill_input, or a larger Cell.s1_count)",
        ), q_prev
    try:
        picked = pick(ctx, att, q_prev)
        turned = turn(ctx, att, picked)
    except StepFailure as f:
        return failed_from(i, comp, f), q_prev
    shift = (float(grasp.shift[0]), float(grasp.shift[1]))
    tilt = (float(grasp.tilt[0]), float(grasp.tilt[1]))
    try:
        placed = place(ctx, att, picked)
    except StepFailure as f:
        bad = failed_from(i, comp, f)
        steps = [
            *picked.steps,
            *(s for s in bad.steps if s.step in ("pre_place", "place", "retreat")),
        ]
        return ComponentCheck(
            index=i,
            kind=comp.kind,
            label=comp.label,
            pose=comp.pose,
            steps=tuple(steps),
            grasp_yaw=(picked.yaw, 0 if grasp.yaw_place is None else grasp.yaw_place),
            grasp_shift=shift,
            grasp_tilt=tilt,
            table_angle=att.table_to,
        ), q_prev
    segments = [*picked.segments, *(() if turned is None else (turned,)), *placed.segments]
    cycle = sum(s.duration for s in segments) + 2 * ctx.settings.gripper_time
    return ComponentCheck(
        index=i,
        kind=comp.kind,
        label=comp.label,
        pose=comp.pose,
        steps=(*picked.steps, *placed.steps),
        segments=tuple(segments),
        grasp_yaw=(picked.yaw, placed.yaw),
        grasp_shift=shift,
        grasp_tilt=tilt,
        cycle_time=cycle,
        table_angle=att.table_to,
    ), placed.q_pre
