"""Where each label's number goes in one view.

Anchors come from the region buffer (the region visible at each pixel): a
region's anchor is its visible pixel farthest from any other region or the
background (the maximum of the distance transform inside its visible mask),
so a number centred there sits on that region's own surface.

LabelBox is greedy and never overlaps two numbers: a number is first put
inside its own region at the largest font size that fits there (numbers
inside their own regions can never collide, the regions being disjoint);
numbers of regions too small for that become callouts, set in free space
nearby (preferring the background) with a leader line to a dot on the
anchor. When no free spot exists within reach, even at a smaller last-resort
size, the number is left out rather than drawn over others; that is reported.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np
from scipy import ndimage

from t2a.render.glyphs import text_box, text_extent

__all__ = ["Anchors", "LabelBox", "place_labels", "region_anchors"]

PlacementKind = Literal["inside", "callout", "omitted"]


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
class LabelBox:
    """One number drawn in one view.

    Attributes:
        region: region index.
        text: the number as drawn.
        anchor: (x, y) pixel on the region that the number refers to.
        center: (x, y) centre of the text, pixels.
        box: (x0, y0, x1, y1) pixel box the text covers, x1 and y1 exclusive;
            None when omitted.
        font_size: font size in pixels; None when omitted.
        kind: ``"inside"`` (on its own region), ``"callout"`` (nearby, with a
            leader line) or ``"omitted"`` (no free spot within reach: not drawn).
    """

    region: int
    text: str
    anchor: tuple[int, int]
    center: tuple[float, float]
    box: tuple[int, int, int, int] | None
    font_size: int | None
    kind: PlacementKind


class _Occupancy:
    """Pixels taken by numbers and anchor dots, with fast vectorized box queries.

    Queries run on cells of `CELL` x `CELL` pixels (a cell is taken when any of
    its pixels is) through a summed-area table; being conservative, a free
    answer is always truly free.
    """

    CELL = 2

    def __init__(self, shape: tuple[int, int]) -> None:
        self.grid = np.zeros(shape, dtype=bool)
        c = self.CELL
        self.cells = np.zeros((-(-shape[0] // c), -(-shape[1] // c)), dtype=bool)
        self.rebuild()

    def sync(self) -> None:
        """Take every pixel set in ``grid`` (after writing to it directly)."""
        c = self.CELL
        h, w = self.grid.shape
        hc, wc = self.cells.shape
        padded = np.zeros((hc * c, wc * c), dtype=bool)
        padded[:h, :w] = self.grid
        self.cells |= padded.reshape(hc, c, wc, c).any(axis=(1, 3))
        self.rebuild()

    def rebuild(self) -> None:
        """Refresh the summed-area table of the cells."""
        hc, wc = self.cells.shape
        table = np.zeros((hc + 1, wc + 1), dtype=np.int32)
        np.cumsum(np.cumsum(self.cells, axis=0, dtype=np.int32), axis=1, out=table[1:, 1:])
        self.table = table

    def take(self, boxes: np.ndarray) -> None:
        """Take the pixels of (n, 4) boxes ``x0, y0, x1, y1`` (x1, y1 exclusive)."""
        c = self.CELL
        for x0, y0, x1, y1 in np.asarray(boxes, dtype=np.int64).tolist():
            self.grid[max(0, y0) : max(0, y1), max(0, x0) : max(0, x1)] = True
            self.cells[
                max(0, y0) // c : -(-max(0, y1) // c), max(0, x0) // c : -(-max(0, x1) // c)
            ] = True
        self.rebuild()

    def free(self, x0: np.ndarray, y0: np.ndarray, x1: np.ndarray, y1: np.ndarray) -> np.ndarray:
        """True for each box (clipped to the image) that covers no taken cell."""
        c = self.CELL
        t = self.table
        cx0, cy0 = x0 // c, y0 // c
        cx1, cy1 = -(-x1 // c), -(-y1 // c)
        return (t[cy1, cx1] - t[cy0, cx1] - t[cy1, cx0] + t[cy0, cx0]) == 0


@lru_cache(maxsize=256)
def _ring_offsets(bw: int, bh: int, reach: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Candidate callout box corners around an anchor: (dx0, dy0, cost by distance).

    Rings of 16 directions, a row height apart, from just clear of the anchor
    out to ``reach`` pixels; offsets are of the box's top-left corner from the
    anchor pixel's centre.
    """
    step = max(4.0, 0.9 * bh)
    first = 0.5 * np.hypot(bw, bh) + 3.0
    radii = first + step * np.arange(max(1, int((reach - first) / step) + 1))
    angles = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    rr = np.repeat(radii, len(angles))
    aa = np.tile(angles, len(radii)) + (np.repeat(np.arange(len(radii)), len(angles)) % 2) * (
        np.pi / 16
    )
    dx = np.floor(0.5 + rr * np.cos(aa) - bw / 2.0).astype(np.int64)
    dy = np.floor(0.5 - rr * np.sin(aa) - bh / 2.0).astype(np.int64)
    return dx, dy, rr / step


