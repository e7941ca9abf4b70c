"""A vectorized z-buffer rasterizer for convex polygons (triangles, quads).

Every polygon is split into the pixels of its screen bounding box, the pixel
centres are tested against the polygon's edges and its depth plane in whole
numpy arrays, and the nearest fragment per pixel wins through one
``np.maximum.at`` over keys that pack the quantized depth above the polygon
id. The result is an exact ID buffer: a pixel shows the polygon nearest to
the viewer at that pixel's centre, nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.errors import RenderError

__all__ = ["Buffers", "rasterize"]

#: Fragments handled per batch; bounds the temporary memory (about 100 bytes each).
CHUNK = 1 << 20

#: Tolerance of the edge test, pixels: edge pixels belong to both neighbours, so
#: adjacent polygons leave no cracks.
EDGE_EPS = 1e-6


@dataclass(frozen=True)
class Buffers:
    """What the rasterizer saw at each pixel.

    Attributes:
        ids: (height, width) int32, index of the visible polygon, -1 for background.
        depth: (height, width) float64 depth of that polygon at the pixel centre
            (larger nearer the viewer), -inf for background.
    """

    ids: np.ndarray
    depth: np.ndarray

    @property
    def covered(self) -> np.ndarray:
        """(height, width) bool: True where some polygon is visible."""
        return self.ids >= 0


def _edges(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Edge functions ``A x + B y + C`` (>= 0 inside) of counter-clockwise polygons.

    Returns arrays of shape (k, n), normalized so that the value is the signed
    distance to the edge in pixels.
    """
    a = xy
    b = np.roll(xy, -1, axis=1)
    ex, ey = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    length = np.hypot(ex, ey)
    length[length == 0] = 1.0
    A = -ey / length
    B = ex / length
    C = -(A * a[..., 0] + B * a[..., 1])
    return A.T.copy(), B.T.copy(), C.T.copy()


