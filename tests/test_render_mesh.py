"""Shaded pictures of meshes and boxes, the default renderer backend, real pipelines."""

from __future__ import annotations

import io

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image

import t2a
from t2a.reason.context import AssignContext
from test_render import check_anchors, labeled_faces


def png_image(data: bytes) -> np.ndarray:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def box_mesh(extents=(1.0, 0.6, 0.4), up: str = "+z") -> t2a.Mesh:
    tm = trimesh.creation.box(extents=extents)
    return t2a.Mesh(vertices=tm.vertices, faces=tm.faces, up=up)


def test_render_mesh_is_a_shaded_png_of_the_requested_size():
    img = png_image(t2a.render_mesh(box_mesh(), size=200))
    assert img.shape == (200, 200, 3)
    assert (img == 255).all(axis=-1).mean() > 0.3
    # A box from above shows three faces in three tones, plus outlines.
    inside = img[(img != 255).any(axis=-1)]
    values, counts = np.unique(inside, axis=0, return_counts=True)
    big = values[counts > 0.05 * len(inside)]
    assert len(big) == 3
    assert len({int(v.sum()) for v in big}) == 3


def l_mesh() -> t2a.Mesh:
    a = trimesh.creation.box(extents=(1.0, 0.4, 0.2))
    b = trimesh.creation.box(extents=(0.2, 0.4, 0.8))
    b.apply_translation((-0.4, 0.0, 0.5))
    tm = trimesh.util.concatenate([a, b])
    return t2a.Mesh(vertices=tm.vertices, faces=tm.faces)


def test_render_mesh_is_deterministic_and_follows_the_view():
    mesh = l_mesh()
    a = t2a.render_mesh(mesh, size=128)
    assert a == t2a.render_mesh(mesh, size=128)
    assert a == t2a.render_mesh(mesh, size=128, view="front-right-above")
    assert a != t2a.render_mesh(mesh, size=128, view="back-left-above")
    assert a != t2a.render_mesh(mesh, size=128, view=(0.2, -1.0, 0.5))


def test_render_mesh_turns_the_up_axis_up():
    z_up = box_mesh((1.0, 0.6, 0.4))
    # The same box as loaded from a y-up file: x stays, the file's y is up.
    y_up = t2a.Mesh(vertices=z_up.vertices[:, [0, 2, 1]] * [1, 1, -1], faces=z_up.faces, up="+y")
    assert t2a.render_mesh(z_up, size=96) == t2a.render_mesh(y_up, size=96)


def test_render_mesh_draws_open_inconsistently_wound_meshes(shared_meshes):
    tm = trimesh.load(shared_meshes / "cube_bookcase.obj", force="mesh", process=False)
    mesh = t2a.Mesh(vertices=tm.vertices, faces=tm.faces)
    img = png_image(t2a.render_mesh(mesh, size=256))
    assert (img != 255).any(axis=-1).mean() > 0.15


def test_render_mesh_rejects_empty_meshes():
    empty = t2a.Mesh(vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), dtype=int))
    with pytest.raises(t2a.RenderError, match="no faces"):
        t2a.render_mesh(empty)
    with pytest.raises(t2a.RenderError, match="supersample"):
        t2a.render_mesh(box_mesh(), supersample=9)


def test_render_boxes_draws_each_box_in_its_colour():
    lo = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.1]])
    hi = lo + 0.1
    colors = np.array([[220, 30, 30], [30, 200, 30], [30, 30, 220]], dtype=np.uint8)
    img = png_image(t2a.render_boxes(lo, hi, colors, size=160))
    assert img.shape == (160, 160, 3)
    r, g, b = (img[..., i].astype(int) for i in range(3))
    assert ((r > 2 * g) & (r > 2 * b)).sum() > 200
    assert ((g > 2 * r) & (g > 2 * b)).sum() > 200
    assert ((b > 2 * r) & (b > 2 * g)).sum() > 200
    # Alpha 0 hides the blue box.
    rgba = np.hstack([colors, np.array([[255], [255], [0]], dtype=np.uint8)])
    img2 = png_image(t2a.render_boxes(lo, hi, rgba, size=160))
    r, g, b = (img2[..., i].astype(int) for i in range(3))
    assert ((b > 2 * r) & (b > 2 * g)).sum() == 0


def test_render_boxes_draws_thin_panels_on_cubes():
    lo = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]])
    hi = np.array([[0.1, 0.1, 0.1], [0.1, 0.1, 0.105]])
    colors = np.array([[200, 200, 200], [230, 120, 30]], dtype=np.uint8)
    img = png_image(t2a.render_boxes(lo, hi, colors, size=128, view="top"))
    centre = img[54:74, 54:74].reshape(-1, 3).astype(int)
    assert (centre[:, 0] > centre[:, 2] + 60).mean() > 0.9  # the orange panel covers the top


