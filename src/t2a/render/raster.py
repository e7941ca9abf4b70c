"""A vectorized z-buffer rasterizer for convex polygons (triangles, quads).

Every polygon is cut into pixel rows; each row's covered run of pixel
centres comes from the polygon's edge equations, its depths from the
polygon's depth plane, all in whole numpy arrays; the nearest fragment per
pixel wins through one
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
        planes: (n, 3) depth plane ``(a, b, c)`` of each input polygon, depth
            ``a x + b y + c`` at pixel position (x, y); NaN for polygons not drawn.
    """

    ids: np.ndarray
    planes: np.ndarray

    @property
    def covered(self) -> np.ndarray:
        """(height, width) bool: True where some polygon is visible."""
        return self.ids >= 0

    def depth_at(self, flat: np.ndarray) -> np.ndarray:
        """Depth (larger nearer) at pixel centres given by flat index ``row * width + col``;
        -inf on background."""
        flat = np.asarray(flat, dtype=np.int64)
        width = self.ids.shape[1]
        poly = self.ids.reshape(-1)[flat]
        row, col = np.divmod(flat, width)
        p = self.planes[np.maximum(poly, 0)]
        z = p[:, 0] * (col + 0.5) + p[:, 1] * (row + 0.5) + p[:, 2]
        return np.where(poly >= 0, z, -np.inf)

    @property
    def depth(self) -> np.ndarray:
        """(height, width) float64 depth of the visible polygon at each pixel centre
        (larger nearer the viewer), -inf for background."""
        return self.depth_at(np.arange(self.ids.size)).reshape(self.ids.shape)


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
    planes = np.full((len(xy), 3), np.nan)
    n = len(xy)
    if n == 0:
        return Buffers(ids, planes)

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
        return Buffers(ids, planes)

    xy, depth = xy[keep], depth[keep]
    A, B, C = _edges(xy)
    zmin, zmax = float(depth.min()), float(depth.max())
    id_bits = max(1, int(n + 1).bit_length())
    levels = float((1 << (62 - id_bits)) - 1)
    polys = _Polys(
        A=A,
        B=B,
        C=C,
        pa=pa[keep],
        pb=pb[keep],
        pc=pc[keep],
        x0=x0[keep],
        y0=y0[keep],
        x1=x1[keep],
        y1=y1[keep],
        tag=(keep + 1).astype(np.int64),
        zmin=zmin,
        scale=levels / (zmax - zmin if zmax > zmin else 1.0),
        levels=levels,
        id_bits=id_bits,
        width=width,
        height=height,
    )
    keys = np.zeros(height * width, dtype=np.int64)
    bw, bh = bw[keep], bh[keep]

    # Row spans: each row's covered run of pixels from the edge equations.
    ends = np.cumsum(bw * bh)
    first = 0
    while first < len(ends):
        base = ends[first - 1] if first else 0
        last = max(first + 1, int(np.searchsorted(ends, base + chunk, side="right")))
        _draw_spans(polys, np.arange(first, last), keys, chunk)
        first = last

    # Background keys are 0, so the id field decodes to -1 there.
    ids = ((keys & ((1 << id_bits) - 1)) - 1).astype(np.int32).reshape(height, width)
    planes[keep] = np.stack([polys.pa, polys.pb, polys.pc], axis=1)
    return Buffers(ids, planes)


@dataclass(frozen=True)
class _Polys:
    """Per-polygon rasterization data (index = position among kept polygons)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    pa: np.ndarray
    pb: np.ndarray
    pc: np.ndarray
    x0: np.ndarray
    y0: np.ndarray
    x1: np.ndarray
    y1: np.ndarray
    tag: np.ndarray
    zmin: float
    scale: float
    levels: float
    id_bits: int
    width: int
    height: int


def _draw_spans(polys: _Polys, members: np.ndarray, keys: np.ndarray, chunk: int) -> None:
    """Rasterize polygons row by row: each row's covered span from the edge equations."""
    rows = polys.y1[members] - polys.y0[members] + 1
    poly = np.repeat(members, rows)
    py = polys.y0[poly] + (np.arange(int(rows.sum())) - np.repeat(np.cumsum(rows) - rows, rows))
    cy = py + 0.5
    lo = np.full(len(poly), -np.inf)
    hi = np.full(len(poly), np.inf)
    alive = np.ones(len(poly), dtype=bool)
    for e in range(polys.A.shape[0]):
        a, b, c = polys.A[e, poly], polys.B[e, poly], polys.C[e, poly]
        rest = -EDGE_EPS - b * cy - c  # need a * x >= rest
        flat = np.abs(a) < 1e-12
        alive &= ~flat | (rest <= 0)
        safe = np.where(flat, 1.0, a)
        bound = rest / safe
        lo = np.where(~flat & (a > 0), np.maximum(lo, bound), lo)
        hi = np.where(~flat & (a < 0), np.minimum(hi, bound), hi)
    # Pixel x is covered when lo <= x + 0.5 <= hi.
    start = np.maximum(np.ceil(np.maximum(lo, -1.0) - 0.5), polys.x0[poly])
    stop = np.minimum(np.floor(np.minimum(hi, polys.width + 1.0) - 0.5), polys.x1[poly])
    length = np.where(alive, np.maximum(stop - start + 1, 0), 0).astype(np.int64)
    keep = length > 0
    poly, py, start, length = poly[keep], py[keep], start[keep].astype(np.int64), length[keep]
    # Per row: first pixel, depth there, depth step per pixel, polygon tag.
    step = polys.pa[poly] * polys.scale
    z0 = polys.pa[poly] * (start + 0.5) + polys.pb[poly] * (py + 0.5) + polys.pc[poly] - polys.zmin
    z0 *= polys.scale
    first_pix = py * polys.width + start
    tag = polys.tag[poly]
    # Batches of rows holding about `chunk` fragments (a huge polygon too).
    ends = np.cumsum(length)
    r0 = 0
    while r0 < len(length):
        base = ends[r0 - 1] if r0 else 0
        r1 = max(r0 + 1, int(np.searchsorted(ends, base + chunk, side="right")))
        n = length[r0:r1]
        local = np.arange(int(n.sum()), dtype=np.int64) - np.repeat(np.cumsum(n) - n, n)
        pix = np.repeat(first_pix[r0:r1], n) + local
        z = np.repeat(z0[r0:r1], n) + np.repeat(step[r0:r1], n) * local
        np.clip(z, 0.0, polys.levels, out=z)
        key = (z.astype(np.int64) << polys.id_bits) | np.repeat(tag[r0:r1], n)
        np.maximum.at(keys, pix, key)
        r0 = r1
