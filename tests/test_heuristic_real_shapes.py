"""The offline heuristic on real shapes: furniture and containers as polygon soup.

Each object is made the way downloaded meshes are: boxes (or prisms) at their
real sizes in metres, concatenated without merging, written to a file, then
taken through the chain a run uses (load, normalize, 10 cubes across the
largest extent at a 10 cm cube, voxelize, label) to `t2a.assign` with the
heuristic. The assertions are on what a user sees: which faces got panels, by
their height and the way they face; never on part names (a soup has none).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import t2a
from real_shapes import bookcase, box, l_planter, prism_bin, sofa, soup, split_table
from t2a.reason.heuristic.descriptors import describe
from t2a.reason.heuristic.recognize import object_for

PITCH = 0.1
CUBES = 10
SIDEWAYS = {"+x": (1, 0), "-x": (-1, 0), "+y": (0, 1), "-y": (0, -1)}


# --- the chain ---------------------------------------------------------------------------


def _assign(tmp_path: Path, mesh, prompt: str, rotate: float = 0.0):
    """Write ``mesh`` (turned ``rotate`` degrees about z) to a file and assign panels."""
    mesh = mesh.copy()
    if rotate:
        mesh.apply_transform(trimesh.transformations.rotation_matrix(np.radians(rotate), [0, 0, 1]))
    path = tmp_path / "object.stl"
    mesh.export(path)
    real = t2a.normalize(t2a.load_mesh(path), up="+z", units="m")
    height = CUBES * PITCH * float(real.extents[2]) / float(real.extents.max())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(t2a.normalize(real, height=height), PITCH)
        faces = t2a.label_faces(grid)
    a = t2a.assign(prompt, faces, grid=grid, method="heuristic")
    return grid, faces, a


def _chosen(faces, a):
    return [faces.region(label) for label in a.labels]


def _top_of(grid) -> float:
    """Height of the object's highest cube top above its bottom, metres."""
    k = np.argwhere(grid.occupancy)[:, 2]
    return float(grid.pitch * (k.max() - k.min() + 1))


def _z(grid, region) -> float:
    """Height of a region's centroid above the object's bottom, metres."""
    k = np.argwhere(grid.occupancy)[:, 2].min()
    return float(region.centroid[2] - (grid.origin[2] + grid.pitch * (k - 0.5)))


# --- shelves -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("prompt", "rotate"),
    [("a bookcase", 0), ("a shelf for books", 90), ("somewhere to put my books", 0)],
)
def test_every_board_on_both_sides_of_the_divider_gets_panels(tmp_path, prompt, rotate):
    grid, faces, a = _assign(tmp_path, bookcase(), prompt, rotate)
    chosen = _chosen(faces, a)
    assert chosen and all(r.direction == "+z" for r in chosen), a.notes
    # Along the bookcase's width (x unturned, y turned by 90 degrees).
    along = 1 if rotate == 90 else 0
    levels: dict[float, set[bool]] = {}
    for r in chosen:
        levels.setdefault(round(_z(grid, r), 2), set()).add(bool(r.centroid[along] > 0))
    top = _top_of(grid)
    # The floor, three boards and the top: five levels from the bottom to the top.
    assert len(levels) == 5, (levels, a.notes)
    assert max(levels) == pytest.approx(top)
    for z, sides in levels.items():
        if z < top - 0.5 * PITCH:
            assert sides == {True, False}, f"only one side of the divider at {z} m: {a.notes}"
    assert a.parts == ("shelf",)
    assert "5 heights" in a.notes[1] and "side by side" in a.notes[1]


@settings(
    max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(boards=st.integers(1, 3), width=st.sampled_from([0.8, 1.0]), divider=st.booleans())
def test_shelves_get_a_panel_on_every_level_that_holds_things(tmp_path, boards, width, divider):
    grid, faces, a = _assign(tmp_path, bookcase(boards, width, divider), "a shelf")
    d = describe(faces, grid)
    # Every upward face in the voxel model with room above it, two cubes wide or
    # under a board, is a place to put things on.
    levels = {
        round(float(d.z_mid[i]), 2)
        for i in range(d.count)
        if d.up[i] and d.labeled[i] and (d.width[i] >= 2 or d.exposed[i] < 0.5)
    }
    got = {round(_z(grid, r), 2) for r in _chosen(faces, a)}
    assert got == levels and len(levels) >= 2


# --- seating -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("prompt", "rotate"),
    [
        ("a sofa", 0),
        ("a couch", 90),
        ("something to sit on with a back", 0),
        ("a sofa", 30),
    ],
)
def test_a_sofa_gets_its_seat_and_the_front_of_its_back_not_the_top_of_the_back(
    tmp_path, prompt, rotate
):
    grid, faces, a = _assign(tmp_path, sofa(), prompt, rotate)
    top = _top_of(grid)
    chosen = _chosen(faces, a)
    up = [r for r in chosen if r.direction == "+z"]
    side = [r for r in chosen if r.direction != "+z"]
    assert up and side, a.notes
    # The seat: at sitting height (half the height here), well under the back's top.
    assert all(_z(grid, r) <= top - 1.5 * PITCH for r in up), a.notes
    # The backrest: the faces of the back towards the seat, the front (-y unturned).
    turn = np.radians(rotate)
    front = np.array([np.sin(turn), -np.cos(turn)])
    for r in side:
        assert np.dot(SIDEWAYS[r.direction], front) > 0.3, (r.direction, a.notes)
        assert r.centroid[2] > max(u.centroid[2] for u in up)
    assert a.parts == ("seat", "backrest")
    assert "the top of the back" in a.notes[1]


