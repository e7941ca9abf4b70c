"""Old path of `t2a.reason.heuristic.descriptors`, kept for existing imports; import from there."""

from __future__ import annotations

from t2a.reason.heuristic.descriptors import (
    Descriptors,
    describe,
)

__all__ = ["Descriptors", "describe"]