def _planes(xy: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Depth planes ``z = a x + b y + c`` through each polygon's first three vertices.

    Returns ``(a, b, c, ok)``; ``ok`` is False for polygons with collinear
    first vertices (degenerate on screen).
    """
    e1 = xy[:, 1] - xy[:, 0]
    e2 = xy[:, 2] - xy[:, 0]
    dz1 = z[:, 1] - z[:, 0]
    dz2 = z[:, 2] - z[:, 0]
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    ok = np.abs(det) > 1e-12
    safe = np.where(ok, det, 1.0)
    a = (dz1 * e2[:, 1] - dz2 * e1[:, 1]) / safe
    b = (e1[:, 0] * dz2 - e2[:, 0] * dz1) / safe
    c = z[:, 0] - a * xy[:, 0, 0] - b * xy[:, 0, 1]
    return a, b, c, ok


def rasterize(
    xy: np.ndarray,
    depth: np.ndarray,
    width: int,
    height: int,
    *,
    chunk: int = CHUNK,
) -> Buffers:
    """Draw convex planar polygons into an ID buffer with exact depth testing.

    Args:
        xy: (n, k, 2) screen vertices in pixels (x right, y down), k >= 3, in
            either winding; each polygon must be convex and planar in depth.
        depth: (n, k) depth of each vertex, larger nearer the viewer.
        width: image width, pixels.
        height: image height, pixels.
        chunk: fragments per batch (memory bound, not a result change).

    Returns:
        The `Buffers`; ``ids`` index the rows of ``xy``. Pixel ``(i, j)`` is
        covered when its centre ``(i + 0.5, j + 0.5)`` lies inside a polygon or
        on its edge; of the polygons covering it, the nearest wins, and on an
        exact tie the one with the larger index.

    Raises:
        RenderError: arrays of the wrong shape or with non-finite values.
    """
    xy = np.asarray(xy, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    if xy.ndim != 3 or xy.shape[1] < 3 or xy.shape[2] != 2 or depth.shape != xy.shape[:2]:
        raise RenderError(
            f"rasterize needs (n, k, 2) vertices and (n, k) depths with k >= 3, "
            f"got {xy.shape} and {depth.shape}"
        )
    if not (np.isfinite(xy).all() and np.isfinite(depth).all()):
        raise RenderError("polygon coordinates must be finite (found NaN or infinity)")
    width, height = int(width), int(height)
    ids = np.full((height, width), -1, dtype=np.int32)
    zbuf = np.full((height, width), -np.inf)
    n = len(xy)
    if n == 0:
        return Buffers(ids, zbuf)

    # Counter-clockwise winding (positive shoelace area) for every polygon.
    x, y = xy[..., 0], xy[..., 1]
    area = 0.5 * (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)
    flip = area < 0
    if flip.any():
        xy = xy.copy()
        depth = depth.copy()
        xy[flip] = xy[flip, ::-1]
        depth[flip] = depth[flip, ::-1]
    pa, pb, pc, ok = _planes(xy, depth)

    # Pixel bounding boxes (pixel j is covered when its centre j + 0.5 is inside).
    lo = np.ceil(xy.min(axis=1) - 0.5 - EDGE_EPS)
    hi = np.floor(xy.max(axis=1) - 0.5 + EDGE_EPS)
    x0 = np.clip(lo[:, 0], 0, width - 1).astype(np.int64)
    x1 = np.clip(hi[:, 0], -1, width - 1).astype(np.int64)
    y0 = np.clip(lo[:, 1], 0, height - 1).astype(np.int64)
    y1 = np.clip(hi[:, 1], -1, height - 1).astype(np.int64)
    bw = np.maximum(x1 - x0 + 1, 0)
    bh = np.maximum(y1 - y0 + 1, 0)
    offscreen = (hi[:, 0] < 0) | (lo[:, 0] > width - 1) | (hi[:, 1] < 0) | (lo[:, 1] > height - 1)
    keep = np.flatnonzero(ok & (np.abs(area) > 1e-12) & ~offscreen & (bw > 0) & (bh > 0))
    if len(keep) == 0:
        return Buffers(ids, zbuf)

    xy, depth = xy[keep], depth[keep]
    pa, pb, pc = pa[keep], pb[keep], pc[keep]
    x0, y0, bw = x0[keep], y0[keep], bw[keep]
    A, B, C = _edges(xy)

    zmin, zmax = float(depth.min()), float(depth.max())
    span = zmax - zmin if zmax > zmin else 1.0
    id_bits = max(1, int(n + 1).bit_length())
    levels = float((1 << (62 - id_bits)) - 1)
    keys = np.zeros(height * width, dtype=np.int64)

    # Polygons with similar boxes share one broadcast grid of pixel offsets.
    cw, ch = _size_class(bw), _size_class(bh[keep])
    order = np.lexsort((cw, ch))
    group_starts = np.flatnonzero(
        np.r_[True, (cw[order][1:] != cw[order][:-1]) | (ch[order][1:] != ch[order][:-1])]
    )
    for g, first in enumerate(group_starts):
        last = group_starts[g + 1] if g + 1 < len(group_starts) else len(order)
        gw, gh = int(cw[order[first]]), int(ch[order[first]])
        step = max(1, chunk // (gw * gh))
        for s0 in range(first, last, step):
            members = order[s0 : min(last, s0 + step)]
            _draw_group(
                members,
                gw,
                gh,
                x0,
                y0,
                A,
                B,
                C,
                pa,
                pb,
                pc,
                keep,
                keys,
                width,
                height,
                zmin,
                span,
                levels,
                id_bits,
            )

    hit = keys > 0
    poly = (keys & ((1 << id_bits) - 1)) - 1
    flat_ids = ids.reshape(-1)
    flat_ids[hit] = poly[hit]
    where = np.flatnonzero(hit)
    p = poly[hit]
    k = np.searchsorted(keep, p)
    row, col = np.divmod(where, width)
    zbuf.reshape(-1)[where] = pa[k] * (col + 0.5) + pb[k] * (row + 0.5) + pc[k]
    return Buffers(ids, zbuf)


def _size_class(n: np.ndarray) -> np.ndarray:
    """Round box sides up to a few classes (exact to 16, then steps of about 12%)."""
    n = np.asarray(n, dtype=np.int64)
    big = n > 16
    out = n.copy()
    if big.any():
        k = np.ceil(np.log(n[big] / 16.0) / np.log(1.125) - 1e-9)
        out[big] = np.maximum(n[big], np.ceil(16.0 * 1.125**k).astype(np.int64))
    return out


def _draw_group(
    members: np.ndarray,
    gw: int,
    gh: int,
    x0: np.ndarray,
    y0: np.ndarray,
    A: np.ndarray,
    B: np.ndarray,
    C: np.ndarray,
    pa: np.ndarray,
    pb: np.ndarray,
    pc: np.ndarray,
    keep: np.ndarray,
    keys: np.ndarray,
    width: int,
    height: int,
    zmin: float,
    span: float,
    levels: float,
    id_bits: int,
) -> None:
    """Test a (m, gh, gw) grid of pixel centres against m polygons; merge into ``keys``."""
    px = x0[members][:, None, None] + np.arange(gw)[None, None, :]
    py = y0[members][:, None, None] + np.arange(gh)[None, :, None]
    cx = px + 0.5
    cy = py + 0.5
    inside = (px < width) & (py < height)
    for e in range(A.shape[0]):
        a = A[e, members][:, None, None]
        b = B[e, members][:, None, None]
        c = C[e, members][:, None, None]
        inside = inside & (a * cx + b * cy + c >= -EDGE_EPS)
    z = pa[members][:, None, None] * cx + pb[members][:, None, None] * cy
    z += pc[members][:, None, None]
    z -= zmin
    z *= levels / span
    np.clip(z, 0.0, levels, out=z)
    key = z.astype(np.int64) << id_bits
    key |= (keep[members] + 1)[:, None, None]
    pix = py * width + px
    np.maximum.at(keys, pix[inside], key[inside])
