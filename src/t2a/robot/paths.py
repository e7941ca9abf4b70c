"""Motion between two poses, checked: straight TCP lines, joint transits, collision sampling.

A straight move (URScript ``movel``) is solved by IK at points ``resolution``
apart, each seeded from the last, and refused where the joints jump (a
singularity) or leave the workspace. A transit (``movej``) is a joint-space
straight line, walked for collisions by conservative advancement; when the
direct line collides, two joint moves are tried, then a detour over the top.
Poses are 4x4 TCP poses in the robot Base frame; joints in rad; lengths in m.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pinocchio as pin

from t2a.models.feasibility import Segment, Step
from t2a.robot.context import CheckContext
from t2a.robot.frames import matrix_to_pose
from t2a.robot.motion import joint_duration, line_duration
from t2a.robot.results import StepFailure
from t2a.robot.state import SceneState

__all__ = ["Leg", "collide_path", "line", "segment", "there_and_back", "transit"]


@dataclass(frozen=True)
class Leg:
    """What a motion serves: its step, the component (-1 on the way home), whether the
    gripper holds it, and the turntable angle (rad) it runs at."""

    step: Step
    component: int
    holding: bool
    table: float


def segment(
    ctx: CheckContext,
    kind: Literal["transit", "line"],
    leg: Leg,
    path: np.ndarray,
    start: np.ndarray,
    end: np.ndarray,
    length: float = 0.0,
    speed: float = 0.0,
    duration: float | None = None,
) -> Segment:
    """A checked segment from ``start`` to ``end`` (Base frame); a line is timed by Ruckig
    at ``speed`` (m/s) over ``length`` (m) unless ``duration`` (s) is given."""
    if duration is None:
        lim = ctx.limits.model_copy(update={"linear_speed": max(speed, 1e-3)})
        duration = line_duration(length, lim)
    return Segment(
        kind=kind,
        step=leg.step,
        component=leg.component,
        holding=leg.holding,
        path=path,
        tcp_start=matrix_to_pose(start),
        tcp_end=matrix_to_pose(end),
        length=length,
        speed=speed,
        duration=duration,
        table=(leg.table, leg.table),
    )


def there_and_back(
    ctx: CheckContext,
    there: Leg,
    back: Leg,
    path: np.ndarray,
    start: np.ndarray,
    end: np.ndarray,
    length: float,
    speed: float,
) -> tuple[Segment, Segment]:
    """A straight move along ``path`` from ``start`` to ``end`` and the same move back."""
    return (
        segment(ctx, "line", there, path, start, end, length, speed),
        segment(ctx, "line", back, path[::-1], end, start, length, speed),
    )


def line(
    ctx: CheckContext, q0: np.ndarray, start: np.ndarray, end: np.ndarray, step: Step
) -> tuple[np.ndarray, float, float]:
    """Joint path (n, 6) of a straight TCP move from joints ``q0`` at ``start`` to ``end``,
    its length (m) and the largest speed (m/s) the joint speed limits allow along it.

    Raises:
        StepFailure: a point has no IK solution near the last one, or the joints jump.
    """
    length = float(np.linalg.norm(end[:3, 3] - start[:3, 3]))
    n = max(math.ceil(length / ctx.settings.resolution), 1) + 1
    rot = start[:3, :3].T @ end[:3, :3]
    w = pin.log3(rot)
    path = [q0]
    q = q0
    for s in np.linspace(0.0, 1.0, n)[1:]:
        pose = np.eye(4)
        pose[:3, :3] = start[:3, :3] @ pin.exp3(w * s)
        pose[:3, 3] = start[:3, 3] * (1 - s) + end[:3, 3] * s
        nxt = ctx.arm.ik(pose @ ctx.tcp_inv, q, restarts=False)
        if nxt is None:
            raise StepFailure(step, "the straight move leaves the workspace", end, reachable=False)
        if np.abs(nxt - q).max() > ctx.settings.max_line_jump:
            raise StepFailure(
                step,
                "the straight move passes through a singularity (the joints jump "
                f"{np.abs(nxt - q).max():.2f} rad in {length / (n - 1) * 1000:.0f} mm)",
                end,
                reachable=False,
            )
        path.append(nxt)
        q = nxt
    arr = np.array(path)
    speed = ctx.limits.linear_speed
    if length > 1e-9:
        ds = length / (n - 1)
        rate = np.abs(np.diff(arr, axis=0)).max(axis=0) / ds  # rad per metre
        with np.errstate(divide="ignore"):
            allowed = np.min(np.where(rate > 0, ctx.limits.velocity / rate, np.inf))
        speed = float(min(speed, allowed))
    return arr, length, speed


def collide_path(
    ctx: CheckContext,
    state: SceneState,
    path: np.ndarray,
    step: Step,
    dense: bool,
    tcp: np.ndarray,
) -> None:
    """Check a joint path (n, 6) for collisions with the scene in ``state``.

    With ``dense`` each piece between path points is a joint-space straight line,
    walked by conservative advancement: from each sample the next one is as far
    as the clearance bound allows (no point of the robot moves farther than the
    bound, given per-joint lever arms), and never less than ``resolution``.
    Without it only the path points are checked (they are ``resolution`` apart).
    A few evenly spaced samples of each piece go first (``coarse_samples``), so a
    move that collides is usually rejected before the walk.

    Raises:
        StepFailure: the first contact found, at ``step`` with the TCP at ``tcp``.
    """
    scene = ctx.scene
    scene.set_state(state)

    def check(q: np.ndarray) -> None:
        hits = scene.collisions(q)
        if hits:
            raise StepFailure(step, f"collision: {hits[0]}", tcp)

    if not dense:
        for q in path:
            check(q)
        return
    for a, b in itertools.pairwise(path):  # a colliding move is usually caught in a few queries
        for s in np.linspace(0.0, 1.0, ctx.settings.coarse_samples)[1:-1]:
            check(a + (b - a) * s)
    for a, b in itertools.pairwise(path):
        reach = ctx.travel(b, a)  # max point travel over the piece, m
        s = 0.0
        while True:
            clearance, hits = scene.probe(a + (b - a) * s)
            if hits:
                raise StepFailure(step, f"collision: {hits[0]}", tcp)
            if s >= 1.0 or reach <= 0:
                break
            s = min(1.0, s + max(clearance, ctx.settings.resolution) / reach)
    check(path[-1])


def transit(
    ctx: CheckContext,
    state: SceneState,
    leg: Leg,
    q_from: np.ndarray,
    t_from: np.ndarray,
    q_to: np.ndarray,
    t_to: np.ndarray,
    top: float,
) -> tuple[list[Segment], np.ndarray]:
    """Segments of a collision-free transit, and the joint values it ends at.

    First the direct joint-space move (to ``q_to``, or to it with the base turned
    a full turn either way); then two joint moves, the arm reshaped at its
    current pan and then turned (or turned first). If those collide: straight
    up to a clearance height (``h_safe`` plus the largest part above ``top``, the
    highest point of the structure so far, build z), a joint-space move there
    to above the target, and straight down onto it.

    Raises:
        StepFailure: every way collides; the reason names the direct move's contact
            and the detour's.
    """
    targets = [q_to]  # the target as solved, then with the base turned the other way round
    for turn in (2 * math.pi, -2 * math.pi):
        alt = q_to.copy()
        alt[0] += turn
        if ctx.arm.within_limits(alt):
            targets.append(alt)
    first: StepFailure | None = None
    for goal in targets:
        try:
            return _joint_moves(ctx, state, leg, q_from, t_from, goal, t_to), goal
        except StepFailure as direct:
            first = first or direct
    assert first is not None
    b_from, b_to = ctx.base @ t_from, ctx.base @ t_to
    part = max(ctx.lib.cube_edge, *ctx.lib.panel_size)
    z_clear = max(top + ctx.cell.safe_height + part, b_from[2, 3], b_to[2, 3])
    try:
        return _over_the_top(ctx, state, leg, q_from, t_from, q_to, t_to, z_clear)
    except StepFailure as f:
        raise StepFailure(
            leg.step,
            f"{first.reason}; also over the top at z = {z_clear:.2f} m: {f.reason}",
            f.tcp,
            reachable=f.reachable,
        ) from None


def _joint_moves(
    ctx: CheckContext,
    state: SceneState,
    leg: Leg,
    q_from: np.ndarray,
    t_from: np.ndarray,
    goal: np.ndarray,
    t_to: np.ndarray,
) -> list[Segment]:
    """The direct joint move to ``goal``, else two: reshape then turn, or turn then reshape.

    Raises:
        StepFailure: the direct move's contact, when all three ways collide.
    """
    try:
        collide_path(ctx, state, np.array([q_from, goal]), leg.step, dense=True, tcp=t_to)
        duration = joint_duration(q_from, goal, ctx.limits)
        path = np.array([q_from, goal])
        return [segment(ctx, "transit", leg, path, t_from, t_to, duration=duration)]
    except StepFailure as direct:
        failure = direct
    for q_mid in (
        np.concatenate([q_from[:1], goal[1:]]),
        np.concatenate([goal[:1], q_from[1:]]),
    ):
        try:
            collide_path(
                ctx, state, np.array([q_from, q_mid, goal]), leg.step, dense=True, tcp=t_to
            )
        except StepFailure:
            continue
        t_mid = ctx.tcp_at(q_mid)
        return [
            segment(
                ctx,
                "transit",
                leg,
                np.array([q_from, q_mid]),
                t_from,
                t_mid,
                duration=joint_duration(q_from, q_mid, ctx.limits),
            ),
            segment(
                ctx,
                "transit",
                leg,
                np.array([q_mid, goal]),
                t_mid,
                t_to,
                duration=joint_duration(q_mid, goal, ctx.limits),
            ),
        ]
    raise failure


def _over_the_top(
    ctx: CheckContext,
    state: SceneState,
    leg: Leg,
    q_from: np.ndarray,
    t_from: np.ndarray,
    q_to: np.ndarray,
    t_to: np.ndarray,
    z_clear: float,
) -> tuple[list[Segment], np.ndarray]:
    """Straight up to ``z_clear`` (build z, m), across in joint space, straight down.

    Raises:
        StepFailure: the first failing piece.
    """
    step = leg.step
    b_from, b_to = ctx.base @ t_from, ctx.base @ t_to
    up_from, up_to = b_from.copy(), b_to.copy()
    up_from[2, 3] = up_to[2, 3] = z_clear
    t_up_from, t_up_to = ctx.base_inv @ up_from, ctx.base_inv @ up_to
    segs: list[Segment] = []
    q = q_from
    if z_clear - b_from[2, 3] > 1e-6:
        rise, length, speed = line(ctx, q_from, t_from, t_up_from, step)
        collide_path(ctx, state, rise, step, dense=False, tcp=t_up_from)
        segs.append(segment(ctx, "line", leg, rise, t_from, t_up_from, length, speed))
        q = rise[-1]
    q_up_to = ctx.ik_tcp(t_up_to, q_to)
    if q_up_to is None:
        raise StepFailure(step, ctx.unreachable(t_up_to), t_up_to, reachable=False)
    collide_path(ctx, state, np.array([q, q_up_to]), step, dense=True, tcp=t_up_to)
    segs.append(
        segment(
            ctx,
            "transit",
            leg,
            np.array([q, q_up_to]),
            t_up_from,
            t_up_to,
            duration=joint_duration(q, q_up_to, ctx.limits),
        )
    )
    q = q_up_to
    if z_clear - b_to[2, 3] > 1e-6:
        down, length, speed = line(ctx, q_up_to, t_up_to, t_to, step)
        collide_path(ctx, state, down, step, dense=False, tcp=t_to)
        segs.append(segment(ctx, "line", leg, down, t_up_to, t_to, length, speed))
        q = down[-1]
    return segs, q
