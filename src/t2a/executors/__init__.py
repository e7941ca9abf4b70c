"""Executors: run a checked plan as a URScript program, on a controller, or in simulation.

Each is an `executor` backend (`t2a.get_executor("urscript")`...) registered by
`t2a.executors.plugin`; the functions behind them can be called directly.
Names load on first use, and none of them loads a solver or PyBullet then.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.executors.report import ComponentResult, ExecutionReport
    from t2a.executors.urscript import (
        GripperCalls,
        TurntableCalls,
        sanitize_comment,
        urscript_program,
    )
    from t2a.executors.urscript_edit import edit_program
    from t2a.executors.validate import (
        URSCRIPT_FUNCTIONS,
        check_motion,
        check_urscript,
        validate_urscript,
    )

__all__ = [
    "URSCRIPT_FUNCTIONS",
    "ComponentResult",
    "ExecutionReport",
    "GripperCalls",
    "TurntableCalls",
    "check_motion",
    "check_urscript",
    "edit_program",
    "sanitize_comment",
    "urscript_program",
    "validate_urscript",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "URSCRIPT_FUNCTIONS": "t2a.executors.validate",
        "ComponentResult": "t2a.models.execution",
        "ExecutionReport": "t2a.models.execution",
        "GripperCalls": "t2a.executors.urscript",
        "TurntableCalls": "t2a.executors.urscript",
        "check_motion": "t2a.executors.validate",
        "check_urscript": "t2a.executors.validate",
        "edit_program": "t2a.executors.urscript_edit",
        "sanitize_comment": "t2a.executors.urscript",
        "urscript_program": "t2a.executors.urscript",
        "validate_urscript": "t2a.executors.validate",
    },
)
