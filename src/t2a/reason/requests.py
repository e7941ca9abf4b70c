"""Old path of `t2a.reason.heuristic.request` and `t2a.reason.heuristic.reader`,
kept for existing imports. ``Request`` is the deprecated name of `FeedbackRequest`."""

from __future__ import annotations

from t2a._lazy import deprecated_names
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


__getattr__ = deprecated_names(
    __name__, {"Request": (FeedbackRequest, "t2a.reason.heuristic.request.FeedbackRequest")}
)
