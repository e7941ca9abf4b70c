"""Where on the plate to build: a search over the structure's position and yaw.

The plan's poses are in the build frame with the structure where the planner
put it (centred on the plate). `search_placement` tries positions on a grid
over the plate (keeping the structure's footprint on it) and quarter-turn
yaws, and counts for each how many components the arm can reach at both
pre-place and place (closed-form IK within the joint limits,
`t2a.robot.screen.solvable`; every grasp turn tried). The grid is also the
search over the distance from the robot's base: moving the structure towards
or away from the base on the plate is the only such move the cell allows (the
base pose is part of the `Cell`). With a turntable the table's stops stand in
for the yaws (see `search_placement`); without one only quarter turns are
tried, which keep a square plate's footprint bounds.
Candidates are tried nearest first to where the planner put the structure;
the first that reaches every component wins, else the one that reaches the
most. Collisions are left to `t2a.check_plan`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from t2a.models import AssemblyPlan, Cell, Component
from t2a.robot.frames import held_size, matrix_to_pose, pose_to_matrix, table_turn
from t2a.robot.gripper import grasp_offset, yaw_indices
from t2a.robot.kinematics import URArm
from t2a.robot.screen import solvable

__all__ = ["Placement", "apply_placement", "search_placement"]


@dataclass(frozen=True)
class Placement:
    """A rigid move of the whole structure on the plate.

    Attributes:
        x, y: translation in the build frame (m).
        yaw: rotation about the build z axis through the plate centre (rad), applied first.
        reachable: components reachable at pre-place and place.
        total: components in the plan.
        farthest: largest horizontal distance (m) of a target TCP from the base axis.
    """

    x: float
    y: float
    yaw: float
    reachable: int
    total: int
    farthest: float


def _move(x: float, y: float, yaw: float) -> np.ndarray:
    return pose_to_matrix([x, y, 0.0, 0.0, 0.0, yaw])


def apply_placement(plan: AssemblyPlan, x: float, y: float, yaw: float) -> AssemblyPlan:
    """The plan with every component turned by ``yaw`` about z, then moved by ``(x, y)``.

    Poses and approach directions move; ``voxel`` and ``face`` keep naming the
    grid cell and the grid face they came from.
    """
    move = _move(x, y, yaw)
    comps = []
    for c in plan.components:
        pose = matrix_to_pose(move @ pose_to_matrix(c.pose))
        approach = move[:3, :3] @ c.approach
        data = {**c.model_dump(), "pose": pose, "approach": approach / np.linalg.norm(approach)}
        comps.append(Component.model_validate(data))
    return plan.model_copy(update={"components": tuple(comps)})


def _footprint(plan: AssemblyPlan) -> np.ndarray:
    """(8n, 2) corners of every component box in the build xy plane."""
    pts = []
    for c in plan.components:
        m = pose_to_matrix(c.pose)
        h = held_size(c.kind, plan.library) / 2
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        pts.append((corners @ m[:3, :3].T + m[:3, 3])[:, :2])
    return np.concatenate(pts) if pts else np.zeros((0, 2))


def _score(plan: AssemblyPlan, cell: Cell, arm: URArm, move: np.ndarray) -> tuple[int, float]:
    base_inv = np.linalg.inv(pose_to_matrix(cell.base_pose))
    tcp_inv = np.linalg.inv(pose_to_matrix(cell.gripper.tcp))
    home = np.asarray(cell.home_q, float)
    stops = [0.0] if cell.turntable is None else cell.turntable.stops().tolist()
    reached, farthest = 0, 0.0
    for c in plan.components:
        ok = False
        for stop in stops:  # with a turntable: at any of its stops
            turned = table_turn(stop) @ move
            target = turned @ pose_to_matrix(c.pose)
            back = np.eye(4)
            back[:3, 3] = -(turned[:3, :3] @ c.approach) * cell.safe_height
            for k in yaw_indices(c.kind, plan.library):
                g = grasp_offset(c.kind, plan.library, k)
                place = base_inv @ target @ g
                pre = base_inv @ back @ target @ g
                if solvable(arm, pre @ tcp_inv, home) and solvable(arm, place @ tcp_inv, home):
                    ok = True
                    farthest = max(farthest, float(np.hypot(*place[:2, 3])))
                    break
            if ok:
                break
        reached += ok
    return reached, farthest


def search_placement(
    plan: AssemblyPlan,
    cell: Cell | None = None,
    *,
    arm: URArm | None = None,
    step: float = 0.1,
    yaws: Sequence[float] = (0.0, math.pi / 2, math.pi, -math.pi / 2),
) -> Placement:
    """The placement on the plate from which the arm reaches the most components.

    Args:
        plan: the plan (build frame).
        cell: the cell (default ``plan.cell``); its plate (the turntable's round top,
            if it has one) bounds the search, and with a turntable a component counts
            as reachable at any of the table's stops.
        arm: the arm (default ``URArm(cell.robot)``).
        step: grid spacing of the positions tried (m).
        yaws: rotations about z tried (rad). With a turntable a quarter turn that is
            one of its stops is left out: the structure turned by it at ``(x, y)`` is
            the structure at yaw 0 at ``(x, y)`` turned back, which the table turns to
            the same place (a quarter turn maps the grid and the round top onto
            themselves), so it reaches the same components.

    Returns:
        The best `Placement`; among equals, the one nearest the plan's own placement.
    """
    cell = cell or plan.cell
    arm = arm or URArm(cell.robot)
    table = cell.turntable
    w, d = cell.plate_size if table is None else (2 * table.radius, 2 * table.radius)
    foot = _footprint(plan)
    if table is not None:
        stops = table.stops()
        quarters = np.arange(4) * (math.pi / 2)
        yaws = [0.0, *(a for a in yaws if not (_among(a, stops) and _among(a, quarters)))]
    candidates = []
    for yaw in dict.fromkeys(yaws):
        rot = _move(0.0, 0.0, yaw)[:2, :2]
        pts = foot @ rot.T
        lo, hi = (pts.min(axis=0), pts.max(axis=0)) if len(pts) else (np.zeros(2), np.zeros(2))
        for x in _range(-w / 2 - lo[0], w / 2 - hi[0], step):
            for y in _range(-d / 2 - lo[1], d / 2 - hi[1], step):
                if table is not None and _beyond(pts + np.array([x, y]), table.radius):
                    continue  # the footprint stays on the round top
                candidates.append((abs(x) + abs(y) + 0.1 * abs(yaw), float(x), float(y), yaw))
    candidates.sort()
    if not candidates:  # the structure is larger than the plate: stay where it is
        candidates = [(0.0, 0.0, 0.0, 0.0)]
    total = len(plan.components)
    best: Placement | None = None
    for _, x, y, yaw in candidates:
        reached, far = _score(plan, cell, arm, _move(x, y, yaw))
        if best is None or reached > best.reachable:
            best = Placement(x, y, float(yaw), reached, total, far)
        if reached == total:
            break  # nothing farther from where the planner put it can do better
    assert best is not None
    return best


def _among(angle: float, stops: np.ndarray) -> bool:
    """Whether ``angle`` (rad) is one of ``stops`` (rad), a whole turn apart or not."""
    gap = np.remainder(stops - angle + math.pi, 2 * math.pi) - math.pi
    return bool(np.any(np.abs(gap) < 1e-9))


def _beyond(points: np.ndarray, radius: float) -> bool:
    """Whether any of the (n, 2) points (m) lies farther than ``radius`` from the axis."""
    return bool(len(points)) and float(np.hypot(points[:, 0], points[:, 1]).max()) > radius + 1e-9


def _range(lo: float, hi: float, step: float) -> np.ndarray:
    """Grid values in [lo, hi] that include 0 when it lies inside."""
    if lo > hi + 1e-12:
        return np.zeros(0)
    k_lo, k_hi = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    return np.arange(k_lo, k_hi + 1) * step
