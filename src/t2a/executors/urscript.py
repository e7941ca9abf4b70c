"""URScript for the cell: the checked motion as one ``def``…``end`` program.

The program follows the paper's Appendix B: home, open; for each component
above the source, down, close, up; to above the target, along the approach,
open, back. Transit segments become ``movej`` to the checked joint solutions
(rad); straight segments become ``movel`` to TCP poses in the robot Base frame
(``p[x, y, z, rx, ry, rz]``, metres and rotation vector) after ``set_tcp``.
The payload changes with ``set_target_payload`` when a part is picked or
released. Gripper actions are Robotiq URCap calls by default and can be
replaced (`GripperCalls`).

With a turntable (`t2a.Turntable`) the program defines a helper,
``t2a_turn_table(target)``, that commands the table through the controller's
general purpose registers (`TurntableCalls`, replaceable too): it turns the
table to 0 before any motion and to each checked angle at the report's
``"turn"`` segments. The table is assumed at 0 when the program starts.

The same writer writes edits and disassemblies (`t2a.executors.urscript_edit`).

Text from a person or a model (the prompt, part names, notes) only ever
appears in comments, after `sanitize_comment`. Before anything is written the
report is checked against the plan, the cell and the joint limits
(`t2a.executors.validate.check_motion`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import ExecutionError
from t2a.executors.validate import check_motion
from t2a.models import AssemblyPlan, Cell, Component, ComponentLibrary, Turntable
from t2a.models.feasibility import ComponentCheck, FeasibilityReport, Segment
from t2a.robot.frames import pose_to_matrix
from t2a.robot.gripper import gripper_shape

__all__ = [
    "GripperCalls",
    "TurntableCalls",
    "check_table_angles",
    "operator_wait",
    "refill_wait",
    "sanitize_comment",
    "turn_call",
    "turntable_definition",
    "turntable_script",
    "urscript_program",
    "uses_turntable",
]

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,62}$")


class GripperCalls(BaseModel):
    """The URScript lines that drive the gripper; ``{placeholders}`` are filled in.

    Placeholders: ``{pos}`` (Robotiq position 0-255, 0 open), ``{width}`` (m),
    ``{force}`` (0-255). ``functions`` names every function these lines call,
    so the validator accepts them. The defaults need Robotiq's gripper URCap on
    the controller.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    setup: tuple[str, ...] = (
        "rq_activate_and_wait()",
        "rq_set_speed(255)",
        "rq_set_force({force})",
    )
    open: str = "rq_move_and_wait({pos})"
    close: str = "rq_close_and_wait()"
    release: str = "rq_move_and_wait({pos})"
    functions: tuple[str, ...] = Field(
        default=(
            "rq_activate_and_wait",
            "rq_set_speed",
            "rq_set_force",
            "rq_move_and_wait",
            "rq_close_and_wait",
            "rq_open_and_wait",
        )
    )


class TurntableCalls(BaseModel):
    """The URScript that turns the table; ``{placeholders}`` are filled in.

    ``define`` is written once at the top of the program body (lines indented
    relative to each other, as here); its placeholders are the registers of the
    `t2a.Turntable`: ``{angle_register}``, ``{request_register}``,
    ``{done_register}``. ``turn`` is the line of one turn, with
    ``{millidegrees}`` (integer, the target angle in 1/1000 degree) and
    ``{angle}`` (rad). ``functions`` names every function these lines call
    that is neither a URScript built-in nor defined by ``define``, so the
    validator accepts them.

    The default is a four-phase handshake with a PLC or the table's own
    controller: write the target to output integer register
    ``angle_register``, raise output boolean ``request_register``, wait until
    input boolean ``done_register`` ("in position") is high, drop the request,
    wait until the input drops.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    define: tuple[str, ...] = (
        "def t2a_turn_table(target):",
        "  write_output_integer_register({angle_register}, target)",
        "  write_output_boolean_register({request_register}, True)",
        "  while not read_input_boolean_register({done_register}):",
        "    sync()",
        "  end",
        "  write_output_boolean_register({request_register}, False)",
        "  while read_input_boolean_register({done_register}):",
        "    sync()",
        "  end",
        "end",
    )
    turn: str = "t2a_turn_table({millidegrees})"
    functions: tuple[str, ...] = ()


def turntable_definition(calls: TurntableCalls, table: Turntable) -> list[str]:
    """``calls.define`` with the table's register numbers filled in (unindented lines)."""
    regs = {
        "angle_register": int(table.angle_register),
        "request_register": int(table.request_register),
        "done_register": int(table.done_register),
    }
    return [line.format(**regs) for line in calls.define]