def test_a_backless_bench_still_gets_its_seat(tmp_path):
    bench = soup(
        [box(-0.7, 0.7, 0, 0.4, 0.35, 0.45)]
        + [box(x - 0.04, x + 0.04, y, y + 0.08, 0, 0.35) for x in (-0.6, 0.6) for y in (0.02, 0.3)]
    )
    grid, faces, a = _assign(tmp_path, bench, "a bench")
    (seat,) = _chosen(faces, a)
    assert seat.direction == "+z" and _z(grid, seat) == pytest.approx(_top_of(grid))
    assert "nothing rises behind it" in a.notes[1]
    assert any(note.startswith("backrest not found") for note in a.notes)


# --- tables ------------------------------------------------------------------------------


@pytest.mark.parametrize(("step", "prompt"), [(0.0, "a table"), (0.1, "a desk")])
def test_a_top_made_of_several_pieces_gets_every_piece(tmp_path, step, prompt):
    grid, faces, a = _assign(tmp_path, split_table(step), prompt)
    chosen = _chosen(faces, a)
    assert len(chosen) >= 2 and all(r.direction == "+z" for r in chosen), a.notes
    top = _top_of(grid)
    assert all(_z(grid, r) >= top - 1.5 * PITCH for r in chosen)
    # Both boards, one each side of the gap.
    assert {bool(r.centroid[0] > 0) for r in chosen} == {True, False}
    # Every upward face open to the sky near the top is covered.
    d = describe(faces, grid)
    high = [
        i
        for i in range(d.count)
        if d.up[i] and d.labeled[i] and d.exposed[i] >= 0.5 and d.z_mid[i] >= top - 1.25 * PITCH
    ]
    assert sum(r.area for r in chosen) >= 0.95 * float(d.area[high].sum())


# --- containers --------------------------------------------------------------------------


def _assert_outer_walls(grid, faces, a):
    """Panels on the outside of the walls all round, never on the inside."""
    d = describe(faces, grid)
    chosen = [faces.regions.index(r) for r in _chosen(faces, a)]
    walls = [i for i in chosen if d.vertical[i]]
    assert {faces.regions[i].direction for i in walls} == set(SIDEWAYS), a.notes
    assert all(d.exposed[i] >= 0.5 for i in walls)  # nothing of the bin in front of them
    # Every outside face as tall as a wall got a panel.
    outside = [
        i
        for i in range(d.count)
        if d.vertical[i]
        and d.labeled[i]
        and d.exposed[i] >= 0.9
        and d.z_max[i] - d.z_min[i] >= 0.5 * d.height
    ]
    assert set(outside) <= set(walls)
    return d, chosen


@pytest.mark.parametrize(
    ("sections", "prompt", "rotate"),
    [
        (4, "a trash can", 45),  # a square bin, its sides along the cubes
        (48, "a trash can", 0),  # round
        (6, "a waste basket", 0),  # hexagonal
        (6, "a trash can", 30),
        (48, "somewhere for the rubbish", 0),
    ],
)
def test_bins_of_any_cross_section_get_their_walls(tmp_path, sections, prompt, rotate):
    grid, faces, a = _assign(tmp_path, prism_bin(sections), prompt, rotate)
    d, chosen = _assert_outer_walls(grid, faces, a)
    assert not any(d.up[i] for i in chosen)  # a trash can's walls only
    assert a.parts == ("wall",)


@pytest.mark.parametrize("rotate", [0, 90])
def test_an_l_shaped_planter_gets_the_walls_of_its_notch_and_its_floor(tmp_path, rotate):
    grid, faces, a = _assign(tmp_path, l_planter(), "a planter", rotate)
    d, chosen = _assert_outer_walls(grid, faces, a)
    # Six outer sides: four round the outline and two into the notch.
    assert len([i for i in chosen if d.vertical[i]]) >= 6
    floors = [i for i in chosen if d.up[i]]
    assert floors and all(d.enclosed[i] >= 0.5 and d.band[i] < 0.5 for i in floors)
    assert a.parts == ("wall", "bottom")


def test_the_bottom_of_a_bin_when_asked(tmp_path):
    grid, faces, a = _assign(tmp_path, prism_bin(4), "a trash can", 45)
    b = t2a.feedback(a, "also the bottom", faces, grid=grid)
    (floor,) = set(b.labels) - set(a.labels)
    region = faces.region(floor)
    assert region.direction == "+z" and _z(grid, region) < 0.3 * _top_of(grid)


# --- what a prompt asks for --------------------------------------------------------------


@pytest.mark.parametrize(
    ("prompt", "name"),
    [
        ("something to sit on with a back", "chair"),
        ("somewhere to put my books", "shelf"),
        ("somewhere for the rubbish", "trash can"),
        ("a pot to grow herbs in", "planter"),
        ("something to grow herbs in", "planter"),
    ],
)
def test_a_prompt_that_names_no_object_is_read_for_its_use(prompt, name):
    obj, note = object_for(prompt)
    assert obj.name == name
    assert prompt in note


def test_a_prompt_with_neither_object_nor_use_still_warns():
    with pytest.warns(t2a.T2AWarning, match="does not recognise"):
        obj, _note = object_for("something nice")
    assert obj.name == "object"


def test_what_rises_behind_a_seat_is_measured_and_nothing_rises_on_the_back_top(tmp_path):
    grid, faces, a = _assign(tmp_path, sofa(), "a sofa")
    d = describe(faces, grid)
    seat = faces.regions.index(faces.region(a.labels[0]))
    assert d.rise[seat] == pytest.approx(_top_of(grid) - _z(grid, faces.regions[seat]))
    assert d.rise_side[seat] == 2  # DIRECTIONS[2] == "+y": the back stands at the rear
    highest = max((i for i in range(d.count) if d.up[i]), key=lambda i: (d.z_mid[i], d.area[i]))
    assert d.rise[highest] == 0 and d.rise_side[highest] == -1
