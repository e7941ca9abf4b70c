"""One component, one grasp, one table angle: the pick, the table's turn, the place.

`attempt` chains three steps that each return a small value or raise
`t2a.robot.results.StepFailure`: `pick` (to above the source, down, lift:
`Picked`), `turn` (the table turns while the arm waits above the source with
the part) and `place` (to pre-place, along the approach, back: `Placed`).
Each check says the scene it runs in (`SceneState`). Poses are 4x4 TCP poses
in the robot Base frame unless named build; joints in rad; angles in rad.

The same steps take a part off the structure back onto its stack (an edit or
a disassembly, `t2a.robot.edit_check`): an `Attempt` with a ``drop`` pose picks
at the component's pose in the structure (``above_pick`` is ``h_safe`` back
along its approach, ``pick`` moves in along it, ``lift`` pulls the part off
against it) and places at ``drop`` on the stack from above (``pre_place``
``h_safe`` over it, ``place`` down, ``retreat`` up). The table turns first,
with the arm where the last step left it, to the angle the part is picked at.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from t2a.models import Component, ComponentLibrary
from t2a.models.feasibility import ComponentCheck, MotionStepCheck, Segment, Step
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
    placed at ``table_to`` (turntable angles, rad), ``picked`` panels gone from S1.

    With ``drop`` (a pose on the part's stack: build frame, m, rotation
    vector) the part is taken off the structure instead: the table turns to
    ``table_to`` first, the part is picked from its place in the structure
    (component ``index`` of the check's plan, standing until it is picked) and
    put down at ``drop``; ``picked`` panels are gone from a full S1 stack
    before it lands.
    """

    index: int
    comp: Component
    picked: int
    grasp: Grasp
    table_from: float
    table_to: float
    drop: np.ndarray | None = None

    @property
    def removing(self) -> bool:
        """The part comes off the structure onto its stack."""
        return self.drop is not None

    def pick_frames(self, ctx: CheckContext) -> tuple[np.ndarray, np.ndarray]:
        """The part where it is picked (cell frame, 4x4) and the move (4x4) to before it."""
        if self.removing:
            return place_frames(ctx, self.comp, self.table_to)
        lib = ctx.lib
        source = pose_to_matrix(ctx.cell.pick_pose(self.comp.s, self.picked, lib.panel_thickness))
        return source, _up(ctx)

    def place_frames(self, ctx: CheckContext) -> tuple[np.ndarray, np.ndarray]:
        """The part where it is placed (cell frame, 4x4) and the move (4x4) to before it."""
        if self.drop is not None:
            return pose_to_matrix(self.drop), _up(ctx)
        return place_frames(ctx, self.comp, self.table_to)

    def pick_grasp(
        self, lib: ComponentLibrary
    ) -> tuple[Callable[[int], np.ndarray], tuple[int, ...]]:
        """The grasp (TCP in the part frame per quarter turn) and the turns tried at the pick.

        A part taken off the structure is picked with the grasp a build places it
        with (its turn fixed when the grasp's is), and put down with the stack's.
        """
        if self.removing:
            return self.grasp.at_place, self._fixed(lib)
        return self.grasp.at_pick, yaw_indices(self.comp.kind, lib)

    def place_grasp(
        self, lib: ComponentLibrary
    ) -> tuple[Callable[[int], np.ndarray], tuple[int, ...]]:
        """The grasp and the quarter turns tried at the place (`pick_grasp` for removals)."""
        if self.removing:
            return self.grasp.at_pick, yaw_indices(self.comp.kind, lib)
        return self.grasp.at_place, self._fixed(lib)

    def _fixed(self, lib: ComponentLibrary) -> tuple[int, ...]:
        """The quarter turns at the part's place in the structure: the grasp's own, or all."""
        k = self.grasp.yaw_place
        return yaw_indices(self.comp.kind, lib) if k is None else (k,)

    def grasp_yaw(self, at_pick: int, at_place: int | None) -> tuple[int, int]:
        """`ComponentCheck.grasp_yaw` from the turns at the pick and the place.

        Ordered (at the source or stack, at the structure) for both directions, so
        `ComponentCheck.grasp` names the ends as a build does. An unknown turn is
        the grasp's own, or 0.
        """
        own = 0 if self.grasp.yaw_place is None else self.grasp.yaw_place
        if self.removing:
            return (0 if at_place is None else at_place, at_pick)
        return (at_pick, own if at_place is None else at_place)

    def before_pick(self) -> SceneState:
        """The scene on the way to the part: it waits at the source, or in the structure."""
        if self.removing:
            return SceneState(
                placed=self.index + 1,
                source_parts=(self.comp.s != 0, True),
                stack_picked=self.picked,
                table=self.table_to,
            )
        return SceneState(placed=self.index, stack_picked=self.picked, table=self.table_from)

    def holding(self, hold: tuple[str, np.ndarray], table: float) -> SceneState:
        """The scene with the part in the gripper (``hold``: kind, part in the TCP frame).

        A returned cube's place at S0 is empty; a returned panel lands on the stack.
        """
        s = self.comp.s
        return SceneState.of(
            placed=self.index,
            holding=hold,
            source_parts=(s != 0, s != 1 or self.removing),
            stack_picked=self.picked + (s == 1 and not self.removing),
            table=table,
        )

    def after_place(self) -> SceneState:
        """The scene with the part placed (in the structure or on its stack), the gripper empty."""
        s = self.comp.s
        if self.removing:
            return SceneState(
                placed=self.index, stack_picked=self.picked - (s == 1), table=self.table_to
            )
        return SceneState(
            placed=self.index + 1,
            source_parts=(s != 0, s != 1),
            stack_picked=self.picked + (s == 1),
            table=self.table_to,
        )


