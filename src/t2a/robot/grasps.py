"""Which grasps to try: IK candidates ranked by joint motion, and the place screen.

A `Grasp` says where the gripper holds a component at the place (shift and
tilt in the target frame) and how it holds the same point at the pick.
`candidates` turns a grasp into TCP poses and joint solutions for each quarter
turn, cheapest first; `screen` rules out, before any motion is checked, the
grasps that cannot even stand at pre-place and place at a table angle. Poses
are 4x4, in the robot Base frame unless named build; joints in rad.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from t2a.models import Component, ComponentLibrary
from t2a.models.feasibility import Step
from t2a.robot.context import CheckContext
from t2a.robot.frames import pose_to_matrix, table_turn
from t2a.robot.gripper import grasp_offset, holding_transform, pick_grasp
from t2a.robot.results import StepFailure
from t2a.robot.state import SceneState

__all__ = ["Candidate", "Grasp", "candidates", "place_frames", "screen"]


@dataclass(frozen=True, eq=False)
class Grasp:
    """One way to hold a component of ``kind``.

    Attributes:
        kind: the component kind.
        library: component sizes.
        shift: the grasp point's offset from the gripped face's centre at place
            (target frame x, y, m).
        tilt: the tool's tilt off the part's normal at place (in-plane rotation
            vector, rad).
        yaw_place: the quarter turn at place, or ``None`` for a centred grasp at
            any turn.
    """

    kind: str
    library: ComponentLibrary
    shift: np.ndarray = field(default_factory=lambda: np.zeros(2))
    tilt: np.ndarray = field(default_factory=lambda: np.zeros(2))
    yaw_place: int | None = None

    def at_pick(self, k: int) -> np.ndarray:
        """The TCP in the part's frame (4x4) at the pick turned ``k`` quarters.

        The part turns by ``yaw_place - k`` quarters between the grasps (a symmetry),
        so the point gripped turns with it (`t2a.robot.gripper.pick_shift`).
        """
        if self.yaw_place is None:
            return grasp_offset(self.kind, self.library, k)
        return pick_grasp(self.kind, self.library, k, self.yaw_place, self.shift, self.tilt)

    def at_place(self, k: int) -> np.ndarray:
        """The TCP in the part's frame (4x4) at the place turned ``k`` quarters."""
        return grasp_offset(self.kind, self.library, k, self.shift, self.tilt)


@dataclass(frozen=True, eq=False)
class Candidate:
    """One grasp tried: its cost, quarter turn, TCP poses and joints before the part.

    Attributes:
        cost: largest point travel (m) from the reference joints; inf when unreachable.
        yaw: the quarter turn of the grasp.
        before: the TCP before the part (above the pick, or at pre-place), Base frame.
        at: the TCP at the part (pick or place), Base frame.
        q: joints (rad) at ``before``, or ``None`` when it has no solution.
    """

    cost: float
    yaw: int
    before: np.ndarray
    at: np.ndarray
    q: np.ndarray | None


