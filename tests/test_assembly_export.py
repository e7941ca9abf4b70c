"""Exports: plan.json, CSV, assembly.glb, bill of materials and picture open again."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest
import trimesh

import t2a
from assembly_fixtures import assign, chair, faces_of, grid_of, labels_facing
from t2a.assembly import (
    bill_of_materials,
    components_csv,
    export_plan,
    load_plan,
    plan_json,
    render_assembly,
    save_plan,
)
from t2a.assembly.export import CUBE_COLOR, PANEL_COLOR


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
    n_cubes = int((plan.types == 0).sum())
    n_panels = int((plan.types == 1).sum())
    assert {name: len(g.faces) for name, g in geoms.items()} == {
        "cubes": 12 * n_cubes,
        "panels": 12 * n_panels,
    }
    colours = {
        name: tuple(int(v) for v in g.visual.vertex_colors[0][:3]) for name, g in geoms.items()
    }
    assert colours == {"cubes": CUBE_COLOR[:3], "panels": PANEL_COLOR[:3]}
    lo = scene.bounds[0]
    assert lo[2] == pytest.approx(0.0, abs=1e-9)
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
