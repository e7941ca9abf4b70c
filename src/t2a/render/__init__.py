"""Rendering: shaded axonometric views and labeled face pictures for the VLM.

Headless and deterministic: a vectorized numpy z-buffer rasterizer draws
the scene, Pillow writes the numbers and the PNG. The default `renderer`
backend (`t2a.render.plugin`) calls these functions.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.render.api import (
        DEFAULT_VIEW,
        EXTRA_VIEWS,
        LABEL_VIEWS,
        label_buffer,
        render_boxes,
        render_labels,
        render_mesh,
    )
    from t2a.render.camera import VIEWS, Camera, fit_camera, view_direction
    from t2a.render.views import LabelPlacement, LabelViews

__all__ = [
    "DEFAULT_VIEW",
    "EXTRA_VIEWS",
    "LABEL_VIEWS",
    "VIEWS",
    "Camera",
    "LabelPlacement",
    "LabelViews",
    "fit_camera",
    "label_buffer",
    "render_boxes",
    "render_labels",
    "render_mesh",
    "view_direction",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "DEFAULT_VIEW": "t2a.render.api",
        "EXTRA_VIEWS": "t2a.render.api",
        "LABEL_VIEWS": "t2a.render.api",
        "VIEWS": "t2a.render.camera",
        "Camera": "t2a.render.camera",
        "LabelPlacement": "t2a.render.views",
        "LabelViews": "t2a.render.views",
        "fit_camera": "t2a.render.camera",
        "label_buffer": "t2a.render.api",
        "render_boxes": "t2a.render.api",
        "render_labels": "t2a.render.api",
        "render_mesh": "t2a.render.api",
        "view_direction": "t2a.render.camera",
    },
)
