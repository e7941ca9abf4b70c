"""One component of a plan, checked at the turntable's stops and with other grasps.

`check_component` tries the table's current angle first, then its other
stops, smallest turn first; at each angle a screen (`t2a.robot.grasps.screen`:
IK at pre-place and place, and no collision standing still there, for any
quarter turn of the grasp) keeps hopeless angles from the full check
(`t2a.robot.pick_place.attempt`), and the first angle whose full check passes
wins. When every angle fails with the centred grasp, a panel whose centred
grasp collides at a place step tries grasp points off the centre of its outer
face and tilted tools (`t2a.robot.gripper.grasp_candidates`). Angles in rad,
lengths in m.
"""

from __future__ import annotations

import math

import numpy as np

from t2a.errors import FeasibilityError
from t2a.models import Component
from t2a.models.feasibility import ComponentCheck
from t2a.robot.context import CheckContext
from t2a.robot.frames import held_size, pose_to_matrix, table_turn
from t2a.robot.grasps import Grasp, screen
from t2a.robot.gripper import grasp_candidates, yaw_indices
from t2a.robot.pick_place import Attempt, attempt
from t2a.robot.results import at_every_stop, failed, failed_from

__all__ = ["check_component", "off_plate"]


def _wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def check_component(
    ctx: CheckContext, i: int, comp: Component, q_prev: np.ndarray, picked: int, table: float
) -> tuple[ComponentCheck, np.ndarray]:
    """Check component ``i`` from joints ``q_prev`` (rad), the table at ``table`` (rad).

    ``picked`` panels are gone from the S1 stack. Out-of-reach poses are not
    retried with other grasps: a few centimetres do not bring them in; a
    candidate grasp that fails the screen is skipped before its motion is checked.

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
    if comp.approach[2] > 0.5:
        return failed(
            i,
            comp,
            "pre_place",
            f"the approach {np.round(comp.approach, 3).tolist()} comes up from below; the "
            "gripper places only from above or from the side (leave downward faces out)",
            tcp=at_target,
        ), q_prev
    off = off_plate(ctx, comp)
    if off:
        return failed(i, comp, "place", off, reachable=True, tcp=at_target), q_prev
    ctx.scene.excuse(ctx.corners.get(i, ()))
    angles = sorted(ctx.stops, key=lambda a: (abs(_wrap(a - table)), -a))
    first: ComponentCheck | None = None
    retry: list[float] = []  # angles whose centred grasp collides at a place step
    centred = Grasp(comp.kind, ctx.lib)
    for angle in angles:
        quarters = [(np.zeros(2), np.zeros(2), k) for k in yaw_indices(comp.kind, ctx.lib)]
        fail = screen(ctx, i, comp, picked, angle, quarters, q_prev)
        if fail is None:
            result, q = attempt(ctx, Attempt(i, comp, picked, centred, table, angle), q_prev)
            if result.ok:
                return result, q
        else:
            result = failed_from(i, comp, fail)
        first = first or result
        bad = result.failure()
        if bad is not None and bad.step in ("pre_place", "place", "retreat") and bad.reachable:
            retry.append(angle)
    assert first is not None
    settings = ctx.settings
    if comp.kind == "panel" and max(settings.max_grasp_shift, settings.max_grasp_tilt) > 0:
        budget = [settings.max_grasp_tries]  # full checks left, over every angle
        for angle in retry:
            found = _grasp_search(ctx, i, comp, q_prev, picked, table, angle, budget)
            if found is not None:
                return found
    return at_every_stop(first, angles), q_prev


def _grasp_search(
    ctx: CheckContext,
    i: int,
    comp: Component,
    q_prev: np.ndarray,
    picked: int,
    table: float,
    angle: float,
    budget: list[int],
) -> tuple[ComponentCheck, np.ndarray] | None:
    """The first off-centre or tilted grasp of a panel that passes at ``angle``, if any.

    The table stands at ``table`` for the pick. ``budget`` holds the number of
    full checks still allowed; each one spends one.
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
            if budget[0] <= 0:
                return None
            if screen(ctx, i, comp, picked, angle, [(shift, tilt, k)], q_prev) is not None:
                continue
            budget[0] -= 1
            grasp = Grasp(comp.kind, ctx.lib, shift, tilt, yaw_place=k)
            alt, q_alt = attempt(ctx, Attempt(i, comp, picked, grasp, table, angle), q_prev)
            if alt.ok:
                return alt, q_alt
    return None


def off_plate(ctx: CheckContext, comp: Component) -> str:
    """Why ``comp`` would stand beside the plate instead of on it ('' when it is on it).

    Only components resting on the plate (their box reaching down to z = 0) are
    concerned; parts higher up may overhang as the structure holds them.
    """
    pose = pose_to_matrix(comp.pose)
    half = 0.5 * np.abs(pose[:3, :3]) @ held_size(comp.kind, ctx.lib)
    if pose[2, 3] - half[2] > 1e-3:
        return ""
    x, y = pose[0, 3], pose[1, 3]
    table = ctx.cell.turntable
    if table is not None:
        reach = math.hypot(abs(x) + half[0], abs(y) + half[1])
        if reach > table.radius + 1e-6:
            return (
                f"it stands off the plate: its footprint reaches {reach:.3f} m from the "
                f"plate centre, the turntable's top has a radius of {table.radius} m "
                "(scale or move the structure, or set a larger Turntable.radius)"
            )
        return ""
    w, d = ctx.cell.plate_size
    if abs(x) + half[0] > w / 2 + 1e-6 or abs(y) + half[1] > d / 2 + 1e-6:
        return (
            f"it stands off the plate: its footprint reaches ({abs(x) + half[0]:.3f}, "
            f"{abs(y) + half[1]:.3f}) m from the plate centre, the plate is {w} x {d} m "
            "(scale or move the structure, or set a larger Cell.plate_size)"
        )
    return ""
