"""Old path of `t2a.reason.heuristic.locate`, kept for existing imports; import from there."""

from __future__ import annotations

from t2a.reason.heuristic.locate import (
    FINDERS,
    Located,
    Locator,
    tiers,
)

__all__ = ["FINDERS", "Located", "Locator", "tiers"]
