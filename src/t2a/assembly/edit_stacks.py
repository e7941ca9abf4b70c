"""The stacks during an edit: where each removed part lands, which part a placement picks.

S0 is the cube feeder: it presents a cube at ``Cell.s0_pose`` and takes a
returned cube back at that pose, holding at most ``Cell.s0_count``. S1 is the
panel stack: ``Cell.s1_pose`` is the top panel of a full stack of
``Cell.s1_count`` panels, and each panel less lowers the top by one panel
thickness (`Cell.pick_pose`). A returned panel lands on top; a placement takes
the top one. Slots count from the bottom (slot 1 is the lowest part). A
return to a full stack waits for the operator to empty it; a pick from an
empty one, for a refill (as a build does, `t2a.robot.check`).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Literal

import numpy as np

from t2a.errors import PlanError
from t2a.models import AssemblyPlan, Cell, Component, ComponentLibrary
from t2a.models.edit import EditStep, StackFill

__all__ = ["STACK_NAMES", "capacity", "filled_after_build", "stack_steps"]

#: How a note names each stack.
STACK_NAMES = ("the cube feeder S0", "the panel stack S1")
_PARTS = ("cubes", "panels")


def capacity(cell: Cell, stack: int) -> int:
    """How many parts stack ``stack`` (0 the S0 feeder, 1 the S1 stack) holds when full."""
    return cell.s0_count if stack == 0 else cell.s1_count


def filled_after_build(plan: AssemblyPlan) -> StackFill:
    """What the stacks hold once ``plan`` is built from full stacks, refilled when empty.

    A stack of ``c`` parts that gave ``n >= 1`` holds ``c - ((n - 1) mod c + 1)``:
    the last refill's parts not yet used (0 when the last pick emptied it).
    """
    counts = [sum(c.s == stack for c in plan.components) for stack in (0, 1)]
    left = []
    for stack, n in enumerate(counts):
        full = capacity(plan.cell, stack)
        left.append(full if n == 0 else full - ((n - 1) % full + 1))
    return StackFill(cubes=left[0], panels=left[1])


def _slot_pose(cell: Cell, lib: ComponentLibrary, stack: int, slot: int) -> np.ndarray:
    """The pose (build frame, m, rotation vector) of the part in ``slot`` of ``stack``."""
    pose = (
        cell.pick_pose(0)
        if stack == 0
        else cell.pick_pose(1, cell.s1_count - slot, lib.panel_thickness)
    )
    pose.setflags(write=False)
    return pose


def stack_steps(
    cell: Cell,
    lib: ComponentLibrary,
    before: StackFill,
    actions: Iterable[tuple[Literal["remove", "place"], Component, int]],
) -> tuple[list[EditStep], StackFill, list[str]]:
    """The steps of ``actions`` (action, component, index in its plan) with their stack slots.

    Returns the steps, what the stacks hold after the last one, and the
    operator's notes (empty a full stack, refill an empty one), each naming
    the step before which it is needed.

    Raises:
        PlanError: ``before`` holds more than a stack's capacity.
    """
    fill = [before.cubes, before.panels]
    for stack in (0, 1):
        if fill[stack] > capacity(cell, stack):
            raise PlanError(
                f"{STACK_NAMES[stack]} cannot hold {fill[stack]} {_PARTS[stack]}: it holds "
                f"{capacity(cell, stack)} when full (Cell.s{stack}_count)"
            )
    steps: list[EditStep] = []
    notes: list[str] = []
    for k, (action, comp, index) in enumerate(actions):
        stack = comp.s
        full = capacity(cell, stack)
        operator: Literal["empty", "refill"] | None = None
        if action == "remove" and fill[stack] == full:
            operator = "empty"
            notes.append(
                f"empty {STACK_NAMES[stack]} before step {k}: it is full "
                f"({full} {_PARTS[stack]}); take them all off"
            )
            fill[stack] = 0
        elif action == "place" and fill[stack] == 0:
            operator = "refill"
            notes.append(
                f"refill {STACK_NAMES[stack]} before step {k}: it is empty "
                f"(a full one holds {full} {_PARTS[stack]})"
            )
            fill[stack] = full
        if action == "remove":
            fill[stack] += 1
            slot = fill[stack]
        else:
            slot = fill[stack]
            fill[stack] -= 1
        steps.append(
            EditStep.model_construct(
                action=action,
                component=comp,
                index=index,
                slot=slot,
                stack_pose=_slot_pose(cell, lib, stack, slot),
                operator=operator,
            )
        )
    return steps, StackFill(cubes=fill[0], panels=fill[1]), notes
