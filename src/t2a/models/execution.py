"""The execution report: what an executor did with a checked plan.

`ExecutionReport` and its `ComponentResult` rows; pure data, numpy-free.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from t2a.models.base import T2AModel

__all__ = ["ComponentResult", "ExecutionReport"]


class ComponentResult(T2AModel):
    """How one component came out (simulators fill this in).

    Errors are measured at release, before the part is fixed in place: position
    error in metres (component frame origin against its target), angle error in
    radians modulo the part's symmetry (quarter turns about its z axis). In an
    edit's report a row is one step (``index`` the step): a ``remove`` step's
    target is its stack pose (`t2a.EditStep.stack_pose`), and ``placed`` says the
    part landed there.
    """

    index: int
    kind: str
    action: Literal["place", "remove"] = Field(
        default="place",
        description="place: onto the structure; remove: off it onto its stack (edits)",
    )
    placed: bool = True
    position_error: float = Field(default=0.0, ge=0, description="m, at release")
    angle_error: float = Field(default=0.0, ge=0, description="rad, at release")
    contacts: tuple[str, ...] = Field(
        default=(), description="unplanned contacts during its motion: 'robot part -> body'"
    )
    settled_displacement: float = Field(
        default=0.0, ge=0, description="m, after the finished structure settles under gravity"
    )


class ExecutionReport(T2AModel):
    """The result of running a plan with an executor.

    ``program`` holds the text sent or written (URScript executors); ``path`` the
    file written, if any; ``components`` per-component results (simulators);
    ``stats`` numbers such as the simulated time and the real-time factor.
    """

    executor: str
    ok: bool
    message: str = ""
    program: str | None = None
    path: str | None = None
    components: tuple[ComponentResult, ...] = ()
    stats: dict[str, float] = Field(default_factory=dict)
    files: tuple[str, ...] = Field(default=(), description="frames or GIF written")
    details: dict[str, Any] = Field(default_factory=dict)
