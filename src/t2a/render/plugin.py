"""The built-in ``default`` renderer: the numpy rasterizer of `t2a.render`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from t2a.errors import RenderError
from t2a.plugins import Renderer, hookimpl
from t2a.render.api import DEFAULT_VIEW, LABEL_VIEWS, render_labels, render_mesh
from t2a.render.views import LabelViews

__all__ = ["DefaultRenderer", "register_renderers"]


class _MeshOptions(BaseModel):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)

    size: int = Field(default=1024, ge=16)
    view: Any = DEFAULT_VIEW
    color: tuple[float, float, float] = (178.0, 190.0, 206.0)
    supersample: int = Field(default=2, ge=1, le=4)
    margin: float = Field(default=0.04, ge=0.0, lt=0.5)


class _LabelOptions(BaseModel):
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)

    size: int = Field(default=1024, ge=16)
    views: tuple[Any, ...] = LABEL_VIEWS
    extra_view: bool = True
    font_size: int | None = Field(default=None, ge=6)
    margin: float = Field(default=0.04, ge=0.0, lt=0.5)


def _parse(model: type[BaseModel], what: str, options: Mapping[str, Any]) -> dict[str, Any]:
    try:
        return dict(model(**options))
    except ValidationError as exc:
        problems = "; ".join(
            f"{'.'.join(map(str, e['loc'])) or 'options'}: {e['msg']}" for e in exc.errors()
        )
        known = ", ".join(model.model_fields)
        raise RenderError(
            f"bad option for renderer 'default' {what}: {problems} (its options: {known})"
        ) from None


class DefaultRenderer(Renderer):
    """Headless numpy z-buffer renderer; Pillow for text and PNG."""

    name = "default"
    description = "headless numpy z-buffer renderer (no GPU, no display), deterministic PNGs"

    class Options(BaseModel):
        """Every keyword either method accepts (each checks its own subset)."""

        model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True)

        size: int = Field(default=1024, ge=16)
        view: Any = DEFAULT_VIEW
        views: tuple[Any, ...] = LABEL_VIEWS
        extra_view: bool = True
        font_size: int | None = None
        color: tuple[float, float, float] = (178.0, 190.0, 206.0)
        supersample: int = 2
        margin: float = 0.04

    def render_mesh(self, mesh: Any, **options: Any) -> bytes:
        """`t2a.render.render_mesh` with ``options`` (size, view, color, supersample, margin)."""
        return render_mesh(mesh, **_parse(_MeshOptions, "render_mesh", options))

    def render_labels(self, faces: Any, **options: Any) -> LabelViews:
        """`t2a.render.render_labels` with ``options`` (size, views, extra_view, font_size,
        margin)."""
        return render_labels(faces, **_parse(_LabelOptions, "render_labels", options))


@hookimpl
def register_renderers(register: Any) -> None:
    """Register the default renderer."""
    register(DefaultRenderer())