def test_render_boxes_checks_its_arrays():
    lo = np.zeros((2, 3))
    with pytest.raises(t2a.RenderError, match=r"\(n, 3\)"):
        t2a.render_boxes(lo, np.ones((3, 3)), np.zeros((2, 3), np.uint8))
    with pytest.raises(t2a.RenderError, match="colors"):
        t2a.render_boxes(lo, lo + 1, np.zeros((2, 5), np.uint8))
    with pytest.raises(t2a.RenderError, match="above its maximum"):
        t2a.render_boxes(lo + 1, lo, np.zeros((2, 3), np.uint8))


def test_the_default_renderer_backend_is_registered(fresh_plugins):
    renderer = t2a.get_renderer("default")
    assert isinstance(renderer, t2a.plugins.Renderer)
    faces = labeled_faces(np.ones((2, 2, 2), dtype=bool))
    views = renderer.render_labels(faces, size=96)
    assert isinstance(views, t2a.LabelViews) and len(views.images) == 2
    assert renderer.render_mesh(box_mesh(), size=64) == t2a.render_mesh(box_mesh(), size=64)
    with pytest.raises(t2a.T2AError, match="its options"):
        renderer.render_labels(faces, colour="red")


def test_assign_context_images_come_from_the_default_renderer(fresh_plugins):
    faces = labeled_faces(np.ones((2, 2, 2), dtype=bool))
    ctx = AssignContext(prompt="a cube", faces=faces, mesh=box_mesh())
    images = ctx.images
    assert len(images.labels) == 2
    assert images.label_views.views == ("front-left-above", "back-right-above")
    assert png_image(images.labels[0]).shape == (1024, 1024, 3)
    assert png_image(images.view).shape == (1024, 1024, 3)


def test_render_labels_on_label_faces_of_a_voxelized_mesh():
    mesh = box_mesh((0.4, 0.3, 0.2))
    mesh = t2a.normalize(mesh)
    grid = t2a.voxelize(mesh, 0.1)
    faces = t2a.label_faces(grid)
    views = t2a.render_labels(faces, size=256)
    assert set(faces.labels) == {p.label for row in views.placements for p in row if p.visible}
    assert views.invisible_labels == ()
    check_anchors(faces, views)


def test_render_labels_on_a_real_bookcase(shared_meshes):
    tm = trimesh.load(shared_meshes / "cube_bookcase.obj", force="mesh", process=False)
    mesh = t2a.normalize(t2a.Mesh(vertices=tm.vertices, faces=tm.faces))
    faces = t2a.label_faces(t2a.voxelize(mesh, 0.1))
    views = t2a.render_labels(faces, size=384)
    check_anchors(faces, views)
    shown = {p.label for row in views.placements for p in row if p.visible}
    assert shown | set(views.invisible_labels) == set(faces.labels)
    assert len(shown) > 0.8 * len(faces.labels)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(occ=arrays(bool, st.tuples(*[st.integers(1, 4)] * 3)), size=st.integers(48, 160))
def test_anchors_always_lie_on_their_own_visible_region(occ, size):
    if not occ.any():
        occ[0, 0, 0] = True
    faces = labeled_faces(occ)
    views = t2a.render_labels(faces, size=size)
    check_anchors(faces, views)
    for row in views.placements:
        for p in row:
            if p.text_box is not None and p.placement == "inside":
                x0, y0, x1, y1 = p.text_box
                assert 0 <= x0 < x1 <= size and 0 <= y0 < y1 <= size


def test_touching_box_faces_are_left_out_and_the_picture_stays_whole():
    from t2a.render.scene import shared_faces

    lo = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.1]])
    hi = lo + 0.1
    hidden = shared_faces(lo, hi).reshape(3, 6)
    # +x of box 0 meets -x of box 1; +z of box 0 meets -z of box 2.
    assert hidden.sum() == 4
    assert hidden[0, 0] and hidden[1, 1] and hidden[0, 4] and hidden[2, 5]
    # A flat panel lying on a cube hides nothing of it.
    flat = shared_faces(np.array([[0, 0, 0], [0, 0, 0.1]]), np.array([[0.1] * 3, [0.1, 0.1, 0.1]]))
    assert not flat.any()
    # A solid block of cubes covers the same pixels as one big box.
    idx = np.argwhere(np.ones((4, 4, 4), dtype=bool))
    cubes = png_image(
        t2a.render_boxes(idx * 0.1, idx * 0.1 + 0.1, np.full((64, 3), 180, np.uint8), size=128)
    )
    block = png_image(
        t2a.render_boxes(
            np.zeros((1, 3)), np.full((1, 3), 0.4), np.full((1, 3), 180, np.uint8), size=128
        )
    )
    assert ((cubes != 255).any(axis=-1) == (block != 255).any(axis=-1)).mean() > 0.999
