"""The built-in executors: ``urscript``, ``ursocket``, ``pybullet`` and ``rtde``.

Each takes ``(plan, cell, feasibility, **options)``; the ``urscript`` and
``ursocket`` executors also take a `t2a.EditPlan` as the plan (checked by
`t2a.check_edit`) and write its edit or disassembly program, and ``pybullet``
simulates it (`t2a.executors.pybullet_sim.simulate`). Registering them loads
no solver: the check, the controller links and PyBullet are imported inside
the ``execute`` that needs them. With no feasibility report
the plan is checked first (`t2a.check_plan`), so what runs is always what was
checked; a report that is given is refused unless it is the checked motion of
this plan in this cell (`t2a.executors.validate.check_motion`, run by the
functions behind every executor).
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from t2a._files import write_atomic
from t2a.errors import ExecutionError
from t2a.executors.pybullet_sim import SimOptions
from t2a.executors.urscript import GripperCalls, TurntableCalls, urscript_program
from t2a.executors.validate import check_urscript
from t2a.models import AssemblyPlan, Cell, EditPlan
from t2a.models.execution import ExecutionReport
from t2a.models.feasibility import FeasibilityReport
from t2a.plugins.backends import Executor
from t2a.plugins.hookspecs import hookimpl

__all__ = [
    "PyBulletExecutor",
    "RTDEExecutor",
    "URScriptExecutor",
    "URSocketExecutor",
    "register_executors",
]


def _checked(
    plan: AssemblyPlan | EditPlan, cell: Cell | None, feasibility: Any
) -> tuple[Cell, Any]:
    if isinstance(plan, EditPlan):
        cell = cell or plan.built.cell
        if feasibility is None:
            from t2a.robot.edit_check import check_edit

            feasibility = check_edit(plan, cell)
    else:
        cell = cell or plan.cell
        if feasibility is None:
            from t2a.robot.check import check_plan

            feasibility = check_plan(plan, cell)
    if not isinstance(feasibility, FeasibilityReport):
        raise ExecutionError(
            f"expected a t2a.FeasibilityReport from t2a.check_plan, got {type(feasibility)!r}"
        )
    return cell, feasibility


def _build_only(plan: Any, executor: str) -> None:
    """Refuse an edit for an executor that runs builds only.

    Raises:
        ExecutionError: ``plan`` is a `t2a.EditPlan`.
    """
    if isinstance(plan, EditPlan):
        raise ExecutionError(
            f"the {executor} executor runs builds only, not an {plan.kind}; write its program "
            "with the urscript executor (t2a.executors.edit_program) and run that"
        )


def _validated_program(
    plan: AssemblyPlan | EditPlan, cell: Cell, feasibility: FeasibilityReport, opts: Any
) -> str:
    """The URScript of the checked motion (a build's or an edit's), refused if the
    validator finds a fault."""
    args = dict(
        gripper=opts.gripper,
        turntable=opts.turntable,
        comments=opts.comments,
        force=opts.force,
    )
    if isinstance(plan, EditPlan):
        from t2a.executors.urscript_edit import edit_program

        name = None if opts.name == _ScriptOptions().name else opts.name
        text = edit_program(plan, feasibility, cell, name=name, **args)
    else:
        text = urscript_program(plan, feasibility, cell, name=opts.name, **args)
    check_urscript(text, functions=opts.gripper.functions + opts.turntable.functions)
    return text


class _ScriptOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = "t2a_build"
    comments: tuple[str, ...] = ()
    force: bool = False
    gripper: GripperCalls = Field(default_factory=GripperCalls)
    turntable: TurntableCalls = Field(default_factory=TurntableCalls)


class URScriptExecutor(Executor):
    """Writes the checked motion as a URScript program (and validates it)."""

    name = "urscript"
    description = "URScript program for the UR20 cell (movej/movel, Robotiq URCap calls)"

    class Options(_ScriptOptions):
        """``path``: where to write the program (optional; the text is in the report)."""

        path: str | None = None

    def execute(self, plan: Any, cell: Any, feasibility: Any, **options: Any) -> Any:
        """Write the program; the report carries its text and path."""
        opts = self.parse_options(options)
        cell, feasibility = _checked(plan, cell, feasibility)
        text = _validated_program(plan, cell, feasibility, opts)
        if opts.path is not None:
            write_atomic(opts.path, text)
        skipped = sum(not c.ok for c in feasibility.components)
        return ExecutionReport(
            executor=self.name,
            ok=feasibility.ok,
            message=f"{len(text.splitlines())} lines" + (f"; {skipped} skipped" if skipped else ""),
            program=text,
            path=opts.path,
            stats={"build_time": feasibility.total_time},
        )


class URSocketExecutor(Executor):
    """Sends the program to a controller's secondary client interface (port 30002)."""

    name = "ursocket"
    description = "send the URScript program to a UR controller at host:30002"

    class Options(_ScriptOptions):
        """``host`` of the controller (or URSim), ``port`` and ``timeout`` (s)."""

        host: str
        port: int = 30002
        timeout: float = 5.0

    def execute(self, plan: Any, cell: Any, feasibility: Any, **options: Any) -> Any:
        """Build, validate and send the program."""
        from t2a.executors.ursocket import send_program

        opts = self.parse_options(options)
        cell, feasibility = _checked(plan, cell, feasibility)
        text = _validated_program(plan, cell, feasibility, opts)
        sent = send_program(text, opts.host, opts.port, timeout=opts.timeout)
        return ExecutionReport(
            executor=self.name,
            ok=feasibility.ok,
            message=f"sent {sent} bytes to {opts.host}:{opts.port}",
            program=text,
            stats={"bytes": float(sent), "build_time": feasibility.total_time},
        )


