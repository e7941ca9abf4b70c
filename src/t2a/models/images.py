"""`Images`: the pictures a vision-language model sees, as PNG bytes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Images"]


@dataclass(frozen=True)
class Images:
    """The pictures a VLM sees.

    Attributes:
        view: PNG of the shaded axonometric view of the mesh (task 1).
        labels: PNGs of the labeled voxel model from two (or more) opposite
            axonometric directions (tasks 2 and 3).
        label_views: the renderer's full result for the labeled views (anchors,
            visibility per label and view), or None when not available.
    """

    view: bytes
    labels: tuple[bytes, ...]
    label_views: Any = None
