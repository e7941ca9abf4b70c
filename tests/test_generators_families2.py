"""The parametric generator's outdoor, monument and toy families: fences, bridges, signs,
wells, castles, columns (pedestals, lecterns), windmills, toy vehicles, boats, rockets,
snowmen and trays."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from part_bodies import bodies, is_one_body, pieces, points, surface_components
from t2a.generators import build_mesh, read_request
from t2a.generators.names_more import MORE_CATEGORIES, MORE_WORDS
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import LIMITS

PHRASINGS = {
    "fence": (
        [
            "a picket fence",
            "build me a little garden fence",
            "a wooden railing 1 m tall",
            "a white picket fence with 5 posts",
        ],
        {"post", "rail"},
    ),
    "bridge": (
        [
            "a footbridge",
            "a small bridge over a stream",
            "a stone arch bridge 3 m long",
            "a viaduct",
        ],
        {"deck", "pier", "rail", "post"},
    ),
    "sign": (
        ["a signpost", "a sign board for the shop", "a road sign 2 m tall", "a notice board"],
        {"base", "post", "board"},
    ),
    "wishing well": (
        ["a wishing well", "an old stone well for the garden", "a water well"],
        {"wall", "post", "roof", "roller"},
    ),
    "castle": (
        ["a castle", "a toy fort", "a sandcastle with round towers", "a fortress with 2 towers"],
        {"wall", "tower", "battlement", "door"},
    ),
    "column": (
        [
            "a greek column",
            "a pedestal for my sculpture",
            "a stone pillar 2.5 m tall",
            "a lectern",
            "a speaker podium",
        ],
        {"base"},
    ),
    "windmill": (
        ["a windmill", "a dutch windmill with 6 sails", "a wind mill 3 m tall"],
        {"wall", "roof", "sail", "hub"},
    ),
    "vehicle": (
        [
            "a toy car",
            "a red truck",
            "a lorry with 8 wheels",
            "a school bus",
            "a pickup",
            "a toy train engine",
        ],
        {"wheel"},
    ),
    "boat": (
        ["a boat", "a little sailboat", "a rowing boat", "a pirate ship", "a steamboat"],
        {"hull"},
    ),
    "rocket": (
        ["a rocket", "a space rocket with 3 fins", "a toy rocket ship 1.5 m tall"],
        {"body", "nose", "fin"},
    ),
    "snowman": (
        ["a snowman", "a big snow man", "a snowman with 2 tiers", "build a little snowman"],
        {"base", "head", "hat", "nose", "arm"},
    ),
    "tray": (
        ["a tray", "a wooden serving tray", "a round platter", "a tea tray 50 cm long"],
        {"bottom", "wall"},
    ),
}

CASES = [(p, c, parts) for c, (prompts, parts) in PHRASINGS.items() for p in prompts]


def test_there_are_twelve_new_families_for_thirty_four_in_all():
    assert set(PHRASINGS) == set(MORE_CATEGORIES)
    assert len(t2a.generators.CATEGORIES) == 34


@pytest.mark.parametrize(("prompt", "category", "parts"), CASES)
def test_each_family_builds_one_body_on_the_ground_with_its_parts(prompt, category, parts):
    assert read_request(prompt).category == category
    mesh = build_mesh(prompt, seed=1)
    assert parts <= set(mesh.part_names)
    assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
    assert abs(mesh.bounds[0, 0] + mesh.bounds[1, 0]) < 1e-6  # centred across its width
    assert is_one_body(mesh)
    assert surface_components(mesh) == 1  # the parts touch: none floats, none only nearly meets
    for body in bodies(mesh):
        assert body.is_watertight and body.volume > 0


def test_the_touch_check_sees_a_part_that_floats_a_little_apart():
    b = PartsBuilder()
    b.box("post", (0.0, 0.0, 0.0), (0.1, 0.1, 1.0))
    b.rod("rail", (0.1, 0.05, 0.5), (1.0, 0.05, 0.9), 0.02)  # touches the post
    assert surface_components(b.build()) == 1
    b.box("board", (0.13, 0.0, 0.64), (0.3, 0.1, 0.7))  # 3 cm off the post and the rail
    assert is_one_body(b.build()) and surface_components(b.build()) == 2


@pytest.mark.parametrize("name", sorted(MORE_WORDS))
def test_every_name_reads_as_its_family_and_builds(name):
    category = MORE_WORDS[name][0]
    assert read_request(f"make me a {name}, please").category == category
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no name's own preset is ignored
        mesh = build_mesh(f"a {name}", sections=8)
    largest = max(hi for _, hi in LIMITS[category])
    assert 0 < mesh.extents.max() <= largest


@pytest.mark.parametrize(
    ("prompt", "category"),
    [("a castle tower", "tower"), ("a round pedestal café table", "table"),
     ("a pedestal dining table", "table"), ("a tray table", "table"),
     ("a table that stands well", "table"), ("a lamp for the bridge", "lamp"),
     ("a bench by the fence", "bench"), ("a boat with a cabin", "boat"),
     ("a bridge with a railing", "bridge"), ("a rocket lamp", "lamp")],
)  # fmt: skip
def test_an_object_named_beside_another_is_read_as_the_one_asked_for(prompt, category):
    assert read_request(prompt).category == category


@pytest.mark.parametrize(
    ("prompt", "height"),
    [("a fence 1.2 m tall", 1.2), ("a footbridge 1.5 m high", 1.5), ("a sign 2 m tall", 2.0),
     ("a wishing well 2 m tall", 2.0), ("a castle 1.5 m tall", 1.5), ("a column 3 m tall", 3.0),
     ("a windmill 2.5 m tall", 2.5), ("a toy car 40 cm tall", 0.4), ("a boat 60 cm tall", 0.6),
     ("a rocket 2 m tall", 2.0), ("a snowman 1.8 m tall", 1.8), ("a tray 6 cm tall", 0.06)],
)  # fmt: skip
def test_a_stated_height_is_built_exactly(prompt, height):
    mesh = build_mesh(prompt)
    assert mesh.extents[2] == pytest.approx(height)
    assert surface_components(mesh) == 1


@pytest.mark.parametrize(
    ("prompt", "axis", "size"),
    [("a fence 5 m long", 0, 5.0), ("a bridge 4 m long and 1.2 m wide", 0, 4.0),
     ("a bridge 4 m long and 1.2 m wide", 1, 1.2), ("a castle 2 m wide", 0, 2.0),
     ("a car 4.5 m long", 0, 4.5), ("a bus 10 m long", 0, 10.0), ("a 30 cm tray", 0, 0.3),
     ("a sailboat 1.2 m long", 0, 1.2), ("a rocket 50 cm in diameter", 1, 0.5),
     ("a footbridge 1.1 m wide", 1, 1.1), ("a car 4 m long, 1.8 m wide", 1, 1.8),
     ("a tray 45 cm long and 30 cm wide", 1, 0.3), ("a fence 2 m wide", 0, 2.0)],
)  # fmt: skip
def test_stated_lengths_and_widths_are_built_exactly(prompt, axis, size):
    assert build_mesh(prompt).extents[axis] == pytest.approx(size)


@pytest.mark.parametrize(
    "prompt",
    ["a fence 3 m tall", "a footbridge 20 cm long", "a sign 10 cm tall", "a castle 9 m wide",
     "a column 7 m tall", "a toy car 5 m tall", "a boat 5 cm long", "a rocket 8 m tall",
     "a snowman 5 m tall", "a tray 2 m long", "a wishing well 6 m tall", "a windmill 20 cm tall"],
)  # fmt: skip
def test_a_size_outside_the_family_limits_is_refused_with_the_range(prompt):
    category = read_request(prompt).category
    with pytest.raises(t2a.PromptError, match=rf"builds a {category} [\d.]+ to [\d.]+ m"):
        build_mesh(prompt)


@settings(max_examples=20, deadline=None)
@given(st.integers(2, 15), st.integers(150, 1000))
def test_a_fence_has_the_posts_asked_for_at_any_length(posts, length_cm):
    mesh = build_mesh(f"a picket fence {length_cm} cm long with {posts} posts", sections=8)
    assert pieces(mesh, "post") == posts
    assert mesh.extents[0] == pytest.approx(length_cm / 100)
    assert is_one_body(mesh)


def test_fence_sections_posts_and_spacing():
    assert pieces(build_mesh("a fence with 4 sections"), "post") == 5
    long = build_mesh("a fence 6 m long")
    assert 6 <= pieces(long, "post") <= 9  # about one every 0.9 m
    assert "board" not in build_mesh("a post and rail fence").part_names
    gate = build_mesh("a garden gate")
    assert pieces(gate, "post") == 2 and gate.extents[0] < 1.2
    with pytest.raises(t2a.PromptError, match="2 to 40 posts"):
        build_mesh("a fence with 1 post")
    with pytest.raises(t2a.PromptError, match="fewer posts or a longer fence"):
        build_mesh("a fence 50 cm long with 30 posts")


@pytest.mark.parametrize("spans", [1, 2, 4])
def test_a_bridge_has_a_pier_at_each_end_of_each_span_and_a_railing_above_its_deck(spans):
    mesh = build_mesh(f"a stone bridge with {spans} spans")
    assert pieces(mesh, "pier") == spans + 1
    deck = points(mesh, "deck")
    rail = points(mesh, "rail")
    assert rail[:, 2].max() == pytest.approx(mesh.extents[2])
    assert rail[:, 2].max() > deck[:, 2].max() + 0.3
    # one can see under it at mid-span: no block crosses the middle of the first span low down
    x = mesh.bounds[0, 0] + mesh.extents[0] / spans / 2
    for lo, hi in (body.bounds for body in bodies(mesh)):
        assert not (lo[0] < x < hi[0] and lo[2] < 0.1 < hi[2])


def test_signs_have_the_posts_of_their_kind():
    assert pieces(build_mesh("a signpost"), "post") == 1
    assert pieces(build_mesh("a notice board"), "post") == 2
    assert pieces(build_mesh("a sign with 3 posts"), "post") == 3
    board = build_mesh("a road sign")
    top = points(board, "board")
    assert top[:, 2].max() == pytest.approx(board.extents[2])  # the board is on top


@pytest.mark.parametrize("towers", range(1, 8))
def test_a_castle_has_the_towers_asked_for_rising_above_its_walls(towers):
    mesh = build_mesh(f"a castle with {towers} towers")
    assert pieces(mesh, "tower") == towers
    tower = points(mesh, "tower")
    wall = points(mesh, "wall")
    assert tower[:, 2].max() > wall[:, 2].max() + 0.1


def test_castle_gate_and_limits():
    assert "door" not in build_mesh("a castle without a door").part_names
    with pytest.raises(t2a.PromptError, match="1 to 7 towers"):
        build_mesh("a castle with 9 towers")


def test_columns_pedestals_and_lecterns_have_their_parts_and_heights():
    column, pedestal, lectern = (build_mesh(p) for p in ("a column", "a plinth", "a lectern"))
    assert {"shaft", "capital"} <= set(column.part_names) and column.extents[2] > 1.5
    assert "top" in pedestal.part_names and 0.8 < pedestal.extents[2] < 1.2
    assert {"top", "ledge", "body"} <= set(lectern.part_names)
    top = points(lectern, "top")
    front, back = top[top[:, 1] < 0, 2].max(), top[top[:, 1] > 0, 2].max()
    assert back > front  # the reading top slopes down towards the reader (-y)


@pytest.mark.parametrize("sails", [2, 3, 4, 6, 8])
def test_a_windmill_has_the_sails_asked_for_clear_of_the_ground(sails):
    mesh = build_mesh(f"a windmill with {sails} sails")
    sail = points(mesh, "sail")
    assert pieces(mesh, "sail") == sails
    assert sail[:, 2].min() > 0.05 and sail[:, 1].max() < 0  # at the front, off the ground


@settings(max_examples=15, deadline=None)
@given(st.integers(3, 12), st.sampled_from(["car", "truck", "bus", "train"]))
def test_a_vehicle_has_the_wheels_asked_for_standing_on_the_ground(wheels, kind):
    mesh = build_mesh(f"a toy {kind} with {wheels} wheels", sections=8)
    assert pieces(mesh, "wheel") == wheels
    wheel = points(mesh, "wheel")
    assert wheel[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    assert surface_components(mesh, cells=80) == 1


def test_vehicles_are_toy_size_unless_a_real_size_is_asked_for():
    car, bus, pickup = build_mesh("a car"), build_mesh("a bus"), build_mesh("a pickup truck")
    assert car.extents[0] < bus.extents[0] < 1.2  # toy size, longer than it is wide
    assert car.extents[0] > car.extents[1]
    assert pieces(pickup, "wheel") == 4 and pieces(build_mesh("a lorry"), "wheel") == 6
    assert {"boiler", "funnel", "cab"} <= set(build_mesh("a locomotive").part_names)
    with pytest.raises(t2a.PromptError, match="3 to 12 wheels"):
        build_mesh("a truck with 14 wheels")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        build_mesh("a car with 4 wheels")  # wheels are what a vehicle has
    with pytest.warns(t2a.T2AWarning, match="wheels"):
        build_mesh("a chair with 4 wheels")  # and what a chair cannot have


def test_boats_carry_what_their_kind_has():
    sail, ship, row = (build_mesh(p) for p in ("a sailboat", "a ship", "a rowboat"))
    assert {"mast", "sail"} <= set(sail.part_names) and sail.extents[2] > sail.extents[0] * 0.8
    assert {"deck", "cabin", "funnel"} <= set(ship.part_names)
    assert {"side", "seat"} <= set(row.part_names) and "deck" not in row.part_names
    assert pieces(build_mesh("a boat with 2 sails"), "mast") == 2
    hull = points(sail, "hull")
    bow, stern = hull[hull[:, 0] > 0.3], hull[hull[:, 0] < -0.3]
    assert np.ptp(bow[:, 1]) < np.ptp(stern[:, 1])  # pointed at the front (+x)


@pytest.mark.parametrize("fins", [2, 3, 4, 5, 8])
def test_a_rocket_stands_on_the_fins_asked_for(fins):
    mesh = build_mesh(f"a rocket with {fins} fins")
    assert pieces(mesh, "fin") == fins
    fin = points(mesh, "fin")
    assert fin[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    nose = points(mesh, "nose")
    assert nose[:, 2].max() == pytest.approx(mesh.extents[2])


@pytest.mark.parametrize(("tiers", "noun"), [(2, "tiers"), (3, "snowballs"), (4, "balls")])
def test_a_snowman_stacks_smaller_balls_on_bigger_ones(tiers, noun):
    mesh = build_mesh(f"a snowman with {tiers} {noun}")
    balls = [n for n in ("base", "body", "head") if n in mesh.part_names]
    assert sum(pieces(mesh, n) for n in balls) == tiers
    widths = [np.ptp(points(mesh, name)[:, 0]) for name in balls]
    assert widths == sorted(widths, reverse=True)
    with pytest.raises(t2a.PromptError, match="2 to 4 tiers"):
        build_mesh("a snowman with 6 tiers")


def test_trays_are_flat_with_handles_when_asked():
    tray = build_mesh("a tray")
    assert tray.extents[2] < 0.08 < tray.extents[1] < tray.extents[0]
    assert "handle" not in tray.part_names
    assert "handle" in build_mesh("a tray with handles").part_names
    assert "handle" in build_mesh("a serving tray").part_names
    platter = build_mesh("a platter")
    assert platter.extents[0] == pytest.approx(platter.extents[1])


@pytest.mark.parametrize(
    "prompt", ["a picket fence", "a castle", "a toy truck", "a snowman", "a footbridge"]
)
def test_new_families_go_through_the_pipeline_to_one_connected_cube_model(prompt):
    from scipy import ndimage

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)  # an object the assigner may not know
        design = t2a.Design.from_prompt(prompt, cubes=8, check_robot=False, image_size=128)
    assert design.plan is not None
    assert sum(c.kind == "structural" for c in design.plan.components) >= 8
    _, n = ndimage.label(design.grid.occupancy)
    assert n == 1
