"""The feasibility report: what `t2a.robot.check_plan` found, and the checked motion.

Per component there are six steps, after the paper's Appendix B:
``above_pick`` (transit), ``pick`` (straight down), ``lift`` (straight up,
holding), ``pre_place`` (transit, holding; ``h_safe`` back from the target
along the approach), ``place`` (straight along the approach), ``retreat``
(straight back). Each has the TCP pose it reaches (robot Base frame), the joint
solution, whether it is reachable and collision-free, and why not
(`MotionStepCheck`).

The motion is a list of `Segment` values: transit segments are joint-space
straight lines (URScript ``movej``, Ruckig with phase synchronization), line
segments are straight TCP moves (``movel``) with the joint path solved along
them, within `MotionLimits`. `FeasibilityReport.timeline` samples all of it in
time (`t2a.robot.report.timeline`, which loads Ruckig).

An edit or a disassembly (`t2a.check_edit`) is reported the same way, one
`ComponentCheck` per edit step (``index`` is the step): a ``"remove"`` step's
six steps take the part off the structure onto its stack (``above_pick``
``h_safe`` back along the part's approach, ``pick`` in along it, ``lift``
pulling it off, ``pre_place`` above its stack, ``place`` down onto it,
``retreat`` up).

Pure data, numpy only: reading a report loads no robot solver.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Annotated, Literal

import numpy as np
from pydantic import Field

from t2a.errors import FeasibilityError
from t2a.models.base import Array, T2AModel

if TYPE_CHECKING:
    from t2a.models.cell import Turntable
    from t2a.models.library import ComponentLibrary
    from t2a.robot.report import Timeline

__all__ = [
    "STEPS",
    "ComponentCheck",
    "FeasibilityReport",
    "Finding",
    "MotionLimits",
    "MotionStepCheck",
    "Segment",
    "Step",
]

Step = Literal["above_pick", "pick", "lift", "pre_place", "place", "retreat", "home"]

#: The six steps of one pick and place, in order.
STEPS: tuple[Step, ...] = ("above_pick", "pick", "lift", "pre_place", "place", "retreat")

_Vec6 = Annotated[np.ndarray, Array(np.float64, (6,))]

#: Failing components a finding leaves on lines of their own in the summary.
_NAMED = 3


class MotionLimits(T2AModel):
    """Limits the motion is planned within.

    ``velocity`` is the arm's published joint speed limits times ``speed``;
    acceleration and jerk are chosen (UR publishes none) and scaled likewise.
    Linear limits apply to the TCP along straight approach and retreat moves.
    """

    velocity: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(description="rad/s")
    acceleration: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(description="rad/s²")
    jerk: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(description="rad/s³")
    linear_speed: float = Field(default=0.25, gt=0, description="m/s (movel v)")
    linear_acceleration: float = Field(default=1.2, gt=0, description="m/s² (movel a)")
    linear_jerk: float = Field(default=10.0, gt=0, description="m/s³")


class Segment(T2AModel):
    """One motion, from rest to rest.

    ``kind`` is ``"transit"`` (joint-space straight line, ``movej``),
    ``"line"`` (straight TCP move, ``movel``) or ``"turn"`` (the turntable
    turns from ``table[0]`` to ``table[1]`` while the arm stands still). ``path``
    holds joint values (rad) along it: the two ends for a transit or a turn, IK
    solutions at evenly spaced points for a line. TCP poses are in the robot
    Base frame (m, rotation vector).
    """

    kind: Literal["transit", "line", "turn"]
    step: Step
    component: int = Field(description="index of the component it serves; -1 for home")
    holding: bool = Field(description="a component is in the gripper")
    path: Annotated[np.ndarray, Array(np.float64, (None, 6))]
    tcp_start: _Vec6
    tcp_end: _Vec6
    length: float = Field(default=0.0, ge=0, description="TCP path length for a line, m")
    speed: float = Field(default=0.0, ge=0, description="TCP speed for a line, m/s")
    duration: float = Field(ge=0, description="s")
    table: tuple[float, float] = Field(
        default=(0.0, 0.0),
        description="turntable angle at the start and the end (rad); equal unless a turn",
    )

    @property
    def q_start(self) -> np.ndarray:
        """Joint values at the start (rad)."""
        return self.path[0]

    @property
    def q_end(self) -> np.ndarray:
        """Joint values at the end (rad)."""
        return self.path[-1]


class MotionStepCheck(T2AModel):
    """The verdict on one motion step of one component.

    (Named ``StepCheck`` before; that name remains a deprecated alias in
    `t2a.robot.report`.)
    """

    step: Step
    tcp: _Vec6 = Field(description="target TCP pose in the robot Base frame")
    q: _Vec6 | None = Field(default=None, description="joint solution (rad)")
    reachable: bool
    collision_free: bool
    reason: str = ""

    @property
    def ok(self) -> bool:
        """Reachable and collision-free."""
        return self.reachable and self.collision_free


class ComponentCheck(T2AModel):
    """All steps of one component, and its part of the motion.

    In the report of an edit, one edit step: ``index`` is the step's position
    in `t2a.EditPlan.steps`, ``action`` whether it takes a part off the
    structure or puts one on.
    """

    index: int
    action: Literal["place", "remove"] = Field(
        default="place",
        description="place: from its source onto the structure; remove: off the structure "
        "onto its stack (edits and disassemblies)",
    )
    kind: Literal["structural", "panel"]
    label: int | None = None
    pose: _Vec6 = Field(description="target pose in the build frame")
    steps: tuple[MotionStepCheck, ...]
    segments: tuple[Segment, ...] = ()
    grasp_yaw: tuple[int, int] = Field(
        default=(0, 0), description="quarter turns of the grasp at pick and at place"
    )
    grasp_shift: tuple[float, float] = Field(
        default=(0.0, 0.0),
        description="the grasp point's offset from the centre of the gripped face at place, "
        "in the component's target frame (x, y, m); (0, 0) for a centred grasp",
    )
    grasp_tilt: tuple[float, float] = Field(
        default=(0.0, 0.0),
        description="the tool's tilt off the part's normal at place, an in-plane rotation "
        "vector in the component's target frame (rad); (0, 0) for a square grasp",
    )
    cycle_time: float = Field(default=0.0, ge=0, description="s, gripper actions included")
    refill: bool = Field(
        default=False,
        description="the S1 stack ran empty: the operator refills it before this pick",
    )
    empty: bool = Field(
        default=False,
        description="the stack this part returns to is full: the operator empties it first",
    )
    table_angle: float = Field(
        default=0.0,
        description="turntable angle while this component is placed (rad); its target in "
        "the cell frame is the build pose turned by it about the build z axis",
    )

    def grasp(
        self, library: ComponentLibrary, at: Literal["pick", "place"] = "place"
    ) -> np.ndarray:
        """The TCP in the component frame (4x4, m) as checked, at the source or the target.

        Its inverse is the held part in the TCP frame. At the pick the shift and
        tilt are turned with the part's symmetry (`t2a.robot.gripper.pick_shift`).
        """
        from t2a.robot.gripper import grasp_offset, pick_grasp

        k_pick, k_place = self.grasp_yaw
        if at == "place":
            return grasp_offset(self.kind, library, k_place, self.grasp_shift, self.grasp_tilt)
        return pick_grasp(self.kind, library, k_pick, k_place, self.grasp_shift, self.grasp_tilt)

    @property
    def ok(self) -> bool:
        """Every step passed."""
        return all(s.ok for s in self.steps) and len(self.steps) == len(STEPS)

    def failure(self) -> MotionStepCheck | None:
        """The first failing step, if any."""
        return next((s for s in self.steps if not s.ok), None)


class Finding(T2AModel):
    """A cause the screens before the motion check found, shared by several components.

    ``off_plate``: the components rest beside the plate; ``out_of_reach``: no
    turntable angle brings their pre-place and place within the arm's reach
    (`t2a.robot.screen`). The summary prints its ``message`` once instead of a
    line per component.
    """

    cause: Literal["off_plate", "out_of_reach"]
    components: tuple[int, ...] = Field(description="indices of the components it fails")
    message: str = Field(description="one line: how many, the limit, the measure, what to do")


class FeasibilityReport(T2AModel):
    """The checks of a plan in a cell, and the motion that passed them.

    ``ok`` is true when every step of every component is reachable within the
    joint limits and free of collisions along the motion as it will run.
    """

    robot: str
    kind: Literal["build", "edit", "disassembly"] = Field(
        default="build",
        description="what was checked: a plan's build, or an EditPlan's steps",
    )
    ok: bool
    home: _Vec6
    tcp: _Vec6 = Field(description="the TCP in the tool0 frame")
    components: tuple[ComponentCheck, ...]
    final: tuple[Segment, ...] = Field(default=(), description="back to home at the end")
    limits: MotionLimits
    gripper_time: float = Field(default=0.5, ge=0, description="s per close or open")
    margin: float = Field(default=0.001, ge=0, description="box shrink per side, m")
    resolution: float = Field(default=0.01, gt=0, description="collision sample step, m")
    placement: tuple[float, float, float] = Field(
        default=(0.0, 0.0, 0.0), description="x, y (m), yaw (rad) the structure was moved by"
    )
    total_time: float = Field(default=0.0, ge=0, description="s, the whole build")
    final_reason: str = Field(default="", description="why the way back home fails, if it does")
    plan_digest: str | None = Field(
        default=None,
        description="SHA-256 of the checked plan's JSON (`t2a.robot.report.plan_digest`); "
        "None in reports older than it, which executors refuse",
    )
    findings: tuple[Finding, ...] = Field(
        default=(),
        description="causes the screens found before the motion check, each shared by "
        "several failing components; () in reports older than them",
    )
    notes: tuple[str, ...] = Field(
        default=(),
        description="what the operator must do during the run (empty a full stack, refill "
        "an empty one), each naming its step",
    )

    def failures(self) -> list[tuple[int, MotionStepCheck]]:
        """``(component index, failing step)`` for every failing component."""
        out = []
        for c in self.components:
            bad = c.failure()
            if bad is not None:
                out.append((c.index, bad))
        return out

    def summary(self) -> str:
        """A line per finding and per other failing component, or a line saying all passed.

        A finding of at most three components leaves them on lines of their own
        (pose and reason); a larger one is one line for all of them.
        """
        fails = self.failures()
        what = "components" if self.kind == "build" else "steps"
        if not fails and not self.final_reason:
            turns = sum(s.kind == "turn" for s in self.segments())
            refills = sum(c.refill for c in self.components)
            extra = (f"; the table turns {turns} time(s)" if turns else "") + (
                f"; the S1 stack is refilled {refills} time(s)"
                if refills and self.kind == "build"
                else ""
            )
            stops = f"; the operator: {'; '.join(self.notes)}" if self.notes else ""
            return (
                f"all {len(self.components)} {what} pass; {self.kind} time "
                f"{self.total_time:.1f} s{extra}{stops}"
            )
        lines = [f"{len(fails)} of {len(self.components)} {what} fail:"]
        groups = [f for f in self.findings if len(f.components) > _NAMED]
        grouped = {i for f in groups for i in f.components}
        lines += [f"  {f.message}" for f in groups]
        for i, s in fails:
            if i in grouped:
                continue
            c = next(c for c in self.components if c.index == i)
            where = ", ".join(f"{v:.3f}" for v in c.pose[:3])
            who = "component" if self.kind == "build" else f"step ({c.action})"
            lines.append(f"  {who} {i} ({c.kind} at {where}): {s.step}: {s.reason}")
        if self.final_reason:
            lines.append(f"  {self.final_reason}")
        return "\n".join(lines)

    def raise_if_infeasible(self) -> None:
        """Raise `t2a.FeasibilityError` naming each failing component, pose and reason."""
        if not self.ok:
            raise FeasibilityError(
                self.summary() + "\nMove the structure on the plate (check_plan(..., "
                "search_placement=True)), change the cell, or drop the failing components."
            )

    def segments(self) -> Iterator[Segment]:
        """Every segment of the build in order, the way home included."""
        for c in self.components:
            yield from c.segments
        yield from self.final

    def timeline(self, dt: float = 0.008, turntable: Turntable | None = None) -> Timeline:
        """Sample the whole checked motion every ``dt`` seconds (Ruckig, as planned).

        A turn segment is sampled over its ``duration`` with the arm standing
        still; the table's angle follows `t2a.robot.report.turn_angles`, with
        ``turntable``'s speed profile when given (pass the cell's table).
        """
        from t2a.robot.report import timeline

        return timeline(self, dt, turntable)