def _up(ctx: CheckContext) -> np.ndarray:
    """The move (4x4) ``h_safe`` straight up, to above a part on a source or a stack."""
    up = np.eye(4)
    up[2, 3] = ctx.cell.safe_height
    return up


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
    source, up = att.pick_frames(ctx)
    grip, yaws = att.pick_grasp(lib)
    tries = candidates(ctx, grip, yaws, source, up, q_prev)
    first: StepFailure | None = None
    for c in tries:
        if c.q is None:
            first = first or StepFailure(
                "above_pick", ctx.unreachable(c.before), c.before, reachable=False
            )
            continue
        t_above, t_pick = c.before, c.at
        hold = ("structural" if comp.s == 0 else "panel", np.linalg.inv(grip(c.yaw)))
        table = att.table_to if att.removing else att.table_from
        try:
            into, q_above = transit(
                ctx,
                att.before_pick(),
                Leg("above_pick", i, False, table),
                q_prev,
                ctx.tcp_at(q_prev),
                c.q,
                t_above,
                ctx.tops[i + att.removing],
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


def turn(
    ctx: CheckContext, att: Attempt, picked: Picked | None, q_wait: np.ndarray | None = None
) -> Segment | None:
    """The table's turn from ``table_from`` to ``table_to``; ``None`` when the angles agree.

    The arm waits above the source holding the part (``picked``); for a part
    taken off the structure (``picked`` None) it waits empty at ``q_wait``
    (rad), where the step before left it, and the turn is that of ``above_pick``.

    Raises:
        StepFailure: the turn sweeps the structure into the arm.
    """
    start, end = att.table_from, att.table_to
    if end == start:
        return None
    table = ctx.cell.turntable
    assert table is not None
    step: Step
    if picked is None:
        assert q_wait is not None
        step, holding, q, where = "above_pick", False, q_wait, "where the last step left it"
        ctx.scene.set_state(dataclasses.replace(att.before_pick(), table=start))
    else:
        step, holding, q, where = "pre_place", True, picked.q_above, "above the source"
        ctx.scene.set_state(att.holding(picked.hold, start))
    t_wait = ctx.tcp_at(q) if picked is None else picked.t_above
    hits = ctx.scene.turn_collisions(q, start, end, ctx.settings.resolution)
    if hits:
        raise StepFailure(
            step,
            f"the turntable's turn from {math.degrees(start):.0f} to "
            f"{math.degrees(end):.0f} deg sweeps the structure into the arm "
            f"waiting {where}: {hits[0]}",
            t_wait,
        )
    return Segment(
        kind="turn",
        step=step,
        component=att.index,
        holding=holding,
        path=np.array([q, q]),
        tcp_start=matrix_to_pose(t_wait),
        tcp_end=matrix_to_pose(t_wait),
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
    i, angle = att.index, att.table_to
    target, back = att.place_frames(ctx)
    grip, yaws = att.place_grasp(ctx.lib)
    tries = candidates(ctx, grip, yaws, target, back, picked.q_above)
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
    if comp.s == 1 and att.picked >= cell.s1_count and not att.removing:
        return failed(
            i,
            comp,
            "above_pick",
            f"the S1 panel stack is empty after {cell.s1_count} panels and the cell "
            "has no refill (set Cell.s1_refill_input, or a larger Cell.s1_count)",
        ), q_prev
    try:
        if att.removing:  # the table turns first, to where the part is picked
            turned = turn(ctx, att, None, q_prev)
            picked = pick(ctx, att, q_prev)
        else:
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
            grasp_yaw=att.grasp_yaw(picked.yaw, None),
            grasp_shift=shift,
            grasp_tilt=tilt,
            table_angle=att.table_to,
        ), q_prev
    turns = () if turned is None else (turned,)
    segments = (
        [*turns, *picked.segments, *placed.segments]
        if att.removing
        else [*picked.segments, *turns, *placed.segments]
    )
    cycle = sum(s.duration for s in segments) + 2 * ctx.settings.gripper_time
    return ComponentCheck(
        index=i,
        kind=comp.kind,
        label=comp.label,
        pose=comp.pose,
        steps=(*picked.steps, *placed.steps),
        segments=tuple(segments),
        grasp_yaw=att.grasp_yaw(picked.yaw, placed.yaw),
        grasp_shift=shift,
        grasp_tilt=tilt,
        cycle_time=cycle,
        table_angle=att.table_to,
    ), placed.q_pre
