"""Exports: plan.json, CSV, assembly.glb, bill of materials and picture open again."""

from __future__ import annotations

import csv
import io
import json
import struct

import numpy as np
import pytest
import trimesh

import t2a
from assembly_fixtures import assign, chair, faces_of, grid_of, labels_facing
from t2a.assembly import (
    assembly_scene,
    bill_of_materials,
    components_csv,
    export_plan,
    load_plan,
    plan_json,
    render_assembly,
    save_assembly_glb,
    save_plan,
)
from t2a.assembly.components import component_boxes
from t2a.assembly.export import (
    BUILD_TO_GLTF,
    CUBE_COLOR,
    PANEL_COLOR,
    PLAN_FORMAT,
    PLAN_FORMAT_VERSION,
    plan_schema,
)


@pytest.fixture
def plan():
    grid = grid_of(chair())
    faces = faces_of(grid)
    return t2a.plan_assembly(grid, faces, assign(faces, labels_facing(faces, "+z", "-y")))


def test_plan_json_holds_C_T_sources_and_cell_and_reads_back(plan, tmp_path):
    data = json.loads(plan_json(plan))
    assert np.allclose(data["C"], plan.coordinates)
    assert data["T"] == plan.types.tolist() and data["S"] == plan.sources.tolist()
    assert data["cell"]["safe_height"] == plan.cell.safe_height
    path = save_plan(plan, tmp_path / "plan.json")
    assert load_plan(path) == plan
    assert t2a.AssemblyPlan.model_validate_json(path.read_text()) == plan


def test_a_plan_json_whose_lists_disagree_is_refused(plan, tmp_path):
    data = json.loads(plan_json(plan))
    data["T"][0] = 1 - data["T"][0]
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    with pytest.raises(t2a.PlanError, match="T disagrees with the components"):
        load_plan(path)
    with pytest.raises(t2a.PlanError, match="cannot read"):
        load_plan(tmp_path / "missing.json")


def test_plan_json_names_its_format_and_version_first(plan):
    data = json.loads(plan_json(plan))
    assert list(data)[:2] == ["format", "format_version"]
    assert (data["format"], data["format_version"]) == (PLAN_FORMAT, PLAN_FORMAT_VERSION)
    assert (PLAN_FORMAT, PLAN_FORMAT_VERSION) == ("t2a-plan", 1)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"format": "t2a-design"}, r"not a t2a plan: its format is 't2a-design'"),
        ({"format_version": 2}, r"version 2, newer than this t2a reads \(up to version 1\)"),
        ({"format_version": "1"}, r"format_version must be a positive integer"),
        ({"format_version": 0}, r"format_version must be a positive integer"),
    ],
)
def test_load_plan_refuses_another_format_or_a_newer_version(plan, tmp_path, change, message):
    data = {**json.loads(plan_json(plan)), **change}
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    with pytest.raises(t2a.PlanError, match=message) as info:
        load_plan(path)
    assert "\n" not in str(info.value) and str(path) in str(info.value)
    with pytest.raises(ValueError, match=message):  # the model refuses it too
        t2a.AssemblyPlan.model_validate_json(path.read_text())


@pytest.mark.parametrize(
    "drop", [("format", "format_version"), ("format", "format_version", *"CTS")]
)
def test_load_plan_reads_plan_json_written_before_the_format_keys(plan, tmp_path, drop):
    data = json.loads(plan_json(plan))
    for key in drop:
        del data[key]
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data, indent=1))
    assert load_plan(path) == plan


def test_published_plan_schema_is_current_and_validates_plan_json(plan):
    jsonschema = pytest.importorskip("jsonschema")
    from pathlib import Path

    published = Path(__file__).parents[1] / "docs" / "schemas" / "plan.schema.json"
    assert published.exists() and json.loads(published.read_text()) == plan_schema(), (
        "docs/schemas/plan.schema.json is out of date; regenerate it with: python -c "
        '"from t2a.assembly.export import save_plan_schema; '
        "save_plan_schema('docs/schemas/plan.schema.json')\""
    )
    schema = plan_schema()
    validator = jsonschema.Draft202012Validator(schema)
    validator.check_schema(schema)
    data = json.loads(plan_json(plan))
    validator.validate(data)
    for bad in ({"format_version": 2}, {"format": "other"}, {"units": "mm"}):
        assert not validator.is_valid({**data, **bad})
    pose = schema["$defs"]["Component"]["properties"]["pose"]
    assert (pose["minItems"], pose["maxItems"]) == (6, 6) and "rad" in pose["description"]
    assert "metres" in schema["description"] and "newtons" in schema["description"]


def test_csv_has_one_row_per_component_in_build_order(plan):
    rows = list(csv.DictReader(io.StringIO(components_csv(plan))))
    assert len(rows) == len(plan.components)
    assert [int(r["step"]) for r in rows] == list(range(len(rows)))
    for row, c in zip(rows, plan.components):
        assert row["kind"] == c.kind and int(row["t"]) == c.t
        assert np.allclose([float(row[k]) for k in ("x", "y", "z", "rx", "ry", "rz")], c.pose)
        assert row["face"] == (c.face or "")


