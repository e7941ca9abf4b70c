"""The build size fits the cell: chosen when not asked for, refused fast when asked and too big."""

from __future__ import annotations

import json
import math
import time
import warnings

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.cli.app import main
from t2a.models import Cell, ComponentLibrary
from t2a.pipeline.options import DesignOptions
from t2a.pipeline.scale import fit_cell
from t2a.robot.envelope import FOOTPRINT_MARGIN, cell_envelope


def _table(width: float, depth: float, height: float, *, round_top: bool = False) -> t2a.Mesh:
    """A table in metres, z up: a top 4 cm thick on four legs (or one pedestal if round)."""
    top_z = height - 0.02
    if round_top:
        top = trimesh.creation.cylinder(radius=width / 2, height=0.04, sections=64)
        top.apply_translation([0, 0, top_z])
        legs = [trimesh.creation.cylinder(radius=0.06, height=top_z, sections=24)]
        legs[0].apply_translation([0, 0, top_z / 2])
    else:
        top = trimesh.creation.box([width, depth, 0.04])
        top.apply_translation([0, 0, top_z])
        legs = []
        for sx in (-1, 1):
            for sy in (-1, 1):
                leg = trimesh.creation.box([0.06, 0.06, top_z])
                leg.apply_translation([sx * (width / 2 - 0.03), sy * (depth / 2 - 0.03), top_z / 2])
                legs.append(leg)
    mesh = trimesh.util.concatenate([top, *legs])
    return t2a.Mesh(vertices=mesh.vertices, faces=mesh.faces, up="+z", units="m")


def _corners(grid: t2a.VoxelGrid) -> np.ndarray:
    """Horizontal distance (m) of every cube corner from the plate axis."""
    centres = grid.centers()[:, :2]
    half = grid.pitch / 2
    offsets = np.array([[sx, sy] for sx in (-1, 1) for sy in (-1, 1)]) * half
    pts = (centres[:, None, :] + offsets[None, :, :]).reshape(-1, 2)
    return np.hypot(pts[:, 0], pts[:, 1])


def _fit(mesh: t2a.Mesh, **options):
    return fit_cell(t2a.normalize(mesh), DesignOptions(**options))


def _save(mesh: t2a.Mesh, folder):
    """The mesh written as an OBJ file in ``folder``."""
    path = folder / "table.obj"
    mesh.to_trimesh().export(path)
    return path


def test_the_envelope_of_the_default_cell():
    envelope = cell_envelope(Cell(), ComponentLibrary())
    assert envelope.radius == pytest.approx(Cell().turntable.radius - FOOTPRINT_MARGIN)
    assert 0.8 < envelope.max_height < 1.5  # the UR20 places cubes about a metre up
    start = time.perf_counter()
    assert cell_envelope(Cell(), ComponentLibrary()) is envelope  # cached
    assert time.perf_counter() - start < 0.01


def test_a_short_arm_builds_nothing_and_a_fixed_plate_bounds_a_rectangle():
    assert cell_envelope(Cell(robot="ur3"), ComponentLibrary()).max_height == 0.0
    fixed = cell_envelope(Cell(turntable=None, plate_size=(1.0, 0.6)), ComponentLibrary())
    assert fixed.radius is None
    assert fixed.half_extents == pytest.approx((0.5 - FOOTPRINT_MARGIN, 0.3 - FOOTPRINT_MARGIN))


def test_a_square_metre_table_is_scaled_to_fit_the_turntable():
    mesh, grid, scale = _fit(_table(1.0, 1.0, 0.75))
    radius = Cell().turntable.radius
    assert _corners(grid).max() <= radius - FOOTPRINT_MARGIN + 1e-9
    assert scale.chosen and scale.cubes < 10
    assert f"{scale.cubes} cubes across fits" in scale.reason
    assert "turntable axis" in scale.reason and "10 cubes across would not fit" in scale.reason
    assert mesh.extents.max() == pytest.approx(scale.cubes * 0.1)
    assert scale.size == pytest.approx(tuple(mesh.extents))


def test_a_round_table_keeps_more_cubes_than_a_square_one():
    square = _fit(_table(1.0, 1.0, 0.75)).scale
    round_ = _fit(_table(1.0, 1.0, 0.75, round_top=True)).scale
    assert round_.cubes > square.cubes


def test_an_object_that_fits_keeps_the_default():
    scale = _fit(_table(0.5, 0.4, 1.0)).scale  # a tall narrow stand
    assert scale.cubes == 10 and scale.reason == "10 cubes across (the default) fits the cell"


def test_larger_cubes_keep_the_top_within_reach():
    _, grid, scale = _fit(_table(0.5, 0.4, 1.0), pitch=0.15)  # 10 cubes would stand 1.5 m
    options = DesignOptions(pitch=0.15)
    assert grid.shape[2] * 0.15 <= cell_envelope(options.cell, options.library).max_height
    assert scale.cubes < 10 and "the arm places a cube top-down at most" in scale.reason


