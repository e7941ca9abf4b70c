"""Part programs: the examples build, the checks name what is wrong, files load clearly."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import t2a
from t2a.errors import GeneratorError
from t2a.generators.part_examples import EXAMPLES
from t2a.generators.part_program import (
    PartProgram,
    build_program,
    check_program,
    load_program,
    part_program_schema,
)

# name -> (part names, (width, depth, height) in metres)
EXPECTED = {
    "chair": (("seat", "leg", "backrest"), (0.45, 0.45, 0.92)),
    "dog house": (("walls", "roof", "door"), (0.9, 1.1, 0.95)),
    "mug": (("wall", "bottom", "handle"), (0.128, 0.092, 0.1)),
}


def _parts_present(mesh: t2a.Mesh) -> int:
    """How many distinct part names the faces carry."""
    return len(set(np.asarray(mesh.face_part).tolist()))


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_examples_pass_the_check_and_build_at_their_size(name: str) -> None:
    names, size = EXPECTED[name]
    assert check_program(EXAMPLES[name]) == []
    mesh = build_program(EXAMPLES[name])
    assert mesh.part_names == names
    assert _parts_present(mesh) == len(names)
    extent = np.ptp(mesh.vertices, axis=0)
    assert extent == pytest.approx(size, abs=0.003)
    assert mesh.vertices[:, 2].min() == pytest.approx(0.0)


def test_solids_are_closed_and_outward() -> None:
    import trimesh

    for program in EXAMPLES.values():
        mesh = build_program(program)
        tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=True)
        for body in tm.split(only_watertight=False):
            assert body.is_watertight and body.is_winding_consistent
            assert body.volume > 0


def test_repetition_makes_copies() -> None:
    program = PartProgram.model_validate(EXAMPLES["chair"])
    legs = program.parts[1].offsets()
    assert len(legs) == 4
    assert sorted({(round(x, 3), round(y, 3)) for x, y, _ in legs}) == [
        (-0.205, -0.205), (-0.205, 0.205), (0.205, -0.205), (0.205, 0.205)
    ]  # fmt: skip
    side = {"kind": "box", "size": [0.02, 0.3, 1.0]}
    board = {"kind": "box", "size": [0.8, 0.3, 0.02]}
    shelves = {
        "parts": [
            {"name": "side", "shape": side, "at": [0, 0, 0.5],
             "repeat": {"grid": [2, 1], "spacing": [0.8, 0]}},
            {"name": "shelf", "shape": board, "at": [0, 0, 0.01],
             "repeat": {"count": 4, "step": [0, 0, 0.3]}},
        ]
    }  # fmt: skip
    assert check_program(shelves) == []
    assert build_program(shelves).vertices[:, 2].max() == pytest.approx(1.0)


def test_floating_part_is_named() -> None:
    chair = copy.deepcopy(EXAMPLES["chair"])
    chair["parts"][2]["at"] = [0, 0.205, 0.8]  # the backrest lifted off the seat
    (problem,) = check_program(chair)
    assert "'backrest' floats apart" in problem and "touches or overlaps" in problem


def test_not_on_the_ground_and_below_it() -> None:
    chair = copy.deepcopy(EXAMPLES["chair"])
    for part in chair["parts"]:
        part["at"][2] += 0.2
    assert check_program(chair) == [
        "The object's lowest point is at z = 0.200 m, not on the ground; move it down by "
        "0.200 m so it stands on z = 0."
    ]
    mug = copy.deepcopy(EXAMPLES["mug"])
    for part in mug["parts"]:
        part["at"][2] -= 0.05
    problems = check_program(mug)
    assert any("'wall' goes down to z = -0.050 m, below the ground" in p for p in problems)


def test_absurd_size_is_refused() -> None:
    mug = copy.deepcopy(EXAMPLES["mug"])
    for part in mug["parts"]:
        part["shape"]["radius"] *= 300
    problems = check_program(mug)
    assert any("more than the 0.75 m a mug can plausibly be" in p for p in problems)
    assert any(
        "1.10 m across, more than the 0.5 m" in p
        for p in check_program(EXAMPLES["dog house"], max_size=0.5)
    )
    assert check_program(EXAMPLES["mug"], max_size=0.3) == []


def test_too_thin_part_and_cell_plate() -> None:
    chair = copy.deepcopy(EXAMPLES["chair"])
    chair["parts"][0]["shape"]["size"][2] = 0.001
    assert any("'seat' is 1.0 mm thin" in p for p in check_program(chair))
    big = t2a.Cell(plate_size=(0.5, 0.5))
    assert any("does not fit the cell's 0.5 x 0.5 m plate" in p for p in
               check_program(EXAMPLES["dog house"], cell=big))  # fmt: skip


def test_schema_problems_are_sentences() -> None:
    (problem,) = check_program({"parts": [{"name": "x", "shape": {"kind": "pyramid"}}]})
    assert problem.startswith("invalid part program: parts.0.shape")
    with pytest.raises(GeneratorError, match="inner_radius"):
        tube = {"kind": "cylinder", "radius": 0.1, "height": 0.1, "inner_radius": 0.2}
        build_program({"parts": [{"name": "t", "shape": tube}]})
    many = {"name": "a", "shape": {"kind": "box", "size": [0.1, 0.1, 0.1]},
            "repeat": {"grid": [30, 30], "spacing": [0.1, 0.1]}}  # fmt: skip
    assert "900 solids, more than 500" in check_program({"parts": [many]})[0]
    schema = part_program_schema()
    assert "parts" in schema["properties"] and "Torus" in schema["$defs"]


def test_bad_files_give_clear_errors(tmp_path) -> None:
    with pytest.raises(GeneratorError, match="no part program at"):
        load_program(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"parts": [')
    with pytest.raises(GeneratorError, match=r"'broken.json' is not JSON: .* line 1"):
        load_program(broken)
    wrong = tmp_path / "wrong.json"
    wrong.write_text(
        json.dumps({"parts": [{"name": "a", "shape": {"kind": "box", "size": [1, 1]}}]})
    )
    with pytest.raises(
        GeneratorError, match=r"part program 'wrong.json'.*parts\.0\.shape\.box\.size"
    ):
        load_program(wrong)


def test_generator_needs_a_program_and_refuses_a_failing_one(tmp_path) -> None:
    with pytest.raises(GeneratorError, match="program=FILE"):
        t2a.generate("a chair", generator="file-parts")
    chair = copy.deepcopy(EXAMPLES["chair"])
    chair["parts"][2]["at"] = [0, 0.205, 0.8]
    path = tmp_path / "chair.json"
    path.write_text(json.dumps(chair))
    with pytest.raises(GeneratorError, match="cannot be built: Part 'backrest' floats"):
        t2a.generate("a chair", generator="file-parts", program=str(path))


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore:the heuristic does not recognise")
def test_design_from_a_hand_written_program(tmp_path) -> None:
    path = tmp_path / "dog_house.json"
    path.write_text(json.dumps(EXAMPLES["dog house"], indent=2))
    design = t2a.Design.from_prompt(
        "a dog house",
        generator="file-parts",
        generator_options={"program": str(path)},
        check_robot=False,
    )
    assert design.mesh.part_names == ("walls", "roof", "door")
    assert any(c.kind == "panel" for c in design.plan.components)


_sizes = st.tuples(*[st.floats(0.05, 0.6) for _ in range(3)])


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(st.tuples(_sizes, st.floats(-0.4, 0.4), st.floats(-0.4, 0.4)), min_size=1, max_size=5)
)
def test_stacked_boxes_pass_and_build(boxes) -> None:
    """Each box rests on the one below (its centre over the lower box's top face)."""
    parts, z, below = [], 0.0, None
    for i, ((sx, sy, sz), fx, fy) in enumerate(boxes):
        x, y = (0.0, 0.0) if below is None else (below[0] + fx * below[2], below[1] + fy * below[3])
        parts.append({"name": f"box{i}", "shape": {"kind": "box", "size": [sx, sy, sz]},
                      "at": [x, y, z + sz / 2]})  # fmt: skip
        below, z = (x, y, sx, sy), z + sz
    program = {"object": "stack", "parts": parts}
    assert check_program(program) == []
    mesh = build_program(program)
    assert np.ptp(mesh.vertices[:, 2]) == pytest.approx(z)
    assert len(mesh.part_names) == len(boxes)


def test_the_documented_example_works(tmp_path, monkeypatch) -> None:
    import re
    from pathlib import Path

    page = (Path(__file__).parents[1] / "docs" / "generators.md").read_text(encoding="utf-8")
    section = page[page.index("## `file-parts`") :]
    chair, _cli, code = re.findall(r"```\w+\n(.*?)```", section, flags=re.S)[:3]
    assert json.loads(chair) == EXAMPLES["chair"]
    monkeypatch.chdir(tmp_path)
    scope: dict[str, object] = {}
    exec(code, scope)
    assert scope["mesh"].part_names == ("wall", "bottom", "handle")  # type: ignore[attr-defined]
