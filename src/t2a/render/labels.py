"""Labels on the pictures: where each number goes, and drawing it with Pillow.

The work is split by concern: `t2a.render.label_layout` finds each region's
anchor and a non-overlapping spot for its number (inside its region, or a
callout nearby), `t2a.render.glyphs` measures and pre-renders the digits, and
`t2a.render.label_draw` draws them. This module keeps the old import path.
"""

from __future__ import annotations

from t2a.render.glyphs import font_sizes
from t2a.render.label_draw import draw_placements
from t2a.render.label_layout import Anchors, LabelBox, place_labels, region_anchors

__all__ = [
    "Anchors",
    "LabelBox",
    "draw_placements",
    "font_sizes",
    "place_labels",
    "region_anchors",
]
