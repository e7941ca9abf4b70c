"""What a simulated build measured: placement errors, settling, and the execution report.

A part's placement error is its distance (m) from its target at release and
the angle (rad) between their rotations up to the part's symmetry; after the
build the structure settles under gravity, neighbours joined as strongly as
the magnets, and each part's displacement and final error are reported
(cell frame, the table at its final angle).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from t2a.executors.pybullet_world import World
from t2a.models import AssemblyPlan, ComponentLibrary
from t2a.models.execution import ComponentResult, ExecutionReport
from t2a.models.feasibility import FeasibilityReport
from t2a.robot.frames import pose_to_matrix, table_turn

__all__ = ["angle_error", "execution_report", "neighbours", "settle"]


def angle_error(target: np.ndarray, got: np.ndarray, quarters: bool) -> float:
    """The angle (rad) between two poses' rotations (4x4), up to the part's symmetry:
    quarter turns about its z axis when ``quarters``, else half turns."""
    err = target[:3, :3].T @ got[:3, :3]
    best = math.inf
    for k in range(4 if quarters else 2):
        turn = Rotation.from_euler("z", k * (math.pi / 2 if quarters else math.pi)).as_matrix()
        best = min(best, float(Rotation.from_matrix(err @ turn.T).magnitude()))
    return best


def settle(
    world: World,
    plan: AssemblyPlan,
    now: dict[int, np.ndarray],
    placed: dict[int, int],
    seconds: float,
    dt: float,
) -> tuple[dict[int, float], dict[int, np.ndarray], int]:
    """Make the placed structure dynamic, join neighbours, let it settle.

    Args:
        now: each placed part's pose (4x4, cell frame) at the end of the build, the
            table at its final angle.

    Returns:
        Each part's displacement while settling (m), its final position (cell frame, m)
        and the number of steps.
    """
    done = sorted(now)
    if seconds <= 0 or not done:
        return {}, {i: now[i][:3, 3].copy() for i in done}, 0
    p, lib = world.p, plan.library
    p.removeBody(world.robot)
    for body in placed.values():
        p.removeBody(body)
    placed.clear()
    bodies = {}
    for i in done:
        comp = plan.components[i]
        mass = lib.cube_mass if comp.kind == "structural" else lib.panel_mass
        bodies[i] = world.part(comp.kind, now[i], mass)
    for a, b in neighbours(plan, done, lib):
        ta, tb = world.body_pose(bodies[a]), world.body_pose(bodies[b])
        rel = np.linalg.inv(ta) @ tb
        world.join(bodies[a], -1, bodies[b], rel, lib.magnet_force)
    start = {i: world.body_pose(bodies[i])[:3, 3].copy() for i in done}
    steps = max(round(seconds / dt), 1)
    for _ in range(steps):
        p.stepSimulation()
    final = {i: world.body_pose(bodies[i])[:3, 3].copy() for i in done}
    return {i: float(np.linalg.norm(final[i] - start[i])) for i in done}, final, steps


def neighbours(plan: AssemblyPlan, done: list[int], lib: ComponentLibrary) -> list[tuple[int, int]]:
    """Pairs of placed components joined face to face by magnets."""
    centres = np.array([plan.components[i].pose[:3] for i in done])
    kinds = [plan.components[i].kind for i in done]
    e, t = lib.cube_edge, lib.panel_thickness
    out = []
    tree = cKDTree(centres)
    for a, b in tree.query_pairs(e * 1.01):
        d = float(np.linalg.norm(centres[a] - centres[b]))
        cubes = kinds[a] == kinds[b] == "structural"
        mixed = kinds[a] != kinds[b]
        if (cubes and abs(d - e) < 0.01 * e) or (mixed and abs(d - (e + t) / 2) < 0.01 * e):
            out.append((done[a], done[b]))
    return out


def execution_report(
    plan: AssemblyPlan,
    report: FeasibilityReport,
    results: dict[int, dict[str, Any]],
    settled: dict[int, float],
    final_pos: dict[int, np.ndarray],
    run: dict[str, float],
    files: list[str],
    tolerance: float,
) -> ExecutionReport:
    """The executor's report from the per-component measurements.

    Args:
        plan: the plan whose structure stands at the end (an edit's wanted plan).
        report: the checked motion; one result row per ``report.components`` entry
            (a component of a build, a step of an edit).
        results: row index -> ``position_error`` (m), ``angle_error`` (rad)
            and ``contacts`` (set of names), for the parts released.
        settled: displacement while settling (m) per row.
        final_pos: final position (cell frame, m) per component of ``plan``.
        run: the run's ``sim_time``, ``wall_time``, ``table_angle``, ``steps``
            and ``settle_steps``; the errors are added here.
        files: frames and GIF written.
        tolerance: placement error (m) a component may have and still count as placed.
    """
    final_angle = run["table_angle"]
    comps = []
    for check in report.components:
        r = results.get(check.index)
        if r is None or "position_error" not in r:
            comps.append(
                ComponentResult(
                    index=check.index, kind=check.kind, action=check.action, placed=False
                )
            )
            continue
        comps.append(
            ComponentResult(
                index=check.index,
                kind=check.kind,
                action=check.action,
                placed=r["position_error"] <= tolerance,
                position_error=r["position_error"],
                angle_error=r["angle_error"],
                contacts=tuple(sorted(r["contacts"])),
                settled_displacement=settled.get(check.index, 0.0),
            )
        )
    final_turn = table_turn(final_angle)
    final_errors = {
        i: float(
            np.linalg.norm(pos - (final_turn @ pose_to_matrix(plan.components[i].pose))[:3, 3])
        )
        for i, pos in final_pos.items()
    }
    errors = [c.position_error for c in comps if c.placed or c.position_error]
    ok = all(c.placed and not c.contacts for c in comps)
    sim_time, wall = run["sim_time"], run["wall_time"]
    stats = {
        "sim_time": sim_time,
        "wall_time": wall,
        "real_time_factor": sim_time / wall if wall > 0 else math.inf,
        "max_position_error": max(errors, default=0.0),
        "max_angle_error": max((c.angle_error for c in comps), default=0.0),
        "max_settled": max((c.settled_displacement for c in comps), default=0.0),
        "max_final_error": max(final_errors.values(), default=0.0),
        "table_angle": final_angle,
        "steps": run["steps"],
        "settle_steps": run["settle_steps"],
    }
    bad = [c.index for c in comps if not c.placed]
    touched = [c.index for c in comps if c.contacts]
    rows = "components" if report.kind == "build" else "steps"
    message = f"all {rows} placed within tolerance without unplanned contact"
    if not ok:
        message = f"{rows} not placed: {bad[:20]}; unplanned contacts: {touched[:20]}"
    return ExecutionReport(
        executor="pybullet",
        ok=ok,
        message=message,
        components=tuple(comps),
        stats=stats,
        files=tuple(files),
        details={
            "final_positions": {i: pos.tolist() for i, pos in sorted(final_pos.items())},
            "final_errors": final_errors,
        },
    )
