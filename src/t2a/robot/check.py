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

With a turntable (`t2a.Turntable`, the default cell has one) a component the
arm cannot place at the table's current angle is tried at the table's other
stops: the table turns after the lift, while the arm waits above the source
holding the part, and the turn's sweep of the structure is checked against the
arm. When the S1 stack runs empty the operator refills it (`Cell.s1_refill_input`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import Literal

import numpy as np
import pinocchio as pin

from t2a.errors import FeasibilityError
from t2a.models import AssemblyPlan, Cell, Component, ComponentLibrary
from t2a.robot.collision import CollisionScene, holding_transform, inside_corners, table_turn
from t2a.robot.gripper import (
    MAX_GRASP_SHIFT,
    MAX_GRASP_TILT,
    grasp_candidates,
    grasp_offset,
    held_size,
    turn_in_plane,
    yaw_indices,
)
from t2a.robot.kinematics import URArm, matrix_to_pose, pose_to_matrix
from t2a.robot.motion import MotionLimits, joint_duration, line_duration, motion_limits
from t2a.robot.report import STEPS, ComponentCheck, FeasibilityReport, Segment, Step, StepCheck

__all__ = ["check_plan"]

_MAX_LINE_JUMP = 0.1  # rad between neighbouring IK points of a line (1 cm apart)


def _wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


class _Fail(Exception):
    def __init__(self, step: Step, reason: str, tcp: np.ndarray, *, reachable: bool = True) -> None:
        super().__init__(reason)
        self.step, self.reason, self.reachable, self.tcp = step, reason, reachable, tcp


class _Checker:
    def __init__(
        self,
        plan: AssemblyPlan,
        cell: Cell,
        arm: URArm,
        limits: MotionLimits,
        margin: float,
        resolution: float,
    ) -> None:
        self.plan, self.cell, self.arm, self.limits = plan, cell, arm, limits
        self.lib: ComponentLibrary = plan.library
        self.resolution = resolution
        self.scene = CollisionScene(arm, cell, self.lib, plan.components, margin=margin)
        self.base = pose_to_matrix(cell.base_pose)
        self.base_inv = np.linalg.inv(self.base)
        self.tcp = pose_to_matrix(cell.gripper.tcp)
        self.tcp_inv = np.linalg.inv(self.tcp)
        p = arm.params
        tool = float(cell.gripper.tcp[2]) + 0.9 * float(
            max(self.lib.cube_edge, *self.lib.panel_size)
        )
        wrist = p.d5 + p.d6 + tool
        # highest point (build z) of the structure before each component, and after all
        tops = [0.0]
        for c in plan.components:
            rot = pose_to_matrix(c.pose)[:3, :3]
            half = 0.5 * np.abs(rot[2]) @ held_size(c.kind, self.lib)
            tops.append(max(tops[-1], float(c.pose[2] + half)))
        self.tops = tops
        self.corners = inside_corners(plan.components, self.lib, margin)
        self.lever = np.array(
            [p.reach + tool, p.reach + tool, abs(p.a3) + wrist, wrist, p.d6 + tool, tool]
        )
        #: the turntable's angle now (rad); the stops it may turn to
        self.angle = 0.0
        self.stops = (0.0,) if cell.turntable is None else tuple(cell.turntable.stops().tolist())

    # --- poses ------------------------------------------------------------
    def tcp_base(self, build_pose: np.ndarray) -> np.ndarray:
        """A TCP pose in the build frame (4x4) -> TCP in the robot Base frame."""
        return self.base_inv @ build_pose

    def ik_tcp(self, tcp_base: np.ndarray, seed: np.ndarray) -> np.ndarray | None:
        return self.arm.ik(tcp_base @ self.tcp_inv, seed)

    # --- motions ----------------------------------------------------------
    def line(
        self, q0: np.ndarray, start: np.ndarray, end: np.ndarray, step: Step
    ) -> tuple[np.ndarray, float, float]:
        """Joint path of a straight TCP move (Base frame 4x4 poses), length and safe speed."""
        length = float(np.linalg.norm(end[:3, 3] - start[:3, 3]))
        n = max(math.ceil(length / self.resolution), 1) + 1
        rot = start[:3, :3].T @ end[:3, :3]
        w = pin.log3(rot)
        path = [q0]
        q = q0
        for s in np.linspace(0.0, 1.0, n)[1:]:
            pose = np.eye(4)
            pose[:3, :3] = start[:3, :3] @ pin.exp3(w * s)
            pose[:3, 3] = start[:3, 3] * (1 - s) + end[:3, 3] * s
            nxt = self.arm.ik(pose @ self.tcp_inv, q, restarts=False)
            if nxt is None:
                raise _Fail(step, "the straight move leaves the workspace", end, reachable=False)
            if np.abs(nxt - q).max() > _MAX_LINE_JUMP:
                raise _Fail(
                    step,
                    "the straight move passes through a singularity (the joints jump "
                    f"{np.abs(nxt - q).max():.2f} rad in {length / (n - 1) * 1000:.0f} mm)",
                    end,
                    reachable=False,
                )
            path.append(nxt)
            q = nxt
        arr = np.array(path)
        speed = self.limits.linear_speed
        if length > 1e-9:
            ds = length / (n - 1)
            rate = np.abs(np.diff(arr, axis=0)).max(axis=0) / ds  # rad per metre
            with np.errstate(divide="ignore"):
                allowed = np.min(np.where(rate > 0, self.limits.velocity / rate, np.inf))
            speed = float(min(speed, allowed))
        return arr, length, speed

    #: evenly spaced samples of each joint move checked before the dense walk
    coarse_samples = 9

    def collide_path(self, path: np.ndarray, step: Step, dense: bool, tcp: np.ndarray) -> None:
        """Check a joint path for collisions.

        With ``dense`` each piece between path points is a joint-space straight line,
        walked by conservative advancement: from each sample the next one is as far
        as the clearance bound allows (no point of the robot moves farther than the
        bound, given per-joint lever arms), and never less than ``resolution``.
        Without it only the path points are checked (they are ``resolution`` apart).
        A few evenly spaced samples of each piece go first (`coarse_samples`), so a
        move that collides is usually rejected before the walk.
        """
        scene = self.scene
        if not dense:
            for q in path:
                hits = scene.collisions(q)
                if hits:
                    raise _Fail(step, f"collision: {hits[0]}", tcp)
            return
        # a coarse pass first: a colliding move is usually caught in a few queries
        for a, b in itertools.pairwise(path):
            for s in np.linspace(0.0, 1.0, self.coarse_samples)[1:-1]:
                hits = scene.collisions(a + (b - a) * s)
                if hits:
                    raise _Fail(step, f"collision: {hits[0]}", tcp)
        for a, b in itertools.pairwise(path):
            reach = float(np.abs(b - a) @ self.lever)  # max point travel over the piece, m
            s = 0.0
            while True:
                clearance, hits = scene.probe(a + (b - a) * s)
                if hits:
                    raise _Fail(step, f"collision: {hits[0]}", tcp)
                if s >= 1.0 or reach <= 0:
                    break
                s = min(1.0, s + max(clearance, self.resolution) / reach)
        hits = scene.collisions(path[-1])
        if hits:
            raise _Fail(step, f"collision: {hits[0]}", tcp)

    def transit(
        self,
        q_from: np.ndarray,
        t_from: np.ndarray,
        q_to: np.ndarray,
        t_to: np.ndarray,
        step: Step,
        component: int,
        holding: bool,
        top: float,
    ) -> tuple[list[Segment], np.ndarray]:
        """Segments of a collision-free transit, and the joint values it ends at.

        First the direct joint-space move; then two joint moves, the arm reshaped
        at its current pan and then turned (or turned first). If those collide:
        straight up to a clearance height (``h_safe`` plus the largest part above ``top``, the
        highest point of the structure so far, build z), a joint-space move there
        to above the target, and straight down onto it.
        """
        first: _Fail | None = None
        # the target as solved, then the same pose with the base turned the other way round
        targets = [q_to]
        for turn in (2 * math.pi, -2 * math.pi):
            alt = q_to.copy()
            alt[0] += turn
            if self.arm.within_limits(alt):
                targets.append(alt)
        for goal in targets:
            try:
                self.collide_path(np.array([q_from, goal]), step, dense=True, tcp=t_to)
                seg = self._seg(
                    "transit",
                    step,
                    component,
                    holding,
                    np.array([q_from, goal]),
                    t_from,
                    t_to,
                    duration=joint_duration(q_from, goal, self.limits),
                )
                return [seg], goal
            except _Fail as direct:
                first = first or direct
            # two joint moves: reshape the arm at the current pan, then turn (or the reverse)
            for q_mid in (
                np.concatenate([q_from[:1], goal[1:]]),
                np.concatenate([goal[:1], q_from[1:]]),
            ):
                try:
                    self.collide_path(np.array([q_from, q_mid, goal]), step, dense=True, tcp=t_to)
                except _Fail:
                    continue
                t_mid = self.arm.fk(q_mid) @ self.tcp
                return [
                    self._seg(
                        "transit",
                        step,
                        component,
                        holding,
                        np.array([q_from, q_mid]),
                        t_from,
                        t_mid,
                        duration=joint_duration(q_from, q_mid, self.limits),
                    ),
                    self._seg(
                        "transit",
                        step,
                        component,
                        holding,
                        np.array([q_mid, goal]),
                        t_mid,
                        t_to,
                        duration=joint_duration(q_mid, goal, self.limits),
                    ),
                ], goal
        assert first is not None
        b_from, b_to = self.base @ t_from, self.base @ t_to
        part = max(self.lib.cube_edge, *self.lib.panel_size)
        z_clear = max(top + self.cell.safe_height + part, b_from[2, 3], b_to[2, 3])
        up_from, up_to = b_from.copy(), b_to.copy()
        up_from[2, 3] = up_to[2, 3] = z_clear
        t_up_from, t_up_to = self.base_inv @ up_from, self.base_inv @ up_to
        segs: list[Segment] = []
        try:
            q = q_from
            if z_clear - b_from[2, 3] > 1e-6:
                rise, length, speed = self.line(q_from, t_from, t_up_from, step)
                self.collide_path(rise, step, dense=False, tcp=t_up_from)
                segs.append(
                    self._seg(
                        "line", step, component, holding, rise, t_from, t_up_from, length, speed
                    )
                )
                q = rise[-1]
            q_up_to = self.ik_tcp(t_up_to, q_to)
            if q_up_to is None:
                raise _Fail(step, self._unreachable(t_up_to), t_up_to, reachable=False)
            self.collide_path(np.array([q, q_up_to]), step, dense=True, tcp=t_up_to)
            segs.append(
                self._seg(
                    "transit",
                    step,
                    component,
                    holding,
                    np.array([q, q_up_to]),
                    t_up_from,
                    t_up_to,
                    duration=joint_duration(q, q_up_to, self.limits),
                )
            )
            q = q_up_to
            if z_clear - b_to[2, 3] > 1e-6:
                down, length, speed = self.line(q_up_to, t_up_to, t_to, step)
                self.collide_path(down, step, dense=False, tcp=t_to)
                segs.append(
                    self._seg("line", step, component, holding, down, t_up_to, t_to, length, speed)
                )
                q = down[-1]
        except _Fail as f:
            raise _Fail(
                step,
                f"{first.reason}; also over the top at z = {z_clear:.2f} m: {f.reason}",
                f.tcp,
                reachable=f.reachable,
            ) from None
        return segs, q

    # --- one component ----------------------------------------------------
    def component(
        self, i: int, comp: Component, q_prev: np.ndarray, picked: int
    ) -> tuple[ComponentCheck, np.ndarray]:
        """Check one component at the turntable's stops, then with off-centre grasps.

        The table's current angle comes first, then its other stops, smallest turn
        first. At each angle a screen (`_screen`: IK at pre-place and place, and no
        collision standing still there, for any quarter turn of the grasp) keeps
        hopeless angles from the full check; the first angle whose full check
        passes wins. When every angle fails with the centred grasp, a panel whose
        centred grasp collides at a place step (out-of-reach poses are not retried:
        a few centimetres do not bring them in) tries grasp points off the centre
        of its outer face and tilted tools (`t2a.robot.gripper.grasp_candidates`,
        up first on a vertical face), at each angle in the same order; a candidate
        that fails the screen is skipped before its motion is checked.
        """
        if (comp.kind == "structural") != (comp.s == 0):
            raise FeasibilityError(
                f"component {i} is a {comp.kind} picked from source S{comp.s}; cubes come "
                f"from S0 and panels from S1. Fix the plan (t2a.plan_assembly sets this)."
            )
        if comp.approach[2] > 0.5:
            return self._fail_all(
                i,
                comp,
                "pre_place",
                f"the approach {np.round(comp.approach, 3).tolist()} comes up from below; the "
                "gripper places only from above or from the side (leave downward faces out)",
                tcp=self.tcp_base(pose_to_matrix(comp.pose)),
            ), q_prev
        off = self._off_plate(comp)
        if off:
            return self._fail_all(
                i, comp, "place", off, reachable=True, tcp=self.tcp_base(pose_to_matrix(comp.pose))
            ), q_prev
        self.scene.excuse(self.corners.get(i, ()))
        angles = sorted(self.stops, key=lambda a: (abs(_wrap(a - self.angle)), -a))
        first: ComponentCheck | None = None
        retry: list[float] = []  # angles whose centred grasp collides at a place step
        for angle in angles:
            centred = [(np.zeros(2), np.zeros(2), k) for k in yaw_indices(comp.kind, self.lib)]
            fail = self._screen(i, comp, picked, angle, centred, q_prev)
            if fail is None:
                result, q = self._attempt(i, comp, q_prev, picked, None, None, angle)
                if result.ok:
                    return result, q
            else:
                result = self._fail_from(i, comp, fail)
            first = first or result
            bad = result.failure()
            if bad is not None and bad.step in ("pre_place", "place", "retreat") and bad.reachable:
                retry.append(angle)
        assert first is not None
        if comp.kind == "panel" and max(self.max_shift, self.max_tilt) > 0:
            budget = [self.max_grasp_tries]  # full checks left, over every angle
            for angle in retry:
                found = self._grasp_search(i, comp, q_prev, picked, angle, budget)
                if found is not None:
                    return found
        return self._at_every_stop(first, angles), q_prev

    def _off_plate(self, comp: Component) -> str:
        """Why ``comp`` would stand beside the plate instead of on it ('' when it is on it).

        Only components resting on the plate (their box reaching down to z = 0) are
        concerned; parts higher up may overhang as the structure holds them.
        """
        pose = pose_to_matrix(comp.pose)
        half = 0.5 * np.abs(pose[:3, :3]) @ held_size(comp.kind, self.lib)
        if pose[2, 3] - half[2] > 1e-3:
            return ""
        x, y = pose[0, 3], pose[1, 3]
        table = self.cell.turntable
        if table is not None:
            reach = math.hypot(abs(x) + half[0], abs(y) + half[1])
            if reach > table.radius + 1e-6:
                return (
                    f"it stands off the plate: its footprint reaches {reach:.3f} m from the "
                    f"plate centre, the turntable's top has a radius of {table.radius} m "
                    "(scale or move the structure, or set a larger Turntable.radius)"
                )
            return ""
        w, d = self.cell.plate_size
        if abs(x) + half[0] > w / 2 + 1e-6 or abs(y) + half[1] > d / 2 + 1e-6:
            return (
                f"it stands off the plate: its footprint reaches ({abs(x) + half[0]:.3f}, "
                f"{abs(y) + half[1]:.3f}) m from the plate centre, the plate is {w} x {d} m "
                "(scale or move the structure, or set a larger Cell.plate_size)"
            )
        return ""

    def _grasp_search(
        self,
        i: int,
        comp: Component,
        q_prev: np.ndarray,
        picked: int,
        angle: float,
        budget: list[int],
    ) -> tuple[ComponentCheck, np.ndarray] | None:
        """The first off-centre or tilted grasp of a panel that passes at ``angle``, if any.

        ``budget`` holds the number of full checks still allowed; each one spends one.
        """
        pose = table_turn(angle) @ pose_to_matrix(comp.pose)
        to_robot = self.base[:3, 3] - pose[:3, 3]
        to_robot[2] = 0.0
        norm = float(np.linalg.norm(to_robot))
        away = to_robot / norm if norm > 1e-9 else None
        for shift, tilt in grasp_candidates(
            self.lib, pose[:3, :3], self.max_shift, self.max_tilt, away
        ):
            for k in yaw_indices(comp.kind, self.lib):
                if budget[0] <= 0:
                    return None
                if self._screen(i, comp, picked, angle, [(shift, tilt, k)], q_prev) is not None:
                    continue
                budget[0] -= 1
                alt, q_alt = self._attempt(i, comp, q_prev, picked, (shift, tilt), k, angle)
                if alt.ok:
                    return alt, q_alt
        return None

    def _at_every_stop(self, result: ComponentCheck, angles: list[float]) -> ComponentCheck:
        """``result`` (at the first angle tried) saying that the other stops fail too."""
        if len(angles) < 2:
            return result
        others = ", ".join(f"{math.degrees(a):.0f}" for a in angles[1:])
        steps = tuple(
            s.model_copy(
                update={
                    "reason": f"{s.reason} (turntable at "
                    f"{math.degrees(angles[0]):.0f} deg; the stops at {others} deg fail too)"
                }
            )
            if s.reason and not s.reason.startswith("not checked")
            else s
            for s in result.steps
        )
        return result.model_copy(update={"steps": steps})

    #: fraction of the panel side the grasp may move off centre (0 turns the search off)
    max_shift = MAX_GRASP_SHIFT
    #: largest tilt of the tool off a vertical panel's normal (rad; 0 keeps it square)
    max_tilt = MAX_GRASP_TILT
    #: off-centre candidates whose motion is checked at most, per component
    max_grasp_tries = 12

    def _screen(
        self,
        i: int,
        comp: Component,
        picked: int,
        angle: float,
        grasps: list[tuple[np.ndarray, np.ndarray, int]],
        q_ref: np.ndarray,
    ) -> _Fail | None:
        """Why no grasp of ``grasps`` can be at pre-place and place at ``angle``; None if one can.

        Each grasp is ``(shift, tilt, quarter turn)`` (`t2a.robot.gripper.grasp_offset`);
        it passes when both poses have an IK solution within the limits that stands
        free of collisions with the structure turned to ``angle``. A collision is
        named for the solution closest to ``q_ref`` (joints, rad).
        """
        turn = table_turn(angle)
        target = turn @ pose_to_matrix(comp.pose)
        back = np.eye(4)
        back[:3, 3] = -(turn[:3, :3] @ comp.approach) * self.cell.safe_height
        home = np.asarray(self.cell.home_q, float)
        first: _Fail | None = None
        for shift, tilt, k in grasps:
            g = grasp_offset(comp.kind, self.lib, k, shift, tilt)
            hold = (comp.kind, holding_transform(comp.kind, self.lib, k, shift, tilt))
            self.scene.set_state(
                placed=i,
                holding=hold,
                source_parts=(True, False),
                stack_picked=picked + 1,
                table=angle,
            )
            poses: tuple[tuple[Step, np.ndarray], ...] = (
                ("pre_place", self.tcp_base(back @ target @ g)),
                ("place", self.tcp_base(target @ g)),
            )
            for step, t in poses:
                found = [self.arm._into_limits(q, home) for q in self.arm.ik_all(t @ self.tcp_inv)]
                sols = [q for q in found if q is not None]
                if not sols:
                    first = first or _Fail(step, self._unreachable(t), t, reachable=False)
                    break
                sols.sort(key=lambda q: float(np.abs(q - q_ref) @ self.lever))
                hits = [self.scene.collisions(q) for q in sols]
                if all(hits):  # named for the solution the arm would take, the closest
                    first = first or _Fail(
                        step, f"collision standing at {step.replace('_', '-')}: {hits[0][0]}", t
                    )
                    break
            else:
                return None
        return first

    def _attempt(
        self,
        i: int,
        comp: Component,
        q_prev: np.ndarray,
        picked: int,
        grasp: tuple[np.ndarray, np.ndarray] | None,
        yaw_place: int | None,
        angle: float,
    ) -> tuple[ComponentCheck, np.ndarray]:
        """Pick and place with one grasp: centred (``grasp`` None, any yaw) or another.

        ``grasp`` is ``(shift (m), tilt (rad))`` in the component frame at the
        target, at place yaw ``yaw_place``; the pick grips the same point of the
        part the same way. The pick runs with the turntable where it is
        (``self.angle``); when ``angle`` differs the table turns after the lift,
        the arm holding the part still above the source, and the place runs with
        the structure turned to ``angle``.
        """
        lib, cell = self.lib, self.cell
        zero = np.zeros(2)
        place_shift, place_tilt = (zero, zero) if grasp is None else grasp

        def pick_grasp(k: int) -> np.ndarray:
            if yaw_place is None:
                return grasp_offset(comp.kind, lib, k)
            turn = yaw_place - k
            return grasp_offset(
                comp.kind,
                lib,
                k,
                turn_in_plane(place_shift, turn),
                turn_in_plane(place_tilt, turn),
            )

        def place_grasp(k: int) -> np.ndarray:
            return grasp_offset(comp.kind, lib, k, place_shift, place_tilt)

        source = pose_to_matrix(cell.s0_pose if comp.s == 0 else cell.s1_pose)
        if comp.s == 1:
            if picked >= cell.s1_count:
                return self._fail_all(
                    i,
                    comp,
                    "above_pick",
                    f"the S1 panel stack is empty after {cell.s1_count} panels and the cell "
                    "has no refill (set Cell.s1_refill_input, or a larger Cell.s1_count)",
                ), q_prev
            source[2, 3] -= picked * lib.panel_thickness
        turn = table_turn(angle)
        target = turn @ pose_to_matrix(comp.pose)
        up = np.eye(4)
        up[2, 3] = cell.safe_height
        back = np.eye(4)
        back[:3, 3] = -(turn[:3, :3] @ comp.approach) * cell.safe_height
        yaws = yaw_indices(comp.kind, lib)
        place_yaws = yaws if yaw_place is None else (yaw_place,)
        steps: list[StepCheck] = []
        segments: list[Segment] = []

        # pick: the yaw with the least joint motion that passes
        pick_tries = self._tries(pick_grasp, yaws, source, up, q_prev)
        first_fail: _Fail | None = None
        chosen = None
        for _cost, k, t_above, t_pick, q_above in pick_tries:
            if q_above is None:
                first_fail = first_fail or _Fail(
                    "above_pick", self._unreachable(t_above), t_above, reachable=False
                )
                continue
            try:
                hold = (
                    "structural" if comp.s == 0 else "panel",
                    np.linalg.inv(pick_grasp(k)),
                )
                self.scene.set_state(
                    placed=i,
                    holding=None,
                    source_parts=True,
                    stack_picked=picked,
                    table=self.angle,
                )
                t_prev = self.arm.fk(q_prev) @ self.tcp
                into, q_above = self.transit(
                    q_prev, t_prev, q_above, t_above, "above_pick", i, False, self.tops[i]
                )
                down, length, speed = self.line(q_above, t_above, t_pick, "pick")
                self.collide_path(down, "pick", dense=False, tcp=t_pick)
                self.scene.set_state(
                    placed=i,
                    holding=hold,
                    source_parts=(comp.s != 0, comp.s != 1),
                    stack_picked=picked + (comp.s == 1),
                    table=self.angle,
                )
                self.collide_path(down[::-1], "lift", dense=False, tcp=t_above)
                chosen = (k, t_above, t_pick, q_above, down, length, speed, hold, into)
                break
            except _Fail as f:
                first_fail = first_fail or f
        if chosen is None:
            assert first_fail is not None
            return self._fail_from(i, comp, first_fail), q_prev
        k_pick, t_above, t_pick, q_above, down, length, speed, hold, into = chosen
        segments += [
            *into,
            self._seg("line", "pick", i, False, down, t_above, t_pick, length, speed),
            self._seg("line", "lift", i, True, down[::-1], t_pick, t_above, length, speed),
        ]
        steps += [
            self._ok("above_pick", t_above, q_above),
            self._ok("pick", t_pick, down[-1]),
            self._ok("lift", t_above, q_above),
        ]
        src_parts = (comp.s != 0, comp.s != 1)
        after = picked + (comp.s == 1)
        if angle != self.angle:
            assert cell.turntable is not None
            hits = self.scene.turn_collisions(q_above, self.angle, angle, self.resolution)
            if hits:
                fail = _Fail(
                    "pre_place",
                    f"the turntable's turn from {math.degrees(self.angle):.0f} to "
                    f"{math.degrees(angle):.0f} deg sweeps the structure into the arm "
                    f"waiting above the source: {hits[0]}",
                    t_above,
                )
                return self._fail_from(i, comp, fail), q_prev
            segments.append(
                Segment(
                    kind="turn",
                    step="pre_place",
                    component=i,
                    holding=True,
                    path=np.array([q_above, q_above]),
                    tcp_start=matrix_to_pose(t_above),
                    tcp_end=matrix_to_pose(t_above),
                    duration=cell.turntable.turn_duration(self.angle, angle),
                    table=(self.angle, angle),
                )
            )

        # place
        place_tries = self._tries(place_grasp, place_yaws, target, back, q_above)
        first_fail = None
        placed = None
        for _cost, k, t_pre, t_place, q_pre in place_tries:
            if q_pre is None:
                first_fail = first_fail or _Fail(
                    "pre_place", self._unreachable(t_pre), t_pre, reachable=False
                )
                continue
            try:
                # the approach and retreat first: they are cheap and fail more often
                approach, length2, speed2 = self._place_line(
                    i, hold, src_parts, after, angle, q_pre, t_pre, t_place
                )
                self.scene.set_state(
                    placed=i, holding=hold, source_parts=src_parts, stack_picked=after, table=angle
                )
                over, q_goal = self.transit(
                    q_above, t_above, q_pre, t_pre, "pre_place", i, True, self.tops[i]
                )
                if not np.allclose(q_goal, q_pre):  # reached with the base turned a full turn
                    q_pre = q_goal
                    approach, length2, speed2 = self._place_line(
                        i, hold, src_parts, after, angle, q_pre, t_pre, t_place
                    )
                placed = (k, t_pre, t_place, q_pre, approach, length2, speed2, over)
                break
            except _Fail as f:
                first_fail = first_fail or f
        if placed is None:
            assert first_fail is not None
            bad = self._fail_from(i, comp, first_fail)
            steps += [s for s in bad.steps if s.step in ("pre_place", "place", "retreat")]
            return ComponentCheck(
                index=i,
                kind=comp.kind,
                label=comp.label,
                pose=comp.pose,
                steps=tuple(steps),
                grasp_yaw=(k_pick, 0 if yaw_place is None else yaw_place),
                grasp_shift=(float(place_shift[0]), float(place_shift[1])),
                grasp_tilt=(float(place_tilt[0]), float(place_tilt[1])),
                table_angle=angle,
            ), q_prev
        k_place, t_pre, t_place, q_pre, approach, length2, speed2, over = placed
        segments += [
            *over,
            self._seg("line", "place", i, True, approach, t_pre, t_place, length2, speed2),
            self._seg("line", "retreat", i, False, approach[::-1], t_place, t_pre, length2, speed2),
        ]
        steps += [
            self._ok("pre_place", t_pre, q_pre),
            self._ok("place", t_place, approach[-1]),
            self._ok("retreat", t_pre, q_pre),
        ]
        cycle = sum(s.duration for s in segments) + 2 * self.gripper_time
        return ComponentCheck(
            index=i,
            kind=comp.kind,
            label=comp.label,
            pose=comp.pose,
            steps=tuple(steps),
            segments=tuple(segments),
            grasp_yaw=(k_pick, k_place),
            grasp_shift=(float(place_shift[0]), float(place_shift[1])),
            grasp_tilt=(float(place_tilt[0]), float(place_tilt[1])),
            cycle_time=cycle,
            table_angle=angle,
        ), q_pre

    gripper_time = 0.5

    def _place_line(
        self,
        i: int,
        hold: tuple[str, np.ndarray],
        src_parts: tuple[bool, bool],
        after: int,
        angle: float,
        q_pre: np.ndarray,
        t_pre: np.ndarray,
        t_place: np.ndarray,
    ) -> tuple[np.ndarray, float, float]:
        """The straight approach from pre-place, checked holding the part and back without it."""
        self.scene.set_state(
            placed=i, holding=hold, source_parts=src_parts, stack_picked=after, table=angle
        )
        if self.scene.collisions(q_pre):  # standing at pre-place: no path can help
            raise _Fail("pre_place", f"collision: {self.scene.collisions(q_pre)[0]}", t_pre)
        approach, length, speed = self.line(q_pre, t_pre, t_place, "place")
        self.collide_path(approach, "place", dense=False, tcp=t_place)
        self.scene.set_state(
            placed=i + 1, holding=None, source_parts=src_parts, stack_picked=after, table=angle
        )
        self.collide_path(approach[::-1], "retreat", dense=False, tcp=t_pre)
        return approach, length, speed

    # --- helpers ----------------------------------------------------------
    max_tries = 8

    def _tries(
        self,
        grasp: Callable[[int], np.ndarray],
        yaws: tuple[int, ...],
        frame: np.ndarray,
        offset: np.ndarray,
        q_ref: np.ndarray,
    ) -> list[tuple[float, int, np.ndarray, np.ndarray, np.ndarray | None]]:
        """Grasp candidates ``(cost, yaw, TCP before, TCP at the part, joints before)``.

        First the solution seeded from ``q_ref`` for the cheapest quarter turn, then
        the arm's other branches for that turn, then the other turns; the cost is
        the largest point travel (m) from ``q_ref``.
        """
        seeded = []
        for k in yaws:
            g = grasp(k)
            t_end = self.tcp_base(frame @ g)
            t_at = self.tcp_base(offset @ frame @ g)
            q = self.ik_tcp(t_at, q_ref)
            cost = math.inf if q is None else float(np.abs(q - q_ref) @ self.lever)
            seeded.append((cost, k, t_at, t_end, q))
        seeded.sort(key=lambda x: x[0])
        best = seeded[0]
        alts = []
        if best[4] is not None:
            for q in self.arm.ik_all(best[2] @ self.tcp_inv):
                q = self.arm._into_limits(q, q_ref)
                if q is None or np.abs(q - best[4]).max() < 1e-3:
                    continue
                alts.append((float(np.abs(q - q_ref) @ self.lever), best[1], best[2], best[3], q))
            alts.sort(key=lambda x: x[0])
        return [best, *alts, *seeded[1:]][: self.max_tries]

    def _seg(
        self,
        kind: Literal["transit", "line"],
        step: Step,
        i: int,
        holding: bool,
        path: np.ndarray,
        start: np.ndarray,
        end: np.ndarray,
        length: float = 0.0,
        speed: float = 0.0,
        duration: float | None = None,
    ) -> Segment:
        if duration is None:
            lim = self.limits.model_copy(update={"linear_speed": max(speed, 1e-3)})
            duration = line_duration(length, lim)
        return Segment(
            kind=kind,
            step=step,
            component=i,
            holding=holding,
            path=path,
            tcp_start=matrix_to_pose(start),
            tcp_end=matrix_to_pose(end),
            length=length,
            speed=speed,
            duration=duration,
            table=(self.scene.table_angle, self.scene.table_angle),
        )

    @staticmethod
    def _ok(step: Step, tcp: np.ndarray, q: np.ndarray) -> StepCheck:
        return StepCheck(
            step=step, tcp=matrix_to_pose(tcp), q=q, reachable=True, collision_free=True
        )

    def _unreachable(self, tcp_base: np.ndarray) -> str:
        x, y, z = tcp_base[:3, 3]
        dist = float(np.hypot(x, y))
        return (
            f"no joint solution within the limits for the TCP at ({x:.3f}, {y:.3f}, {z:.3f}) m "
            f"in the robot Base frame ({dist:.2f} m from the base axis; reach "
            f"{self.arm.params.reach} m to the flange)"
        )

    def _fail_from(self, i: int, comp: Component, fail: _Fail) -> ComponentCheck:
        return self._fail_all(
            i, comp, fail.step, fail.reason, reachable=fail.reachable, tcp=fail.tcp
        )

    def _fail_all(
        self,
        i: int,
        comp: Component,
        step: Step,
        reason: str,
        *,
        reachable: bool = False,
        tcp: np.ndarray | None = None,
    ) -> ComponentCheck:
        """Steps from the failing one on: it with its reason, the rest not checked."""
        pose = matrix_to_pose(tcp) if tcp is not None else np.zeros(6)
        out = []
        for s in STEPS[STEPS.index(step) :]:
            if s == step:
                out.append(
                    StepCheck(
                        step=s, tcp=pose, reachable=reachable, collision_free=False, reason=reason
                    )
                )
            else:
                out.append(
                    StepCheck(
                        step=s,
                        tcp=pose,
                        reachable=False,
                        collision_free=False,
                        reason="not checked: an earlier step failed",
                    )
                )
        return ComponentCheck(
            index=i, kind=comp.kind, label=comp.label, pose=comp.pose, steps=tuple(out)
        )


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
    offset = (0.0, 0.0, 0.0)
    from t2a.robot.report import plan_digest

    digest = plan_digest(plan)  # of the plan as given: the one the executors get
    if search_placement:
        from t2a.robot.placement import apply_placement
        from t2a.robot.placement import search_placement as _search

        found = _search(plan, cell, arm=arm)
        plan = apply_placement(plan, found.x, found.y, found.yaw)
        offset = (found.x, found.y, found.yaw)
    checker = _Checker(plan, cell, arm, limits, margin, resolution)
    checker.gripper_time = gripper_time
    checker.max_shift = max_grasp_shift
    checker.max_tilt = max_grasp_tilt
    home = np.asarray(cell.home_q, float)
    if not arm.within_limits(home):
        raise FeasibilityError(
            f"the cell's home configuration {np.round(home, 3).tolist()} rad is outside the "
            f"{arm.params.name} joint limits; set Cell.home_q within them"
        )
    checker.scene.set_state(placed=0, holding=None, source_parts=True, stack_picked=0)
    hits = checker.scene.collisions(home)
    if hits:
        raise FeasibilityError(
            f"the cell's home configuration collides ({hits[0]}); choose another Cell.home_q"
        )
    q = home
    picked = 0
    comps = []
    for i, comp in enumerate(plan.components):
        refill = comp.s == 1 and picked >= cell.s1_count and cell.s1_refill_input is not None
        if refill:  # the operator refills the stack before this pick
            picked = 0
        result, q = checker.component(i, comp, q, picked)
        if refill:
            result = result.model_copy(update={"refill": True})
        if result.ok:
            checker.angle = result.table_angle
        # a failing component is skipped by forced programs: the stack keeps its panel
        picked += comp.s == 1 and result.ok
        comps.append(result)
    final: tuple[Segment, ...] = ()
    final_ok, final_reason = True, ""
    if not np.allclose(q, home):
        checker.scene.set_state(
            placed=len(plan.components),
            holding=None,
            source_parts=True,
            stack_picked=picked,
            table=checker.angle,
        )
        start = arm.fk(q) @ checker.tcp
        end = arm.fk(home) @ checker.tcp
        try:
            segs, _ = checker.transit(q, start, home, end, "home", -1, False, checker.tops[-1])
            final = tuple(segs)
        except _Fail as f:
            final_ok, final_reason = False, f"the way back home: {f.reason}"
    ok = final_ok and all(c.ok for c in comps)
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
    )