def test_export_writes_every_file_and_the_glb_reopens_coloured(plan, tmp_path):
    written = export_plan(plan, tmp_path / "run", picture=True)
    assert set(written) == {
        "plan.json",
        "components.csv",
        "assembly.glb",
        "bom.json",
        "assembly.png",
    }
    assert not list((tmp_path / "run").glob(".*tmp"))  # no temporary file left
    scene = trimesh.load(written["assembly.glb"])
    geoms = scene.geometry
    assert {name: len(g.faces) for name, g in geoms.items()} == {"cube": 12, "panel": 12}
    colours = {
        name: tuple(int(v) for v in g.visual.vertex_colors[0][:3]) for name, g in geoms.items()
    }
    assert colours == {"cube": CUBE_COLOR[:3], "panel": PANEL_COLOR[:3]}
    assert written["assembly.png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bill_of_materials_counts_masses_and_area(plan):
    bom = bill_of_materials(plan)
    lib = plan.library
    assert bom.cubes == int((plan.types == 0).sum()) and bom.panels == int(plan.types.sum())
    assert bom.total_mass == pytest.approx(bom.cubes * lib.cube_mass + bom.panels * lib.panel_mass)
    assert bom.panel_area == pytest.approx(bom.panels * lib.panel_size[0] * lib.panel_size[1])
    assert sum(bom.panels_by_label.values()) == bom.panels
    assert set(bom.panels_by_label) == set(plan.labels)
    assert bom.layers == 8 and bom.size[2] == pytest.approx(0.8 + lib.panel_thickness)
    assert "structural cubes" in bom.to_text()


def test_render_assembly_draws_cubes_and_panels(plan):
    from PIL import Image

    png = render_assembly(plan, size=128)
    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    assert image.shape == (128, 128, 3)
    orange = (image[..., 0] > 150) & (image[..., 2] < 120)
    grey = (np.abs(image[..., 0] - image[..., 2]) < 30) & (image[..., 0] < 220)
    assert orange.sum() > 100 and grey.sum() > 100
    assert t2a.render_assembly is render_assembly


# --------------------------------------------------------------------------- assembly.glb
def _glb_nodes(path):
    """The glTF JSON chunk's nodes, in file order."""
    data = path.read_bytes()
    (length,) = struct.unpack("<I", data[12:16])
    return json.loads(data[20 : 20 + length])["nodes"]


def test_assembly_glb_is_y_up_with_one_named_node_per_component_in_build_order(plan, tmp_path):
    path = save_assembly_glb(plan, tmp_path / "assembly.glb")
    scene = trimesh.load(path)
    n = len(plan.components)
    assert len(scene.graph.nodes_geometry) == n
    width = max(4, len(str(n - 1)))
    kinds = {"structural": "cube", "panel": "panel"}
    expected = [f"step_{i:0{width}d}_{kinds[c.kind]}" for i, c in enumerate(plan.components)]
    nodes = _glb_nodes(path)
    assert [node["name"] for node in nodes] == expected  # file order is build order
    assert expected[0] == "step_0000_cube"
    # The structure's height is along +y: the plate (z = 0) at y = 0, the top at y = height.
    mins, maxs, _ = component_boxes(plan)
    lo, hi = scene.bounds
    assert lo[1] == pytest.approx(0.0, abs=1e-6)
    assert hi[1] == pytest.approx(maxs[:, 2].max(), abs=1e-6)
    # x stays x, build y becomes -z (right-handed: a rotation, no mirror).
    assert lo[0] == pytest.approx(mins[:, 0].min(), abs=1e-6)
    assert hi[2] == pytest.approx(-mins[:, 1].min(), abs=1e-6)
    assert np.linalg.det(BUILD_TO_GLTF) == pytest.approx(1.0)
    # Every node's box is the component's box, turned y-up.
    for name, (c_lo, c_hi) in zip(expected, zip(mins, maxs)):
        transform, geom = scene.graph[name]
        corners = trimesh.transform_points(scene.geometry[geom].vertices, transform)
        box = np.sort(np.stack([c_lo, c_hi]) @ BUILD_TO_GLTF.T, axis=0)
        assert np.allclose(corners.min(0), box[0], atol=1e-6)
        assert np.allclose(corners.max(0), box[1], atol=1e-6)
    # extras: voxel for all, face and label for panels
    for node, c in zip(nodes, plan.components):
        assert node["extras"]["voxel"] == list(c.voxel)
        assert node["extras"].get("face") == c.face
        assert node["extras"].get("label") == c.label


def test_assembly_glb_shares_two_meshes_and_stays_compact():
    grid = grid_of(np.ones((12, 12, 6), bool))
    faces = faces_of(grid)
    plan = t2a.plan_assembly(grid, faces, assign(faces, labels_facing(faces, "+z", "+x")))
    n = len(plan.components)
    data = assembly_scene(plan).export(file_type="glb")
    assert len(trimesh.load(io.BytesIO(data), file_type="glb").geometry) == 2
    assert len(data) < 200 * n  # about 150 bytes a component: a node, not a box
