"""The offline heuristic meets the paper's reference behaviour, judged by part names."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import t2a
from assign_objects import OBJECTS, build, chair, parts_of, shelf
from t2a.reason.descriptors import describe

STRUCTURE = {"leg", "pole", "base", "stretcher", "apron", "side"}

#: object -> (parts that must be there, parts a chosen region may touch)
REFERENCE = {
    "chair": ({"seat"}, {"seat", "backrest"}),
    "stool": ({"seat"}, {"seat"}),
    "table": ({"tabletop"}, {"tabletop"}),
    "coffee table": ({"tabletop"}, {"tabletop"}),
    "desk": ({"tabletop"}, {"tabletop"}),
    "lamp": ({"shade"}, {"shade"}),
    "shelf": ({"shelf"}, {"shelf"}),
    # A rim thinner than a cube shares its cubes with the wall's top: its outer
    # faces are the top of the outer wall, and the heuristic takes them as such.
    "trash can": ({"wall"}, {"wall", "bottom", "rim"}),
    "bowl": ({"wall", "bottom"}, {"wall", "bottom", "rim"}),
}


def judge(faces, assignment, name):
    required, allowed = REFERENCE[name]
    chosen = [faces.region(label) for label in assignment.labels]
    assert chosen, f"{name}: nothing chosen; notes: {assignment.notes}"
    touched = {p for r in chosen for p in r.parts}
    assert required <= touched, f"{name}: missing {required - touched}"
    for r in chosen:
        assert set(r.parts) & allowed, f"{name}: region {r.label} is only {r.parts}"
        assert not set(r.parts) <= STRUCTURE, f"{name}: panel on structure {r.parts}"


def every_tier(faces, assignment):
    """Every height at which a shelf board faces up is chosen."""
    boards = [r for r in faces.regions if r.label and r.direction == "+z" and "shelf" in r.parts]
    big = max(r.area for r in boards)
    heights = {round(float(r.centroid[2]), 3) for r in boards if r.area >= 0.3 * big}
    chosen = {round(float(faces.region(label).centroid[2]), 3) for label in assignment.labels}
    assert heights <= chosen
    return heights


PROMPTS = {
    "chair": "Make me a chair",
    "stool": "a stool",
    "table": "a table",
    "coffee table": "I want a round coffee table",
    "lamp": "Assemble a lamp",
    "shelf": "Build a shelf with two tiers",
    "trash can": "a trash can",
    "bowl": "A wide bowl",
}


@pytest.mark.parametrize("name", list(OBJECTS))
def test_hand_made_objects(name):
    grid, faces = build(OBJECTS[name]())
    a = t2a.assign(PROMPTS[name], faces, grid=grid)
    assert a.method == "heuristic" and a.revision == 0
    judge(faces, a, name)
    if name == "shelf":
        assert len(every_tier(faces, a)) == 4
    assert len(a.notes) >= 2


def test_chair_gets_seat_and_the_front_of_its_backrest():
    grid, faces = build(chair(arms=True))
    a = t2a.assign("an armchair", faces, grid=grid)
    assert parts_of(faces, a.labels) == {"seat", "backrest"}
    back = [faces.region(label) for label in a.labels if faces.region(label).direction != "+z"]
    assert len(back) == 1 and back[0].direction == "-y"  # faces the seat
    assert a.parts == ("seat", "backrest")


def _strip_parts(faces):
    regions = tuple(r.model_copy(update={"parts": ()}) for r in faces.regions)
    return faces.model_copy(update={"regions": regions})


@pytest.mark.parametrize("name", list(OBJECTS))
def test_never_reads_part_names(name):
    grid, faces = build(OBJECTS[name]())
    blind_grid = t2a.VoxelGrid(occupancy=grid.occupancy, origin=grid.origin, pitch=grid.pitch)
    seen = t2a.assign(PROMPTS[name], faces, grid=grid)
    blind = t2a.assign(PROMPTS[name], _strip_parts(faces), grid=blind_grid)
    assert seen.labels == blind.labels


def test_without_a_grid_the_answer_is_the_same_on_these_objects():
    for name, make in OBJECTS.items():
        grid, faces = build(make())
        assert (
            t2a.assign(PROMPTS[name], faces).labels
            == t2a.assign(PROMPTS[name], faces, grid=grid).labels
        )


def test_unknown_object_warns_and_uses_the_top_surfaces():
    grid, faces = build(OBJECTS["table"]())
    with pytest.warns(t2a.T2AWarning, match="does not recognise"):
        a = t2a.assign("a thingamajig", faces, grid=grid)
    assert parts_of(faces, a.labels) == {"tabletop"}
    assert "no known object" in a.notes[0]


def test_object_option_overrides_the_prompt():
    grid, faces = build(shelf(2))
    a = t2a.assign("a thingamajig", faces, grid=grid, object="shelf")
    assert parts_of(faces, a.labels) >= {"shelf"}
    with pytest.raises(t2a.AssignmentError, match="knows no object"):
        t2a.assign("a chair", faces, object="spaceship")
    with pytest.raises(t2a.T2AError, match="bad option"):
        t2a.assign("a chair", faces, colour="red")


def test_other_components_are_refused():
    _grid, faces = build(chair())
    with pytest.raises(t2a.AssignmentError, match="only knows where panels go"):
        t2a.assign("a chair", faces, component="hinge")


# --- the parametric generator's objects -------------------------------------------


def _generated(prompt, pitch=0.05, seed=0):
    generate = getattr(t2a, "generate", None)
    try:
        mesh = t2a.normalize(generate(prompt, seed=seed))
    except (AttributeError, ImportError, TypeError) as exc:  # generator not installed yet
        pytest.skip(f"t2a.generate unavailable: {exc}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, pitch)
        faces = t2a.label_faces(grid)
    return grid, faces


GENERATED = [
    ("Make me a chair", "chair"),
    ("I want a chair", "chair"),
    ("a dining chair with armrests", "chair"),
    ("a stool", "stool"),
    ("a tall bar stool", "stool"),
    ("a table", "table"),
    ("a round table", "table"),
    ("I want a round coffee table", "coffee table"),
    ("a square coffee table", "coffee table"),
    ("a desk", "desk"),
    ("Assemble a lamp", "lamp"),
    ("a floor lamp", "lamp"),
    ("Build a shelf with two tiers", "shelf"),
    ("a bookshelf with four shelves", "shelf"),
    ("a trash can", "trash can"),
    ("a waste bin", "trash can"),
    ("A wide bowl", "bowl"),
    ("a deep bowl", "bowl"),
]


@pytest.mark.parametrize(("prompt", "name"), GENERATED)
@pytest.mark.parametrize(("pitch", "seed"), [(0.05, 0), (0.1, 2), (0.03, 5)])
def test_parametric_objects(prompt, name, pitch, seed):
    if pitch == 0.1 and name == "stool":
        pytest.skip("at 0.1 m a stool is one solid block whose top cells are named 'leg'")
    grid, faces = _generated(prompt, pitch, seed)
    a = t2a.assign(prompt, faces, grid=grid)
    judge(faces, a, name)
    if name == "shelf":
        assert len(every_tier(faces, a)) >= 2


@pytest.mark.parametrize(("prompt", "extra"), [("a bench", set()), ("a sofa", {"backrest"})])
def test_parametric_seats(prompt, extra):
    grid, faces = _generated(prompt)
    a = t2a.assign(prompt, faces, grid=grid)
    touched = {p for label in a.labels for p in faces.region(label).parts}
    assert "seat" in touched and extra <= touched
    assert not touched & {"leg", "armrest"}


# --- real meshes, judged by geometry ----------------------------------------------


def _real(shared_meshes, name):
    trimesh = pytest.importorskip("trimesh")
    tm = trimesh.load(shared_meshes / name, force="mesh")
    mesh = t2a.normalize(t2a.Mesh(vertices=tm.vertices, faces=tm.faces))
    pitch = float(max(mesh.extents[:2])) / 10
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, pitch)
        faces = t2a.label_faces(grid)
    return grid, faces


def test_real_bin_gets_walls_or_bottom(shared_meshes):
    grid, faces = _real(shared_meshes, "open_box_bin.stl")
    a = t2a.assign("a bin", faces, grid=grid)
    chosen = [faces.region(label) for label in a.labels]
    assert chosen
    d = describe(faces, grid)
    for r in chosen:
        i = faces.regions.index(r)
        wall = r.direction in ("+x", "-x", "+y", "-y") and d.outward[i] > 0.3
        bottom = r.direction == "+z" and d.enclosed[i] >= 0.5
        assert wall or bottom
    assert {r.direction for r in chosen} >= {"+x", "-x", "+y", "-y"}


def test_real_bookcase_gets_boards_at_several_heights(shared_meshes):
    grid, faces = _real(shared_meshes, "cube_bookcase.obj")
    a = t2a.assign("a bookcase", faces, grid=grid)
    chosen = [faces.region(label) for label in a.labels]
    assert all(r.direction == "+z" for r in chosen)
    heights = {round(float(r.centroid[2]), 2) for r in chosen}
    assert len(heights) >= 4
    assert max(heights) - min(heights) > 0.5 * float(grid.shape[2] * grid.pitch)


def test_real_coffee_table_gets_its_top_only(shared_meshes):
    grid, faces = _real(shared_meshes, "oval_coffee_table.obj")
    a = t2a.assign("a low oval coffee table", faces, grid=grid)
    top = grid.origin[2] + grid.pitch * (np.argwhere(grid.occupancy)[:, 2].max() + 0.5)
    chosen = [faces.region(label) for label in a.labels]
    assert chosen and all(r.direction == "+z" for r in chosen)
    assert all(r.centroid[2] > 0.5 * top for r in chosen)
    assert sum(r.area for r in chosen) > 0.5 * max(r.area for r in faces.regions)


def test_real_meshes_take_feedback(shared_meshes):
    grid, faces = _real(shared_meshes, "cube_bookcase.obj")
    a = t2a.assign("a bookcase", faces, grid=grid)
    heights = sorted({round(float(faces.region(label).centroid[2]), 3) for label in a.labels})
    b = t2a.feedback(a, "only the bottom two tiers", faces, grid=grid)
    assert {round(float(faces.region(label).centroid[2]), 3) for label in b.labels} == set(
        heights[:2]
    )
    grid, faces = _real(shared_meshes, "open_box_bin.stl")
    a = t2a.assign("a bin", faces, grid=grid)
    b = t2a.feedback(a, "only the bottom", faces, grid=grid)
    (floor,) = (faces.region(label) for label in b.labels)
    assert floor.direction == "+z" and floor.centroid[2] < 0.5 * grid.pitch * grid.shape[2]
