"""`ExecutionReport`: what an executor did with a checked plan.

The models live in `t2a.models.execution`; this module re-exports them.
"""

from t2a.models.execution import ComponentResult, ExecutionReport

__all__ = ["ComponentResult", "ExecutionReport"]
