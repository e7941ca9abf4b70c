"""Issue 13, one error contract: every input a person can get wrong ends in one line.

Prompts and feedback texts (undecodable bytes, terminal escapes), cell files,
scale options and the cube budget, and mesh files: each case exits with code 2
and one ``t2a: error:`` line that says what was wrong and what to do, or, for
a mesh that loads but cannot make a solid, warns.
"""

from __future__ import annotations

import contextlib
import importlib
import json
import math
import os
import re
import unicodedata
import warnings

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

import t2a
from t2a._text import clean_text
from t2a.cli import main
from t2a.generators import read_request
from t2a.generators.files import load_mesh, mesh_from_bytes
from t2a.models import Cell
from t2a.models.cell import Gripper, Turntable
from t2a.pipeline.design import _check_prompt
from t2a.pipeline.options import DesignOptions
from t2a.pipeline.scale import fit_mesh
from t2a.reason.requests import parse_request


def one_error(err: str) -> str:
    """The single error line of a failed command (progress and warnings aside)."""
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    other = [ln for ln in lines if not ln.startswith(("t2a: [", "t2a: warning:"))]
    assert len(other) == 1, err
    assert other[0].startswith("t2a: error: ") and lines[-1] == other[0], err
    return other[0]


def run_fails(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 2
    return one_error(capsys.readouterr().err)


# --- 1. prompts and feedback texts --------------------------------------------------


def test_a_prompt_with_an_undecodable_byte_is_refused_with_its_position(tmp_path, capsys):
    out = tmp_path / "run"
    err = run_fails(["run", "a chair \udcff", "--no-check", "--out", str(out)], capsys)
    assert "character 9" in err and "0xff" in err and "UTF-8" in err
    assert not out.exists()
    with pytest.raises(t2a.PromptError, match="character 9"):
        t2a.generate("a chair \udcff")
    with pytest.raises(t2a.PromptError, match="lone surrogate U\\+D800"):
        _check_prompt("a \ud800 chair")


def test_terminal_escapes_in_a_prompt_are_not_read_as_sizes():
    request = read_request("a chair \x1b[31m 2 m tall\x1b[0m")
    assert request.category == "chair" and request.sizes == {"height": 2.0}
    assert _check_prompt("  a chair\x1b[1m\ttall\x07 ") == "a chair tall"
    with pytest.raises(t2a.PromptError, match="empty"):
        _check_prompt("\x1b[31m\x1b[0m")


def test_feedback_text_is_cleaned_and_undecodable_bytes_are_refused(tmp_path, capsys):
    request = parse_request("no panels on the \x1b[1mseat\x1b[0m")
    assert request.edits[0].op == "remove" and request.edits[0].targets[0].part == "seat"
    with pytest.raises(t2a.AssignmentError, match="feedback request is not valid text"):
        parse_request("no panels on the seat \udcff")
    folder = tmp_path / "stool"
    t2a.Design.from_prompt("a stool", check_robot=False, image_size=128).save(folder)
    before = (folder / "design.json").read_bytes()
    err = run_fails(["feedback", str(folder), "only the seat \udcff"], capsys)
    assert "character 15" in err
    assert (folder / "design.json").read_bytes() == before


@settings(max_examples=300, deadline=None)
@given(st.text())
def test_clean_text_leaves_no_control_character(text):
    out = clean_text(text, what="prompt", error=t2a.PromptError)
    assert not any(unicodedata.category(ch) == "Cc" for ch in out)
    assert "\x1b" not in out and "\u202e" not in out
    assert out == out.strip() and "  " not in out
    assert clean_text(out, what="prompt", error=t2a.PromptError) == out


@settings(max_examples=100, deadline=None)
@given(st.text(), st.characters(min_codepoint=0xD800, max_codepoint=0xDFFF), st.text())
def test_clean_text_refuses_any_lone_surrogate(before, surrogate, after):
    with pytest.raises(t2a.PromptError, match=f"character {len(before) + 1}"):
        clean_text(before + surrogate + after, what="prompt", error=t2a.PromptError)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.characters(codec="utf-8") | st.sampled_from("\x1b[]0123m ;")))
def test_the_prompt_reader_raises_only_prompt_errors(text):
    with contextlib.suppress(t2a.PromptError):
        read_request(text)


