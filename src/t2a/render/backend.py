"""`DefaultRenderer`: the built-in ``default`` renderer backend over `t2a.render.api`.

Its options are the keywords of `t2a.render.render_mesh` and
`t2a.render.render_labels`; each method refuses the other's. An option left
out, or None, takes the function's default. The rasterizer (numpy, Pillow) is
imported when a picture is drawn, not when the backend is looked up.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from t2a.errors import RenderError, validation_summary
from t2a.plugins.backends import Renderer

__all__ = ["DefaultRenderer"]

_MESH = ("size", "view", "color", "supersample", "margin")
_LABELS = ("size", "views", "extra_view", "font_size", "margin")


class DefaultRenderer(Renderer):
    """Headless numpy z-buffer renderer; Pillow for text and PNG."""

    name = "default"
    description = "headless numpy z-buffer renderer (no GPU, no display), deterministic PNGs"

    class Options(BaseModel):
        """Every keyword either method accepts."""

        model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)

        size: int = Field(default=1024, ge=16, description="width and height of a picture, pixels")
        margin: float = Field(
            default=0.04, ge=0.0, lt=0.5, description="white border, fraction of the size"
        )
        view: Any = Field(
            default=None,
            description="render_mesh: a view name or a direction towards the viewer "
            "(None: t2a.render.DEFAULT_VIEW, isometric)",
        )
        color: tuple[float, float, float] | None = Field(
            default=None, description="render_mesh: RGB of the mesh, 0-255 (None: light grey-blue)"
        )
        supersample: int = Field(
            default=2, ge=1, le=4, description="render_mesh: samples per pixel side"
        )
        views: tuple[Any, ...] | None = Field(
            default=None,
            description="render_labels: the labeled views (None: t2a.render.LABEL_VIEWS, "
            "two opposite views from above)",
        )
        extra_view: bool = Field(
            default=True, description="render_labels: add a view of labels the others miss"
        )
        font_size: int | None = Field(
            default=None, ge=6, description="render_labels: label text size (None: fitted)"
        )

    def _keywords(self, method: str, allowed: tuple[str, ...], options: Mapping[str, Any]) -> Any:
        """The options given, checked, as keywords of the function behind ``method``."""
        unknown = sorted(set(options) - set(allowed))
        problem = f"{', '.join(unknown)}: not an option of {method}" if unknown else ""
        if not problem:
            try:
                given = self.Options(**options)
            except ValidationError as exc:
                problem = validation_summary(exc)
            else:
                return given.model_dump(include=set(options), exclude_none=True)  # None: default
        raise RenderError(
            f"bad option for renderer 'default' {method}: {problem} "
            f"(its options: {', '.join(allowed)})"
        )

    def render_mesh(self, mesh: Any, **options: Any) -> bytes:
        """`t2a.render.render_mesh` with ``options`` (size, view, color, supersample, margin)."""
        from t2a.render.api import render_mesh

        return render_mesh(mesh, **self._keywords("render_mesh", _MESH, options))

    def render_labels(self, faces: Any, **options: Any) -> Any:
        """`t2a.render.render_labels` with ``options`` (size, views, extra_view, font_size,
        margin); returns its `t2a.LabelViews`."""
        from t2a.render.api import render_labels

        return render_labels(faces, **self._keywords("render_labels", _LABELS, options))
