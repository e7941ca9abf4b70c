"""The `vlm` assigner: the paper's three VLM tasks over a `vlm` provider.

- `assigner`: `VLMAssigner` and its options (the calls, corrections and checks).
- `prompts`: the task prompts, word for word, and the corrective follow-ups.
- `parse`: tolerant reading of ``Parts = [...]`` and ``Labels = [...]`` replies.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.reason.vlm.assigner import VLMAssigner, VLMAssignerOptions

__all__ = ["VLMAssigner", "VLMAssignerOptions"]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "VLMAssigner": "t2a.reason.vlm.assigner",
        "VLMAssignerOptions": "t2a.reason.vlm.assigner",
    },
)