# --- 2. cell files -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        (b"\xff\xfe{}", "not UTF-8 text \\(byte 0xff at offset 0\\)"),
        (b'{"robot": "ur20",}', "not valid JSON: .* at line 1, column 18"),
        (b"[1, 2]", "must hold one JSON object"),
        (b'{"turntable": {"speed": Infinity}}', "Infinity is not a number a cell can hold"),
        (b'{"turntable": {"speed": 1e999}}', "turntable.speed: input should be a finite"),
        (b'{"robot": "ur99"}', "unknown robot model 'ur99'; known models: .*ur20"),
        (b'{"gripper": {"stroke": NaN}}', "NaN is not a number"),
        (b'{"plate_size": [1.0, -1]}', "plate_size must be two positive lengths"),
        (b'{"home_q": [0, 0, 4.0, 0, 0, 0]}', "home_q joint 3 is 4 rad, outside"),
        (b'{"colour": "red"}', "colour: extra inputs are not permitted"),
    ],
)
def test_a_bad_cell_file_is_one_line_before_any_stage(tmp_path, capsys, content, expected):
    path = tmp_path / "cell.json"
    path.write_bytes(content)
    with pytest.raises(t2a.T2AError, match=expected) as info:
        Cell.from_file(path)
    assert "cell.json" in str(info.value) and "\n" not in str(info.value)
    err = run_fails(["run", "a chair", "--cell", str(path), "--out", str(tmp_path / "r")], capsys)
    assert re.search(expected, err) and "[1/9]" not in err


def test_a_missing_or_folder_cell_file_is_one_line(tmp_path, capsys):
    err = run_fails(["run", "a chair", "--cell", str(tmp_path / "nope.json")], capsys)
    assert "does not exist" in err
    err = run_fails(["run", "a chair", "--cell", str(tmp_path)], capsys)
    assert "is a folder" in err


def test_a_good_cell_file_reads_back_equal(tmp_path):
    cell = Cell(robot="UR-10", turntable=None, s1_count=50)
    path = tmp_path / "cell.json"
    path.write_text(cell.model_dump_json(), encoding="utf-8")
    assert Cell.from_file(path) == cell
    path.write_bytes(b"\xef\xbb\xbf" + cell.model_dump_json().encode())  # a BOM is fine
    assert Cell.from_file(path) == cell


@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan])
@pytest.mark.parametrize(
    "make",
    [
        lambda v: Turntable(speed=v),
        lambda v: Turntable(settle=v),
        lambda v: Gripper(stroke=v),
        lambda v: Gripper(body=(0.1, v)),
        lambda v: Cell(safe_height=v),
        lambda v: Cell(plate_size=(v, 1.0)),
        lambda v: Cell(s0_pose=[0, 0, v, 0, 0, 0]),
        lambda v: Cell(turntable={"radius": v}),
    ],
)
def test_no_cell_number_may_be_infinite_or_nan(make, bad):
    with pytest.raises(ValidationError):
        make(bad)


def test_the_robot_is_checked_when_the_cell_is_made():
    with pytest.raises(ValidationError, match="known models: ur10, ur20, ur3, ur5"):
        Cell(robot="ur99")
    assert Cell(robot="UR20").robot == "UR20"  # the check's own spelling rules


# --- 3. scale options and the cube budget -------------------------------------------


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--pitch", "inf"], "--pitch: input should be a finite number"),
        (["--pitch", "nan"], "--pitch: input should be a finite number"),
        (["--pitch", "-0.1"], "--pitch: input should be greater than 0"),
        (["--height", "inf"], "--height: input should be a finite number"),
        (["--height", "-1"], "--height: input should be greater than 0"),
        (["--cubes", "-3"], "--cubes: input should be greater than or equal to 1"),
        (["--cubes", "0"], "--cubes: input should be greater than or equal to 1"),
    ],
)
def test_non_finite_or_negative_sizes_are_refused_as_options(tmp_path, capsys, argv, expected):
    err = run_fails(["run", "a chair", *argv, "--out", str(tmp_path / "r")], capsys)
    assert expected in err and "[1/9]" not in err


def test_a_tiny_pitch_says_it_is_too_small_and_what_works(tmp_path, capsys):
    err = run_fails(["run", "a chair", "--pitch", "1e-6", "--out", str(tmp_path / "r")], capsys)
    assert "--pitch: the pitch (cube edge) of 1e-06 m is too small" in err
    assert "larger than 0.005 m" in err and "[1/9]" not in err
    assert "panel_thickness must be smaller" not in err
    assert DesignOptions(pitch=0.006).cube_edge == 0.006  # just above the panel works


