"""The PyBullet executor on an edit or a disassembly: parts pulled off, stacked, put on.

`simulate_edit` replays `t2a.check_edit`'s motion of a `t2a.EditPlan` in the
world of a simulated build (`t2a.executors.pybullet_sim`: the same arm, plate,
S0 feeder, S1 stack, time step, contact and placement measurements). The world
starts with ``edit.state(0)``, the built structure, standing as a build leaves
it: each part a static body at its build pose, turning with the table.

- A ``remove`` step's part is excused from colliding with the robot when its
  step begins. When the gripper closes at the end of its ``pick`` the part
  leaves the structure (its static body becomes a dynamic one held by a fixed
  constraint: its magnets let go) and is pulled off and carried; when the
  gripper opens at its ``place`` it is measured against
  `t2a.EditStep.stack_pose` as a build's part is against its target. A panel
  stays on the S1 stack (a static body the next one lands on); a cube is taken
  in by the S0 feeder.
- A ``place`` step picks the top of its stack (the panel a removal left there,
  or one of the stack's own) and places it as a build does.
- When a step's slot says the operator emptied or refilled the S1 stack
  (`t2a.EditStep.operator`), the stack is made to hold what the slot says.

At the end what stands on the plate settles under gravity as after a build.
Frames: the cell frame is the build frame with the table at 0 (z up, x width,
y depth, the front faces -y, objects stand on z = 0); metres, radians.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from t2a.errors import ExecutionError
from t2a.executors.pybullet_sim import SimOptions, _Replay, replayed
from t2a.executors.validate import check_motion
from t2a.models import AssemblyPlan, Cell, EditPlan, EditStep
from t2a.models.execution import ExecutionReport
from t2a.robot.corners import inside_corners
from t2a.robot.frames import pose_to_matrix, table_turn
from t2a.robot.report import FeasibilityReport

if TYPE_CHECKING:
    from t2a.executors.pybullet_world import World

__all__ = ["simulate_edit"]


def simulate_edit(
    edit: EditPlan, report: FeasibilityReport, cell: Cell | None = None, **options: Any
) -> ExecutionReport:
    """Carry out ``edit`` in PyBullet along ``report``'s checked motion (`t2a.check_edit`).

    Args:
        edit: the edit or disassembly.
        report: its checked motion; steps that failed the check are skipped (their
            part stays where it is).
        cell: the cell (default ``edit.built.cell``).
        **options: the fields of `SimOptions`, as for `simulate`.

    Returns:
        An `ExecutionReport` with one `ComponentResult` per step (``index`` the
        step, ``action`` remove or place): a removal's errors are at its stack
        pose, a placement's at its target; ``placed`` says the part landed within
        ``tolerance``. ``stats`` are a build's (`simulate`) plus ``max_kept_error``
        (m, the largest distance at the end of a part that stays from its pose,
        turned by the table's final angle) and ``max_kept_settled`` (m, the largest
        displacement of such a part while the result settles). ``details`` has
        ``final_positions`` and ``final_errors`` keyed by the wanted plan's
        component index (cell frame, m) and ``stack_positions`` (removal step ->
        where its part was let go on its stack, cell frame, m).

    Raises:
        pydantic.ValidationError: an option is unknown or out of range.
        ExecutionError: ``report`` is not a report of this kind of edit with one row
            per step, or it turns the table and ``cell`` has no turntable.
        FeasibilityError: the report is not the checked motion of ``edit`` in ``cell``.
    """
    from t2a.executors.pybullet_results import execution_report

    opts = SimOptions(**options)
    cell = cell or edit.built.cell
    if report.kind != edit.kind or len(report.components) != len(edit.steps):
        raise ExecutionError(
            f"this report is of a {report.kind} with {len(report.components)} rows, the plan "
            f"a {edit.kind} with {len(edit.steps)} steps; check it with t2a.check_edit(edit)"
        )
    check_motion(edit, report, cell)
    run, settled, final_pos, stats, files = replayed(
        lambda world: _EditReplay(world, edit, report, opts), edit.built, report, cell, opts
    )
    n_built = len(edit.built.components)
    wanted_of = {i: j for i, j in edit.kept}
    wanted_of.update({n_built + j: j for j in range(len(edit.wanted.components))})
    ids = run.standing
    final = {wanted_of[ids[k]]: xyz for k, xyz in final_pos.items() if ids[k] in wanted_of}
    row_of = {part: k for k, part in enumerate(ids)}
    by_step = {
        k: settled[row_of[run.key(k)]]
        for k, step in enumerate(edit.steps)
        if step.action == "place" and run.key(k) in row_of
    }
    out = execution_report(
        edit.wanted, report, run.results, by_step, final, stats, files, opts.tolerance
    )
    kept = [i for i, _ in edit.kept if i in row_of]
    errors = out.details["final_errors"]
    return out.model_copy(
        update={
            "stats": {
                **out.stats,
                "max_kept_error": max((errors[wanted_of[i]] for i in kept), default=0.0),
                "max_kept_settled": max((settled.get(row_of[i], 0.0) for i in kept), default=0.0),
            },
            "details": {
                **out.details,
                "stack_positions": {k: xyz.tolist() for k, xyz in sorted(run.landed.items())},
            },
        }
    )


class _EditReplay(_Replay):
    """One replay of an edit's checked motion, step ``k`` at a time.

    The parts of the structure are keyed by id: a built component's index in the
    built plan, a placed one's index in the wanted plan plus the built plan's
    length. ``placed`` maps ids to static bodies, ``results`` is keyed by step;
    ``stacked`` maps an S1 slot to the static body of a panel a removal left
    there, above the ``base`` panels the stack's stand stands for; ``landed``
    maps a removal step to where its part was let go (cell frame, m).
    """

    def __init__(
        self, world: World, edit: EditPlan, report: FeasibilityReport, opts: SimOptions
    ) -> None:
        super().__init__(world, edit.built, report, opts)
        self.edit = edit
        self.n_built = len(edit.built.components)
        self.parts = (*edit.built.components, *edit.wanted.components)
        for i, comp in enumerate(edit.built.components):
            self._fix(i, comp.kind, pose_to_matrix(comp.pose))
        self.stacked: dict[int, int] = {}
        self.landed: dict[int, np.ndarray] = {}
        self.standing: list[int] = []
        self.base = 0
        self._stand(edit.stacks_before.panels)

    def key(self, k: int) -> int:
        """The id of step ``k``'s part."""
        step = self.edit.steps[k]
        return step.index if step.action == "remove" else self.n_built + step.index

    def structure(self) -> tuple[AssemblyPlan, dict[int, int]]:
        """What stands on the plate, as a plan; ``standing`` lists the ids in its order."""
        self.standing = sorted(self.placed)
        built = self.edit.built
        plan = AssemblyPlan.model_construct(
            components=tuple(self.parts[i] for i in self.standing),
            library=built.library,
            cell=self.world.cell,
            prompt=built.prompt,
            labels=built.labels,
        )
        return plan, {k: self.placed[i] for k, i in enumerate(self.standing)}

    def _appear(self, ci: int) -> None:
        """Step ``ci`` begins: its part in the structure, or at the top of its stack."""
        step = self.edit.steps[ci]
        self.results[ci] = {"contacts": set()}
        if step.stack == 1:
            self._stack_holds(step.slot - 1 if step.action == "remove" else step.slot)
        body = self.placed[self.key(ci)] if step.action == "remove" else self._from_stack(step)
        self.world.ignore_robot(body)
        self._excuse_corners(ci, body)
        self.held_body = body

    def _close(self, ci: int) -> None:
        """The gripper closes; a removal's part leaves the structure and is held."""
        step = self.edit.steps[ci]
        if step.action == "remove":
            world, key = self.world, self.key(ci)
            body = self.placed.pop(key)
            pose = world.body_pose(body)
            world.unfix(body)
            world.p.removeBody(body)
            self.held_body = world.part(step.component.kind, pose, self._mass(step))
            world.ignore_robot(self.held_body)
            self._excuse_corners(ci, self.held_body)
        self._grip(ci)

    def _open(self, ci: int, steps: int) -> None:
        """The gripper opens: on the stack (removal) or on the structure (placement)."""
        step = self.edit.steps[ci]
        if step.action == "place":
            target = table_turn(self.checks[ci].table_angle) @ pose_to_matrix(step.component.pose)
            self._fix(self.key(ci), step.component.kind, self._release(ci, target, steps))
            return
        got = self._release(ci, pose_to_matrix(step.stack_pose), steps)
        self.landed[ci] = got[:3, 3].copy()
        if step.stack == 1:  # a cube goes into the feeder; a panel stays on the stack
            self.stacked[step.slot] = self.world.part("panel", got, 0.0, static=True)

    def _names(self) -> dict[int, str]:
        """Built parts as ``component i`` (built plan), placed ones as ``wanted component j``."""
        names = super()._names()
        n = self.n_built
        names.update({b: f"wanted component {i - n}" for i, b in self.placed.items() if i >= n})
        names.update({b: "S1 stack" for b in self.stacked.values()})
        return names

    def _mass(self, step: EditStep) -> float:
        lib = self.plan.library
        return lib.cube_mass if step.component.kind == "structural" else lib.panel_mass

    def _excuse_corners(self, k: int, body: int) -> None:
        """Let ``body``, step ``k``'s part, overlap the panels it meets at an inside
        corner of the structure (as the check does, `t2a.robot.corners`)."""
        key = self.key(k)
        others = [i for i in self.placed if i != key]
        comps = (*(self.parts[i] for i in others), self.parts[key])
        corners = inside_corners(comps, self.plan.library, self.report.margin)
        for j in corners.get(len(others), ()):
            self.world.p.setCollisionFilterPair(body, self.placed[others[j]], -1, -1, 0)

    def _stand(self, n: int) -> None:
        """The S1 stack's stand as ``n`` panels (its top the top of slot ``n``)."""
        self.world.set_stack(self.world.cell.s1_count - n - 1)
        self.base = n

    def _stack_holds(self, n: int) -> None:
        """Make the S1 stack hold ``n`` panels: if it does not, the operator has emptied
        or refilled it, and what removals left on it is gone."""
        if self.base + len(self.stacked) == n:
            return
        for body in self.stacked.values():
            self.world.p.removeBody(body)
        self.stacked.clear()
        self._stand(n)

    def _from_stack(self, step: EditStep) -> int:
        """A placement's part at the top of its stack: a new dynamic body."""
        world = self.world
        if step.stack == 1 and step.slot in self.stacked:
            old = self.stacked.pop(step.slot)
            pose = world.body_pose(old)
            world.p.removeBody(old)
        else:
            if step.stack == 1:
                self._stand(step.slot - 1)
            pose = pose_to_matrix(step.stack_pose)
        return world.part(step.component.kind, pose, self._mass(step))
