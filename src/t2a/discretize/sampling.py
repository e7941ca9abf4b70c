"""Vectorized surface sampling: points spread over triangles at a given spacing.

Each triangle is split into ``n * n`` congruent sub-triangles, ``n`` the
smallest count that makes every sub-triangle edge at most ``spacing``, and one
sample is taken at each sub-triangle's centroid. Samples therefore lie strictly
inside their triangle (never on an edge or a corner), every point of the
surface is within ``2/3 * spacing`` of a sample, and the density is about the
same whatever the triangulation. Triangles small enough for one sample (the
common case on dense meshes) take a fast path; the others are processed in
groups of equal ``n`` and chunks of bounded size: the Python loop runs over
groups, never over triangles.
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
    corners: np.ndarray, spacing: float, *, chunk_points: int = CHUNK_POINTS
) -> Iterator[tuple[np.ndarray, np.ndarray | None]]:
    """Yield ``(points, owner)`` chunks of samples over the triangles.

    Args:
        corners: (3, 3, m) triangle corners, ``corners[k, c]`` coordinate ``c``
            of corner ``k`` (see `t2a.discretize.convert.Triangles`).
        spacing: the longest sub-triangle edge allowed (same unit as ``corners``).
        chunk_points: bound on the points yielded at once (a single triangle
            that needs more is still yielded whole).

    Yields:
        ``points`` (3, k) float sample coordinates and ``owner`` (k,) int64
        index of the triangle each sample lies on; ``owner`` is None for the
        first chunk when it holds one sample (the centroid) of every triangle
        in order.
    """
    a = corners[0]
    ab = corners[1] - a
    ac = corners[2] - a
    bc = ac - ab
    longest2 = np.maximum(
        np.maximum((ab * ab).sum(axis=0), (ac * ac).sum(axis=0)), (bc * bc).sum(axis=0)
    )
    splits = np.maximum(1, np.ceil(np.sqrt(longest2) / spacing - 1e-9)).astype(np.int64)
    single = splits == 1
    if single.all():
        yield a + (ab + ac) / 3.0, None
        return
    ids = np.flatnonzero(single)
    if len(ids):
        yield a[:, ids] + (ab[:, ids] + ac[:, ids]) / 3.0, ids
    rest = np.flatnonzero(~single)
    order = rest[np.argsort(splits[rest], kind="stable")]
    bounds = np.flatnonzero(np.diff(splits[order])) + 1
    for group in np.split(order, bounds):
        n = int(splits[group[0]])
        uv = barycentric_template(n)
        per_chunk = max(1, chunk_points // len(uv))
        for start in range(0, len(group), per_chunk):
            part = group[start : start + per_chunk]
            pts = (
                a[:, part, None]
                + uv[None, None, :, 0] * ab[:, part, None]
                + uv[None, None, :, 1] * ac[:, part, None]
            )
            yield pts.reshape(3, -1), np.repeat(part, len(uv))
