"""The z-buffer rasterizer and the cameras, against brute force."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.render.camera import VIEWS, fit_camera, view_direction
from t2a.render.raster import rasterize


def brute_force(xy: np.ndarray, depth: np.ndarray, w: int, h: int) -> np.ndarray:
    """Nearest polygon whose interior holds each pixel centre (constant-depth polygons)."""
    ids = np.full((h, w), -1)
    best = np.full((h, w), -np.inf)
    yy, xx = np.mgrid[0:h, 0:w] + 0.5
    for i, (poly, z) in enumerate(zip(xy, depth)):
        area = 0.5 * np.sum(
            poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1]
        )
        sign = 1.0 if area > 0 else -1.0
        inside = np.ones((h, w), dtype=bool)
        for a, b in zip(poly, np.roll(poly, -1, axis=0)):
            cross = (b[0] - a[0]) * (yy - a[1]) - (b[1] - a[1]) * (xx - a[0])
            inside &= sign * cross > 0
        nearer = inside & (z[0] > best)
        ids[nearer] = i
        best[nearer] = z[0]
    return ids


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(1, 25),
    k=st.sampled_from([3, 4]),
    size=st.integers(8, 48),
)
def test_rasterizer_matches_brute_force(seed, n, k, size):
    rng = np.random.default_rng(seed)
    centre = rng.uniform(-4, size + 4, (n, 1, 2))
    radius = rng.uniform(0.5, size / 2, (n, 1, 1))
    # Corners in angular order on a circle: always a convex polygon.
    angle = np.sort(rng.uniform(0, 2 * np.pi, (n, k)), axis=1)[:, :, None]
    xy = centre + radius * np.concatenate([np.cos(angle), np.sin(angle)], axis=2)
    depth = np.repeat(rng.permutation(n)[:, None].astype(float), k, axis=1)
    got = rasterize(xy, depth, size, size).ids
    want = brute_force(xy, depth, size, size)
    # Pixel centres exactly on an edge (where the two tests may differ) are
    # measure-zero for random input.
    assert (got != want).sum() <= 1


def test_rasterizer_depth_is_the_plane_depth_at_pixel_centres():
    xy = np.array([[[0.0, 0.0], [16.0, 0.0], [16.0, 16.0], [0.0, 16.0]]])
    depth = np.array([[0.0, 16.0, 16.0, 0.0]])  # depth = x
    buf = rasterize(xy, depth, 16, 16)
    assert (buf.ids == 0).all()
    assert np.allclose(buf.depth, np.arange(16)[None, :] + 0.5)


def test_rasterizer_nearest_wins_whatever_the_order():
    square = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])
    xy = np.stack([square, square + 2.0])
    for near in (0, 1):
        depth = np.zeros((2, 4))
        depth[near] = 1.0
        ids = rasterize(xy, depth, 12, 12).ids
        assert ids[5, 5] == near
        assert ids[1, 1] == 0 and ids[11, 11] == 1


def test_rasterizer_rejects_bad_arrays():
    with pytest.raises(t2a.RenderError, match="n, k, 2"):
        rasterize(np.zeros((2, 2, 2)), np.zeros((2, 2)), 8, 8)
    with pytest.raises(t2a.RenderError, match="finite"):
        rasterize(np.full((1, 3, 2), np.nan), np.zeros((1, 3)), 8, 8)


def test_named_views_point_where_their_names_say():
    assert np.allclose(view_direction("front-left-above"), np.array([-1, -1, 1]) / np.sqrt(3))
    assert np.allclose(view_direction("isometric"), view_direction("front-right-above"))
    assert np.allclose(view_direction((0, 0, 5)), [0, 0, 1])
    assert {"top", "front", "back-right-below"} <= set(VIEWS)
    with pytest.raises(t2a.RenderError, match="unknown view"):
        view_direction("upside")
    with pytest.raises(t2a.RenderError, match="zero"):
        view_direction((0, 0, 0))


@settings(max_examples=30, deadline=None)
@given(
    d=st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1),
    size=st.integers(16, 512),
)
def test_fitted_cameras_keep_z_up_and_every_point_in_the_picture(d, size):
    pts = np.random.default_rng(0).uniform(-1, 2, (50, 3))
    cam = fit_camera(d, pts, size)
    xy, _ = cam.project(pts)
    assert (xy >= 0).all() and (xy <= size).all()
    assert abs(float(cam.right @ cam.direction)) < 1e-9
    assert abs(float(cam.up @ cam.direction)) < 1e-9
    if abs(cam.direction[2]) < 0.99:
        assert cam.up[2] > 0 and abs(cam.right[2]) < 1e-9


def test_small_batches_give_the_same_buffer():
    rng = np.random.default_rng(5)
    centre = rng.uniform(0, 64, (30, 1, 2))
    angle = np.sort(rng.uniform(0, 2 * np.pi, (30, 4)), axis=1)[:, :, None]
    xy = centre + 20 * np.concatenate([np.cos(angle), np.sin(angle)], axis=2)
    depth = rng.uniform(0, 1, (30, 1)) + 0.01 * xy[..., 0]
    a = rasterize(xy, depth, 64, 64)
    b = rasterize(xy, depth, 64, 64, chunk=7)
    assert (a.ids == b.ids).all()
    assert np.array_equal(a.depth, b.depth)
