"""Use loads by function: a sitter, a table top, shelf boards, a vessel's contents.

The built-in objects run offline without the robot check; what a user sees is
the load cases of ``design.stability``, their notes and the ``--loads`` flag.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy import ndimage

import t2a
from t2a.assembly.loads import load_vector
from t2a.cli.app import main
from t2a.pipeline.contents import contents_loads, inner_volume
from t2a.pipeline.use_loads import UseLoads, read_loads, use_loads

G = 9.81


def _design(prompt: str, **options) -> t2a.Design:
    return t2a.Design.from_prompt(prompt, check_robot=False, **options)


@pytest.fixture(scope="module")
def chair() -> t2a.Design:
    return _design("make me a chair")


@pytest.fixture(scope="module")
def table() -> t2a.Design:
    return _design("make me a table")


@pytest.fixture(scope="module")
def shelf() -> t2a.Design:
    return _design("make me a bookshelf")


@pytest.fixture(scope="module", params=["make me a bin", "make me a bowl"])
def vessel(request) -> t2a.Design:
    return _design(request.param)


def _case(design: t2a.Design, name: str):
    cases = {c.name: c for c in design.stability.load_cases}
    assert name in cases, f"no case {name!r} in {list(cases)}"
    return cases[name]


def _uses(design: t2a.Design, assignment=None, settings=None):
    return use_loads(
        design.plan, assignment or design.assignment, design.faces, design.grid, settings=settings
    )


# --- the sitter ------------------------------------------------------------------------
def test_chair_sitter_sits_on_exactly_the_seat_panels(chair):
    seat_label = next(
        lab for lab in chair.assignment.labels if chair.faces.region(lab).direction == "+z"
    )
    sitter = _case(chair, "sitter")
    seat = next(load for load in sitter.loads if load.labels)
    assert seat.labels == (seat_label,)
    assert seat.force == (0.0, 0.0, -1000.0)
    # the 1,000 N reach exactly the seat label's panels, in equal shares
    fz = load_vector(chair.plan, [seat], gravity=0.0)[2::6]  # what the connections carry
    panels = [i for i, c in enumerate(chair.plan.components) if c.t == 1 and c.label == seat_label]
    assert set(np.flatnonzero(fz)) == set(panels) and len(panels) > 1
    assert fz.sum() == pytest.approx(1000.0)
    assert np.allclose(fz[panels], 1000.0 / len(panels))


def test_chair_sitter_pushes_the_backrest_top_away_from_the_seat(chair):
    push = next(load for load in _case(chair, "sitter").loads if load.at is not None)
    force, at = np.array(push.force), np.array(push.at)
    assert np.linalg.norm(force) == pytest.approx(250.0) and force[2] == 0.0
    seat = chair.faces.region(next(iter(_case(chair, "sitter").loads)).labels[0])
    assert force[:2] @ (at[:2] - seat.centroid[:2]) > 0  # backwards: away from the seat
    top = chair.grid.centers()[:, 2].max()
    assert at[2] == pytest.approx(top)  # the face centre of the highest row of the back


def test_sitter_forces_are_configurable(chair):
    cases, _ = _uses(chair, settings=UseLoads(seat=700.0, backrest=0.0))
    (sitter,) = cases
    assert [load.force for load in sitter.loads] == [(0.0, 0.0, -700.0)]


# --- the table and the shelf -------------------------------------------------------------
def test_table_top_two_cases_at_the_centre_and_spread(table):
    (top_label,) = table.assignment.labels
    centre = _case(table, "table top, at the centre").loads
    spread = _case(table, "table top, spread").loads
    assert [load.force for load in (*centre, *spread)] == [(0.0, 0.0, -500.0)] * 2
    assert spread[0].labels == (top_label,)
    top = table.faces.region(top_label)
    assert centre[0].at == pytest.approx(tuple(top.centroid))  # on the top, at its centre


def test_shelf_every_board_carries_200_n_on_its_own_panels(shelf):
    case = _case(shelf, "shelf boards, every board loaded")
    assert [load.force for load in case.loads] == [(0.0, 0.0, -200.0)] * len(case.loads)
    labels = [load.labels for load in case.loads]
    assert sorted(lab for group in labels for lab in group) == list(shelf.assignment.labels)
    heights = [shelf.faces.region(group[0]).centroid[2] for group in labels]
    assert len(case.loads) == 4 and heights == sorted(heights)


# --- a vessel's contents -----------------------------------------------------------------
def _holes(occ: np.ndarray) -> np.ndarray:
    """Cells walled in within their layer and standing on cubes or contents (per-layer fill)."""
    out = np.zeros_like(occ)
    for k in range(1, occ.shape[2]):  # the lowest layer stands on the plate: it holds nothing
        hole = ndimage.binary_fill_holes(occ[:, :, k]) & ~occ[:, :, k]
        out[:, :, k] = hole & (occ[:, :, k - 1] | out[:, :, k - 1])
    return out


def test_vessel_contents_weigh_density_times_inner_volume(vessel):
    case = next(c for c in vessel.stability.load_cases if c.name.startswith("contents"))
    volume = _holes(vessel.grid.occupancy).sum() * vessel.grid.pitch**3
    assert volume > 0
    total = np.sum([load.force for load in case.loads], axis=0)
    assert -total[2] == pytest.approx(1000.0 * volume * G, rel=1e-9)
    assert np.abs(total[:2]).max() < 1e-6 * -total[2]  # the wall pressures cancel
    assert any("litres" in note for note in vessel.stability.load_notes)


def test_contents_density_is_configurable_and_floor_only_keeps_the_weight(vessel):
    volume = _holes(vessel.grid.occupancy).sum() * vessel.grid.pitch**3
    for settings in (UseLoads(density=500.0), UseLoads(density=500.0, wall_pressure=False)):
        (case,) = _uses(vessel, settings=settings)[0]
        fz = [load.force[2] for load in case.loads]
        assert -sum(fz) == pytest.approx(500.0 * volume * G, rel=1e-9)
    assert all(load.force[:2] == (0.0, 0.0) for load in case.loads)  # floor only


def _cup(nz: int = 4) -> np.ndarray:
    occ = np.zeros((5, 5, nz), bool)
    occ[:, :, 0] = True
    occ[[0, -1], :, :] = True
    occ[:, [0, -1], :] = True
    return occ


def test_inner_volume_of_a_cup_fills_to_its_lowest_open_top():
    cavity, level = inner_volume(_cup())
    assert cavity.sum() == 27 and np.nanmax(level) == 3.5
    notched = _cup()
    notched[2, 0, 3] = False  # a notch in the rim: the contents spill at its bottom
    cavity, level = inner_volume(notched)
    assert cavity.sum() == 18 and np.nanmax(level) == 2.5
    leaky = _cup()
    leaky[2, 2, 0] = False  # a hole in the floor holds nothing
    assert not inner_volume(leaky)[0].any()


def test_hydrostatic_pressure_on_a_cup_wall_is_rho_g_depth():
    grid = t2a.VoxelGrid(occupancy=_cup(), origin=np.zeros(3), pitch=0.1)
    loads = contents_loads(grid, 1000.0)
    cell = 1000.0 * G * 0.1**3
    floor = [load for load in loads if load.force[2] < 0]
    assert len(floor) == 9 and all(f.force[2] == pytest.approx(-3 * cell) for f in floor)
    wall = [load for load in loads if load.force[0] > 0 and load.at[2] == pytest.approx(0.1)]
    assert len(wall) == 3 and all(w.force[0] == pytest.approx(2.5 * cell) for w in wall)


# --- parts without a use -----------------------------------------------------------------
def test_a_part_with_no_known_use_gets_no_load_and_a_note(chair):
    odd = chair.assignment.model_copy(update={"parts": ("seat", "cup holder", "armrest")})
    cases, notes = _uses(chair, odd)
    assert [c.name for c in cases] == ["sitter"]
    assert any("'cup holder'" in n and "no load" in n for n in notes)
    assert any("'armrest'" in n for n in notes)
    assert not any("backrest" in n for n in _uses(chair)[1])  # it serves the sitter


def test_a_models_part_words_find_the_same_loads(table):
    said = table.assignment.model_copy(update={"parts": ("Tabletop",)})
    assert [c.name for c in _uses(table, said)[0]] == [
        "table top, at the centre",
        "table top, spread",
    ]


def test_loads_move_with_the_plan_on_the_plate(table):
    cases, _ = use_loads(
        table.plan, table.assignment, table.faces, table.grid, placement=(0.2, 0.0, math.pi / 2)
    )
    home = _case(table, "table top, at the centre").loads[0].at
    moved = cases[0].loads[0].at
    assert moved == pytest.approx((0.2 - home[1], home[0], home[2]))


# --- Design and the command line ----------------------------------------------------------
def test_design_runs_the_use_loads_by_default(chair):
    assert chair.options.loads == "use"
    summary = chair.summary()
    assert summary["load_cases"] == {"sitter": chair.stability.load_cases[0].stable}
    assert summary["holds_loads"] == chair.stability.holds_loads


def test_design_takes_loads_as_values_or_none():
    load = t2a.Load(force=(0.0, 0.0, -100.0), at=(0.0, 0.0, 0.5), name="a pot")
    given = _design("make me a table", loads=[load])
    assert [(c.name, c.loads) for c in given.stability.load_cases] == [("loads", (load,))]
    none = _design("make me a table", loads="none")
    assert none.stability.load_cases == () and "none" in none.stability.load_notes[0]


def test_cli_loads_none_checks_gravity_only(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "make me a chair", "--no-check", "--loads", "none", "--out", str(out)]) == 0
    saved = json.loads((out / "design.json").read_text(encoding="utf-8"))
    assert saved["stability"]["load_cases"] == []
    assert "load case:" not in capsys.readouterr().out


def test_cli_prints_each_load_case_of_a_loads_file(tmp_path, capsys):
    file = tmp_path / "loads.json"
    case = {"name": "vase on top", "loads": [{"force": [0, 0, -50], "at": [0, 0, 0.5]}]}
    file.write_text(json.dumps({"cases": [case]}), encoding="utf-8")
    out = tmp_path / "run"
    assert (
        main(["run", "make me a table", "--no-check", "--loads", str(file), "--out", str(out)]) == 0
    )
    lines = [line for line in capsys.readouterr().out.splitlines() if "load case:" in line]
    assert len(lines) == 1 and "vase on top (withstands" in lines[0]
    assert t2a.Design.load(out).options.loads == read_loads(file)


@pytest.mark.parametrize(
    ("text", "said"),
    [
        ("[{", "is not JSON"),
        ('[{"force": [0, 0, -5]}]', "give a load either a point"),
        ('{"loads": 3}', "give a list of loads"),
    ],
)
def test_cli_bad_loads_file_exits_2_and_writes_no_folder(tmp_path, capsys, text, said):
    file = tmp_path / "bad.json"
    file.write_text(text, encoding="utf-8")
    out = tmp_path / "run"
    assert (
        main(["run", "make me a chair", "--no-check", "--loads", str(file), "--out", str(out)]) == 2
    )
    err = capsys.readouterr().err
    assert str(file) in err and said in err
    assert not out.exists()


def test_cli_missing_loads_file_is_named(tmp_path, capsys):
    out = tmp_path / "run"
    missing = tmp_path / "nope.json"
    assert main(["run", "make me a chair", "--loads", str(missing), "--out", str(out)]) == 2
    assert f"cannot read the loads file {missing}" in capsys.readouterr().err
    assert not out.exists()


def test_points_of_use_loads_lie_on_faces_of_the_structure(vessel):
    """Every point load sits on a cube face (its centre), where the structure can take it."""
    case = next(c for c in vessel.stability.load_cases if c.name.startswith("contents"))
    grid = vessel.grid
    for load in case.loads[:50]:
        e = np.array(load.force) / np.linalg.norm(load.force)
        cell = np.rint((np.array(load.at) - grid.origin) / grid.pitch + 0.5 * e).astype(int)
        assert np.abs(e).max() == pytest.approx(1.0)  # along an axis: a face's normal
        assert grid.occupancy[tuple(cell)]  # the cube the contents press on
        assert not grid.occupancy[tuple(cell - e.astype(int))]  # from the contents' side
