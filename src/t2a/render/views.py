"""`LabelViews`: the labeled pictures and where each label is seen in them."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal

from pydantic import ConfigDict, Field, model_validator

from t2a._files import write_atomic
from t2a.errors import RenderError
from t2a.models.base import T2AModel

__all__ = ["LabelPlacement", "LabelViews"]


class LabelPlacement(T2AModel):
    """One label in one view.

    Pixel coordinates are (x, y) with x to the right and y down from the
    top-left corner of the image.

    Attributes:
        label: the region's label.
        visible: True when at least one pixel of the region shows in this view.
        area: visible pixels of the region in this view.
        anchor: a pixel of the region's visible surface that the number marks
            (the one farthest inside it), or None when not visible.
        text_box: (x0, y0, x1, y1) pixels covered by the drawn number (x1, y1
            exclusive), or None when not drawn.
        font_size: font size of the number, pixels.
        placement: ``"inside"`` (drawn on its own region), ``"callout"`` (beside
            it with a leader line to the anchor), ``"omitted"`` (visible, but no
            free spot for its number within reach: not drawn; use a bigger
            image), or None when not visible.
    """

    label: int
    visible: bool
    area: int = Field(ge=0)
    anchor: tuple[int, int] | None = None
    text_box: tuple[int, int, int, int] | None = None
    font_size: int | None = None
    placement: Literal["inside", "callout", "omitted"] | None = None


class LabelViews(T2AModel):
    """Labeled axonometric pictures of a `t2a.LabeledFaces` and what each shows.

    Attributes:
        images: PNG bytes, one per view, in ``views`` order.
        views: view names (or ``"(x, y, z)"`` directions towards the viewer).
        directions: unit vector towards the viewer of each view (build frame).
        size: width and height of every image, pixels.
        labels: every label of the faces, ascending.
        placements: per view, one `LabelPlacement` per label in ``labels`` order.
        invisible_labels: labels visible in none of the views.
        extra: True when the last view was added to show labels the requested
            views could not.
    """

    model_config = ConfigDict(
        frozen=True,
        extra="forbid",
        validate_default=True,
        ser_json_bytes="base64",
        val_json_bytes="base64",
    )

    images: tuple[bytes, ...]
    views: tuple[str, ...]
    directions: tuple[tuple[float, float, float], ...]
    size: int = Field(gt=0)
    labels: tuple[int, ...]
    placements: tuple[tuple[LabelPlacement, ...], ...]
    invisible_labels: tuple[int, ...] = ()
    extra: bool = False

    @model_validator(mode="after")
    def _check(self) -> LabelViews:
        n = len(self.views)
        if not (len(self.images) == len(self.directions) == len(self.placements) == n):
            raise ValueError("images, views, directions and placements need one entry per view")
        for row in self.placements:
            if tuple(p.label for p in row) != self.labels:
                raise ValueError("each view needs one placement per label, in label order")
        return self

    def __repr_args__(self) -> Any:
        # Never print megabytes of PNG bytes or thousands of placements.
        yield "views", self.views
        yield "size", self.size
        yield "images", _Summary(f"{len(self.images)} PNGs, {sum(map(len, self.images))} bytes")
        yield "labels", _Summary(f"{len(self.labels)} labels")
        yield "invisible_labels", self.invisible_labels
        yield "extra", self.extra

    def _view_index(self, view: int | str) -> int:
        if isinstance(view, int):
            if not -len(self.views) <= view < len(self.views):
                raise RenderError(f"view index {view} out of range: there are {len(self.views)}")
            return view % len(self.views)
        if view not in self.views:
            raise RenderError(f"no view named {view!r}; views are {list(self.views)}")
        return self.views.index(view)

    def placement(self, label: int, view: int | str = 0) -> LabelPlacement:
        """The placement of ``label`` in ``view`` (index or name)."""
        if label not in self.labels:
            raise RenderError(f"no label {label}; labels are {list(self.labels)}")
        return self.placements[self._view_index(view)][self.labels.index(label)]

    def visible(self, label: int, view: int | str = 0) -> bool:
        """True when ``label`` shows in ``view``."""
        return self.placement(label, view).visible

    def anchor(self, label: int, view: int | str = 0) -> tuple[int, int] | None:
        """The (x, y) anchor pixel of ``label`` in ``view``, None when not visible."""
        return self.placement(label, view).anchor

    def area(self, label: int, view: int | str = 0) -> int:
        """Visible pixels of ``label`` in ``view``."""
        return self.placement(label, view).area

    def views_showing(self, label: int) -> tuple[str, ...]:
        """Names of the views in which ``label`` is visible."""
        return tuple(v for v in self.views if self.visible(label, v))

    def save(self, folder: str | os.PathLike[str], prefix: str = "labels") -> list[Path]:
        """Write ``<prefix>_<view>.png`` per view into ``folder`` (atomically); return paths."""
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        paths = []
        for i, (name, data) in enumerate(zip(self.views, self.images)):
            safe = name if name.replace("-", "").isalpha() else f"view{i}"
            paths.append(write_atomic(out / f"{prefix}_{safe}.png", data))
        return paths


class _Summary:
    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text
