"""Drawing the placed numbers: leader lines, anchor dots and outlined digits."""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw

from t2a.render.glyphs import digit_glyphs, load_font, pasteable, stroke_width, text_extent
from t2a.render.label_layout import LabelBox

__all__ = ["LEADER_RGB", "STROKE_RGB", "TEXT_RGB", "draw_placements"]

TEXT_RGB = (20, 20, 20)
STROKE_RGB = (255, 255, 255)
LEADER_RGB = (30, 30, 30)


def draw_placements(image: Image.Image, placements: list[LabelBox]) -> None:
    """Draw leader lines, anchor dots and numbers (black, white outline) in place."""
    draw = ImageDraw.Draw(image)
    for p in placements:
        if p.kind != "callout" or p.box is None:
            continue
        ax, ay = p.anchor[0] + 0.5, p.anchor[1] + 0.5
        x0, y0, x1, y1 = p.box
        tx = min(max(ax, x0), x1 - 1)
        ty = min(max(ay, y0), y1 - 1)
        lw = max(1, (p.font_size or 10) // 10)
        draw.line([(ax, ay), (tx, ty)], fill=STROKE_RGB, width=lw + 2)
        draw.line([(ax, ay), (tx, ty)], fill=LEADER_RGB, width=lw)
    for p in placements:
        if p.kind != "callout":
            continue
        ax, ay = p.anchor[0] + 0.5, p.anchor[1] + 0.5
        rad = max(2.0, (p.font_size or 12) / 6.0)
        draw.ellipse([ax - rad, ay - rad, ax + rad, ay + rad], fill=LEADER_RGB, outline=STROKE_RGB)
    # Numbers: every glyph's outline and fill coverage gathered into two
    # full-image layers, then blended once (white outline, black fill).
    h, w = image.height, image.width
    outline = np.zeros((h, w), dtype=np.uint8)
    fill = np.zeros((h, w), dtype=np.uint8)
    typeset = []
    for p in placements:
        if p.font_size is None:
            continue
        size = int(p.font_size)
        left, top, right, bottom = text_extent(p.text, size)
        x = p.center[0] - (left + right) / 2.0
        y = p.center[1] - (top + bottom) / 2.0
        if not pasteable(p.text):
            typeset.append((x, y, p.text, size))
            continue
        glyphs = digit_glyphs(size)
        pen = 0.0
        ox, oy = round(x), round(y)
        for ch in p.text:
            g = glyphs[ch]
            _max_into(outline, g.outline, ox + round(pen) + g.left, oy + g.top)
            _max_into(fill, g.fill, ox + round(pen) + g.left, oy + g.top)
            pen += g.advance
    if outline.any():
        rgb = np.asarray(image, dtype=np.uint8).copy()
        for layer, color in ((outline, STROKE_RGB), (fill, TEXT_RGB)):
            rows, cols = np.nonzero(layer)
            a = layer[rows, cols].astype(np.float64)[:, None] / 255.0
            mixed = rgb[rows, cols] * (1.0 - a) + np.asarray(color, dtype=np.float64) * a
            rgb[rows, cols] = np.clip(np.rint(mixed), 0, 255).astype(np.uint8)
        image.paste(Image.fromarray(rgb, "RGB"), (0, 0))
    for x, y, text, size in typeset:
        draw.text(
            (x, y),
            text,
            font=load_font(size),
            fill=TEXT_RGB,
            anchor="ls",
            stroke_width=stroke_width(size),
            stroke_fill=STROKE_RGB,
        )


def _max_into(layer: np.ndarray, mask: np.ndarray, x: int, y: int) -> None:
    """``layer[y:, x:] = max(layer, mask)`` over the mask's extent, clipped to the layer."""
    h, w = layer.shape
    mh, mw = mask.shape
    x0, y0 = max(0, x), max(0, y)
    x1, y1 = min(w, x + mw), min(h, y + mh)
    if x0 >= x1 or y0 >= y1:
        return
    view = layer[y0:y1, x0:x1]
    np.maximum(view, mask[y0 - y : y1 - y, x0 - x : x1 - x], out=view)
