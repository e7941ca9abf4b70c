"""Axonometric (orthographic) cameras: named view directions and the screen mapping.

A view is given by the direction from the object towards the viewer, in the
build frame (metres, z up). Named views combine "front"/"back" (viewer on the
-y / +y side), "left"/"right" (on the -x / +x side) and "above"/"below"
(+z / -z), e.g. ``"front-left-above"`` looks from ``(-1, -1, 1)``; single
sides (``"front"``, ``"top"``...) look along an axis, and ``"front-steep"``
etc. from a side and high above (``(0, -1, 2.5)``). The
isometric default is ``"front-right-above"``; the two default label views,
front-left-above and back-right-above, are opposite in plan and together see
every face that points up or sideways.

Screen coordinates are pixels: x to the right, y down, pixel ``(i, j)``
covering ``[i, i+1) x [j, j+1)``. Depth grows towards the viewer.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from t2a.errors import RenderError

__all__ = [
    "VIEWS",
    "Camera",
    "ViewSpec",
    "basis",
    "fit_camera",
    "view_direction",
    "view_name",
]

#: Something that names a view: a name from `VIEWS` or a 3-vector towards the viewer.
ViewSpec = str | Sequence[float] | np.ndarray


def _named_views() -> dict[str, tuple[float, float, float]]:
    views: dict[str, tuple[float, float, float]] = {}
    for fb, y in (("front", -1.0), ("back", 1.0)):
        for lr, x in (("left", -1.0), ("right", 1.0)):
            for ab, z in (("above", 1.0), ("below", -1.0)):
                views[f"{fb}-{lr}-{ab}"] = (x, y, z)
    views["isometric"] = views["front-right-above"]
    for name, vec in (
        ("front", (0.0, -1.0, 0.0)),
        ("back", (0.0, 1.0, 0.0)),
        ("left", (-1.0, 0.0, 0.0)),
        ("right", (1.0, 0.0, 0.0)),
        ("top", (0.0, 0.0, 1.0)),
        ("bottom", (0.0, 0.0, -1.0)),
    ):
        views[name] = vec
    for name, vec in (
        ("front-steep", (0.0, -1.0, 2.5)),
        ("back-steep", (0.0, 1.0, 2.5)),
        ("left-steep", (-1.0, 0.0, 2.5)),
        ("right-steep", (1.0, 0.0, 2.5)),
    ):
        views[name] = vec
    return views


#: Named views: name -> direction from the object towards the viewer (not normalized).
VIEWS: dict[str, tuple[float, float, float]] = _named_views()


def view_direction(view: ViewSpec) -> np.ndarray:
    """Unit vector from the object towards the viewer (build frame).

    Args:
        view: a name from `VIEWS` or any non-zero 3-vector.

    Raises:
        RenderError: unknown name, or a vector that is not three finite,
            not-all-zero numbers.
    """
    if isinstance(view, str):
        if view not in VIEWS:
            raise RenderError(
                f"unknown view {view!r}; use a 3-vector towards the viewer or one of: "
                + ", ".join(sorted(VIEWS))
            )
        vec = np.asarray(VIEWS[view], dtype=float)
    else:
        vec = np.asarray(view, dtype=float).reshape(-1)
        if vec.shape != (3,) or not np.isfinite(vec).all():
            raise RenderError(f"a view direction needs three finite numbers, got {view!r}")
    norm = float(np.linalg.norm(vec))
    if norm == 0.0:
        raise RenderError("a view direction cannot be the zero vector")
    return vec / norm


def view_name(view: ViewSpec) -> str:
    """The name of a view: itself when named, else ``"(x, y, z)"`` of its unit direction."""
    if isinstance(view, str):
        view_direction(view)
        return view
    d = view_direction(view)
    return "(" + ", ".join(f"{v:.3f}" for v in d) + ")"


@dataclass(frozen=True)
class Camera:
    """An orthographic camera: view basis, scale and image size.

    Attributes:
        direction: unit vector from the object towards the viewer.
        right: unit screen-right vector (build frame).
        up: unit screen-up vector (build frame).
        center: build-frame point shown at the image centre (metres).
        scale: pixels per metre.
        width: image width, pixels.
        height: image height, pixels.
    """

    direction: np.ndarray
    right: np.ndarray
    up: np.ndarray
    center: np.ndarray
    scale: float
    width: int
    height: int

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Screen positions and depths of build-frame points.

        Args:
            points: (..., 3) metres.

        Returns:
            ``(xy, depth)``: (..., 2) pixel coordinates (x right, y down) and
            (...,) depth in metres, larger nearer the viewer.
        """
        p = np.asarray(points, dtype=float) - self.center
        x = p @ self.right * self.scale + self.width / 2.0
        y = self.height / 2.0 - p @ self.up * self.scale
        return np.stack([x, y], axis=-1), p @ self.direction

    def scaled(self, factor: int) -> Camera:
        """The same view at ``factor`` times the resolution (for supersampling)."""
        return Camera(
            self.direction,
            self.right,
            self.up,
            self.center,
            self.scale * factor,
            self.width * factor,
            self.height * factor,
        )


def basis(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Screen right and up vectors for a view direction, keeping z up on screen.

    Looking straight down or up, screen-up is +y, so the front (-y side) is at
    the bottom of a top view.
    """
    d = np.asarray(direction, dtype=float)
    world_up = np.array([0.0, 0.0, 1.0])
    if abs(d[2]) > 1.0 - 1e-9:
        world_up = np.array([0.0, 1.0, 0.0])
    forward = -d
    right = np.cross(forward, world_up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return right, up


def fit_camera(
    view: ViewSpec,
    points: np.ndarray,
    size: int,
    *,
    margin: float = 0.04,
) -> Camera:
    """A camera looking from ``view`` that fits ``points`` into a square image.

    Args:
        view: a view name or a direction towards the viewer.
        points: (n, 3) build-frame points (metres) that must be in the picture,
            e.g. the corners of every drawn face.
        size: image width and height, pixels.
        margin: blank border on each side, as a fraction of ``size``.

    Raises:
        RenderError: a size below 16 pixels, or no points.
    """
    if int(size) != size or size < 16:
        raise RenderError(f"image size must be an integer of at least 16 pixels, got {size!r}")
    size = int(size)
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(pts) == 0:
        raise RenderError("nothing to draw: the scene is empty")
    d = view_direction(view)
    right, up = basis(d)
    sx, sy = pts @ right, pts @ up
    lo = np.array([sx.min(), sy.min()])
    hi = np.array([sx.max(), sy.max()])
    extent = float(max(hi[0] - lo[0], hi[1] - lo[1]))
    usable = size * (1.0 - 2.0 * margin)
    scale = usable / extent if extent > 0 else 1.0
    mid = (lo + hi) / 2.0
    depth_mid = float((pts @ d).mean())
    center = mid[0] * right + mid[1] * up + depth_mid * d
    return Camera(d, right, up, center, scale, size, size)
