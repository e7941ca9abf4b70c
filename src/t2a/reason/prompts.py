"""Old path of `t2a.reason.vlm.prompts`, kept for existing imports; import from there."""

from __future__ import annotations

from t2a.reason.vlm.prompts import (
    FEEDBACK_QUERY,
    FEEDBACK_SYSTEM,
    LABELS_QUERY,
    LABELS_SYSTEM,
    PARTS_QUERY,
    PARTS_SYSTEM,
    TaskPrompt,
    correction,
    current_labels_note,
    feedback_prompt,
    labels_prompt,
    parts_prompt,
)

__all__ = [
    "FEEDBACK_QUERY",
    "FEEDBACK_SYSTEM",
    "LABELS_QUERY",
    "LABELS_SYSTEM",
    "PARTS_QUERY",
    "PARTS_SYSTEM",
    "TaskPrompt",
    "correction",
    "current_labels_note",
    "feedback_prompt",
    "labels_prompt",
    "parts_prompt",
]