@settings(max_examples=15, deadline=None)
@given(
    width=st.floats(0.3, 3.0),
    depth=st.floats(0.3, 3.0),
    height=st.floats(0.3, 3.0),
    pitch=st.sampled_from([0.1, 0.15]),  # 10 cubes of 15 cm stand above the arm's reach
)
def test_the_chosen_size_fits_and_keeps_the_proportions(width, depth, height, pitch):
    mesh, grid, scale = _fit(_table(width, depth, height), pitch=pitch)
    options = DesignOptions(pitch=pitch)
    envelope = cell_envelope(options.cell, options.library)
    assert _corners(grid).max() <= envelope.radius + 1e-9
    assert grid.shape[2] * grid.pitch <= envelope.max_height + 1e-9
    real = np.array([width, depth, height])
    ratio = mesh.extents / real
    assert ratio == pytest.approx(np.full(3, scale.factor), rel=1e-6)  # one uniform factor
    cubes = np.array(grid.shape)
    expected = real * scale.factor / grid.pitch
    assert np.all(np.abs(cubes - expected) <= 1 + 1e-6)  # extents within one cube


def test_a_cell_without_turntable_uses_its_plate():
    cell = Cell(turntable=None, plate_size=(0.6, 1.6))
    _, grid, scale = _fit(_table(1.0, 1.0, 0.75), cell=cell)
    centres = grid.centers()[:, :2]
    assert np.abs(centres[:, 0]).max() + grid.pitch / 2 <= 0.3 - FOOTPRINT_MARGIN + 1e-9
    assert "0.6 m x 1.6 m" in scale.reason


def _no_robot_check(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("the robot check ran")

    monkeypatch.setattr(t2a, "check_plan", refuse)


def test_too_many_cubes_are_refused_fast_with_the_size_that_fits(monkeypatch, tmp_path):
    _no_robot_check(monkeypatch)
    table = _table(1.0, 1.0, 0.75)
    fitting = _fit(table).scale.cubes
    cell_envelope(Cell(), ComponentLibrary())  # measured once per process
    start = time.perf_counter()
    with pytest.raises(t2a.StageError) as info:
        t2a.Design.from_mesh(_save(table, tmp_path), "a table", cubes=12, image_size=64)
    assert time.perf_counter() - start < 1.0
    message = str(info.value)
    assert info.value.stage == "voxelize"
    assert isinstance(info.value.__cause__, t2a.FeasibilityError)
    assert "the turntable's top is 0.6 m in radius" in message
    assert f"at most {fitting} cubes across (--cubes {fitting}" in message
    assert "--height" in message
    assert message.count("\n") == 0


def test_a_height_out_of_reach_is_refused_with_a_height_that_fits(monkeypatch):
    _no_robot_check(monkeypatch)
    table = _table(0.4, 0.4, 0.75)
    with pytest.raises(t2a.FeasibilityError) as info:
        _fit(table, height=2.5)
    message = str(info.value)
    assert "the arm places a cube top-down at most" in message
    height = float(message.split("--height ")[1].split(",")[0].split()[0])
    assert height < 2.5
    assert _fit(table, height=height).scale.reason.endswith("(asked for) fits the cell")


def test_without_the_robot_check_a_size_that_does_not_fit_is_kept_with_one_warning():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _, grid, scale = _fit(_table(1.0, 1.0, 0.75), cubes=12, check_robot=False)
    said = [w for w in caught if issubclass(w.category, t2a.T2AWarning)]
    assert len(said) == 1 and "does not fit the cell" in str(said[0].message)
    assert scale.cubes == 12 and not scale.chosen
    assert grid.shape[0] == 12


def test_the_cli_prints_the_chosen_scale_and_keeps_it_in_the_run(tmp_path, capsys):
    mesh = _save(_table(1.0, 1.0, 0.75), tmp_path)
    out = tmp_path / "run"
    code = main(["run", "a table", "--mesh", str(mesh), "--no-check", "--out", str(out)])
    assert code == 0
    printed = capsys.readouterr().out
    line = next(line for line in printed.splitlines() if line.strip().startswith("scale:"))
    assert "cubes across would not fit" in line and "cubes across fits" in line
    saved = json.loads((out / "design.json").read_text())
    assert saved["scale"]["chosen"] is True
    assert saved["options"]["cubes"] is None
    assert "Scale: " in (out / "report.html").read_text()
    loaded = t2a.Design.load(out)
    assert loaded.scale is not None and loaded.scale.cubes == saved["scale"]["cubes"]
    assert loaded.summary()["scale"] == saved["scale"]


def test_a_run_folder_saved_before_the_scale_was_kept_still_loads(tmp_path):
    design = t2a.Design.from_mesh(
        _save(_table(0.5, 0.4, 0.6), tmp_path), "a table", check_robot=False, image_size=64
    )
    folder = design.save(tmp_path / "old")
    data = json.loads((folder / "design.json").read_text())
    del data["scale"], data["summary"]["scale"]
    data["options"]["cubes"] = 10  # as the old default was written
    (folder / "design.json").write_text(json.dumps(data))
    loaded = t2a.Design.load(folder)
    assert loaded.scale is None and loaded.summary()["scale"] is None
    assert loaded.options.cubes == 10
    assert loaded.grid.count == design.grid.count
    assert math.isfinite(sum(loaded.timings.values()))
