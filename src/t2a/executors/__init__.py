"""Executors: run a checked plan as a URScript program, on a controller, or in simulation.

Each is an `executor` backend (`t2a.get_executor("urscript")`...) registered by
`t2a.executors.plugin`; the functions behind them can be called directly.
"""

from __future__ import annotations

from t2a.executors.report import ComponentResult, ExecutionReport
from t2a.executors.urscript import (
    GripperCalls,
    TurntableCalls,
    sanitize_comment,
    urscript_program,
)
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
    "sanitize_comment",
    "urscript_program",
    "validate_urscript",
]
