"""Drive a real UR controller (or URSim) over RTDE with ``ur_rtde``.

Optional: ``pip install "t2a[rtde]"`` (PyPI ``ur-rtde``). Each checked segment
becomes one blocking call: ``moveJ`` to the checked joint values for transit
moves, ``moveL`` to the TCP pose (Base frame) for straight moves; gripper
actions run as one-line custom scripts, and each turn of the turntable as a
small custom script holding the turn handshake (`t2a.executors.urscript.TurntableCalls`),
after a first turn to 0 before any motion.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from t2a.errors import ExecutionError
from t2a.executors.urscript import (
    GripperCalls,
    TurntableCalls,
    check_table_angles,
    refill_wait,
    turntable_script,
    uses_turntable,
)
from t2a.executors.validate import check_motion
from t2a.models import AssemblyPlan, Cell
from t2a.models.feasibility import FeasibilityReport

__all__ = ["HOST_VARIABLE", "rtde_host", "run_rtde"]

#: Environment variable naming the controller for the RTDE executor and its tests.
HOST_VARIABLE = "T2A_RTDE_HOST"


def rtde_host(host: str | None = None) -> str:
    """The controller address: ``host`` or ``$T2A_RTDE_HOST``; an error if neither."""
    host = host or os.environ.get(HOST_VARIABLE)
    if not host:
        raise ExecutionError(
            f"no robot host: pass host='192.168.x.y' or set {HOST_VARIABLE} (URSim works too)"
        )
    return host


def _control(host: str) -> Any:
    try:
        import rtde_control
    except ImportError as exc:
        raise ExecutionError(
            'the rtde executor needs ur_rtde: pip install "t2a[rtde]" (PyPI: ur-rtde)'
        ) from exc
    try:
        return rtde_control.RTDEControlInterface(host)
    except Exception as exc:  # ur_rtde raises RuntimeError subclasses of its own
        raise ExecutionError(f"could not connect to the controller at {host}: {exc}") from exc


def run_rtde(
    plan: AssemblyPlan,
    report: FeasibilityReport,
    cell: Cell | None = None,
    *,
    host: str | None = None,
    gripper: GripperCalls | None = None,
    turntable: TurntableCalls | None = None,
    control: Any = None,
) -> int:
    """Run the checked motion on the controller; return the number of segments run.

    Args:
        plan: the plan.
        report: its feasibility report (must be ``ok``).
        cell: the cell (default ``plan.cell``).
        host: the controller address (default ``$T2A_RTDE_HOST``).
        gripper: the gripper lines (default Robotiq URCap calls).
        turntable: the turntable lines (default: the register handshake).
        control: an ``RTDEControlInterface``-like object (for tests); made from
            ``host`` when omitted.
    """
    if not report.ok:
        raise ExecutionError(
            "refusing to drive the robot with an infeasible plan:\n" + report.summary()
        )
    cell = cell or plan.cell
    check_motion(plan, report, cell)
    gripper = gripper or GripperCalls()
    table_calls = turntable or TurntableCalls()
    use_table = uses_turntable(report, cell)
    check_table_angles(report)
    rtde = control if control is not None else _control(rtde_host(host))
    g = cell.gripper
    fill = {"force": g.force, "pos": round(255 * (1 - g.open_width / g.stroke))}
    rel = dict(fill, pos=round(255 * (1 - g.release_width / g.stroke)))
    v = float(np.min(report.limits.velocity))
    a = float(np.min(report.limits.acceleration))
    a_l = report.limits.linear_acceleration

    def script(line: str) -> None:
        if not rtde.sendCustomScript(f"def t2a_gripper():\n  {line}\nend\n"):
            raise ExecutionError(f"the controller refused the gripper call {line!r}")

    def turn(angle: float) -> None:
        assert cell.turntable is not None  # uses_turntable raises otherwise
        if not rtde.sendCustomScript(turntable_script(table_calls, cell.turntable, angle)):
            raise ExecutionError(
                f"the controller refused the turntable script (to {np.degrees(angle):.1f} deg)"
            )

    rtde.setTcp(list(map(float, g.tcp)))
    for line in gripper.setup:
        script(line.format(**fill))
    if use_table:
        turn(0.0)
    rtde.moveJ(list(map(float, report.home)), v, a)
    script(gripper.open.format(**fill))
    count = 0
    refills = {c.index for c in report.components if c.refill and c.ok}
    for seg in report.segments():
        if seg.component in refills and cell.s1_refill_input is not None:
            refills.discard(seg.component)
            wait = "".join(f"  {line}\n" for line in refill_wait(cell.s1_refill_input))
            if not rtde.sendCustomScript(f"def t2a_refill():\n{wait}end\n"):
                raise ExecutionError("the controller refused the S1 refill wait")
        if seg.kind == "turn":
            turn(seg.table[1])
            ok = True
        elif seg.kind == "transit":
            ok = rtde.moveJ(list(map(float, seg.q_end)), v, a)
        else:
            ok = rtde.moveL(list(map(float, seg.tcp_end)), seg.speed, a_l)
        if ok is False:
            raise ExecutionError(f"the controller stopped at segment {count} ({seg.step})")
        count += 1
        if seg.step == "pick":
            script(gripper.close.format(**fill))
        elif seg.step == "place":
            script(gripper.release.format(**rel))
    rtde.stopScript()
    return count
