"""`FeasibilityReport` and its timeline: what the checks found, and the motion in time.

The report models are pure data in `t2a.models.feasibility` (re-exported
here): `FeasibilityReport`, `ComponentCheck`, `MotionStepCheck` (formerly
``StepCheck``, still a deprecated alias here), `Segment`. This module adds what
is computed from them: `timeline` samples the checked motion in time
(`Timeline`, loading Ruckig on first use), `turn_angles` the turntable's angle.

``plan_digest`` records which plan was checked (`plan_digest`): the executors
refuse a report whose digest is not their plan's (`t2a.executors.validate`).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from t2a._lazy import deprecated_names
from t2a.models.feasibility import (
    STEPS,
    ComponentCheck,
    FeasibilityReport,
    MotionStepCheck,
    Segment,
    Step,
)
from t2a.robot.motion import sample_line, sample_transit

if TYPE_CHECKING:
    from t2a.models import AssemblyPlan, EditPlan, Turntable

__all__ = [
    "STEPS",
    "ComponentCheck",
    "FeasibilityReport",
    "MotionStepCheck",
    "Segment",
    "Step",
    "Timeline",
    "plan_digest",
    "timeline",
    "turn_angles",
]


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


def plan_digest(plan: AssemblyPlan | EditPlan) -> str:
    """Hex SHA-256 of the plan's model JSON (``plan.model_dump_json()``).

    It survives ``plan.json`` (`t2a.assembly.export.save_plan` and `load_plan`
    give back the same JSON), and changes with any component, the library, the
    cell, the prompt or the labels. An `t2a.EditPlan`'s digest covers both its
    plans and its steps (`t2a.check_edit`).
    """
    return hashlib.sha256(plan.model_dump_json().encode("utf-8")).hexdigest()


def timeline(
    report: FeasibilityReport, dt: float = 0.008, turntable: Turntable | None = None
) -> Timeline:
    """Sample the whole checked motion of ``report`` every ``dt`` seconds (Ruckig).

    `FeasibilityReport.timeline` calls it. A turn segment is sampled over its
    ``duration`` with the arm standing still; the table's angle follows
    `turn_angles`, with ``turntable``'s speed profile when given (pass the
    cell's table).
    """
    ts, qs, comp, hold, seg, table = [], [], [], [], [], []
    events: list[tuple[int, str, int]] = []
    t0 = 0.0
    n = 0
    for k, s in enumerate(report.segments()):
        if s.kind == "transit":
            t, q = sample_transit(s.path[0], s.path[-1], report.limits, dt)
        elif s.kind == "turn":
            steps = max(int(np.ceil(s.duration / dt)), 1)
            t = np.linspace(0.0, s.duration, steps + 1)
            q = np.repeat(s.path[:1], len(t), axis=0)
        else:
            lim = report.limits.model_copy(update={"linear_speed": s.speed or 1e-3})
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
            t0 += report.gripper_time
        elif s.step == "place":
            events.append((n - 1, "open", s.component))
            t0 += report.gripper_time
    if not ts:
        z = np.zeros(1)
        return Timeline(
            z, report.home.reshape(1, 6), -np.ones(1, int), z.astype(bool), (), z, z.copy()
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


__getattr__ = deprecated_names(
    __name__, {"StepCheck": (MotionStepCheck, "t2a.models.feasibility.MotionStepCheck")}
)
