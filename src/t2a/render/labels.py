"""Where each label's number goes, and drawing it with Pillow.

Anchors come from the region buffer (the region visible at each pixel): a
region's anchor is its visible pixel farthest from any other region or the
background (the maximum of the distance transform inside its visible mask),
so a number centred there sits on that region's own surface.

Placement is greedy and never overlaps two numbers: a number is first put
inside its own region at the largest font size that fits there (numbers
inside their own regions can never collide, the regions being disjoint);
numbers of regions too small for that become callouts, set in free space
nearby (preferring the background) with a leader line to a dot on the
anchor. Only when no free spot exists within reach is a number forced onto
its anchor, overlapping; that is reported.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from scipy import ndimage

__all__ = [
    "Anchors",
    "Placement",
    "draw_placements",
    "font_sizes",
    "place_labels",
    "region_anchors",
]

PlacementKind = Literal["inside", "callout", "forced"]

TEXT_RGB = (20, 20, 20)
STROKE_RGB = (255, 255, 255)
LEADER_RGB = (30, 30, 30)


@dataclass(frozen=True)
class Anchors:
    """Per-region visibility in one view.

    Attributes:
        area: (r,) visible pixels of each region.
        anchor: (r, 2) int pixel (x, y) of each region's anchor; -1 where not visible.
        clearance: (r,) distance in pixels from the anchor to the nearest pixel
            of another region or the background.
    """

    area: np.ndarray
    anchor: np.ndarray
    clearance: np.ndarray


def region_anchors(region_buf: np.ndarray, n_regions: int) -> Anchors:
    """Visible area and anchor pixel of every region.

    Args:
        region_buf: (h, w) int, region index seen at each pixel, -1 for background.
        n_regions: number of regions (indices 0 .. n_regions - 1).
    """
    h, w = region_buf.shape
    dist = np.zeros((h, w))
    rows = np.flatnonzero((region_buf >= 0).any(axis=1))
    cols = np.flatnonzero((region_buf >= 0).any(axis=0))
    if len(rows):
        # Only the covered bounding box needs the distance transform.
        r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
        padded = np.pad(region_buf[r0:r1, c0:c1], 1, constant_values=-1)
        centre = padded[1:-1, 1:-1]
        edge = (
            (padded[:-2, 1:-1] != centre)
            | (padded[2:, 1:-1] != centre)
            | (padded[1:-1, :-2] != centre)
            | (padded[1:-1, 2:] != centre)
        )
        dist[r0:r1, c0:c1] = ndimage.distance_transform_edt(~edge) + 1.0
    flat = region_buf.reshape(-1)
    seen = np.flatnonzero(flat >= 0)
    regions = flat[seen].astype(np.int64)
    area = np.bincount(regions, minlength=n_regions)[:n_regions]
    # Maximum distance per region; ties go to the larger pixel index (deterministic).
    pix_bits = max(1, int(h * w).bit_length())
    quant = np.rint(dist.reshape(-1)[seen] * 64.0).astype(np.int64)
    best = np.full(n_regions, -1, dtype=np.int64)
    np.maximum.at(best, regions, (quant << pix_bits) | seen)
    anchor = np.full((n_regions, 2), -1, dtype=np.int64)
    clearance = np.zeros(n_regions)
    vis = best >= 0
    pix = best[vis] & ((1 << pix_bits) - 1)
    anchor[vis, 0] = pix % w
    anchor[vis, 1] = pix // w
    clearance[vis] = (best[vis] >> pix_bits) / 64.0
    return Anchors(area, anchor, clearance)


@dataclass(frozen=True)
class Placement:
    """One number drawn in one view.

    Attributes:
        region: region index.
        text: the number as drawn.
        anchor: (x, y) pixel on the region that the number refers to.
        center: (x, y) centre of the text, pixels.
        box: (x0, y0, x1, y1) pixel box the text covers, x1 and y1 exclusive.
        font_size: font size in pixels.
        kind: ``"inside"`` (on its own region), ``"callout"`` (nearby, with a
            leader line) or ``"forced"`` (on its anchor, overlapping others).
    """

    region: int
    text: str
    anchor: tuple[int, int]
    center: tuple[float, float]
    box: tuple[int, int, int, int]
    font_size: int
    kind: PlacementKind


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
def _font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    return ImageFont.load_default(size=size)


def _stroke(size: int) -> int:
    return max(1, round(size / 9))


@lru_cache(maxsize=4096)
def _extent(text: str, size: int) -> tuple[float, float, float, float]:
    """Ink box of ``text`` drawn at the origin with anchor "ls", stroke included."""
    left, top, right, bottom = _font(size).getbbox(text, anchor="ls", stroke_width=_stroke(size))
    return float(left), float(top), float(right), float(bottom)


def _box_at(text: str, size: int, cx: float, cy: float, pad: int) -> tuple[int, int, int, int]:
    left, top, right, bottom = _extent(text, size)
    w, h = right - left, bottom - top
    x0 = int(np.floor(cx - w / 2.0)) - pad
    y0 = int(np.floor(cy - h / 2.0)) - pad
    return x0, y0, x0 + int(np.ceil(w)) + 2 * pad, y0 + int(np.ceil(h)) + 2 * pad


def place_labels(
    region_buf: np.ndarray,
    anchors: Anchors,
    texts: dict[int, str],
    *,
    sizes: list[int],
    reach: float | None = None,
) -> list[Placement]:
    """Choose non-overlapping spots for the numbers of the visible regions.

    Args:
        region_buf: (h, w) region index per pixel, -1 for background.
        anchors: the regions' anchors in this view (`region_anchors`).
        texts: region index -> text, for the regions that get a number.
        sizes: font sizes to try, largest first (`font_sizes`).
        reach: farthest a callout may sit from its anchor, pixels (default a
            fifth of the image side).

    Returns:
        One `Placement` per visible region in ``texts``, in ``texts`` order.
    """
    h, w = region_buf.shape
    reach = float(reach) if reach is not None else 0.2 * max(h, w)
    visible = [r for r in texts if anchors.area[r] > 0]
    occupied = np.zeros((h, w), dtype=bool)
    # Keep every anchor free of other numbers.
    dot = max(2, sizes[-1] // 4)
    for r in visible:
        ax, ay = anchors.anchor[r]
        occupied[max(0, ay - dot) : ay + dot + 1, max(0, ax - dot) : ax + dot + 1] = True

    placed: dict[int, Placement] = {}
    pending: list[int] = []
    for r in visible:
        ax, ay = (int(v) for v in anchors.anchor[r])
        cx, cy = ax + 0.5, ay + 0.5
        for size in sizes:
            x0, y0, x1, y1 = _box_at(texts[r], size, cx, cy, 1)
            if x0 < 0 or y0 < 0 or x1 > w or y1 > h:
                continue
            if (region_buf[y0:y1, x0:x1] == r).all():
                placed[r] = Placement(
                    r, texts[r], (ax, ay), (cx, cy), (x0, y0, x1, y1), size, "inside"
                )
                occupied[y0:y1, x0:x1] = True
                break
        else:
            pending.append(r)

    if pending:
        background = np.pad((region_buf < 0).astype(np.int64), ((1, 0), (1, 0)))
        integral = background.cumsum(axis=0).cumsum(axis=1)
        # Smaller regions first: they have the fewest good spots nearby.
        pending.sort(key=lambda r: (int(anchors.area[r]), r))
        for r in pending:
            placed[r] = _callout(r, texts[r], anchors, sizes[-1], occupied, integral, reach)
    return [placed[r] for r in visible]


def _callout(
    r: int,
    text: str,
    anchors: Anchors,
    size: int,
    occupied: np.ndarray,
    integral: np.ndarray,
    reach: float,
) -> Placement:
    h, w = occupied.shape
    ax, ay = (int(v) for v in anchors.anchor[r])
    left, top, right, bottom = _extent(text, size)
    bw, bh = int(np.ceil(right - left)) + 2, int(np.ceil(bottom - top)) + 2
    step = max(4.0, 0.9 * bh)
    first = 0.5 * np.hypot(bw, bh) + 3.0
    radii = first + step * np.arange(max(1, int((reach - first) / step) + 1))
    angles = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    rr = np.repeat(radii, len(angles))
    aa = np.tile(angles, len(radii)) + (np.repeat(np.arange(len(radii)), len(angles)) % 2) * (
        np.pi / 16
    )
    cx = ax + 0.5 + rr * np.cos(aa)
    cy = ay + 0.5 - rr * np.sin(aa)
    x0 = np.floor(cx - bw / 2.0).astype(np.int64)
    y0 = np.floor(cy - bh / 2.0).astype(np.int64)
    x1, y1 = x0 + bw, y0 + bh
    ok = (x0 >= 0) & (y0 >= 0) & (x1 <= w) & (y1 <= h)
    x0c, y0c = np.clip(x0, 0, w), np.clip(y0, 0, h)
    x1c, y1c = np.clip(x1, 0, w), np.clip(y1, 0, h)
    bg = (
        integral[y1c, x1c] - integral[y0c, x1c] - integral[y1c, x0c] + integral[y0c, x0c]
    ) / float(bw * bh)
    cost = rr / step + 3.0 * (1.0 - bg)
    for i in np.flatnonzero(ok)[np.argsort(cost[ok], kind="stable")]:
        if not occupied[y0[i] : y1[i], x0[i] : x1[i]].any():
            box = (int(x0[i]), int(y0[i]), int(x1[i]), int(y1[i]))
            occupied[box[1] : box[3], box[0] : box[2]] = True
            centre = ((box[0] + box[2]) / 2.0, (box[1] + box[3]) / 2.0)
            return Placement(r, text, (ax, ay), centre, box, size, "callout")
    centre = (ax + 0.5, ay + 0.5)
    box = _box_at(text, size, centre[0], centre[1], 1)
    return Placement(r, text, (ax, ay), centre, box, size, "forced")


def draw_placements(image: Image.Image, placements: list[Placement]) -> None:
    """Draw leader lines, anchor dots and numbers (black, white outline) in place."""
    draw = ImageDraw.Draw(image)
    for p in placements:
        if p.kind != "callout":
            continue
        ax, ay = p.anchor[0] + 0.5, p.anchor[1] + 0.5
        x0, y0, x1, y1 = p.box
        tx = min(max(ax, x0), x1 - 1)
        ty = min(max(ay, y0), y1 - 1)
        lw = max(1, p.font_size // 10)
        draw.line([(ax, ay), (tx, ty)], fill=STROKE_RGB, width=lw + 2)
        draw.line([(ax, ay), (tx, ty)], fill=LEADER_RGB, width=lw)
    for p in placements:
        if p.kind != "callout":
            continue
        ax, ay = p.anchor[0] + 0.5, p.anchor[1] + 0.5
        rad = max(2.0, p.font_size / 6.0)
        draw.ellipse([ax - rad, ay - rad, ax + rad, ay + rad], fill=LEADER_RGB, outline=STROKE_RGB)
    for p in placements:
        left, top, right, bottom = _extent(p.text, p.font_size)
        x = p.center[0] - (left + right) / 2.0
        y = p.center[1] - (top + bottom) / 2.0
        draw.text(
            (x, y),
            p.text,
            font=_font(p.font_size),
            fill=TEXT_RGB,
            anchor="ls",
            stroke_width=_stroke(p.font_size),
            stroke_fill=STROKE_RGB,
        )
