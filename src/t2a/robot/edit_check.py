"""`check_edit`: prove that the robot can carry out an edit or a disassembly, step by step.

An `t2a.EditPlan` is a list of steps, each taking one part off the structure
back onto its stack (``remove``) or putting one on (``place``). Every step is
checked with the machinery of `t2a.check_plan` (`t2a.robot.component`,
`t2a.robot.pick_place`): the same table angles, screens, grasp turns, straight
moves, transits and collision checks, in the cell as the step finds it.

- A ``place`` step is a build placement: the top part of its stack
  (`t2a.EditStep.slot`) is picked, the table turns, the part goes on along its
  approach, against the structure standing before the step
  (`t2a.EditPlan.state`).
- A ``remove`` step picks from the structure: the table turns to an angle the
  arm reaches the part at, the arm goes to ``h_safe`` back along the part's
  approach (``above_pick``), in along it (``pick``), grasps, and pulls the part
  off against the approach (``lift``), checked against the structure without
  the part; it carries the part to ``h_safe`` above `t2a.EditStep.stack_pose`
  (``pre_place``), puts it down (``place``: a panel on the S1 stack's top, a
  cube back into the S0 feeder) and rises (``retreat``). Before any motion the
  pull that takes the part off (its magnet connections, `pull_force`) is
  checked against what the gripper holds (`grip_hold`); too strong a pull fails
  at ``lift``. Off-centre and tilted grasps are searched as for a build.

The report (`t2a.FeasibilityReport`, ``kind`` ``"edit"`` or ``"disassembly"``)
has one `ComponentCheck` per step: ``index`` the step, ``action``, and the
operator's stops (``empty``, ``refill``; the words in ``notes``). Its
``plan_digest`` is that of the `EditPlan`. Frames: build frame (z up, x width,
y depth, the front faces -y, objects stand on z = 0), metres, radians.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from t2a.assembly.stability_program import connections
from t2a.models import AssemblyPlan, Cell, Component, EditPlan, Gripper
from t2a.models.directions import NORMALS
from t2a.models.feasibility import ComponentCheck, FeasibilityReport, MotionLimits
from t2a.robot.check import _checked_home, _return_home
from t2a.robot.component import check_component
from t2a.robot.context import CheckContext, CheckSettings
from t2a.robot.frames import pose_to_matrix
from t2a.robot.kinematics import URArm
from t2a.robot.motion import motion_limits
from t2a.robot.report import plan_digest
from t2a.robot.results import failed

__all__ = ["GRIP_FORCE", "check_edit", "grip_hold", "pull_force"]

#: Each gripper model's grip force range (N) over Robotiq's 0-255 force setting, as
#: Robotiq's data sheets give it (Hand-E 20-185 N, 2F-85 20-235 N).
GRIP_FORCE: dict[str, tuple[float, float]] = {"hand-e": (20.0, 185.0), "2f-85": (20.0, 235.0)}

#: Friction between a finger pad and a part (a documented guess: rubber-like pads on
#: printed plastic); the gripper holds against a pull by both fingers' friction.
FINGER_FRICTION = 0.5

_G = 9.81  # m/s²


def grip_hold(gripper: Gripper) -> float:
    """The largest pull (N) along the TCP axis the closed ``gripper`` holds a part against.

    Both fingers' friction, ``2 · FINGER_FRICTION · F``, with the grip force
    ``F`` at ``gripper.force`` on its model's range (`GRIP_FORCE`).
    """
    low, high = GRIP_FORCE[gripper.model]
    force = low + (high - low) * gripper.force / 255.0
    return 2.0 * FINGER_FRICTION * force


def pull_force(plan: AssemblyPlan, i: int) -> tuple[float, int, int]:
    """The pull (N) that takes component ``i`` off ``plan``'s structure against its approach.

    Each magnet connection of the component (to a cube, a panel or the plate,
    `t2a.assembly.stability_program.connections`) whose normal lies along the
    pull opens with ``magnet_force``; one across it slides with
    ``magnet_shear``; the part's weight comes on top.

    Returns:
        The force (N), and the connections that open and that slide.
    """
    lib = plan.library
    first, second, dirs = connections(plan)[:3]
    mine = (first == i) | (second == i)
    away = -np.asarray(plan.components[i].approach, float)
    along = np.abs(NORMALS[dirs[mine]] @ away) > 0.5
    opened, slid = int(along.sum()), int((~along).sum())
    comp = plan.components[i]
    mass = lib.cube_mass if comp.kind == "structural" else lib.panel_mass
    return opened * lib.magnet_force + slid * lib.magnet_shear + mass * _G, opened, slid


def check_edit(
    edit: EditPlan,
    cell: Cell | None = None,
    *,
    arm: URArm | None = None,
    speed: float = 0.5,
    limits: MotionLimits | None = None,
    margin: float = 0.001,
    resolution: float = 0.01,
    gripper_time: float = 0.5,
    pull_limit: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> FeasibilityReport:
    """Check every step of ``edit`` in ``cell``, in order, from the cell's home.

    Args:
        edit: the edit or disassembly (`t2a.edit_plan`, `t2a.disassembly_plan`).
        cell: the robot cell; default the built plan's.
        arm, speed, limits, margin, resolution, gripper_time: as for `t2a.check_plan`.
        pull_limit: the largest pull (N) the gripper holds a part with along the
            TCP axis; default `grip_hold` of the cell's gripper.
        progress: called with ``(steps checked, steps)`` after each step.

    Returns:
        A `FeasibilityReport` with one `ComponentCheck` per step (``index`` the
        step), the checked motion and the way home. Failing steps are reported,
        not raised (``report.raise_if_infeasible()``).

    Raises:
        FeasibilityError: the cell's home is outside the limits or collides, or a
            component names the wrong source.
    """
    cell = cell or edit.built.cell
    arm = arm or URArm(cell.robot)
    limits = limits or motion_limits(arm.params, speed=speed)
    settings = CheckSettings(margin=margin, resolution=resolution, gripper_time=gripper_time)
    hold = grip_hold(cell.gripper) if pull_limit is None else pull_limit
    n = len(edit.steps)
    home = _checked_home(_context(edit.state(0), (), cell, arm, limits, settings))
    q, table, panels = home, 0.0, edit.stacks_before.panels
    searched = 0
    results: list[ComponentCheck] = []
    for k, step in enumerate(edit.steps):
        removing = step.action == "remove"
        ctx = _context(
            edit.state(k + 1), (step.component,) if removing else (), cell, arm, limits, settings
        )
        i = len(ctx.plan.components) - 1
        comp = ctx.plan.components[i]
        if step.stack == 1:  # panels on S1 before the part lands, or with it still on top
            panels = step.slot - 1 if removing else step.slot
        picked = cell.s1_count - panels
        result = _too_strong(ctx, i, comp, hold) if removing else None
        if result is None:
            search = searched < settings.max_grasp_searches
            result, q = check_component(
                ctx,
                i,
                comp,
                q,
                picked,
                table,
                search_grasps=search,
                drop=step.stack_pose if removing else None,
            )
            searched += search and comp.kind == "panel" and not result.ok
        if result.ok:
            table = result.table_angle
        if step.stack == 1:
            panels += 1 if removing else -1
        results.append(_as_step(result, k, step.action, step.operator))
        if progress is not None:
            progress(k + 1, n)
    last = _context(edit.state(n), (), cell, arm, limits, settings)
    final, final_reason = _return_home(last, q, home, cell.s1_count - panels, table)
    total = sum(c.cycle_time for c in results) + sum(s.duration for s in final)
    return FeasibilityReport(
        robot=arm.params.name,
        kind=edit.kind,
        ok=not final_reason and all(c.ok for c in results),
        home=home,
        tcp=cell.gripper.tcp,
        components=tuple(results),
        final=final,
        limits=limits,
        gripper_time=gripper_time,
        margin=margin,
        resolution=resolution,
        total_time=total,
        final_reason=final_reason,
        plan_digest=plan_digest(edit),
        notes=edit.operator_notes,
    )


def _context(
    state: AssemblyPlan,
    extra: tuple[Component, ...],
    cell: Cell,
    arm: URArm,
    limits: MotionLimits,
    settings: CheckSettings,
) -> CheckContext:
    """The check's view of the structure ``state`` with ``extra`` components after it.

    A step's component is the plan's last: a placed part is ``state``'s last
    (`EditPlan.state` appends it), a removed one is the ``extra`` one, still
    standing in the structure until it is picked.
    """
    plan = AssemblyPlan.model_construct(
        components=(*state.components, *extra),
        library=state.library,
        cell=cell,
        prompt=state.prompt,
        labels=state.labels,
    )
    return CheckContext(plan, cell, arm, limits, settings)


def _too_strong(ctx: CheckContext, i: int, comp: Component, hold: float) -> ComponentCheck | None:
    """Component ``i`` failing at ``lift`` when pulling it off takes more than ``hold`` (N)."""
    force, opened, slid = pull_force(ctx.plan, i)
    if force <= hold:
        return None
    return failed(
        i,
        comp,
        "lift",
        f"pulling the {comp.kind} off takes {force:.0f} N ({opened} magnet connection(s) "
        f"opening, {slid} sliding, and its weight) but the gripper holds {hold:.0f} N along "
        "its axis; take its neighbours off first, raise Gripper.force, or pass a larger "
        "pull_limit if the grasp holds more",
        reachable=True,
        tcp=ctx.tcp_base(pose_to_matrix(comp.pose)),
    )


def _as_step(result: ComponentCheck, k: int, action: str, operator: str | None) -> ComponentCheck:
    """``result`` as edit step ``k``: its index, action, operator stops and segments."""
    segments = tuple(s.model_copy(update={"component": k}) for s in result.segments)
    return result.model_copy(
        update={
            "index": k,
            "action": action,
            "segments": segments,
            "refill": operator == "refill",
            "empty": operator == "empty",
        }
    )
