"""voxelize: occupancy rule, grid placement, parts, islands, budget and bad input."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh

import t2a
from t2a.models import Mesh


def box(extents, centre=(0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    b = trimesh.creation.box(extents=extents)
    b.apply_translation(np.asarray(centre, float))
    return b


@pytest.mark.parametrize(
    ("extents", "pitch", "cells"),
    [
        ((0.3, 0.2, 0.1), 0.1, (3, 2, 1)),
        ((0.4, 0.4, 0.4), 0.1, (4, 4, 4)),
        ((0.5, 0.3, 0.7), 0.1, (5, 3, 7)),
        ((0.6, 0.2, 0.2), 0.05, (12, 4, 4)),
    ],
)
def test_box_of_whole_pitches_becomes_exactly_that_many_cubes(extents, pitch, cells):
    grid = t2a.voxelize(t2a.normalize(box(extents)), pitch)
    assert grid.shape == cells
    assert grid.count == int(np.prod(cells))


def test_grid_rests_on_the_plate_and_is_centred_on_the_origin():
    grid = t2a.voxelize(t2a.normalize(box((0.3, 0.2, 0.2), centre=(5, -3, 7))), 0.1)
    assert grid.origin[2] == pytest.approx(0.05)
    centres = grid.centers()
    assert centres[:, 2].min() == pytest.approx(0.05)
    assert centres[:, :2].mean(axis=0) == pytest.approx([0.0, 0.0], abs=1e-12)
    # odd count: a cell centre on the origin; even count: a cell boundary
    assert np.isclose(centres[:, 0], 0.0).any()
    assert not np.isclose(centres[:, 1], 0.0).any()
