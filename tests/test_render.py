"""Labeled views of voxel faces: visibility, anchors, occlusion, pictures."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

import t2a
from t2a.models import FaceRegion, LabeledFaces
from t2a.models.directions import DIRECTIONS, NORMALS
from t2a.render import label_buffer


def labeled_faces(
    occupancy: np.ndarray, pitch: float = 0.1, origin=(0.0, 0.0, 0.0)
) -> LabeledFaces:
    """Exterior faces of an occupancy grid, one region per 4-connected coplanar set.

    Downward faces are unreachable; every other region gets the next label.
    """
    occ = np.asarray(occupancy, dtype=bool)
    padded = np.pad(occ, 1)
    regions = []
    label = 0
    origin = np.asarray(origin, dtype=float)
    for d, name in enumerate(DIRECTIONS):
        n = NORMALS[d].astype(int)
        neighbour = np.roll(padded, -n, axis=(0, 1, 2))[1:-1, 1:-1, 1:-1]
        exposed = occ & ~neighbour
        axis = d // 2
        for k in range(occ.shape[axis]):
            plane = np.take(exposed, k, axis=axis)
            comps, count = ndimage.label(plane)
            for c in range(1, count + 1):
                uv = np.argwhere(comps == c)
                idx = np.insert(uv, axis, k, axis=1).astype(np.int32)
                centers = origin + pitch * idx + NORMALS[d] * pitch / 2
                reachable = name != "-z"
                if reachable:
                    label += 1
                regions.append(
                    FaceRegion(
                        label=label if reachable else None,
                        direction=name,
                        faces=idx,
                        plane=float(centers[0, axis]),
                        area=pitch * pitch * len(idx),
                        centroid=centers.mean(axis=0),
                        reachable=reachable,
                        reason=None if reachable else "faces down",
                    )
                )
    return LabeledFaces(regions=tuple(regions), pitch=pitch, origin=origin, grid_shape=occ.shape)


def box_faces(shape=(3, 2, 2)) -> LabeledFaces:
    return labeled_faces(np.ones(shape, dtype=bool))


def png_image(data: bytes) -> np.ndarray:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def labels_by_direction(faces: LabeledFaces) -> dict[str, list[int]]:
    out: dict[str, list[int]] = {}
    for r in faces.regions:
        if r.label is not None:
            out.setdefault(r.direction, []).append(r.label)
    return out


def check_anchors(faces: LabeledFaces, views: t2a.LabelViews) -> None:
    """Every visible label's anchor lies on its own region; areas match the buffer."""
    for i, name in enumerate(views.views):
        buf = label_buffer(faces, size=views.size, view=name)
        counts = np.bincount(buf[buf > 0].ravel(), minlength=max(views.labels, default=0) + 1)
        for p in views.placements[i]:
            assert p.area == counts[p.label]
            assert p.visible == (p.area > 0)
            if p.visible:
                x, y = p.anchor
                assert buf[y, x] == p.label
            else:
                assert p.anchor is None and p.text_box is None


def test_a_box_shows_its_top_and_two_sides_in_each_view():
    faces = box_faces()
    by_dir = labels_by_direction(faces)
    assert sorted(by_dir) == ["+x", "+y", "+z", "-x", "-y"]  # the bottom is unlabeled
    views = t2a.render_labels(faces, size=256)
    assert views.views == ("front-left-above", "back-right-above")
    shown = [{p.label for p in row if p.visible} for row in views.placements]
    assert shown[0] == {*by_dir["-x"], *by_dir["-y"], *by_dir["+z"]}
    assert shown[1] == {*by_dir["+x"], *by_dir["+y"], *by_dir["+z"]}
    assert shown[0] | shown[1] == set(faces.labels)
    assert views.invisible_labels == ()
    assert not views.extra
    # Each of the three visible faces gets its number on its own surface.
    for row in views.placements:
        assert all(p.placement == "inside" for p in row if p.visible)
    check_anchors(faces, views)


def test_images_are_png_of_the_requested_size_and_not_blank():
    views = t2a.render_labels(box_faces(), size=200)
    assert len(views.images) == 2
    for data in views.images:
        img = png_image(data)
        assert img.shape == (200, 200, 3)
        assert (img == 255).all(axis=-1).mean() > 0.2  # white background around
        assert (img != 255).any(axis=-1).mean() > 0.2  # and the object itself
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 5


def test_the_same_faces_give_the_same_bytes():
    faces = box_faces((3, 3, 2))
    a = t2a.render_labels(faces, size=160)
    b = t2a.render_labels(faces, size=160)
    assert a.images == b.images
    assert a == b


def _wall_and_cube() -> np.ndarray:
    # A tall wall on the -x side, and a small cube behind it (seen from -x).
    occ = np.zeros((4, 4, 5), dtype=bool)
    occ[0, :, :] = True
    occ[2, 1:3, 0:2] = True
    return occ


def _region_label(faces: LabeledFaces, direction: str, voxel: tuple[int, int, int]) -> int:
    for r in faces.regions:
        if r.direction == direction and any(tuple(f) == voxel for f in r.faces.tolist()):
            assert r.label is not None
            return r.label
    raise AssertionError(f"no {direction} region holds {voxel}")


