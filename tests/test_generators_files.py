"""Loading mesh files: every format, scenes with transforms, names, up axis, units, errors."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import t2a
from t2a.generators.files import SUPPORTED_FORMATS, load_mesh


def _two_bodies() -> trimesh.Scene:
    seat = trimesh.creation.box((0.4, 0.4, 0.05))
    leg = trimesh.creation.cylinder(0.02, 0.4)
    scene = trimesh.Scene()
    scene.add_geometry(seat, node_name="Seat_01", geom_name="seat_mesh")
    scene.add_geometry(
        leg,
        node_name="Leg.001",
        geom_name="leg_mesh",
        transform=trimesh.transformations.translation_matrix((0.0, 0.0, -0.3)),
    )
    return scene


@pytest.mark.parametrize("ext", sorted(SUPPORTED_FORMATS))
def test_every_format_loads(tmp_path, ext):
    scene = _two_bodies()
    path = tmp_path / f"thing{ext}"
    if ext in (".stl", ".ply", ".off"):
        scene.to_mesh().export(path)  # single-body formats: flattened first
    else:
        scene.export(path)
    mesh = load_mesh(path)
    assert len(mesh.faces) == sum(len(g.faces) for g in scene.geometry.values())
    np.testing.assert_allclose(mesh.bounds, scene.bounds, atol=1e-6)
    assert mesh.source == path.name
    assert mesh.part_names == () and mesh.face_part is None  # never guessed from names
    assert mesh.face_group is not None and len(mesh.face_group) == len(mesh.faces)
    assert mesh.up == ("+y" if ext in (".glb", ".gltf") else "+z")
    assert mesh.units == "m"


@pytest.mark.parametrize("ext", [".glb", ".gltf", ".obj"])
def test_scene_nodes_keep_their_names_and_transforms(tmp_path, ext):
    path = tmp_path / f"scene{ext}"
    _two_bodies().export(path)
    mesh = load_mesh(path)
    assert len(mesh.group_names) == 2
    if ext != ".obj":  # OBJ has no node names: trimesh writes the geometry names
        assert set(mesh.group_names) == {"Seat_01", "Leg.001"}
    leg = next(i for i, n in enumerate(mesh.group_names) if "eg" in n)
    leg_z = mesh.vertices[np.unique(mesh.faces[mesh.face_group == leg])][:, 2]
    assert leg_z.min() == pytest.approx(-0.5) and leg_z.max() == pytest.approx(-0.1)


def test_parts_map_groups_explicitly(tmp_path):
    path = tmp_path / "chair.glb"
    _two_bodies().export(path)
    mesh = load_mesh(path, parts={"Seat_*": "seat", "Leg*": "leg"})
    assert mesh.part_names == ("seat", "leg")
    names = mesh.face_part_names
    seat = mesh.group_names.index("Seat_01")
    assert {names[i] for i in np.flatnonzero(mesh.face_group == seat)} == {"seat"}
    with pytest.raises(t2a.MeshError, match=r"no group of that name.*Seat_01"):
        load_mesh(path, parts={"Backrest": "backrest"})


def test_up_and_units_recorded_when_told(tmp_path):
    path = tmp_path / "part.stl"
    trimesh.creation.box((10.0, 20.0, 30.0)).export(path)
    mesh = load_mesh(path, up="y", units="millimetres")
    assert (mesh.up, mesh.units) == ("+y", "mm")
    np.testing.assert_allclose(mesh.extents, [10, 20, 30])  # not scaled by the loader
    with pytest.raises(t2a.MeshError, match="up must be one of"):
        load_mesh(path, up="sideways")
    with pytest.raises(t2a.MeshError, match="units must be one of"):
        load_mesh(path, units="parsecs")


def test_a_y_up_obj_comes_out_upright_after_normalize(tmp_path):
    # a tall thin post modelled y-up: 0.2 x 1.0 x 0.1 (x, y=up, z)
    post = trimesh.creation.box((0.2, 1.0, 0.1))
    path = tmp_path / "post_yup.obj"
    post.export(path)
    mesh = load_mesh(path, up="+y")
    assert mesh.up == "+y"
    upright = t2a.normalize(mesh)
    np.testing.assert_allclose(sorted(upright.extents), sorted([0.2, 1.0, 0.1]), atol=1e-9)
    assert upright.extents[2] == pytest.approx(1.0)
    assert upright.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)


def test_a_glb_from_a_y_up_tool_comes_out_upright(tmp_path):
    # glTF is y-up by specification: a 1 m tall post along +y
    path = tmp_path / "post.glb"
    trimesh.creation.box((0.2, 1.0, 0.1)).export(path)
    upright = t2a.normalize(load_mesh(path))
    assert upright.extents[2] == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("name", "faces", "extents"),
    [
        ("open_box_bin.stl", 108, (0.2, 0.2, 0.06)),
        ("cube_bookcase.obj", 418, (1.75, 0.45, 2.56)),
        ("oval_coffee_table.obj", 15736, (1.20, 0.80, 0.30)),
    ],
)
def test_real_meshes(shared_meshes, name, faces, extents):
    mesh = load_mesh(shared_meshes / name)
    assert len(mesh.faces) == faces
    np.testing.assert_allclose(mesh.extents, extents, atol=0.01)
    assert mesh.up == "+z" and mesh.units == "m"
    assert mesh.group_names and mesh.part_names == ()


def test_real_obj_group_names_are_kept_as_found(shared_meshes):
    mesh = load_mesh(shared_meshes / "cube_bookcase.obj")
    assert mesh.group_names == ("Chocofur_Interior_Scene_11.113_Chocofur_Interior_Scene_11.011",)


def test_file_generator_through_generate(tmp_path):
    path = tmp_path / "bin.ply"
    trimesh.creation.annulus(0.1, 0.15, 0.3).export(path)
    mesh = t2a.generate("my bin", generator="file", path=str(path), units="cm")
    assert mesh.units == "cm" and mesh.source == "bin.ply"
    with pytest.raises(t2a.MeshError, match="path="):
        t2a.generate("my bin", generator="file")
    with pytest.raises(t2a.T2AError, match="its options: path, up, units, parts"):
        t2a.generate("my bin", generator="file", path=str(path), colour="red")


def test_missing_file(tmp_path):
    with pytest.raises(t2a.MeshError, match="no mesh file at"):
        load_mesh(tmp_path / "nope.obj")
    with pytest.raises(t2a.MeshError, match="is a folder"):
        load_mesh(tmp_path)


def test_unknown_extension_lists_supported(tmp_path):
    path = tmp_path / "model.fbx"
    path.write_bytes(b"Kaydara FBX Binary")
    with pytest.raises(t2a.MeshError) as info:
        load_mesh(path)
    for ext in SUPPORTED_FORMATS:
        assert ext in str(info.value)


def test_empty_and_garbage_files(tmp_path):
    empty = tmp_path / "empty.obj"
    empty.write_text("# nothing here\n")
    with pytest.raises(t2a.MeshError, match="no triangles"):
        load_mesh(empty)
    garbage = tmp_path / "garbage.glb"
    garbage.write_bytes(b"\x00\x01 this is not a mesh" * 10)
    with pytest.raises(t2a.MeshError, match="could not be parsed as GLB"):
        load_mesh(garbage)
    points = tmp_path / "points.ply"
    trimesh.PointCloud(np.random.default_rng(0).random((20, 3))).export(points)
    with pytest.raises(t2a.MeshError, match="no triangles"):
        load_mesh(points)


def test_nan_coordinates_are_refused(tmp_path):
    path = tmp_path / "nan.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")
    with pytest.raises(t2a.MeshError, match="NaN"):
        load_mesh(path)


def test_open_and_multi_body_meshes_are_accepted(tmp_path):
    sheet = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5], [6, 5, 5], [5, 6, 5]],
                            [[0, 1, 2], [3, 4, 5]])  # fmt: skip
    path = tmp_path / "sheets.obj"
    sheet.export(path)
    with pytest.warns(t2a.T2AWarning, match="only 2 triangles"):  # accepted, with a word
        mesh = load_mesh(path)
    assert len(mesh.faces) == 2
