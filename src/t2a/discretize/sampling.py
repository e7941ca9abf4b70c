"""Vectorized surface sampling: points spread over triangles at a given spacing.

Each triangle is cut into bands of height at most ``spacing`` parallel to its
longest edge; each band into columns at most ``spacing`` wide across its
widest cross-section; each column holds one sample, half-way up the part of
the triangle inside the band at the column's middle. So every point of the
triangle is within ``1.12 * spacing`` of a sample (about ``0.7 * spacing``
away from the corners), the count follows the triangle's area (about ``area /
spacing²``, long slivers and fans included), and samples lie strictly inside
their triangle (never on an edge or a corner). A triangle no longer than
``spacing`` gets one sample, its centroid (the common case on dense meshes).
The density is the same whatever the triangulation.

Everything is vectorized: triangles go through in chunks of bounded sample
count, and the Python loop runs over chunks, never over triangles or rows.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

__all__ = ["sample_surface"]

#: Upper bound on the number of sample points generated at once (one triangle
#: that needs more is still generated whole).
CHUNK_POINTS = 1 << 20


def _ragged_index(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For groups of ``counts`` items: each item's group and its index within the group."""
    group = np.repeat(np.arange(len(counts)), counts)
    starts = np.cumsum(counts) - counts
    return group, np.arange(int(counts.sum())) - starts[group]


def sample_surface(
    corners: np.ndarray, spacing: float, *, chunk_points: int = CHUNK_POINTS
) -> Iterator[tuple[np.ndarray, np.ndarray | None]]:
    """Yield ``(points, owner)`` chunks of samples over the triangles.

    Args:
        corners: (3, 3, m) triangle corners, ``corners[k, c]`` coordinate ``c``
            of corner ``k`` (see `t2a.discretize.convert.Triangles`).
        spacing: the largest distance between neighbouring samples (same unit
            as ``corners``).
        chunk_points: bound on the points yielded at once.

    Yields:
        ``points`` (3, k) float sample coordinates and ``owner`` (k,) int64
        index of the triangle each sample lies on; ``owner`` is None for a
        chunk that holds exactly one sample (the centroid) of every triangle,
        in order.
    """
    p0, p1, p2 = corners[0], corners[1], corners[2]
    edges2 = np.stack(
        [((p1 - p0) ** 2).sum(axis=0), ((p2 - p1) ** 2).sum(axis=0), ((p0 - p2) ** 2).sum(axis=0)]
    )
    longest2 = edges2.max(axis=0)
    single = longest2 <= spacing * spacing
    if single.all():
        yield (p0 + p1 + p2) / 3.0, None
        return
    ids = np.flatnonzero(single)
    if len(ids):
        yield (p0[:, ids] + p1[:, ids] + p2[:, ids]) / 3.0, ids

    rest = np.flatnonzero(~single)
    # Each triangle in its own plane frame: the longest edge from a (x = 0) to
    # b (x = length), the third corner c at (xc, height) with 0 <= xc <= length.
    which = edges2[:, rest].argmax(axis=0)
    stacked = corners[:, :, rest]  # (3 corners, 3 coords, k)
    cols = np.arange(len(rest))
    a = stacked[which, :, cols].T
    b = stacked[(which + 1) % 3, :, cols].T
    c = stacked[(which + 2) % 3, :, cols].T
    length = np.sqrt(longest2[rest])
    ex = (b - a) / length
    side = c - a
    xc = np.clip((side * ex).sum(axis=0), 0.0, length)
    across = side - xc * ex
    height = np.sqrt((across**2).sum(axis=0))
    ey = across / height
    # Bands of height <= spacing parallel to the base; in each band, columns at
    # most spacing apart across the band's widest (lowest) cross-section.
    bands = np.maximum(1, np.ceil(height / spacing - 1e-9)).astype(np.int64)
    band_tri, band_index = _ragged_index(bands)
    y0 = height[band_tri] * band_index / bands[band_tri]
    y1 = height[band_tri] * (band_index + 1) / bands[band_tri]
    h_b, l_b, xc_b = height[band_tri], length[band_tri], xc[band_tri]
    left = xc_b * y0 / h_b
    width = (l_b - (l_b - xc_b) * y0 / h_b) - left
    per_band = np.maximum(1, np.ceil(width / spacing - 1e-9)).astype(np.int64)
    per_tri = np.bincount(band_tri, weights=per_band, minlength=len(rest)).astype(np.int64)
    band_start = np.cumsum(bands) - bands

    cut = np.searchsorted(np.cumsum(per_tri), np.arange(chunk_points, per_tri.sum(), chunk_points))
    with np.errstate(divide="ignore", invalid="ignore"):
        for lo, hi in zip(np.r_[0, cut], np.r_[cut, len(rest)]):
            if hi <= lo:
                continue
            b_lo, b_hi = band_start[lo], band_start[hi - 1] + bands[hi - 1]
            counts = per_band[b_lo:b_hi]
            local, j = _ragged_index(counts)
            band = b_lo + local
            tri = band_tri[band]
            x = left[band] + (j + 0.5) / counts[local] * width[band]
            h, xcp, lp = h_b[band], xc_b[band], l_b[band]
            top = np.minimum(
                np.where(xcp > 0, h * x / xcp, np.inf),
                np.where(lp > xcp, h * (lp - x) / (lp - xcp), np.inf),
            )
            y = (y0[band] + np.minimum(y1[band], top)) / 2
            pts = a[:, tri] + x * ex[:, tri] + y * ey[:, tri]
            yield pts, rest[tri]
