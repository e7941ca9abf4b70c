"""normalize: any mesh into the build frame (z up, on z = 0, centred, metres)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from discretize_shapes import box, box_between, with_parts
from t2a.discretize import as_mesh
from t2a.discretize.normalize import UP_ROTATIONS
from t2a.models import Mesh


def tall_along(axis: int, sign: int = 1) -> trimesh.Trimesh:
    """A 0.2 × 0.2 × 1.0 post along ``axis``, with a 0.6-wide foot at its low end."""
    post = [0.2, 0.2, 0.2]
    post[axis] = 1.0
    foot = [0.6, 0.6, 0.6]
    foot[axis] = 0.1
    centre = [0.0, 0.0, 0.0]
    centre[axis] = -0.45 * sign
    return trimesh.util.concatenate([box(post), box(foot, centre)])


def test_a_y_up_gltf_file_comes_out_standing_upright(tmp_path):
    path = tmp_path / "post.glb"
    tall_along(1).export(path)
    loaded = trimesh.load(path, force="mesh")
    assert loaded.extents[1] == pytest.approx(1.0)  # glTF keeps y up on disk
    mesh = as_mesh(loaded).model_copy(update={"up": "+y"})
    upright = t2a.normalize(mesh)
    assert upright.up == "+z"
    assert upright.units == "m"
    assert upright.extents == pytest.approx([0.6, 0.6, 1.0])
    # the foot is at the bottom: the widest slice is near z = 0
    low = upright.vertices[:, 2] < 0.05
    assert np.abs(upright.vertices[low, 0]).max() == pytest.approx(0.3)


@pytest.mark.parametrize("up", list(UP_ROTATIONS))
def test_every_up_axis_turns_to_z_and_keeps_the_foot_down(up):
    axis, sign = "xyz".index(up[1]), 1 if up[0] == "+" else -1
    mesh = as_mesh(tall_along(axis, sign)).model_copy(update={"up": up})
    out = t2a.normalize(mesh)
    assert out.extents == pytest.approx([0.6, 0.6, 1.0])
    foot = out.vertices[np.abs(out.vertices[:, 0]) > 0.25]
    assert foot[:, 2].max() == pytest.approx(0.1)
    # a proper rotation keeps the winding: the closed post keeps a positive volume
    assert out.to_trimesh().volume > 0


def test_the_result_rests_on_z0_and_is_centred_in_x_and_y():
    out = t2a.normalize(box((0.4, 0.2, 0.3), centre=(3.0, -2.0, 5.0)))
    assert out.bounds[0] == pytest.approx([-0.2, -0.1, 0.0])
    assert out.bounds[1] == pytest.approx([0.2, 0.1, 0.3])


def test_units_scale_to_metres_and_the_argument_overrides_the_mesh():
    cm = as_mesh(box((40, 20, 30))).model_copy(update={"units": "cm"})
    assert t2a.normalize(cm).extents == pytest.approx([0.4, 0.2, 0.3])
    assert t2a.normalize(cm, units="mm").extents == pytest.approx([0.04, 0.02, 0.03])


def test_height_scales_uniformly():
    out = t2a.normalize(box((2.0, 1.0, 4.0)), height=0.8)
    assert out.extents == pytest.approx([0.4, 0.2, 0.8])


def test_up_argument_overrides_the_mesh():
    mesh = as_mesh(tall_along(0))
    assert t2a.normalize(mesh, up="+x").extents == pytest.approx([0.6, 0.6, 1.0])


def test_part_names_and_unused_vertices_are_kept_but_stray_vertices_do_not_move_it():
    named = with_parts([("seat", box_between((0, 0, 0), (1, 1, 0.1)))])
    stray = named.model_copy(
        update={"vertices": np.vstack([named.vertices, [[50.0, 50.0, -50.0]]])}
    )
    out = t2a.normalize(stray)
    assert out.part_names == ("seat",)
    assert out.face_part is not None
    assert len(out.vertices) == len(stray.vertices)
    assert out.vertices[out.faces].reshape(-1, 3).min(axis=0) == pytest.approx([-0.5, -0.5, 0])


def test_accepts_a_trimesh_scene():
    scene = trimesh.Scene()
    scene.add_geometry(box((0.2, 0.2, 0.2)), node_name="a")
    scene.add_geometry(box((0.2, 0.2, 0.2), centre=(1, 0, 0)), node_name="b")
    out = t2a.normalize(scene)
    assert out.extents == pytest.approx([1.2, 0.2, 0.2])
    assert set(out.group_names) == {"a", "b"}


def test_bad_input_raises_mesh_errors_that_say_what_to_do():
    with pytest.raises(t2a.MeshError, match="empty"):
        t2a.normalize(Mesh(vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), int)))
    bad = trimesh.Trimesh(
        vertices=[[0, 0, 0], [1, 0, 0], [np.nan, 1, 0]], faces=[[0, 1, 2]], process=False
    )
    with pytest.raises(t2a.MeshError, match="NaN or infinite"):
        t2a.normalize(bad)
    flat = Mesh(vertices=[[0, 0, 0], [1, 0, 0], [2, 0, 0]], faces=[[0, 1, 2]])
    with pytest.raises(t2a.MeshError, match="degenerate"):
        t2a.normalize(flat)
    with pytest.raises(t2a.MeshError, match="height"):
        t2a.normalize(box((1, 1, 1)), height=-1.0)
    sheet = Mesh(vertices=[[0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[[0, 1, 2]])
    with pytest.raises(t2a.MeshError, match="flat"):
        t2a.normalize(sheet, height=1.0)
    with pytest.raises(t2a.MeshError, match="up axis"):
        t2a.normalize(box((1, 1, 1)), up="up")
    with pytest.raises(t2a.MeshError, match=r"expected a t2a\.Mesh"):
        t2a.normalize("chair.obj")


@settings(max_examples=40, deadline=None)
@given(
    up=st.sampled_from(list(UP_ROTATIONS)),
    scale=st.floats(0.01, 100.0),
    shift=st.tuples(*[st.floats(-1e3, 1e3)] * 3),
    extents=st.tuples(*[st.floats(0.05, 3.0)] * 3),
)
def test_normalized_meshes_always_stand_on_the_origin(up, scale, shift, extents):
    mesh = as_mesh(box(np.array(extents) * scale, centre=shift)).model_copy(update={"up": up})
    out = t2a.normalize(mesh, height=1.0)
    lo, hi = out.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9)
    assert hi[2] == pytest.approx(1.0)
    assert (lo[:2] + hi[:2]) / 2 == pytest.approx([0.0, 0.0], abs=1e-9)
