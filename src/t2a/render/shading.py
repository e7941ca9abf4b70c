"""Colours, light and outlines: from ID buffers to RGB pictures and PNG bytes.

The light comes from over the viewer's right shoulder (a fixed direction in
camera terms), so every view shows tops bright and the two visible sides in
two distinct tones. Outlines are drawn where the ID buffer changes; all of it
is plain numpy, so the same buffers always give the same bytes.
"""

from __future__ import annotations

import colorsys
import io
from collections.abc import Sequence

import numpy as np
from PIL import Image

from t2a.render.camera import Camera

__all__ = [
    "BACKGROUND",
    "MUTED",
    "boundaries",
    "composite",
    "composite8",
    "downsample",
    "encode_png",
    "label_color",
    "light_direction",
    "shade",
    "thicken",
    "to_image",
]

#: Background colour (RGB 0-255): white.
BACKGROUND = np.array([255.0, 255.0, 255.0])
#: Colour of unreachable (unlabelled) faces: a muted grey.
MUTED = np.array([196.0, 196.0, 196.0])

#: zlib level for PNG output; fixed so that the bytes are reproducible.
PNG_COMPRESS_LEVEL = 3


def light_direction(camera: Camera) -> np.ndarray:
    """Unit vector towards the light: from behind the viewer, up and to the right."""
    light = camera.direction + 0.9 * camera.up + 0.35 * camera.right
    return light / np.linalg.norm(light)


def shade(normals: np.ndarray, camera: Camera, *, ambient: float = 0.66) -> np.ndarray:
    """Brightness factor in [ambient, 1] of surfaces with these unit normals.

    Args:
        normals: (n, 3) unit normals (build frame); flip them towards the
            viewer first for two-sided surfaces.
        camera: the view (fixes the light).
        ambient: brightness of a surface facing away from the light.
    """
    lit = np.clip(np.asarray(normals, dtype=float) @ light_direction(camera), 0.0, 1.0)
    return ambient + (1.0 - ambient) * lit


def label_color(labels: np.ndarray) -> np.ndarray:
    """A distinct pastel colour (RGB 0-255) per label; label 0 gets `MUTED`.

    Hues step by the golden ratio so that neighbouring numbers differ clearly;
    light pastels keep black numbers legible on every colour.
    """
    labels = np.asarray(labels, dtype=np.int64).reshape(-1)
    out = np.empty((len(labels), 3))
    for i, lab in enumerate(labels.tolist()):
        if lab <= 0:
            out[i] = MUTED
            continue
        hue = (lab * 0.618033988749895) % 1.0
        sat = 0.30 + 0.12 * ((lab * 7) % 3) / 2.0
        out[i] = np.array(colorsys.hsv_to_rgb(hue, sat, 0.97)) * 255.0
    return out


def boundaries(ids: np.ndarray) -> np.ndarray:
    """(h, w) bool: pixels whose right or lower neighbour shows something else.

    A one-pixel line along every change of ``ids`` (including the outline
    against the background, where ``ids`` is negative).
    """
    edge = np.zeros(ids.shape, dtype=bool)
    dx = ids[:, 1:] != ids[:, :-1]
    dy = ids[1:, :] != ids[:-1, :]
    edge[:, :-1] |= dx
    edge[:-1, :] |= dy
    return edge


def thicken(mask: np.ndarray, width: int) -> np.ndarray:
    """Grow one-pixel lines to about ``width`` pixels (square dilation)."""
    if width <= 1:
        return mask
    out = mask.copy()
    lo = -((width - 1) // 2)
    for oy in range(lo, lo + width):
        for ox in range(lo, lo + width):
            if ox == 0 and oy == 0:
                continue
            src = mask[
                max(0, -oy) : mask.shape[0] - max(0, oy), max(0, -ox) : mask.shape[1] - max(0, ox)
            ]
            out[
                max(0, oy) : mask.shape[0] - max(0, -oy), max(0, ox) : mask.shape[1] - max(0, -ox)
            ] |= src
    return out


def composite(
    ids: np.ndarray,
    colors: np.ndarray,
    lines: Sequence[tuple[np.ndarray, tuple[float, float, float], float]] = (),
) -> np.ndarray:
    """RGB float image: each polygon's colour where it is visible, then lines on top.

    Args:
        ids: (h, w) polygon index per pixel, -1 for background.
        colors: (n, 3) RGB 0-255 of each polygon (already shaded).
        lines: ``(mask, rgb, opacity)`` layers drawn in order.
    """
    table = np.vstack([BACKGROUND[None, :], np.asarray(colors, dtype=float)]).astype(np.float32)
    img = table[ids + 1]
    for mask, rgb, alpha in lines:
        img[mask] = img[mask] * np.float32(1.0 - alpha) + np.asarray(rgb, np.float32) * alpha
    return img


def composite8(
    ids: np.ndarray,
    colors: np.ndarray,
    lines: Sequence[tuple[np.ndarray, tuple[float, float, float], float]] = (),
) -> np.ndarray:
    """Like `composite`, straight to 8-bit RGB (for pictures not supersampled)."""
    table = np.vstack([BACKGROUND[None, :], np.asarray(colors, dtype=float)])
    rgba = np.zeros((len(table), 4), dtype=np.uint8)
    rgba[:, :3] = np.clip(np.rint(table), 0, 255)
    # Gather 4-byte pixels as one uint32 each: far faster than 3-byte rows.
    packed = rgba.view(np.uint32).reshape(-1)[ids + 1]
    img = packed.view(np.uint8).reshape(*ids.shape, 4)[..., :3].copy()
    for mask, rgb, alpha in lines:
        mixed = img[mask] * (1.0 - alpha) + np.asarray(rgb, dtype=float) * alpha
        img[mask] = np.clip(np.rint(mixed), 0, 255).astype(np.uint8)
    return img


def downsample(img: np.ndarray, factor: int) -> np.ndarray:
    """Average ``factor`` x ``factor`` blocks (antialiasing after supersampling).

    8-bit input gives 8-bit output (rounded half up); float input gives float.
    """
    if factor == 1:
        return img
    h, w = img.shape[0] // factor, img.shape[1] // factor
    acc = np.zeros((h, w, img.shape[2]), dtype=np.uint32 if img.dtype == np.uint8 else np.float64)
    for oy in range(factor):
        for ox in range(factor):
            acc += img[oy : h * factor : factor, ox : w * factor : factor]
    n = factor * factor
    if img.dtype == np.uint8:
        return ((acc + n // 2) // n).astype(np.uint8)
    return acc / float(n)


def to_image(img: np.ndarray) -> Image.Image:
    """A Pillow RGB image from an RGB array in 0-255 (float or uint8)."""
    if img.dtype == np.uint8:
        return Image.fromarray(img, "RGB")
    return Image.fromarray(np.clip(np.rint(img), 0, 255).astype(np.uint8), "RGB")


def encode_png(image: Image.Image) -> bytes:
    """PNG bytes with fixed compression and no metadata (reproducible)."""
    buf = io.BytesIO()
    image.save(buf, format="PNG", compress_level=PNG_COMPRESS_LEVEL, optimize=False)
    return buf.getvalue()
