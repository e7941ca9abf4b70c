"""`EditPlan`: the steps that turn a built structure into a wanted one, or take it apart.

An edit keeps the components both plans share where they are (the edit never
moves them), takes off the ones only the built plan has (``remove`` steps,
top-down, each back onto its stack) and then puts on the ones only the wanted
plan has (``place`` steps, bottom-up, in the wanted plan's build order). A
disassembly is the edit to nothing: every component back into stock.

Poses are in the build frame (origin at the plate centre, z up, x width, y
depth, the front faces -y, objects stand on z = 0), metres and rotation
vectors. Stacks: S0 is the cube feeder (``Cell.s0_pose``, ``Cell.s0_count``
cubes when full), S1 the panel stack (``Cell.s1_pose`` is the top panel of a
full stack of ``Cell.s1_count``; each panel less lowers the top by one panel
thickness). A stack's **slot** counts from its bottom: slot 1 is the lowest
part, slot ``s1_count`` the top of a full stack.

`t2a.edit_plan` and `t2a.disassembly_plan` (`t2a.assembly.edit`) make these.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import ConfigDict, Field, model_validator

from t2a.models.base import Array, T2AModel
from t2a.models.plan import AssemblyPlan, Component
from t2a.models.stability import BuildStateCheck

__all__ = ["EditPlan", "EditStep", "StackFill"]


class StackFill(T2AModel):
    """How many parts the stacks hold: ``cubes`` in the S0 feeder, ``panels`` on S1."""

    cubes: int = Field(ge=0, description="cubes in the S0 feeder")
    panels: int = Field(ge=0, description="panels on the S1 stack")


class EditStep(T2AModel):
    """One robot action of an edit: take a component off the structure, or put one on.

    ``component`` is the component as its plan holds it: the built plan's for a
    removal, the wanted plan's for a placement (its ``voxel`` is then in the
    wanted plan's grid: add `EditPlan.offset` for the built plan's). Only its
    ``approach`` may differ: a cube whose own way is blocked by a part that
    stays moves in from above or sideways, and a removed one leaves against
    ``approach``. ``slot``
    and ``stack_pose`` say where on its stack (``component.s``: 0 the S0 cube
    feeder, 1 the S1 panel stack) a removed part lands, or which part a
    placement picks (the top one).
    """

    action: Literal["remove", "place"]
    component: Component
    index: int = Field(
        ge=0, description="position in the built plan (remove) or in the wanted plan (place)"
    )
    slot: int = Field(
        ge=1,
        description="the part's place in its stack, 1 the bottom: where it lands (remove) "
        "or where it is picked (place)",
    )
    stack_pose: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        description="the part's pose on its stack (build frame, m, rotation vector)"
    )
    operator: Literal["empty", "refill"] | None = Field(
        default=None,
        description="before this step the operator empties the full stack (empty) or "
        "refills the empty one (refill)",
    )

    @property
    def stack(self) -> Literal[0, 1]:
        """The stack the part returns to or comes from: 0 the S0 feeder, 1 the S1 stack."""
        return self.component.s


class EditPlan(T2AModel):
    """The steps from the ``built`` structure to the ``wanted`` one, in order.

    ``kind`` is ``"edit"`` or ``"disassembly"`` (``wanted`` then has no
    components). ``kept`` pairs the components that stay, ``(index in built,
    index in wanted)``, listed in an order that builds them with support
    (plate first); their poses agree within 1 µm, and the structure keeps the
    built ones. ``moved`` pairs the components both plans hold that come off
    and go back on at the same pose because they are in the way of another
    part (a ``remove`` and a ``place`` step each). ``offset`` maps the wanted
    plan's voxels into the built plan's grid (wanted voxel + offset = built
    voxel). ``checks`` hold the stability of the state after each checked
    step (``step`` is the edit step, ``layer`` its component's layer).
    ``operator_notes`` are what a person at the cell must do (empty a full
    stack, refill an empty one).
    """

    model_config = ConfigDict(
        frozen=True, extra="forbid", validate_default=True, ser_json_inf_nan="strings"
    )

    kind: Literal["edit", "disassembly"]
    built: AssemblyPlan
    wanted: AssemblyPlan
    offset: tuple[int, int, int] = (0, 0, 0)
    kept: tuple[tuple[int, int], ...]
    moved: tuple[tuple[int, int], ...] = ()
    steps: tuple[EditStep, ...]
    stacks_before: StackFill
    stacks_after: StackFill
    checks: tuple[BuildStateCheck, ...] = ()
    operator_notes: tuple[str, ...] = ()

    @model_validator(mode="after")
    def _check(self) -> EditPlan:
        built = [i for i, _ in self.kept] + [s.index for s in self.removals]
        wanted = [j for _, j in self.kept] + [s.index for s in self.placements]
        for name, got, plan in (("built", built, self.built), ("wanted", wanted, self.wanted)):
            if sorted(got) != list(range(len(plan.components))):
                raise ValueError(
                    f"kept and the steps must name every component of the {name} plan once "
                    f"(it has {len(plan.components)}; they name {len(got)})"
                )
        gone = {s.index for s in self.removals}
        back = {s.index for s in self.placements}
        if any(i not in gone or j not in back for i, j in self.moved):
            raise ValueError("each moved pair must have a remove and a place step")
        for s in self.steps:
            plan = self.built if s.action == "remove" else self.wanted
            if not np.allclose(s.component.pose, plan.components[s.index].pose, atol=1e-9):
                raise ValueError(
                    f"the {s.action} step of {s.component.kind} {s.index} does not hold the "
                    f"{self.kind} plan's component {s.index}: edit the plans, not the steps"
                )
        if self.kind == "disassembly" and self.wanted.components:
            raise ValueError("a disassembly leaves nothing: its wanted plan has no components")
        return self

    @property
    def removals(self) -> tuple[EditStep, ...]:
        """The ``remove`` steps, in order."""
        return tuple(s for s in self.steps if s.action == "remove")

    @property
    def placements(self) -> tuple[EditStep, ...]:
        """The ``place`` steps, in order."""
        return tuple(s for s in self.steps if s.action == "place")

    @property
    def stable(self) -> bool | None:
        """Every checked state stands (None: stability was not checked)."""
        return all(c.stable for c in self.checks) if self.checks else None

    @property
    def first_unstable_step(self) -> int | None:
        """The first edit step after which the structure does not stand, if any."""
        bad = [c.step for c in self.checks if not c.stable]
        return min(bad) if bad else None

    @property
    def weakest_margin(self) -> float:
        """The smallest gravity factor a checked state withstands (inf: none needs a magnet)."""
        return min((c.margin for c in self.checks), default=math.inf)

    def state(self, done: int) -> AssemblyPlan:
        """The structure on the plate after the first ``done`` steps, as a plan.

        Its components are in a supported build order (the kept ones, then the
        removed ones still there in their reverse removal order, then the
        placed ones), voxels in the built plan's grid, with the built plan's
        library and cell; the prompt and labels are the built plan's until
        the last step, then the wanted plan's. ``state(0)`` is the built
        structure, ``state(len(steps))`` the wanted one.
        """
        if not 0 <= done <= len(self.steps):
            raise IndexError(f"done must be 0 to {len(self.steps)} steps, got {done}")
        comps = [self.built.components[i] for i, _ in self.kept]
        later = self.steps[done:]
        comps += [s.component for s in reversed(later) if s.action == "remove"]
        shift = np.asarray(self.offset)
        for s in self.steps[:done]:
            if s.action == "place":
                voxel = tuple(int(v) for v in np.asarray(s.component.voxel) + shift)
                comps.append(s.component.model_copy(update={"voxel": voxel}))
        last = self.wanted if done == len(self.steps) else self.built
        return AssemblyPlan.model_construct(
            components=tuple(comps),
            library=self.built.library,
            cell=self.built.cell,
            prompt=last.prompt,
            labels=last.labels,
        )