def place_labels(
    region_buf: np.ndarray,
    anchors: Anchors,
    texts: dict[int, str],
    *,
    sizes: list[int],
    reach: float | None = None,
) -> list[LabelBox]:
    """Choose non-overlapping spots for the numbers of the visible regions.

    Args:
        region_buf: (h, w) region index per pixel, -1 for background.
        anchors: the regions' anchors in this view (`region_anchors`).
        texts: region index -> text, for the regions that get a number.
        sizes: font sizes to try, largest first (`font_sizes`).
        reach: farthest a callout may sit from its anchor, pixels (default
            15% of the image side).

    Returns:
        One `LabelBox` per visible region in ``texts``, in ``texts`` order.
    """
    h, w = region_buf.shape
    reach = float(reach) if reach is not None else 0.15 * max(h, w)
    visible = [r for r in texts if anchors.area[r] > 0]
    occupied = _Occupancy((h, w))
    # Keep every anchor free of other numbers.
    dot = max(2, sizes[-1] // 4)
    for r in visible:
        ax, ay = (int(v) for v in anchors.anchor[r])
        occupied.grid[max(0, ay - dot) : ay + dot + 1, max(0, ax - dot) : ax + dot + 1] = True
    occupied.sync()

    placed: dict[int, LabelBox] = {}
    pending: list[int] = []
    for r in visible:
        ax, ay = (int(v) for v in anchors.anchor[r])
        cx, cy = ax + 0.5, ay + 0.5
        for size in sizes:
            left, top, right, bottom = text_extent(texts[r], size)
            # A box holds the disc of its half-side: too little clearance, no fit.
            if anchors.clearance[r] < min(right - left, bottom - top) / 2.0 - 1.0:
                continue
            x0, y0, x1, y1 = text_box(texts[r], size, cx, cy, 1)
            if x0 < 0 or y0 < 0 or x1 > w or y1 > h:
                continue
            if (region_buf[y0:y1, x0:x1] == r).all():
                box = (x0, y0, x1, y1)
                placed[r] = LabelBox(r, texts[r], (ax, ay), (cx, cy), box, size, "inside")
                occupied.grid[y0:y1, x0:x1] = True
                break
        else:
            pending.append(r)
    occupied.sync()

    if pending:
        background = np.pad((region_buf < 0).astype(np.int32), ((1, 0), (1, 0)))
        integral = background.cumsum(axis=0).cumsum(axis=1)
        last_resort = max(7, round(sizes[-1] * 0.75))
        fallback = [sizes[-1]] + ([last_resort] if last_resort < sizes[-1] else [])
        # Smaller regions first: they have the fewest good spots nearby.
        pending.sort(key=lambda r: (int(anchors.area[r]), r))
        for size in fallback:
            found = _callouts(pending, texts, anchors, size, occupied, integral, reach)
            placed.update(found)
            pending = [r for r in pending if r not in found]
        for r in pending:
            ax, ay = (int(v) for v in anchors.anchor[r])
            placed[r] = LabelBox(r, texts[r], (ax, ay), (ax + 0.5, ay + 0.5), None, None, "omitted")
    return [placed[r] for r in visible]


def _candidates(
    order: list[int],
    texts: dict[int, str],
    anchors: Anchors,
    size: int,
    shape: tuple[int, int],
    integral: np.ndarray,
    reach: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Every label's candidate callout boxes and their static cost (distance, background).

    Padded to one (labels, candidates) table, boxes clipped to the image; the
    cost is infinite where a box leaves the image or the row is padding. Only
    freeness changes from round to round.
    """
    h, w = shape
    groups: dict[tuple[int, int], list[int]] = {}
    for i, r in enumerate(order):
        left, top, right, bottom = text_extent(texts[r], size)
        key = (int(np.ceil(right - left)) + 2, int(np.ceil(bottom - top)) + 2)
        groups.setdefault(key, []).append(i)
    k = max(len(_ring_offsets(bw, bh, int(reach))[0]) for bw, bh in groups)
    boxes = np.zeros((len(order), k, 4), dtype=np.int64)
    cost = np.full((len(order), k), np.inf)
    for (bw, bh), members in groups.items():
        dx, dy, rr = _ring_offsets(bw, bh, int(reach))
        n = len(dx)
        anchor = anchors.anchor[[order[i] for i in members]]
        x0 = anchor[:, :1] + dx[None, :]
        y0 = anchor[:, 1:] + dy[None, :]
        x1, y1 = x0 + bw, y0 + bh
        inside = (x0 >= 0) & (y0 >= 0) & (x1 <= w) & (y1 <= h)
        cx0, cy0, cx1, cy1 = (
            np.clip(x0, 0, w),
            np.clip(y0, 0, h),
            np.clip(x1, 0, w),
            np.clip(y1, 0, h),
        )
        bg = (
            integral[cy1, cx1] - integral[cy0, cx1] - integral[cy1, cx0] + integral[cy0, cx0]
        ) / float(bw * bh)
        rows = np.asarray(members)
        boxes[rows, :n] = np.stack([cx0, cy0, cx1, cy1], axis=2)
        cost[rows, :n] = np.where(inside, rr[None, :] + 3.0 * (1.0 - bg), np.inf)
    return boxes, cost


def _callouts(
    order: list[int],
    texts: dict[int, str],
    anchors: Anchors,
    size: int,
    occupied: _Occupancy,
    integral: np.ndarray,
    reach: float,
) -> dict[int, LabelBox]:
    """Callout spots for the regions in ``order`` (priority order) at one font size.

    Works in rounds, vectorized over all labels still waiting: each picks its
    best free candidate (nearest, mostly over the background) against the
    boxes of earlier rounds; in priority order a pick is kept unless it hits
    a pick kept earlier in the same round. Kept boxes are taken and the rest
    try again, until every label has a spot or none is free. The first
    waiting label with a free candidate is always kept, so rounds end.
    """
    found: dict[int, LabelBox] = {}
    if not order:
        return found
    shape = occupied.grid.shape
    boxes, cost = _candidates(order, texts, anchors, size, (shape[0], shape[1]), integral, reach)
    waiting = np.arange(len(order))
    while len(waiting):
        bx = boxes[waiting]
        free = occupied.free(bx[..., 0], bx[..., 1], bx[..., 2], bx[..., 3])
        live = np.where(free, cost[waiting], np.inf)
        pick = np.argmin(live, axis=1)
        rows = np.arange(len(waiting))
        has = np.isfinite(live[rows, pick])
        chosen = bx[rows, pick].tolist()
        kept = np.zeros((len(waiting), 4), dtype=np.int64)
        n_kept = 0
        retry: list[int] = []
        for i in np.flatnonzero(has).tolist():
            box: list[int] = chosen[i]
            q = kept[:n_kept]
            if (
                n_kept
                and (
                    (box[0] < q[:, 2])
                    & (q[:, 0] < box[2])
                    & (box[1] < q[:, 3])
                    & (q[:, 1] < box[3])
                ).any()
            ):
                retry.append(int(waiting[i]))
                continue
            kept[n_kept] = box
            n_kept += 1
            r = order[int(waiting[i])]
            ax, ay = (int(v) for v in anchors.anchor[r])
            bx0, by0, bx1, by1 = box
            centre = ((bx0 + bx1) / 2.0, (by0 + by1) / 2.0)
            found[r] = LabelBox(
                r, texts[r], (ax, ay), centre, (bx0, by0, bx1, by1), size, "callout"
            )
        occupied.take(kept[:n_kept])
        waiting = np.asarray(retry, dtype=np.int64)
    return found
