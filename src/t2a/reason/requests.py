"""Old path of `t2a.reason.heuristic.request` and `t2a.reason.heuristic.reader`,
kept for existing imports. ``Request`` is the deprecated name of `FeedbackRequest`."""

from __future__ import annotations

import warnings
from typing import Any

from t2a.reason.heuristic.reader import parse_request
from t2a.reason.heuristic.request import (
    Edit,
    FeedbackRequest,
    Selection,
    Target,
    apply_request,
    suggestions,
)

__all__ = [
    "Edit",
    "FeedbackRequest",
    "Selection",
    "Target",
    "apply_request",
    "parse_request",
    "suggestions",
]


def __getattr__(name: str) -> Any:
    if name == "Request":
        warnings.warn(
            "t2a.reason.requests.Request is now t2a.reason.heuristic.request.FeedbackRequest",
            DeprecationWarning,
            stacklevel=2,
        )
        return FeedbackRequest
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