def turn_call(calls: TurntableCalls, angle: float) -> str:
    """The line that turns the table to ``angle`` (rad, counter-clockwise from above)."""
    if not math.isfinite(angle):
        raise ExecutionError(f"refusing to turn the table to a non-finite angle ({angle})")
    return calls.turn.format(millidegrees=round(math.degrees(angle) * 1000), angle=_num(angle))


def turntable_script(
    calls: TurntableCalls, table: Turntable, angle: float, *, name: str = "t2a_turn"
) -> str:
    """A whole program that turns the table to ``angle`` (rad) and returns when it is there.

    For executors that send one action at a time (`t2a.executors.rtde`).
    """
    body = [*turntable_definition(calls, table), turn_call(calls, angle)]
    return f"def {name}():\n" + "".join(f"  {line}\n" for line in body) + "end\n"


def refill_wait(digital_input: int) -> list[str]:
    """Lines that wait for the operator's signal that the S1 stack is full again.

    The operator refills the panel stack and switches standard digital input
    ``digital_input`` on and off (a push button); the program goes on once it
    has seen both, so one press is one refill.
    """
    return operator_wait(digital_input, "S1 is empty: refill the panel stack")


#: What the operator does at a stop, per (stop, stack): the comment's words.
_STOPS = {
    ("refill", 1): "S1 is empty: refill the panel stack",
    ("refill", 0): "S0 is empty: refill the cube feeder",
    ("empty", 1): "S1 is full: take the panels off the stack",
    ("empty", 0): "S0 is full: take the cubes out of the feeder",
}


def operator_wait(digital_input: int, task: str) -> list[str]:
    """Lines that wait until the operator has done ``task`` and pressed the button.

    The button switches standard digital input ``digital_input`` on and off;
    the program goes on once it has seen both, so one press is one stop.
    """
    return [
        f"# {sanitize_comment(task)}, then press the button on DI {digital_input}",
        f"while not get_standard_digital_in({digital_input}):",
        "  sync()",
        "end",
        f"while get_standard_digital_in({digital_input}):",
        "  sync()",
        "end",
    ]


def uses_turntable(report: FeasibilityReport, cell: Cell) -> bool:
    """Whether running ``report`` turns the table: a turn segment or a component off angle 0.

    Raises:
        ExecutionError: the report turns the table but ``cell`` has none.
    """
    turns = any(s.kind == "turn" for s in report.segments())
    off = any(c.ok and abs(c.table_angle) > _ANGLE_TOL for c in report.components)
    if (turns or off) and cell.turntable is None:
        raise ExecutionError(
            "the report turns the turntable but the cell has none (cell.turntable is None); "
            "check the plan in the cell it will run in"
        )
    return turns or off


def check_table_angles(report: FeasibilityReport) -> None:
    """Check that the motion of the feasible components is consistent in table angle.

    The table starts at 0; each ``"turn"`` segment must start where the table
    is and moves it to ``table[1]``; every other segment must run at the
    table's angle, and each component's ``place`` at its ``table_angle``.

    Raises:
        ExecutionError: a segment was checked at another table angle than the
            one the program would have the table at.
    """
    angle = 0.0
    comps = [(c.index, c.table_angle, c.segments) for c in report.components if c.ok]
    for index, placed, segments in [*comps, (-1, None, report.final)]:
        for seg in segments:
            if abs(seg.table[0] - angle) > _ANGLE_TOL:
                raise ExecutionError(
                    f"segment {seg.step!r} of component {index} was checked with the table at "
                    f"{math.degrees(seg.table[0]):.3f} deg, but the table is at "
                    f"{math.degrees(angle):.3f} deg there; re-run t2a.check_plan in this cell"
                )
            if seg.kind == "turn":
                angle = seg.table[1]
            elif seg.step == "place" and placed is not None and abs(placed - angle) > _ANGLE_TOL:
                raise ExecutionError(
                    f"component {index} is placed with the table at {math.degrees(angle):.3f} "
                    f"deg but its table_angle is {math.degrees(placed):.3f} deg; re-run "
                    "t2a.check_plan in this cell"
                )


#: Table angles closer than this are the same stop (rad).
_ANGLE_TOL = 1e-6


def sanitize_comment(text: object, limit: int = 160) -> str:
    """Text safe to put after ``#``: printable ASCII, one line, at most ``limit`` chars."""
    s = str(text)
    s = "".join(ch if 32 <= ord(ch) < 127 else " " for ch in s)
    s = re.sub(r"\s+", " ", s).strip()
    return s[:limit] + ("..." if len(s) > limit else "")


def _num(x: float) -> str:
    if not math.isfinite(x):
        raise ExecutionError(f"refusing to write a non-finite number ({x}) into URScript")
    v = round(float(x), 6)
    return "0" if v == 0 else f"{v:.6f}".rstrip("0").rstrip(".")


