"""`FeasibilityReport`: what the checks found, and the checked motion executors run.

Per component there are six steps, after the paper's Appendix B:
``above_pick`` (transit), ``pick`` (straight down), ``lift`` (straight up,
holding), ``pre_place`` (transit, holding; ``h_safe`` back from the target
along the approach), ``place`` (straight along the approach), ``retreat``
(straight back). Each has the TCP pose it reaches (robot Base frame), the joint
solution, whether it is reachable and collision-free, and why not.

The motion is a list of `Segment` values: transit segments are joint-space
straight lines (URScript ``movej``, Ruckig with phase synchronization), line
segments are straight TCP moves (``movel``) with the joint path solved along
them. `FeasibilityReport.timeline` samples all of it in time.

``plan_digest`` records which plan was checked (`plan_digest`): the executors
refuse a report whose digest is not their plan's (`t2a.executors.validate`).
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Literal

import numpy as np
from pydantic import Field

from t2a.errors import FeasibilityError
from t2a.models import ComponentLibrary, Turntable
from t2a.models._base import Array, T2AModel
from t2a.robot.gripper import grasp_offset, pick_grasp
from t2a.robot.motion import MotionLimits, sample_line, sample_transit

if TYPE_CHECKING:
    from t2a.models import AssemblyPlan

__all__ = [
    "STEPS",
    "ComponentCheck",
    "FeasibilityReport",
    "Segment",
    "Step",
    "StepCheck",
    "Timeline",
    "plan_digest",
    "turn_angles",
]

Step = Literal["above_pick", "pick", "lift", "pre_place", "place", "retreat", "home"]

#: The six steps of one pick and place, in order.
STEPS: tuple[Step, ...] = ("above_pick", "pick", "lift", "pre_place", "place", "retreat")

_Vec6 = Annotated[np.ndarray, Array(np.float64, (6,))]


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


class StepCheck(T2AModel):
    """The verdict on one step of one component."""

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
    """All steps of one component, and its part of the motion."""

    index: int
    kind: Literal["structural", "panel"]
    label: int | None = None
    pose: _Vec6 = Field(description="target pose in the build frame")
    steps: tuple[StepCheck, ...]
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
        k_pick, k_place = self.grasp_yaw
        if at == "place":
            return grasp_offset(self.kind, library, k_place, self.grasp_shift, self.grasp_tilt)
        return pick_grasp(self.kind, library, k_pick, k_place, self.grasp_shift, self.grasp_tilt)

    @property
    def ok(self) -> bool:
        """Every step passed."""
        return all(s.ok for s in self.steps) and len(self.steps) == len(STEPS)

    def failure(self) -> StepCheck | None:
        """The first failing step, if any."""
        return next((s for s in self.steps if not s.ok), None)


@dataclass(frozen=True)
class Timeline:
    """The checked motion sampled in time.

    Attributes:
        t: (n,) times (s).
        q: (n, 6) joint values (rad).
        component: (n,) the component each sample serves (-1 on the way home).
        holding: (n,) whether a component is in the gripper.
        events: ``(sample index, "close" | "open", component)`` gripper actions,
            each taking ``gripper_time`` at that sample.
        segment: (n,) index of the segment each sample belongs to.
        table: (n,) the turntable's angle (rad); it changes only during turn segments.
    """

    t: np.ndarray
    q: np.ndarray
    component: np.ndarray
    holding: np.ndarray
    events: tuple[tuple[int, str, int], ...]
    segment: np.ndarray
    table: np.ndarray | None = None


def turn_angles(
    start: float,
    end: float,
    t: np.ndarray,
    duration: float,
    turntable: Turntable | None = None,
) -> np.ndarray:
    """The turntable's angle (rad) at times ``t`` (s) of a turn from ``start`` to ``end``.

    With ``turntable`` the angle follows its trapezoidal speed profile (top
    ``speed``, ``acceleration``; `Turntable.turn_duration`) and then stands still
    while it settles; without one it eases in and out (a cosine) over ``duration``.
    """
    t = np.asarray(t, float)
    delta = end - start
    if abs(delta) < 1e-12:
        return np.full(t.shape, float(end))
    if turntable is None:
        u = np.clip(t / max(duration, 1e-12), 0.0, 1.0)
        return start + delta * (1.0 - np.cos(np.pi * u)) / 2.0
    dist, a = abs(delta), turntable.acceleration
    v = min(turntable.speed, float(np.sqrt(dist * a)))
    ramp, moving = v / a, dist / v + v / a
    tt = np.clip(t, 0.0, moving)
    s = np.where(
        tt < ramp,
        0.5 * a * tt**2,
        np.where(
            tt < moving - ramp,
            0.5 * a * ramp**2 + v * (tt - ramp),
            dist - 0.5 * a * (moving - tt) ** 2,
        ),
    )
    return start + np.sign(delta) * np.clip(s, 0.0, dist)


def plan_digest(plan: AssemblyPlan) -> str:
    """Hex SHA-256 of the plan's model JSON (``plan.model_dump_json()``).

    It survives ``plan.json`` (`t2a.assembly.export.save_plan` and `load_plan`
    give back the same JSON), and changes with any component, the library, the
    cell, the prompt or the labels.
    """
    return hashlib.sha256(plan.model_dump_json().encode("utf-8")).hexdigest()


class FeasibilityReport(T2AModel):
    """The checks of a plan in a cell, and the motion that passed them.

    ``ok`` is true when every step of every component is reachable within the
    joint limits and free of collisions along the motion as it will run.
    """

    robot: str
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
        description="SHA-256 of the checked plan's JSON (`plan_digest`); None in reports "
        "older than it, which executors refuse",
    )

    def failures(self) -> list[tuple[int, StepCheck]]:
        """``(component index, failing step)`` for every failing component."""
        out = []
        for c in self.components:
            bad = c.failure()
            if bad is not None:
                out.append((c.index, bad))
        return out

    def summary(self) -> str:
        """One line per failing component, or a line saying all passed."""
        fails = self.failures()
        if not fails and not self.final_reason:
            turns = sum(s.kind == "turn" for s in self.segments())
            refills = sum(c.refill for c in self.components)
            extra = (f"; the table turns {turns} time(s)" if turns else "") + (
                f"; the S1 stack is refilled {refills} time(s)" if refills else ""
            )
            return (
                f"all {len(self.components)} components pass; build time "
                f"{self.total_time:.1f} s{extra}"
            )
        lines = [f"{len(fails)} of {len(self.components)} components fail:"]
        for i, s in fails:
            c = self.components[i]
            where = ", ".join(f"{v:.3f}" for v in c.pose[:3])
            lines.append(f"  component {i} ({c.kind} at {where}): {s.step}: {s.reason}")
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
        still; the table's angle follows `turn_angles`, with ``turntable``'s speed
        profile when given (pass the cell's table).
        """
        ts, qs, comp, hold, seg, table = [], [], [], [], [], []
        events: list[tuple[int, str, int]] = []
        t0 = 0.0
        n = 0
        for k, s in enumerate(self.segments()):
            if s.kind == "transit":
                t, q = sample_transit(s.path[0], s.path[-1], self.limits, dt)
            elif s.kind == "turn":
                steps = max(int(np.ceil(s.duration / dt)), 1)
                t = np.linspace(0.0, s.duration, steps + 1)
                q = np.repeat(s.path[:1], len(t), axis=0)
            else:
                lim = self.limits.model_copy(update={"linear_speed": s.speed or 1e-3})
                t, q = sample_line(s.path, s.length, lim, dt)
            ts.append(t + t0)
            qs.append(q)
            comp.append(np.full(len(t), s.component))
            hold.append(np.full(len(t), s.holding))
            seg.append(np.full(len(t), k))
            if s.kind == "turn":
                table.append(turn_angles(*s.table, t, s.duration, turntable))
            else:
                table.append(np.full(len(t), s.table[1]))
            n += len(t)
            t0 += float(t[-1])
            if s.step == "pick":
                events.append((n - 1, "close", s.component))
                t0 += self.gripper_time
            elif s.step == "place":
                events.append((n - 1, "open", s.component))
                t0 += self.gripper_time
        if not ts:
            z = np.zeros(1)
            return Timeline(
                z, self.home.reshape(1, 6), -np.ones(1, int), z.astype(bool), (), z, z.copy()
            )
        return Timeline(
            np.concatenate(ts),
            np.concatenate(qs),
            np.concatenate(comp).astype(int),
            np.concatenate(hold).astype(bool),
            tuple(events),
            np.concatenate(seg).astype(int),
            np.concatenate(table),
        )
