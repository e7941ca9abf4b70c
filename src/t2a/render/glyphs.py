"""Numbers as pixels: font sizes, digits pre-rendered per size, and text boxes.

Digits are rendered once per font size with Pillow's default font (fill and
white-outline masks), so the many numbers of a view are measured and pasted
rather than typeset; other text falls back to Pillow.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from PIL import Image, ImageDraw, ImageFont

__all__ = [
    "DIGITS",
    "Glyph",
    "digit_glyphs",
    "font_sizes",
    "load_font",
    "pasteable",
    "stroke_width",
    "text_box",
    "text_extent",
]


def font_sizes(size: int, font_size: int | None = None) -> list[int]:
    """Font sizes to try, largest first, for an image of ``size`` pixels.

    The largest is ``font_size`` or about 1/32 of the image (32 px at 1024);
    the smallest about 1/85 (12 px at 1024), never under 9 px.
    """
    top = int(font_size) if font_size else max(10, round(size / 32))
    low = min(top, max(9, round(size / 85)))
    sizes = np.unique(np.rint(np.geomspace(top, low, 5)).astype(int))[::-1]
    return [int(s) for s in sizes]


@lru_cache(maxsize=64)
def load_font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """Pillow's default font at ``size`` pixels (cached)."""
    return ImageFont.load_default(size=size)


def stroke_width(size: int) -> int:
    """Width of the white outline around text of ``size`` pixels."""
    return max(1, round(size / 9))


@dataclass(frozen=True)
class Glyph:
    """One character pre-rendered at one size: outline and fill masks, metrics."""

    fill: np.ndarray
    outline: np.ndarray
    left: int
    top: int
    advance: float


#: The characters pre-rendered by `digit_glyphs`.
DIGITS = "0123456789-"


@lru_cache(maxsize=64)
def digit_glyphs(size: int) -> dict[str, Glyph]:
    """Digits pre-rendered once per size, so numbers are pasted, not typeset."""
    font = load_font(size)
    stroke = stroke_width(size)
    out = {}
    for ch in DIGITS:
        left, top, right, bottom = (
            int(v) for v in font.getbbox(ch, anchor="ls", stroke_width=stroke)
        )
        masks = []
        for width in (0, stroke):
            mask = Image.new("L", (right - left, bottom - top), 0)
            ImageDraw.Draw(mask).text(
                (-left, -top),
                ch,
                font=font,
                fill=255,
                anchor="ls",
                stroke_width=width,
                stroke_fill=255,
            )
            masks.append(np.asarray(mask, dtype=np.uint8))
        out[ch] = Glyph(masks[0], masks[1], left, top, float(font.getlength(ch)))
    return out


def pasteable(text: str) -> bool:
    """True when every character of ``text`` has a pre-rendered glyph (`DIGITS`)."""
    return all(ch in DIGITS for ch in text)


@lru_cache(maxsize=1 << 16)
def text_extent(text: str, size: int) -> tuple[float, float, float, float]:
    """Ink box of ``text`` with its pen at the origin on the baseline, outline included."""
    if not pasteable(text):
        box = load_font(size).getbbox(text, anchor="ls", stroke_width=stroke_width(size))
        return float(box[0]), float(box[1]), float(box[2]), float(box[3])
    glyphs = digit_glyphs(size)
    pen, left, top = 0.0, float("inf"), float("inf")
    right, bottom = float("-inf"), float("-inf")
    for ch in text:
        g = glyphs[ch]
        x = round(pen) + g.left
        left, right = min(left, x), max(right, x + g.outline.shape[1])
        top, bottom = min(top, g.top), max(bottom, g.top + g.outline.shape[0])
        pen += g.advance
    return float(left), float(top), float(right), float(bottom)


def text_box(text: str, size: int, cx: float, cy: float, pad: int) -> tuple[int, int, int, int]:
    """Pixel box ``(x0, y0, x1, y1)`` of ``text`` centred at ``(cx, cy)``, ``pad`` wider."""
    left, top, right, bottom = text_extent(text, size)
    w, h = right - left, bottom - top
    x0 = int(np.floor(cx - w / 2.0)) - pad
    y0 = int(np.floor(cy - h / 2.0)) - pad
    return x0, y0, x0 + int(np.ceil(w)) + 2 * pad, y0 + int(np.ceil(h)) + 2 * pad