def place_frames(
    ctx: CheckContext, comp: Component, angle: float, pose: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The component's target with the table at ``angle`` (rad), and the step back from it.

    ``pose`` is the component's pose as a 4x4 matrix when the caller has it
    (`CheckContext.poses`), else it is made from ``comp.pose``.

    Returns:
        ``(target, back)``: the target pose in the cell frame (4x4), and the
        translation (4x4) by ``h_safe`` against the approach to pre-place.
    """
    turn = table_turn(angle)
    target = turn @ (pose_to_matrix(comp.pose) if pose is None else pose)
    back = np.eye(4)
    back[:3, 3] = -(turn[:3, :3] @ comp.approach) * ctx.cell.safe_height
    return target, back


def candidates(
    ctx: CheckContext,
    grasp: Callable[[int], np.ndarray],
    yaws: tuple[int, ...],
    frame: np.ndarray,
    offset: np.ndarray,
    q_ref: np.ndarray,
) -> list[Candidate]:
    """Grasps to try at the part at ``frame`` (build frame), ``offset`` before it.

    First the solution seeded from ``q_ref`` for the cheapest quarter turn, then
    the arm's other branches for that turn, then the other turns; at most
    ``max_tries`` of them. The cost is the largest point travel (m) from ``q_ref``.

    Args:
        grasp: the TCP in the part's frame for a quarter turn (`Grasp.at_pick`...).
        yaws: the quarter turns to try.
        frame: the part's pose (4x4, build frame).
        offset: the move (4x4, build frame) from the part to the pose before it.
        q_ref: the joints (rad) the arm comes from.
    """
    seeded = []
    for k in yaws:
        g = grasp(k)
        t_end = ctx.tcp_base(frame @ g)
        t_at = ctx.tcp_base(offset @ frame @ g)
        q = ctx.ik_tcp(t_at, q_ref)
        cost = math.inf if q is None else ctx.travel(q, q_ref)
        seeded.append(Candidate(cost, k, t_at, t_end, q))
    seeded.sort(key=lambda c: c.cost)
    best = seeded[0]
    alts = []
    if best.q is not None:
        for q in ctx.arm.ik_all(best.before @ ctx.tcp_inv):
            q = ctx.arm.into_limits(q, q_ref)
            if q is None or np.abs(q - best.q).max() < 1e-3:
                continue
            alts.append(Candidate(ctx.travel(q, q_ref), best.yaw, best.before, best.at, q))
        alts.sort(key=lambda c: c.cost)
    return [best, *alts, *seeded[1:]][: ctx.settings.max_tries]


def screen(
    ctx: CheckContext,
    i: int,
    comp: Component,
    picked: int,
    angle: float,
    grasps: Sequence[tuple[np.ndarray, np.ndarray, int]],
    q_ref: np.ndarray,
) -> StepFailure | None:
    """Why no grasp of ``grasps`` can be at pre-place and place at ``angle``; None if one can.

    Each grasp is ``(shift, tilt, quarter turn)`` (`t2a.robot.gripper.grasp_offset`);
    it passes when both poses have an IK solution within the limits that stands
    free of collisions with the structure turned to ``angle`` (rad). A collision is
    named for the solution closest to ``q_ref`` (joints, rad). Both poses are
    solved before the collision scene is touched (standing it in a new state
    costs more than the IK); a centred square grasp holds the part the same way
    at every quarter turn (its box turns onto itself), so those share one state.
    """
    target, back = place_frames(ctx, comp, angle)
    home = np.asarray(ctx.cell.home_q, float)
    first: StepFailure | None = None
    for shift, tilt, k in grasps:
        g = grasp_offset(comp.kind, ctx.lib, k, shift, tilt)
        poses: tuple[tuple[Step, np.ndarray], ...] = (
            ("pre_place", ctx.tcp_base(back @ target @ g)),
            ("place", ctx.tcp_base(target @ g)),
        )
        solved: list[tuple[Step, np.ndarray, list[np.ndarray]]] = []
        for step, t in poses:
            found = [ctx.arm.into_limits(q, home) for q in ctx.arm.ik_all(t @ ctx.tcp_inv)]
            sols = [q for q in found if q is not None]
            if not sols:
                first = first or StepFailure(step, ctx.unreachable(t), t, reachable=False)
                break
            sols.sort(key=lambda q: ctx.travel(q, q_ref))
            solved.append((step, t, sols))
        else:
            centred = not (np.any(shift) or np.any(tilt))
            hold = holding_transform(comp.kind, ctx.lib, 0 if centred else k, shift, tilt)
            ctx.scene.set_state(
                SceneState.of(
                    placed=i,
                    holding=(comp.kind, hold),
                    source_parts=(True, False),
                    stack_picked=picked + 1,
                    table=angle,
                )
            )
            for step, t, sols in solved:
                hits = ctx.scene.collisions(sols[0])
                if not hits or any(not ctx.scene.collisions(q) for q in sols[1:]):
                    continue
                # named for the solution the arm would take, the closest
                first = first or StepFailure(
                    step, f"collision standing at {step.replace('_', '-')}: {hits[0]}", t
                )
                break
            else:
                return None
    return first