def test_more_cubes_across_than_the_budget_gives_a_number_that_fits(tmp_path, capsys):
    err = run_fails(["run", "a chair", "--cubes", "100000", "--out", str(tmp_path)], capsys)
    assert "at least 100000 cubes, over the budget of 20000" in err
    assert "any shape fits at 27 cubes across" in err
    assert not re.search(r"\d m\b", err)  # no pitch advice: --cubes sets the size in cubes
    assert 27**3 <= 20000 < 28**3


@pytest.fixture()
def no_grid(monkeypatch):
    """Fail if voxelize gets as far as sampling the surface into a grid."""

    def refuse(*args, **kwargs):
        raise AssertionError("the grid was made")

    module = importlib.import_module("t2a.discretize.voxelize")
    monkeypatch.setattr(module, "surface_cells", refuse)


def test_far_over_the_budget_is_refused_before_the_grid_is_made(no_grid, tmp_path, capsys):
    err = run_fails(
        ["run", "a chair", "--cubes", "500", "--no-check", "--out", str(tmp_path)], capsys
    )
    assert "would become about" in err and "far over the budget of 20000" in err
    assert "--cubes " in err and "--height " in err and "pitch of at least" in err


@pytest.mark.parametrize("prompt", ["a chair", "a bowl", "a box", "a shelf"])
def test_the_budget_advice_fits(prompt):
    raw = t2a.generate(prompt)
    mesh = fit_mesh(raw, pitch=0.1, cubes=300)
    with pytest.raises(t2a.DiscretizationError) as info:
        t2a.voxelize(mesh, 0.1, max_cubes=20000)
    text = str(info.value)
    across = int(re.search(r"--cubes (\d+)", text).group(1))
    height = float(re.search(r"--height ([\d.e+]+)[,;)]", text).group(1))
    pitch = float(re.search(r"--pitch ([\d.e+-]+)\)", text).group(1))
    smaller = fit_mesh(raw, pitch=0.1, cubes=across)
    assert t2a.voxelize(smaller, 0.1, max_cubes=None).count <= 20000
    lower = fit_mesh(raw, pitch=0.1, height=height)
    assert t2a.voxelize(lower, 0.1, max_cubes=None).count <= 20000
    assert t2a.voxelize(mesh, pitch, max_cubes=None).count <= 20000  # same size, larger cubes


def test_just_over_the_budget_is_counted_and_the_advice_fits():
    raw = t2a.generate("a chair")
    mesh = fit_mesh(raw, pitch=0.1, cubes=100)  # about 35000 cubes: counted, not estimated
    with pytest.raises(t2a.DiscretizationError, match=r"the mesh becomes 3\d{4} cubes") as info:
        t2a.voxelize(mesh, 0.1, max_cubes=20000)
    across = int(re.search(r"--cubes (\d+)", str(info.value)).group(1))
    assert 50 < across < 100
    assert t2a.voxelize(fit_mesh(raw, pitch=0.1, cubes=across), 0.1).count <= 20000


def test_an_open_bowl_is_not_refused_for_a_volume_it_does_not_have():
    bowl = trimesh.creation.icosphere(subdivisions=3)
    bowl.update_faces(bowl.triangles_center[:, 2] < 0.3)  # open at the top: not filled
    mesh = t2a.normalize(bowl, height=5.5)  # 81 x 81 x 55 cells: 18 times the budget
    assert t2a.voxelize(mesh, 0.1, max_cubes=None).count > 15000  # a shell, not filled
    grid = t2a.voxelize(mesh, 0.1, max_cubes=20000)
    assert grid.count <= 20000


@pytest.mark.parametrize(
    ("options", "expected"),
    [
        ({"pitch": math.inf}, "pitch must be a positive finite length"),
        ({"pitch": 0.1, "height": math.nan}, "height must be a positive finite length"),
        ({"pitch": 0.1, "cubes": -1}, "cubes must be a whole number from 1"),
        ({"pitch": 0.1, "cubes": 10**400}, "too large to compute"),
        ({"pitch": 0.1, "height": 1e300}, "more than any grid t2a makes"),
        ({"pitch": 1e-300}, "too small to compute with"),
    ],
)
def test_fit_mesh_refuses_sizes_it_cannot_compute(options, expected):
    with pytest.raises(t2a.DiscretizationError, match=expected):
        fit_mesh(t2a.generate("a chair"), **options)


# --- 4. mesh files -----------------------------------------------------------------


