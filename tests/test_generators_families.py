"""The parametric generator's newer families: stairs, pyramids, arches, towers, houses
(dog houses, birdhouses), block letters and digits, beds, cabinets (wardrobes,
dressers, kitchen islands), ladders and mugs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from part_bodies import bodies as _bodies
from part_bodies import is_one_body as _is_one_body
from part_bodies import pieces as _pieces
from t2a.generators import build_mesh, read_request
from t2a.generators.parametric.letters import GLYPHS

PHRASINGS = {
    "stairs": (
        ["a staircase with 5 steps", "stairs, 80 cm tall", "make me some steps"],
        {"tread", "riser"},
    ),
    "pyramid": (
        ["a pyramid", "build a stepped pyramid with 4 tiers", "a little ziggurat"],
        {"tier"},
    ),
    "arch": (["an arch", "a stone archway 1.5 m tall", "make a gateway"], {"pillar", "lintel"}),
    "tower": (
        ["a tower", "a round tower with 4 storeys", "could you build me a tall turret"],
        {"wall", "band", "battlement"},
    ),
    "house": (
        ["a simple house", "a dog house", "a kennel for my puppy", "a birdhouse"],
        {"floor", "wall", "roof", "door"},
    ),
    "letter": (
        ["the letter A", "a block letter T, 50 cm tall", "the digit seven"],
        {"stem", "bar"},
    ),
    "bed": (["a bed", "a queen size bed for the guest room", "a bunk bed"], {"frame", "mattress"}),
    "cabinet": (
        ["a cabinet", "a wardrobe with 3 doors", "a chest of drawers", "a kitchen island"],
        {"side", "back", "handle"},
    ),
    "ladder": (["a ladder", "a ladder with 8 rungs", "a wooden stepladder"], {"rail", "rung"}),
    "mug": (["a mug", "a coffee cup", "a big tea mug, 12 cm tall"], {"bottom", "wall", "handle"}),
}

CASES = [(p, c, parts) for c, (prompts, parts) in PHRASINGS.items() for p in prompts]


@pytest.mark.parametrize(("prompt", "category", "parts"), CASES)
def test_each_family_builds_one_body_on_the_ground_with_its_parts(prompt, category, parts):
    assert read_request(prompt).category == category
    mesh = build_mesh(prompt, seed=1)
    assert parts <= set(mesh.part_names)
    assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
    if category != "mug":  # a mug's handle stands out on one side
        assert abs(mesh.bounds[0, 0] + mesh.bounds[1, 0]) < 1e-6  # centred across its width
    assert 0.08 < mesh.extents.max() < 2.7
    assert _is_one_body(mesh)
    for body in _bodies(mesh):
        assert body.is_watertight and body.volume > 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_stairs_have_the_steps_asked_for_and_climb_towards_the_back(seed):
    mesh = build_mesh("a staircase with 5 steps", seed=seed)
    assert _pieces(mesh, "tread") == 5
    tread = mesh.part_names.index("tread")
    points = mesh.vertices[np.unique(mesh.faces[mesh.face_part == tread])]
    front, back = points[:, 1] < 0, points[:, 1] > 0
    assert points[back, 2].max() > points[front, 2].max()  # higher at the back (+y)
    assert 0.15 <= mesh.extents[2] / 5 <= 0.2  # a comfortable rise per step


@settings(max_examples=25, deadline=None)
@given(st.integers(1, 24), st.integers(30, 300))
def test_any_number_of_steps_and_height_is_built_exactly(steps, height_cm):
    mesh = build_mesh(f"stairs with {steps} steps, {height_cm} cm tall", sections=8)
    assert _pieces(mesh, "tread") == steps
    assert mesh.extents[2] == pytest.approx(height_cm / 100)
    assert _is_one_body(mesh)


def test_a_stated_height_alone_gives_steps_of_a_comfortable_rise():
    mesh = build_mesh("stairs, 90 cm tall")
    assert mesh.extents[2] == pytest.approx(0.9)
    assert _pieces(mesh, "tread") == 5


def test_pyramid_tiers_and_size_are_honoured():
    mesh = build_mesh("a pyramid with 4 tiers, 1.2 m wide")
    assert _pieces(mesh, "tier") == 4
    assert mesh.extents[0] == pytest.approx(1.2) and mesh.extents[1] == pytest.approx(1.2)


def test_arch_leaves_an_opening_under_its_curve():
    mesh = build_mesh("an arch 1.5 m tall and 1.2 m wide")
    assert mesh.extents[0] == pytest.approx(1.2) and mesh.extents[2] == pytest.approx(1.5)
    # one can see (and walk) through it: no block spans the centre line, 0.3 m up
    for lo, hi in (body.bounds for body in _bodies(mesh)):
        assert not (lo[0] < 0.0 < hi[0] and lo[2] < 0.3 < hi[2])
    assert _pieces(mesh, "pillar") == 2


def test_arch_too_flat_for_its_width_is_refused():
    with pytest.raises(t2a.PromptError, match="taller or a narrower"):
        build_mesh("an arch 3 m wide and 0.5 m tall")


@pytest.mark.parametrize(
    ("prompt", "storeys"), [("a tower with 4 storeys", 4), ("a 3 level tower", 3)]
)
def test_tower_storeys_are_built(prompt, storeys):
    mesh = build_mesh(prompt)
    assert _pieces(mesh, "band") == storeys and _pieces(mesh, "wall") == storeys


def test_a_lighthouse_is_a_round_tower_and_too_tall_a_tower_is_refused():
    mesh = build_mesh("a lighthouse")
    assert mesh.extents[0] == pytest.approx(mesh.extents[1])
    with pytest.raises(t2a.PromptError, match="tower"):
        build_mesh("a tower 6 m tall")


def test_house_kinds_have_their_sizes_and_parts():
    dog = build_mesh("a dog house")
    house = build_mesh("a house with a chimney")
    bird = build_mesh("a birdhouse")
    assert dog.extents[2] < 1.0 < house.extents[2]
    assert "chimney" in house.part_names and "chimney" not in dog.part_names
    assert {"post", "perch", "base"} <= set(bird.part_names)
    assert bird.extents[0] < 0.4 and bird.extents[2] > 1.0  # a small box up on a post
    assert "door" not in build_mesh("a shed without a door").part_names
    assert "chimney" not in build_mesh("a cottage with no chimney", seed=3).part_names


def test_house_size_is_built_exactly():
    mesh = build_mesh("a dog house 1 m wide and 90 cm tall")
    assert mesh.extents[0] == pytest.approx(1.0) and mesh.extents[2] == pytest.approx(0.9)


def _glyph_of(mesh: t2a.Mesh) -> np.ndarray:
    """The 7 x 5 grid of cells the letter fills, read back from its boxes (row 0 on top)."""
    w, _, h = mesh.extents
    x0 = mesh.bounds[0, 0]
    boxes = [body.bounds for body in _bodies(mesh)]
    cells = np.zeros((7, 5), dtype=bool)
    for r in range(7):
        for c in range(5):
            point = np.array([x0 + (c + 0.5) * w / 5, 0.0, h - (r + 0.5) * h / 7])
            cells[r, c] = any(((lo < point) & (point < hi)).all() for lo, hi in boxes)
    return cells


@pytest.mark.parametrize(
    ("prompt", "glyph"),
    [("the letter K", "K"), ("a capital letter r", "R"), ("the digit 4", "4"),
     ("a block number eight", "8")],
)  # fmt: skip
def test_letters_show_the_glyph_asked_for(prompt, glyph):
    assert read_request(prompt).variant == glyph
    assert (_glyph_of(build_mesh(prompt)) == GLYPHS[glyph]).all()


def test_a_number_named_with_its_digit_is_a_digit_but_a_number_of_things_is_not():
    assert read_request("the number 3, 60 cm tall").variant == "3"
    assert read_request("a shelf with a number of tiers").category == "shelf"


@pytest.mark.parametrize("glyph", sorted(GLYPHS))
def test_every_letter_and_digit_is_one_body(glyph):
    mesh = build_mesh(f"the letter {glyph.lower()}", seed=0)
    assert _is_one_body(mesh)
    assert mesh.extents[2] > mesh.extents[0] > mesh.extents[1]  # standing up, facing front


def test_a_letter_with_no_glyph_named_is_an_a_and_sizes_are_honoured():
    mesh = build_mesh("a block letter, 1 m tall and 20 cm deep")
    assert mesh.extents[2] == pytest.approx(1.0) and mesh.extents[1] == pytest.approx(0.2)
    assert (_glyph_of(mesh) == GLYPHS["A"]).all()


@pytest.mark.parametrize(
    ("prompt", "closest"),
    [("a stairkase", "stairs"), ("a towwr please", "tower"), ("a pyramyd", "pyramid")],
)
def test_unknown_objects_name_the_closest_families_and_part_programs(prompt, closest):
    with pytest.raises(t2a.PromptError) as info:
        read_request(prompt)
    message = str(info.value)
    head = message.split("It builds:")[0]
    assert closest in head
    assert "--generator parts --vlm" in message and "--parts FILE" in message


def test_an_object_like_no_family_still_gets_suggestions():
    with pytest.raises(t2a.PromptError, match=r"closest objects it builds are: \w+") as info:
        read_request("a giraffe")
    assert "--generator parts" in str(info.value)


def test_beds_have_their_widths_and_ends():
    single, queen = build_mesh("a single bed"), build_mesh("a queen bed")
    assert queen.extents[0] > single.extents[0] + 0.4
    assert 1.9 <= single.extents[1] <= 2.1  # its length runs along y
    assert "footboard" not in build_mesh("a bed without a footboard").part_names
    bunk = build_mesh("a bunk bed")
    assert _pieces(bunk, "mattress") == 2 and bunk.extents[2] > 1.4
    assert build_mesh("a double bed 1.6 m wide").extents[0] == pytest.approx(1.6)


@pytest.mark.parametrize(
    ("prompt", "part", "count"),
    [("a wardrobe with 3 doors", "door", 3), ("a dresser with 5 drawers", "drawer", 5),
     ("a narrow cupboard 50 cm wide", "door", 1), ("a sideboard with 2 drawers", "drawer", 2)],
)  # fmt: skip
def test_cabinets_have_the_doors_or_drawers_asked_for(prompt, part, count):
    mesh = build_mesh(prompt)
    assert _pieces(mesh, part) == count
    front = mesh.vertices[np.unique(mesh.faces[mesh.face_part == mesh.part_names.index(part)])]
    assert front[:, 1].min() <= mesh.bounds[0, 1] + 0.02  # the panels close the front (-y)


def test_a_wardrobe_is_tall_and_a_kitchen_island_has_a_countertop_at_counter_height():
    assert build_mesh("a wardrobe").extents[2] > 1.7
    island = build_mesh("a kitchen island")
    top = island.vertices[
        np.unique(island.faces[island.face_part == island.part_names.index("countertop")])
    ]
    assert top[:, 2].max() == pytest.approx(island.extents[2]) and 0.85 < top[:, 2].max() < 0.95


def test_a_cabinet_style_nightstand_is_still_a_nightstand():
    assert read_request("a cabinet-style nightstand with doors").category == "table"


@settings(max_examples=20, deadline=None)
@given(st.integers(1, 30), st.integers(80, 400))
def test_a_ladder_has_the_rungs_asked_for_at_any_height(rungs, height_cm):
    mesh = build_mesh(f"a ladder {height_cm} cm tall with {rungs} rungs", sections=8)
    assert _pieces(mesh, "rung") == rungs
    assert mesh.extents[2] == pytest.approx(height_cm / 100)
    assert _is_one_body(mesh)


def test_a_step_ladder_stands_on_a_wide_footprint():
    mesh = build_mesh("a step ladder with 3 steps")
    assert _pieces(mesh, "rung") == 3 and "cap" in mesh.part_names
    assert mesh.extents[1] > 0.4  # an A-frame, not a flat ladder


def test_mugs_have_real_sizes_and_handles_only_when_they_should():
    mug = build_mesh("a mug")
    assert 0.08 <= mug.extents[2] <= 0.12 and mug.extents[0] > mug.extents[1]  # the handle
    assert "handle" not in build_mesh("a tumbler").part_names
    assert "handle" not in build_mesh("a cup without a handle").part_names
    assert build_mesh("a mug 15 cm tall").extents[2] == pytest.approx(0.15)
    with pytest.raises(t2a.PromptError, match="mug"):
        build_mesh("a mug 1 m tall")


@pytest.mark.parametrize(
    "prompt",
    ["a staircase with 3 steps", "a pyramid", "an arch", "a tower", "a dog house", "the letter L",
     "a bed", "a wardrobe", "a ladder", "a mug"],
)  # fmt: skip
def test_each_family_goes_through_the_pipeline_to_a_plan(prompt):
    design = t2a.Design.from_prompt(prompt, cubes=6, check_robot=False, image_size=128)
    assert design.plan is not None
    assert sum(c.kind == "structural" for c in design.plan.components) >= 6
