"""Old path of `t2a.reason.vlm.parse`, kept for existing imports; import from there."""

from __future__ import annotations

from t2a.reason.vlm.parse import (
    Reading,
    parse_labels,
    parse_parts,
    read_labels,
    read_parts,
)

__all__ = ["Reading", "parse_labels", "parse_parts", "read_labels", "read_parts"]