def _box_stl() -> bytes:
    return trimesh.creation.box((1, 1, 1)).export(file_type="stl")


@pytest.mark.parametrize(
    ("name", "content", "expected"),
    [
        ("noise.obj", os.urandom(4000), "could not be parsed as OBJ: OBJ is text"),
        ("words.obj", b"hello world\nthis is not a mesh\n", "nothing in it could be parsed"),
        ("half.stl", _box_stl()[:342], "header announces 12 triangles .* truncated or corrupt"),
        ("noise.stl", b"\x01" * 2000, "could not be parsed as STL"),
        ("short.stl", b"hello", "fewer than the 84 of a binary STL's header"),
        ("zero.obj", b"", "is empty \\(0 bytes\\)"),
        ("noise.glb", os.urandom(500), "could not be parsed as GLB"),
    ],
)
def test_an_unparsable_mesh_file_is_named_and_not_called_empty(
    tmp_path, capsys, name, content, expected
):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(t2a.MeshError, match=expected) as info:
        load_mesh(path)
    assert name in str(info.value)
    assert "is empty: it holds no triangles" not in str(info.value)
    err = run_fails(["run", "a thing", "--mesh", str(path), "--out", str(tmp_path / "r")], capsys)
    assert name in err


def test_a_mesh_file_whose_name_is_not_utf8_loads_and_saves(tmp_path):
    path = tmp_path / os.fsdecode(b"box\xff.stl")  # what sys.argv holds for such a name
    path.write_bytes(_box_stl())
    mesh = load_mesh(path)
    assert mesh.source == "box\ufffd.stl" and len(mesh.faces) == 12
    design = t2a.Design.from_mesh(path, "a box", check_robot=False, image_size=128)
    design.save(tmp_path / "run")
    saved = json.loads((tmp_path / "run" / "design.json").read_text(encoding="utf-8"))
    assert saved["options"]["mesh_file"] == "box\ufffd.stl"


def test_downloaded_bytes_get_the_same_checks():
    with pytest.raises(t2a.MeshError, match="the data from meshy could not be parsed as STL"):
        mesh_from_bytes(_box_stl()[:300], "stl", source="meshy")


def test_a_single_triangle_warns_what_to_expect(tmp_path):
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.warns(t2a.T2AWarning, match=r"flat sheet \(1 triangle, no volume") as caught:
        load_mesh(path)
    assert "follow its surface only" in str(caught[0].message)
    few = tmp_path / "two.obj"
    few.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n")
    with pytest.warns(t2a.T2AWarning, match="only 2 triangles, too few to enclose a volume"):
        load_mesh(few)


def test_solid_and_soup_meshes_load_without_a_warning(tmp_path):
    box = tmp_path / "box.stl"
    box.write_bytes(_box_stl())
    soup = trimesh.util.concatenate(
        [trimesh.creation.box((1, 1, 0.1)), trimesh.creation.box((0.1, 0.1, 1))]
    )
    soup.update_faces(np.arange(len(soup.faces)) != 3)  # open, overlapping: still a chair
    path = tmp_path / "soup.obj"
    soup.export(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error", t2a.T2AWarning)
        load_mesh(box)
        load_mesh(path)


def test_the_cli_prints_the_flat_sheet_warning(tmp_path, capsys):
    path = tmp_path / "sheet.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n")
    out = tmp_path / "r"
    code = main(["run", "a table", "--mesh", str(path), "--no-check", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0 and "Traceback" not in err
    assert "t2a: warning: sheet.obj is a flat sheet (2 triangles, no volume" in err
    assert json.loads((out / "design.json").read_text())["prompt"] == "a table"


def test_a_negative_up_axis_is_read_as_the_value_of_up(tmp_path, capsys):
    from t2a.cli.app import _join_signed_axes

    assert _join_signed_axes(["run", "x", "--up", "-y", "--json"]) == [
        "run",
        "x",
        "--up=-y",
        "--json",
    ]
    assert _join_signed_axes(["run", "--", "--up", "-y"]) == ["run", "--", "--up", "-y"]
    mesh = tmp_path / "box.obj"
    trimesh.creation.box(extents=(0.4, 0.8, 0.4)).export(mesh)
    code = main(
        [
            "run",
            "a box",
            "--mesh",
            str(mesh),
            "--up",
            "-y",
            "--no-check",
            "--cubes",
            "4",
            "--out",
            str(tmp_path / "run"),
            "--json",
        ]
    )
    assert code == 0, capsys.readouterr().err
