"""URScript of an edit or a disassembly: the checked steps of a `t2a.EditPlan`.

`edit_program` writes `t2a.check_edit`'s motion with the writer of build
programs (`t2a.executors.urscript`), one step at a time: a removal goes to
``h_safe`` back along the part's approach, in along it, closes the gripper,
pulls the part off, carries it above its stack (S0 for cubes, S1 for panels),
down onto it, opens and rises; a placement is a build's pick and place. The
payload changes at each close and open as in a build. Before a step whose
stack the operator must empty or refill, the program waits for the
operator's button (`t2a.executors.urscript.operator_wait`, on
``Cell.s1_refill_input``). Poses in the robot Base frame (m, rotation vector),
joints in rad.
"""

from __future__ import annotations

from collections.abc import Sequence

from t2a.errors import ExecutionError
from t2a.executors.urscript import (
    _NAME,
    GripperCalls,
    TurntableCalls,
    _refuse_infeasible,
    _Writer,
)
from t2a.executors.validate import check_motion
from t2a.models import Cell, EditPlan
from t2a.models.feasibility import FeasibilityReport

__all__ = ["edit_program"]


def edit_program(
    edit: EditPlan,
    report: FeasibilityReport,
    cell: Cell | None = None,
    *,
    name: str | None = None,
    gripper: GripperCalls | None = None,
    turntable: TurntableCalls | None = None,
    comments: Sequence[str] = (),
    force: bool = False,
    acceleration: float | None = None,
) -> str:
    """The URScript program that runs an edit's or a disassembly's checked steps.

    ``report`` is `t2a.check_edit`'s of ``edit`` in ``cell`` (default the built
    plan's cell); ``name`` defaults to ``t2a_edit`` or ``t2a_disassembly``; the
    other arguments are `urscript_program`'s. The program passes the checks a
    build program passes (`t2a.executors.validate.check_urscript`).

    Raises:
        FeasibilityError: the report is not the checked motion of ``edit`` in ``cell``.
        ExecutionError: as for `urscript_program`, or the operator must empty or
            refill a stack during the run and the cell has no button for it
            (``Cell.s1_refill_input`` is None).
    """
    cell = cell or edit.built.cell
    name = name or f"t2a_{edit.kind}"
    if not _NAME.match(name):
        raise ExecutionError(f"program name {name!r} is not a URScript identifier")
    if report.kind != edit.kind or len(report.components) != len(edit.steps):
        raise ExecutionError(
            f"this report is of a {report.kind} with {len(report.components)} steps, the plan "
            f"a {edit.kind} with {len(edit.steps)}; check it with t2a.check_edit(edit)"
        )
    stops = [c.index for c in report.components if c.refill or c.empty]
    if stops and cell.s1_refill_input is None:
        raise ExecutionError(
            f"the operator must empty or refill a stack before step {stops[0]}, but the cell "
            "has no button to say so; set Cell.s1_refill_input (a digital input) and check again"
        )
    _refuse_infeasible(report, force)
    check_motion(edit, report, cell)
    title = f"{edit.kind}, {len(edit.removals)} removals and {len(edit.placements)} placements"
    writer = _Writer.of(edit.built.library, report, cell, gripper, turntable, acceleration)
    return writer.program(name, title, report, cell, [s.component for s in edit.steps], comments)
