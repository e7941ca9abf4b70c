"""Core models: validation errors name the field; JSON gives back an equal object."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from pydantic import ValidationError

import t2a
from t2a.models import Component, Exchange


def roundtrip(model):
    text = model.model_dump_json()
    back = type(model).model_validate_json(text)
    assert back == model
    return back


def test_mesh_roundtrip_with_parts():
    rng = np.random.default_rng(0)
    mesh = t2a.Mesh(
        vertices=rng.normal(size=(40, 3)),
        faces=rng.integers(0, 40, size=(30, 3)),
        part_names=("seat", "leg"),
        face_part=rng.integers(-1, 2, size=30),
        up="+y",
        units="cm",
        source="chair.obj",
    )
    back = roundtrip(mesh)
    assert back.vertices.dtype == np.float64 and back.faces.dtype == np.int64
    assert back.face_part_names.count("seat") == int((mesh.face_part == 0).sum())


def test_arrays_are_read_only_copies():
    verts = np.zeros((3, 3))
    mesh = t2a.Mesh(vertices=verts, faces=[[0, 1, 2]])
    verts[0, 0] = 5.0
    assert mesh.vertices[0, 0] == 0.0
    with pytest.raises(ValueError):
        mesh.vertices[0, 0] = 1.0


def test_models_are_frozen_and_forbid_extra_fields():
    mesh = t2a.Mesh(vertices=np.zeros((3, 3)), faces=[[0, 1, 2]])
    with pytest.raises(ValidationError):
        mesh.up = "+y"  # type: ignore[misc]
    with pytest.raises(ValidationError, match="colour"):
        t2a.Mesh(vertices=np.zeros((3, 3)), faces=[[0, 1, 2]], colour="red")


@pytest.mark.parametrize(
    ("vertices", "faces", "field", "words"),
    [
        ([[0, 0, math.nan]], np.zeros((0, 3)), "vertices", "NaN"),
        ([[0, 0, math.inf]], np.zeros((0, 3)), "vertices", "finite"),
        ([[0, 0]], np.zeros((0, 3)), "vertices", "shape"),
        (np.zeros((3, 3)), [[0, 1, 2.5]], "faces", "fractional"),
        (np.zeros((3, 3)), [[0, 1, 3]], "faces", "range"),
    ],
)
def test_bad_mesh_names_the_field(vertices, faces, field, words):
    with pytest.raises(ValidationError) as info:
        t2a.Mesh(vertices=vertices, faces=faces)
    text = str(info.value)
    assert words in text
    if field == "vertices":
        assert "vertices" in text


def test_voxel_grid_roundtrip_compact_and_parts():
    rng = np.random.default_rng(1)
    occ = rng.random((7, 5, 9)) > 0.4
    grid = t2a.VoxelGrid(
        occupancy=occ,
        origin=[-0.3, -0.2, 0.05],
        pitch=0.1,
        part_names=("seat", "leg"),
        voxel_part=np.where(occ, rng.integers(0, 2, occ.shape), -1),
    )
    back = roundtrip(grid)
    assert back.count == int(occ.sum())
    assert back.shape == (7, 5, 9)
    np.testing.assert_allclose(back.centers([[1, 2, 3]]), [[-0.2, 0.0, 0.35]])
    # compact: a big grid does not turn into megabytes of nested lists
    big = t2a.VoxelGrid(occupancy=np.ones((64, 64, 64), bool), origin=[0, 0, 0], pitch=0.1)
    assert len(big.model_dump_json()) < 64**3 / 4


@pytest.mark.parametrize("pitch", [0.0, -0.1, math.nan, math.inf])
def test_voxel_grid_rejects_bad_pitch(pitch):
    with pytest.raises(ValidationError, match="pitch"):
        t2a.VoxelGrid(occupancy=np.ones((1, 1, 1), bool), origin=[0, 0, 0], pitch=pitch)


def test_labeled_faces_roundtrip_and_lookup():
    regions = (
        t2a.FaceRegion(
            label=1,
            direction="+z",
            faces=[[0, 0, 0], [1, 0, 0]],
            plane=0.1,
            area=0.02,
            centroid=[0.05, 0.0, 0.1],
            parts=("seat",),
        ),
        t2a.FaceRegion(
            direction="-z",
            faces=[[0, 0, 0]],
            plane=0.0,
            area=0.01,
            centroid=[0, 0, 0],
            reachable=False,
            reason="downward",
        ),
    )
    faces = t2a.LabeledFaces(regions=regions, pitch=0.1, origin=[0, 0, 0.05], grid_shape=(2, 1, 1))
    back = roundtrip(faces)
    assert back.labels == [1]
    assert back.region(1).parts == ("seat",)
    with pytest.raises(KeyError, match="labels are"):
        back.region(7)


def test_face_region_needs_reason_when_unreachable():
    with pytest.raises(ValidationError, match="reason"):
        t2a.FaceRegion(
            direction="-z",
            faces=[[0, 0, 0]],
            plane=0,
            area=0.01,
            centroid=[0, 0, 0],
            reachable=False,
        )
    with pytest.raises(ValidationError, match="direction"):
        t2a.FaceRegion(
            label=1, direction="up", faces=[[0, 0, 0]], plane=0, area=0.01, centroid=[0, 0, 0]
        )


def test_assignment_roundtrip_keeps_provenance():
    a = t2a.Assignment(
        prompt="make me a chair",
        labels=(6, 4, 4),
        parts=("seat", "backrest"),
        method="vlm",
        provider="gemini",
        model="gemini-2.5-pro",
        exchanges=(
            Exchange(
                task="parts", system="s", user="u", image_sha256=("ab",), reply="Parts = [seat]"
            ),
        ),
    )
    assert a.labels == (4, 6)
    roundtrip(a)
    with pytest.raises(ValidationError, match="labels"):
        t2a.Assignment(prompt="x", labels=(0,), method="rule")


def test_component_library_and_cell_defaults_and_bad_sizes():
    lib = roundtrip(t2a.ComponentLibrary())
    assert lib.cube_edge == pytest.approx(0.10)
    for field in ("cube_edge", "panel_thickness", "cube_mass", "magnet_force"):
        with pytest.raises(ValidationError, match=field):
            t2a.ComponentLibrary(**{field: 0})
    with pytest.raises(ValidationError, match="panel_size"):
        t2a.ComponentLibrary(panel_size=(0.1, -0.1))
    cell = roundtrip(t2a.Cell())
    assert cell.home_q.shape == (6,)
    with pytest.raises(ValidationError, match="base_pose"):
        t2a.Cell(base_pose=[0, 0, 0])
    with pytest.raises(ValidationError, match="stroke"):
        t2a.Gripper(open_width=0.2)


def test_assembly_plan_views_and_roundtrip():
    comps = (
        Component(
            kind="structural",
            t=0,
            s=0,
            pose=[0, 0, 0.05, 0, 0, 0],
            approach=[0, 0, -1],
            voxel=(0, 0, 0),
        ),
        Component(
            kind="panel",
            t=1,
            s=1,
            pose=[0, 0, 0.1025, 0, 0, 0],
            approach=[0, 0, -1],
            voxel=(0, 0, 0),
            face="+z",
            label=1,
        ),
    )
    plan = roundtrip(t2a.AssemblyPlan(components=comps))
    assert plan.coordinates.shape == (2, 6)
    assert plan.types.tolist() == [0, 1]
    assert plan.sources.tolist() == [0, 1]
    with pytest.raises(ValidationError, match="type t"):
        Component(
            kind="panel", t=0, s=1, pose=[0] * 6, approach=[0, 0, -1], voxel=(0, 0, 0), face="+z"
        )


def test_repr_is_readable():
    grid = t2a.VoxelGrid(occupancy=np.ones((10, 10, 10), bool), origin=[0, 0, 0], pitch=0.1)
    assert "array<bool 10x10x10>" in repr(grid)


@settings(max_examples=40, deadline=None)
@given(
    hnp.arrays(
        np.float64,
        hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=6).map(lambda s: (s[0], 3)),
        elements=st.floats(-1e6, 1e6, allow_nan=False),
    )
)
def test_any_finite_vertices_roundtrip(vertices):
    mesh = t2a.Mesh(vertices=vertices, faces=np.zeros((0, 3), int))
    roundtrip(mesh)