class PyBulletExecutor(Executor):
    """Builds the plan, or carries out the edit, in PyBullet and measures it (the
    reference executor)."""

    name = "pybullet"
    description = "PyBullet simulation: placement error, unplanned contacts, settling"

    class Options(SimOptions):
        """`t2a.executors.pybullet_sim.SimOptions`: step, settling, contacts, frames."""

    def execute(self, plan: Any, cell: Any, feasibility: Any, **options: Any) -> Any:
        """Simulate the build, edit or disassembly and return the measurements."""
        from t2a.executors.pybullet_sim import simulate

        opts = self.parse_options(options)
        cell, feasibility = _checked(plan, cell, feasibility)
        return simulate(plan, feasibility, cell, **opts.model_dump())


class RTDEExecutor(Executor):
    """Drives a real controller or URSim over RTDE (needs the ``rtde`` extra)."""

    name = "rtde"
    description = "drive a UR controller over RTDE with ur_rtde (optional extra)"
    requires = ("rtde_control", "rtde_receive")
    extra = "rtde"

    class Options(BaseModel):
        """``host`` (default ``$T2A_RTDE_HOST``), the gripper and the turntable calls."""

        model_config = ConfigDict(extra="forbid")

        host: str | None = None
        gripper: GripperCalls = Field(default_factory=GripperCalls)
        turntable: TurntableCalls = Field(default_factory=TurntableCalls)

    def execute(self, plan: Any, cell: Any, feasibility: Any, **options: Any) -> Any:
        """Run every checked segment on the controller."""
        from t2a.executors.rtde import rtde_host, run_rtde

        _build_only(plan, self.name)
        opts = self.parse_options(options)
        cell, feasibility = _checked(plan, cell, feasibility)
        host = rtde_host(opts.host)
        count = run_rtde(
            plan, feasibility, cell, host=host, gripper=opts.gripper, turntable=opts.turntable
        )
        return ExecutionReport(
            executor=self.name,
            ok=True,
            message=f"ran {count} segments on {host}",
            stats={"segments": float(count), "build_time": feasibility.total_time},
        )


@hookimpl
def register_executors(register: Any) -> None:
    """Register the four built-in executors."""
    for backend in (URScriptExecutor(), URSocketExecutor(), PyBulletExecutor(), RTDEExecutor()):
        register(backend)
