"""Geometric descriptors of labeled regions, on hand-made objects."""

from __future__ import annotations

import numpy as np
import pytest

from assign_objects import build, chair, shelf, trash_can
from t2a.errors import AssignmentError
from t2a.models import LabeledFaces
from t2a.reason.descriptors import describe


def _region(faces, part, direction):
    for i, r in enumerate(faces.regions):
        if r.parts == (part,) and r.direction == direction and r.label:
            return i
    raise AssertionError(f"no {direction} region on {part}")


def test_heights_widths_and_orientation_of_a_chair():
    grid, faces = build(chair())
    d = describe(faces, grid)
    assert d.height == pytest.approx(0.9)
    seat = _region(faces, "seat", "+z")
    assert d.z_mid[seat] == pytest.approx(0.45)
    assert d.band[seat] == pytest.approx(0.5)
    assert d.width[seat] == 9  # the seat minus the row the backrest stands on
    back_top = _region(faces, "backrest", "+z")
    assert d.width[back_top] == 1  # a strip one cube wide
    assert d.up[seat] and not d.vertical[seat]


def test_the_inside_of_a_bin_is_enclosed_and_its_walls_face_out():
    grid, faces = build(trash_can())
    d = describe(faces, grid)
    floor = _region(faces, "bottom", "+z")
    assert d.enclosed[floor] == 1.0
    outer = [i for i, r in enumerate(faces.regions) if d.vertical[i] and "bottom" in r.parts]
    inner = [i for i, r in enumerate(faces.regions) if d.vertical[i] and r.parts == ("wall",)]
    assert len(outer) == len(inner) == 4
    assert all(d.outward[i] > 0.5 and d.exposed[i] == 1.0 for i in outer)
    assert all(d.outward[i] < -0.5 and d.exposed[i] == 0.0 for i in inner)


def test_mirror_partners_and_the_radial_profile():
    grid, faces = build(shelf(3))
    d = describe(faces, grid)
    sides = [i for i, r in enumerate(faces.regions) if r.direction in ("+x", "-x") and r.label]
    assert sides and all(d.mirror_x[i] >= 0 for i in sides)
    assert all(faces.regions[d.mirror_x[i]].direction != faces.regions[i].direction for i in sides)
    assert len(d.layer_radius) == grid.shape[2] and np.all(d.layer_radius > 0)


def test_without_a_grid_the_face_voxels_stand_in():
    grid, faces = build(trash_can())
    with_grid, without = describe(faces, grid), describe(faces)
    np.testing.assert_allclose(with_grid.enclosed, without.enclosed)
    np.testing.assert_allclose(with_grid.width, without.width)


def test_no_regions_is_an_error():
    empty = LabeledFaces(regions=(), pitch=0.1, origin=np.zeros(3), grid_shape=(1, 1, 1))
    with pytest.raises(AssignmentError, match="label_faces"):
        describe(empty)
