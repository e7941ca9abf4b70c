"""Rendering: shaded axonometric views and labeled face pictures for the VLM.

Headless and deterministic: a vectorized numpy z-buffer rasterizer draws
the scene, Pillow writes the numbers and the PNG. The default `renderer`
backend (`t2a.render.plugin`) calls these functions.
"""

from __future__ import annotations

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
