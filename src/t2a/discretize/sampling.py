"""Vectorized surface sampling: points spread over triangles at a given spacing.

Each triangle is split into ``n * n`` congruent sub-triangles, ``n`` the
smallest count that makes every sub-triangle edge at most ``spacing``, and one
sample is taken at each sub-triangle's centroid. Samples therefore lie strictly
inside their triangle (never on an edge or a corner), every point of the
surface is within ``2/3 * spacing`` of a sample, and the density is about
the same whatever the triangulation. Triangles are processed in groups of equal
``n`` and in chunks of bounded size: the Python loop runs over groups, never
over triangles.
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import lru_cache

import numpy as np

__all__ = ["barycentric_template", "sample_surface"]

#: Upper bound on the number of sample points generated at once.
CHUNK_POINTS = 1 << 20


@lru_cache(maxsize=64)
def barycentric_template(n: int) -> np.ndarray:
    """(n*n, 2) barycentric coordinates (u, v) of the sub-triangle centroids of an n-split."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    up = (i + j) <= n - 1
    down = (i + j) <= n - 2
    uv = np.concatenate(
        [
            np.stack([i[up] + 1 / 3, j[up] + 1 / 3], axis=1),
            np.stack([i[down] + 2 / 3, j[down] + 2 / 3], axis=1),
        ]
    ) / float(n)
    uv.setflags(write=False)
    return uv


def sample_surface(
    tri: np.ndarray, spacing: float, *, chunk_points: int = CHUNK_POINTS
) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Yield ``(points, owner)`` chunks of samples over the triangles.

    Args:
        tri: (m, 3, 3) triangle corners.
        spacing: the longest sub-triangle edge allowed (same unit as ``tri``).
        chunk_points: bound on the points yielded at once (a single triangle
            that needs more is still yielded whole).

    Yields:
        ``points`` (k, 3) float sample positions and ``owner`` (k,) int64 index
        of the triangle each sample lies on.
    """
    a = tri[:, 0]
    ab = tri[:, 1] - a
    ac = tri[:, 2] - a
    longest = np.sqrt(
        np.maximum.reduce(
            [
                np.einsum("ij,ij->i", ab, ab),
                np.einsum("ij,ij->i", ac, ac),
                np.einsum("ij,ij->i", ac - ab, ac - ab),
            ]
        )
    )
    splits = np.maximum(1, np.ceil(longest / spacing - 1e-9)).astype(np.int64)
    order = np.argsort(splits, kind="stable")
    sorted_splits = splits[order]
    bounds = np.flatnonzero(np.diff(sorted_splits)) + 1
    for group in np.split(order, bounds):
        if len(group) == 0:
            continue
        n = int(splits[group[0]])
        uv = barycentric_template(n)
        per_chunk = max(1, chunk_points // len(uv))
        for start in range(0, len(group), per_chunk):
            ids = group[start : start + per_chunk]
            pts = (
                a[ids, None, :]
                + uv[None, :, 0, None] * ab[ids, None, :]
                + uv[None, :, 1, None] * ac[ids, None, :]
            )
            yield pts.reshape(-1, 3), np.repeat(ids, len(uv))