def test_a_face_hidden_behind_another_is_reported_invisible_there():
    occ = _wall_and_cube()
    faces = labeled_faces(occ)
    hidden = _region_label(faces, "-x", (2, 1, 0))  # faces the wall, looks at the viewer
    views = t2a.render_labels(faces, size=256, extra_view=False)
    assert not views.visible(hidden, "front-left-above")
    assert views.area(hidden, "front-left-above") == 0
    check_anchors(faces, views)

    # Without the wall the same face shows in the same view.
    alone = occ.copy()
    alone[0] = False
    faces2 = labeled_faces(alone)
    label2 = _region_label(faces2, "-x", (2, 1, 0))
    views2 = t2a.render_labels(faces2, size=256, extra_view=False)
    assert views2.visible(label2, "front-left-above")


def _table() -> np.ndarray:
    # A wide slab on one central leg: the leg's sides hide under the slab from above.
    occ = np.zeros((9, 9, 3), dtype=bool)
    occ[:, :, 2] = True
    occ[4, 4, :2] = True
    return occ


def test_labels_hidden_in_both_views_are_reported_and_get_a_third_view():
    faces = labeled_faces(_table())
    leg = {_region_label(faces, d, (4, 4, 0)) for d in ("+x", "-x", "+y", "-y")}
    two = t2a.render_labels(faces, size=256, extra_view=False)
    assert set(two.invisible_labels) == leg
    assert len(two.images) == 2 and not two.extra

    three = t2a.render_labels(faces, size=256)
    assert three.extra and len(three.images) == 3
    assert three.views[:2] == two.views
    assert three.views[2].endswith("-below") or three.views[2] in ("left", "right", "front", "back")
    newly = {lab for lab in leg if three.visible(lab, 2)}
    assert newly
    assert set(three.invisible_labels) == leg - newly
    for lab in three.labels:
        assert (lab in three.invisible_labels) == (three.views_showing(lab) == ())
    check_anchors(faces, three)


def test_unreachable_faces_are_muted_and_unnumbered():
    faces = box_faces()
    bottom = [r for r in faces.regions if r.label is None]
    assert len(bottom) == 1
    views = t2a.render_labels(faces, size=256, views=("front-left-below",), extra_view=False)
    buf = label_buffer(faces, size=256, view="front-left-below")
    img = png_image(views.images[0])
    grey = img[buf == 0]
    assert len(grey) > 500
    # Away from lines and numbers the bottom is one neutral grey.
    values, counts = np.unique(grey, axis=0, return_counts=True)
    r, g, b = values[counts.argmax()].astype(int)
    assert r == g == b and 120 < r < 240
    assert [p.label for p in views.placements[0]] == faces.labels


def test_numbers_never_overlap_on_a_busy_object():
    rng = np.random.default_rng(3)
    occ = np.ones((10, 10, 2), dtype=bool)
    occ[:, :, 1] = rng.random((10, 10)) < 0.5  # a checker of bumps: many small regions
    faces = labeled_faces(occ)
    assert len(faces.labels) > 60
    views = t2a.render_labels(faces, size=384, extra_view=False)
    for row in views.placements:
        boxes = [p.text_box for p in row if p.placement in ("inside", "callout")]
        assert len(boxes) > 20
        for i, a in enumerate(boxes):
            for b in boxes[i + 1 :]:
                overlap = a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]
                assert not overlap, (a, b)
        assert all(p.placement != "omitted" for p in row)
        assert any(p.placement == "callout" for p in row)
    check_anchors(faces, views)


def test_label_views_lookup_errors_name_what_exists():
    views = t2a.render_labels(box_faces(), size=128)
    with pytest.raises(t2a.RenderError, match="labels are"):
        views.placement(99)
    with pytest.raises(t2a.RenderError, match="views are"):
        views.visible(1, "top")


def test_bad_requests_raise_render_errors():
    faces = box_faces()
    with pytest.raises(t2a.RenderError, match="unknown view"):
        t2a.render_labels(faces, views=("sideways",))
    with pytest.raises(t2a.RenderError, match="at least 16"):
        t2a.render_labels(faces, size=8)
    with pytest.raises(t2a.RenderError, match="at least one view"):
        t2a.render_labels(faces, views=())


def test_label_views_round_trip_through_json(tmp_path):
    views = t2a.render_labels(box_faces(), size=96)
    again = t2a.LabelViews.model_validate_json(views.model_dump_json())
    assert again == views
    paths = views.save(tmp_path)
    assert [p.name for p in paths] == ["labels_front-left-above.png", "labels_back-right-above.png"]
    assert paths[0].read_bytes() == views.images[0]


def test_label_views_print_short():
    views = t2a.render_labels(box_faces(), size=96)
    text = repr(views)
    assert "2 PNGs" in text and "5 labels" in text
    assert len(text) < 300


def test_a_view_that_sees_only_backs_is_blank_not_an_error():
    # A single upward face seen from below: nothing faces the viewer.
    top = next(r for r in box_faces((1, 1, 1)).regions if r.direction == "+z")
    faces = LabeledFaces(regions=(top,), pitch=0.1, origin=np.zeros(3), grid_shape=(1, 1, 1))
    views = t2a.render_labels(faces, size=64, views=("bottom",), extra_view=False)
    assert (png_image(views.images[0]) == 255).all()
    assert views.invisible_labels == (top.label,)
    again = t2a.render_labels(faces, size=64, views=("bottom",))
    assert again.extra and again.views[0] == "bottom"
    assert again.visible(top.label, 1) and again.invisible_labels == ()