def _list(values: Iterable[float]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _pose(values: Iterable[float]) -> str:
    return "p" + _list(values)


def _robotiq_pos(width: float, stroke: float) -> int:
    return round(255 * (1.0 - min(max(width / stroke, 0.0), 1.0)))


def urscript_program(
    plan: AssemblyPlan,
    report: FeasibilityReport,
    cell: Cell | None = None,
    *,
    name: str = "t2a_build",
    gripper: GripperCalls | None = None,
    turntable: TurntableCalls | None = None,
    comments: Sequence[str] = (),
    force: bool = False,
    acceleration: float | None = None,
) -> str:
    """The URScript program that runs ``report``'s checked motion.

    Args:
        plan: the plan (for component kinds, masses and comments).
        report: the `t2a.FeasibilityReport` of ``plan`` in ``cell``.
        cell: the cell (default ``plan.cell``); gripper TCP, widths and force.
        name: the program's function name (letters, digits, underscores).
        gripper: the gripper lines (default: Robotiq URCap calls).
        turntable: the turntable lines (default: the register handshake of
            `TurntableCalls`); written only when the motion turns the table.
        comments: free text (prompt, feedback...) for the header, sanitized.
        force: write the feasible components even when others fail (they are
            skipped with a comment); otherwise an infeasible report is refused.
        acceleration: ``movej`` acceleration (rad/s²); default the slowest joint's.

    Raises:
        FeasibilityError: the report is not the checked motion of ``plan`` in
            ``cell``, or leaves the joint limits or the cell
            (`t2a.executors.validate.check_motion`).
        ExecutionError: the report is infeasible and ``force`` is false, the
            name is not a URScript identifier, or the report turns a table the
            cell does not have or was checked at other table angles.
    """
    cell = cell or plan.cell
    if not _NAME.match(name):
        raise ExecutionError(f"program name {name!r} is not a URScript identifier")
    _refuse_infeasible(report, force)
    check_motion(plan, report, cell)
    title = f"{len(plan.components)} components"
    writer = _Writer.of(plan.library, report, cell, gripper, turntable, acceleration)
    return writer.program(name, title, report, cell, plan.components, comments)


def _refuse_infeasible(report: FeasibilityReport, force: bool) -> None:
    """Refuse an infeasible report unless ``force`` (its failing parts are then skipped).

    Raises:
        ExecutionError: naming what fails.
    """
    if not report.ok and not force:
        raise ExecutionError(
            "refusing to write a program for an infeasible plan:\n"
            + report.summary()
            + "\nFix the plan or cell, or pass force=True to skip the failing components."
        )


@dataclass(frozen=True)
class _Writer:
    """What every line of one program is written with: the calls, speeds and payloads.

    ``fill`` and ``release`` fill the gripper lines' placeholders (open and release
    widths); ``a_j``, ``v_j`` are the ``movej`` acceleration (rad/s²) and speed
    (rad/s), ``a_l`` the ``movel`` acceleration (m/s²); ``tool_tcp`` is the TCP in
    ``tool0`` (4x4); ``gripper_mass`` (kg) sits at ``gripper_cog`` (tool0, m).
    """

    gripper: GripperCalls
    table: TurntableCalls
    library: ComponentLibrary
    fill: dict[str, Any]
    release: dict[str, Any]
    a_j: float
    v_j: float
    a_l: float
    tool_tcp: np.ndarray
    gripper_mass: float
    gripper_cog: np.ndarray

    @classmethod
    def of(
        cls,
        library: ComponentLibrary,
        report: FeasibilityReport,
        cell: Cell,
        gripper: GripperCalls | None,
        table: TurntableCalls | None,
        acceleration: float | None,
    ) -> _Writer:
        """The writer for ``report``'s motion in ``cell`` (`urscript_program`'s arguments)."""
        g = cell.gripper
        fill = {
            "force": g.force,
            "pos": _robotiq_pos(g.open_width, g.stroke),
            "width": _num(g.open_width),
        }
        lim = report.limits
        return cls(
            gripper=gripper or GripperCalls(),
            table=table or TurntableCalls(),
            library=library,
            fill=fill,
            release=dict(
                fill, pos=_robotiq_pos(g.release_width, g.stroke), width=_num(g.release_width)
            ),
            a_j=float(acceleration if acceleration is not None else np.min(lim.acceleration)),
            v_j=float(np.min(lim.velocity)),
            a_l=lim.linear_acceleration,
            tool_tcp=pose_to_matrix(g.tcp),
            gripper_mass=gripper_shape(g).mass,
            gripper_cog=np.array([0.0, 0.0, 0.4 * float(g.tcp[2])]),
        )

    def payload(self, part_mass: float, part_cog: np.ndarray) -> str:
        """Gripper plus part; ``part_cog`` is the part's centre in tool0 (m)."""
        m = self.gripper_mass + part_mass
        cog = (self.gripper_mass * self.gripper_cog + part_mass * part_cog) / m
        return f"set_target_payload({_num(m)}, {_list(cog)})"

    def program(
        self,
        name: str,
        title: str,
        report: FeasibilityReport,
        cell: Cell,
        components: Sequence[Component],
        comments: Sequence[str],
    ) -> str:
        """The whole program: ``report``'s components (or steps), each with its component.

        Raises:
            ExecutionError: the report turns a table the cell does not have, or
                was checked at other table angles.
        """
        use_table = uses_turntable(report, cell)
        check_table_angles(report)
        body = self.header(title, report, cell, comments, use_table)
        for check, comp in zip(report.components, components):
            body += self.component(check, comp, cell)
        for seg in report.final:
            body += self.segment(seg)
        return "\n".join([f"def {name}():", *("  " + b for b in body), "end"]) + "\n"

    def header(
        self,
        title: str,
        report: FeasibilityReport,
        cell: Cell,
        comments: Sequence[str],
        use_table: bool,
    ) -> list[str]:
        """The lines before the first component: definitions, notes, TCP, gripper, home."""
        body: list[str] = []
        add = body.append
        if use_table:
            assert cell.turntable is not None  # uses_turntable raises otherwise
            body += turntable_definition(self.table, cell.turntable)
        add(f"# t2a: {title} for a {report.robot.upper()}")
        for c in comments:
            add("# " + sanitize_comment(c))
        add(
            f"# checked {report.kind} time {report.total_time:.1f} s; joint speed "
            f"{self.v_j:.3f} rad/s"
        )
        if use_table:
            assert cell.turntable is not None
            tt = cell.turntable
            add("# turntable: assumed at 0 when the program starts")
            if any("_register}" in line for line in self.table.define):
                add(
                    f"# turntable registers: target (millideg) out int {tt.angle_register}, "
                    f"request out bool {tt.request_register}, in position in bool "
                    f"{tt.done_register}"
                )
        add(f"set_tcp({_pose(cell.gripper.tcp)})")
        add(self.payload(0.0, np.zeros(3)))
        for line in self.gripper.setup:
            add(line.format(**self.fill))
        if use_table:
            add(turn_call(self.table, 0.0) + "  # table to 0 before any motion")
        add(f"movej({_list(report.home)}, a={_num(self.a_j)}, v={_num(self.v_j)})")
        add(self.gripper.open.format(**self.fill))
        return body

    def component(self, check: ComponentCheck, comp: Component, cell: Cell) -> list[str]:
        """One component's lines: a comment, the operator's stop, its motion and gripper calls.

        A removal (an edit's step) picks the part from the structure and puts it
        on its stack; its segments run in the same order of steps.
        """
        lib = self.library
        where = ", ".join(f"{v:.3f}" for v in comp.pose[:3])
        label = "" if comp.label is None else f", label {comp.label}"
        head = "component" if check.action == "place" else "removal"
        body = [f"# {head} {check.index}: {comp.kind} at ({where}) m{label}"]
        stop = "refill" if check.refill else "empty" if check.empty else None
        if stop is not None and cell.s1_refill_input is not None:
            body += operator_wait(cell.s1_refill_input, _STOPS[stop, comp.s])
        if not check.ok:
            bad = check.failure()
            reason = sanitize_comment(bad.reason if bad else "not checked")
            return [*body, f"# skipped: {bad.step if bad else ''}: {reason}"]
        mass = lib.cube_mass if comp.kind == "structural" else lib.panel_mass
        # the part's centre in tool0 through the checked grasp (off-centre grasps included)
        part_cog = (self.tool_tcp @ np.linalg.inv(check.grasp(lib, "pick")))[:3, 3]
        for seg in check.segments:
            body += self.segment(seg)
            if seg.kind == "turn":
                continue
            if seg.step == "pick":
                body.append(self.gripper.close.format(**self.fill))
                body.append(self.payload(mass, part_cog))
            elif seg.step == "place":
                body.append(self.gripper.release.format(**self.release))
                body.append(self.payload(0.0, np.zeros(3)))
        return body

    def segment(self, seg: Segment) -> list[str]:
        """The line of one segment: a table turn, ``movej`` or ``movel``."""
        if seg.kind == "turn":
            return [turn_call(self.table, seg.table[1]) + "  # turn"]
        return [_move(seg, self.a_j, self.v_j, self.a_l)]


def _move(seg: Segment, a_j: float, v_j: float, a_l: float) -> str:
    """``movej`` to a transit's joints or ``movel`` to a line's TCP pose."""
    if seg.kind == "transit":
        return f"movej({_list(seg.q_end)}, a={_num(a_j)}, v={_num(v_j)})  # {seg.step}"
    return f"movel({_pose(seg.tcp_end)}, a={_num(a_l)}, v={_num(seg.speed)})  # {seg.step}"
