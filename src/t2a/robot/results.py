"""Step and component results of the checks: what passed, what failed and why.

A check that fails raises `StepFailure`, which carries the step, the reason,
the TCP pose it was at (robot Base frame, 4x4) and whether the pose was
reachable; the functions here turn passes and failures into the
`t2a.models.feasibility` values (`MotionStepCheck`, `ComponentCheck`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from t2a.models import Component
from t2a.models.feasibility import STEPS, ComponentCheck, MotionStepCheck, Step
from t2a.robot.frames import matrix_to_pose

__all__ = [
    "MOTION_FAILS",
    "NOT_TRIED",
    "OUT_OF_REACH",
    "STANDING_HIT",
    "StepFailure",
    "at_every_angle",
    "failed",
    "failed_from",
    "passed",
]

#: How a table angle ended for a component, in the words of `at_every_angle`'s note.
OUT_OF_REACH = "out of reach"
STANDING_HIT = "colliding standing at pre-place or place"
MOTION_FAILS = "failing in motion"
NOT_TRIED = "not tried (CheckSettings.max_angles, max_angle_tries)"


class StepFailure(Exception):
    """A step of one component failed.

    Attributes:
        step: the step that failed.
        reason: why, in words.
        tcp: the TCP pose of the step (robot Base frame, 4x4).
        reachable: whether that pose has a joint solution within the limits.
    """

    def __init__(self, step: Step, reason: str, tcp: np.ndarray, *, reachable: bool = True) -> None:
        super().__init__(reason)
        self.step, self.reason, self.reachable, self.tcp = step, reason, reachable, tcp


def passed(step: Step, tcp: np.ndarray, q: np.ndarray) -> MotionStepCheck:
    """A step that passed with the TCP at ``tcp`` (Base frame, 4x4) and joints ``q`` (rad)."""
    return MotionStepCheck(
        step=step, tcp=matrix_to_pose(tcp), q=q, reachable=True, collision_free=True
    )


def failed(
    i: int,
    comp: Component,
    step: Step,
    reason: str,
    *,
    reachable: bool = False,
    tcp: np.ndarray | None = None,
) -> ComponentCheck:
    """Component ``i`` failing at ``step``: it with its reason, the later steps not checked."""
    pose = matrix_to_pose(tcp) if tcp is not None else np.zeros(6)
    out = []
    for s in STEPS[STEPS.index(step) :]:
        if s == step:
            out.append(
                MotionStepCheck(
                    step=s, tcp=pose, reachable=reachable, collision_free=False, reason=reason
                )
            )
        else:
            out.append(
                MotionStepCheck(
                    step=s,
                    tcp=pose,
                    reachable=False,
                    collision_free=False,
                    reason="not checked: an earlier step failed",
                )
            )
    return ComponentCheck(
        index=i, kind=comp.kind, label=comp.label, pose=comp.pose, steps=tuple(out)
    )


def failed_from(i: int, comp: Component, fail: StepFailure) -> ComponentCheck:
    """`failed` from a `StepFailure`."""
    return failed(i, comp, fail.step, fail.reason, reachable=fail.reachable, tcp=fail.tcp)


def at_every_angle(
    result: ComponentCheck, angle: float, outcomes: Mapping[str, int]
) -> ComponentCheck:
    """``result`` (the failure at table angle ``angle``, rad) saying how every angle ended.

    ``outcomes`` counts the table's angles by how they ended, in words
    (``{"out of reach": 14, ...}``); with a single angle ``result`` is returned as it is.
    """
    total = sum(outcomes.values())
    if total < 2:
        return result
    told = ", ".join(f"{n} {what}" for what, n in outcomes.items() if n)
    note = f" (turntable at {math.degrees(angle):.0f} deg; of its {total} angles: {told})"
    steps = tuple(
        s.model_copy(update={"reason": s.reason + note})
        if s.reason and not s.reason.startswith("not checked")
        else s
        for s in result.steps
    )
    return result.model_copy(update={"steps": steps})
