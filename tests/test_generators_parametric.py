"""The offline parametric generator: the paper's prompts, parts, sizes, seeds, voxels."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.generators import CATEGORIES, build_mesh
from t2a.generators.parametric import PartsBuilder
from t2a.generators.parametric.sizing import LIMITS

PAPER_PROMPTS = {
    "Make me a chair": {"seat", "backrest", "leg"},
    "I want a chair": {"seat", "backrest", "leg"},
    "A wide bowl": {"bottom", "wall", "rim"},
    "Assemble a lamp": {"shade", "pole", "base"},
    "Build a shelf with two tiers": {"shelf", "side"},
    "I want a round coffee table": {"tabletop"},
    "a table": {"tabletop", "leg"},
    "a trash can": {"wall", "bottom"},
    "a stool": {"seat", "leg"},
}


@pytest.mark.parametrize("prompt", sorted(PAPER_PROMPTS))
def test_paper_prompts_give_meshes_with_the_parts_that_matter(prompt):
    mesh = t2a.generate(prompt)
    assert isinstance(mesh, t2a.Mesh)
    assert PAPER_PROMPTS[prompt] <= set(mesh.part_names)
    assert mesh.face_part is not None and (mesh.face_part >= 0).all()
    assert mesh.up == "+z" and mesh.units == "m" and mesh.source == "parametric"
    assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("seed", range(6))
def test_a_chair_has_real_size_and_seat_height(seed):
    mesh = build_mesh("Make me a chair", seed=seed)
    w, d, h = mesh.extents
    assert 0.38 <= w <= 0.7 and 0.38 <= d <= 0.6 and 0.8 <= h <= 1.0
    seat = mesh.vertices[np.unique(mesh.faces[mesh.face_part == mesh.part_names.index("seat")])]
    assert 0.40 <= seat[:, 2].max() <= 0.52


def test_two_tier_shelf_has_two_shelf_boards():
    mesh = build_mesh("Build a shelf with two tiers")
    shelf = mesh.part_names.index("shelf")
    boards = trimesh.Trimesh(
        mesh.vertices, mesh.faces[mesh.face_part == shelf], process=True
    ).split(only_watertight=False)
    assert len(boards) == 2


@pytest.mark.parametrize(
    ("prompt", "tiers"), [("a bookcase with 5 shelves", 5), ("three tier shelving", 3)]
)
def test_tier_counts_are_built(prompt, tiers):
    mesh = build_mesh(prompt)
    shelf = mesh.part_names.index("shelf")
    boards = trimesh.Trimesh(mesh.vertices, mesh.faces[mesh.face_part == shelf]).split(
        only_watertight=False
    )
    assert len(boards) == tiers


def test_round_coffee_table_is_low_and_round():
    mesh = build_mesh("I want a round coffee table")
    w, d, h = mesh.extents
    assert w == pytest.approx(d) and 0.35 <= h <= 0.5
    top = mesh.vertices[np.unique(mesh.faces[mesh.face_part == 0])]
    radii = np.linalg.norm(top[:, :2], axis=1)
    assert radii.max() == pytest.approx(w / 2, rel=1e-6)
    assert np.ptp(radii[radii > 0.9 * radii.max()]) < 1e-9  # a circle, not a square


def test_same_prompt_and_seed_give_the_same_mesh_and_seeds_vary_it():
    a, b = build_mesh("a stool", seed=3), build_mesh("a stool", seed=3)
    assert a == b
    sizes = {tuple(np.round(build_mesh("a stool", seed=s).extents, 4)) for s in range(5)}
    assert len(sizes) > 1


def test_stated_sizes_win():
    assert build_mesh("a lamp 80 cm tall").extents[2] == pytest.approx(0.8)
    w, d, _ = build_mesh("a 1.2 m wide table, 70 cm deep").extents
    assert (w, d) == (pytest.approx(1.2), pytest.approx(0.7))
    assert build_mesh("a 30 inch bar stool").extents[2] == pytest.approx(0.762, rel=1e-3)


def test_size_words_change_proportions():
    wide = build_mesh("a wide bowl").extents[0]
    plain = build_mesh("a bowl").extents[0]
    assert wide > 1.2 * plain
    assert build_mesh("a floor lamp").extents[2] > 1.4 > build_mesh("a table lamp").extents[2]
    assert build_mesh("a tall shelf").extents[2] > build_mesh("a low shelf").extents[2]


def test_optional_parts_follow_the_prompt():
    assert "armrest" in build_mesh("a chair with armrests").part_names
    assert "armrest" not in build_mesh("a chair with no arms").part_names
    assert "backrest" not in build_mesh("a chair without a backrest").part_names
    assert "lid" in build_mesh("a trash can with a lid").part_names
    assert "backrest" in build_mesh("a garden bench").part_names
    assert "shelf" in build_mesh("a coffee table with a lower shelf").part_names
    for seed in range(4):
        assert "shelf" in build_mesh("a two-tier side table", seed=seed).part_names
        assert "shelf" in build_mesh("a pedestal table with a shelf", seed=seed).part_names
    for seed in range(4):
        legs = build_mesh("a three legged stool", seed=seed)
        leg = legs.part_names.index("leg")
        pieces = trimesh.Trimesh(legs.vertices, legs.faces[legs.face_part == leg]).split(
            only_watertight=False
        )
        assert len(pieces) == 3


@pytest.mark.parametrize("category", sorted(CATEGORIES))
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_category_builds_closed_parts_on_the_ground(category, seed):
    mesh = build_mesh(f"a {category}", seed=seed)
    assert len(mesh.faces) > 0 and np.isfinite(mesh.vertices).all()
    assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
    assert 0.1 < mesh.extents.max() < 2.5
    # every piece is a closed, outward-facing solid
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)  # pieces keep own vertices
    for body in tm.split(only_watertight=False):
        assert body.is_watertight and body.volume > 0


@pytest.mark.parametrize("prompt", sorted(PAPER_PROMPTS))
def test_survives_voxelization_at_ten_centimetres(prompt):
    mesh = build_mesh(prompt)
    grid = mesh.to_trimesh().voxelized(pitch=0.1)
    occupied = grid.matrix.sum()
    cells_along = np.ceil(mesh.extents / 0.1)
    assert occupied >= 4
    assert (np.array(grid.matrix.shape) >= cells_along - 1).all()


def test_chair_voxels_show_a_seat_and_a_back():
    mesh = build_mesh("Make me a chair")
    m = mesh.to_trimesh().voxelized(pitch=0.1).matrix  # x, y, z
    layers = m.sum(axis=(0, 1))
    seat_layer = int(np.argmax(layers))
    assert 3 <= seat_layer <= 5  # the seat is the fullest layer, about 0.45 m up
    assert layers[-1] > 0 and layers[-1] < layers[seat_layer]  # the backrest reaches the top


def test_bad_seed_is_a_prompt_error():
    with pytest.raises(t2a.PromptError, match="seed"):
        build_mesh("a chair", seed=-1)


WORDS = ["tall", "low", "wide", "narrow", "small", "large", "deep", "round", "square", "long"]


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(sorted(CATEGORIES)),
    st.integers(0, 2**32 - 1),
    st.lists(st.sampled_from(WORDS), max_size=3, unique=True),
)
def test_any_category_seed_and_words_give_a_sound_mesh(category, seed, words):
    prompt = " ".join(["a", *words, category])
    mesh = build_mesh(prompt, seed=seed, sections=12)
    assert np.isfinite(mesh.vertices).all()
    assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
    largest = max(hi for _, hi in LIMITS[category])  # the category's size limits
    smallest = min(lo for lo, _ in LIMITS[category])  # a tray is a few cm tall
    assert mesh.extents.min() >= min(0.05, smallest) - 1e-6
    assert mesh.extents.max() <= largest + 1e-6
    assert mesh.face_part is not None and (mesh.face_part >= 0).all()
    assert build_mesh(prompt, seed=seed, sections=12) == mesh


@given(
    st.lists(st.floats(0.02, 1.0), min_size=2, max_size=8),  # inner radius stays off the axis
    st.floats(0.002, 0.01),
    st.integers(6, 40),
)
def test_revolved_walls_are_closed_solids(radii, wall, sections):
    heights = np.linspace(0.0, 0.1 * len(radii), len(radii))
    outer = np.column_stack([radii, heights])
    inner = np.column_stack([np.asarray(radii) - wall, heights])[::-1]
    builder = PartsBuilder(sections=sections)
    builder.revolve("wall", np.vstack([outer, inner]))
    builder.frustum("bottom", radii[0], radii[0] * 0.5, 0.0, 0.02)
    mesh = builder.build()
    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    for body in tm.split(only_watertight=False):
        assert body.is_watertight and body.volume > 0


@pytest.mark.parametrize("prompt", ["a square stool with rungs", "a round bar stool"])
def test_stool_rails_join_neighbouring_legs(prompt):
    mesh = build_mesh(prompt)
    rail = mesh.part_names.index("stretcher")
    points = mesh.vertices[np.unique(mesh.faces[mesh.face_part == rail])]
    # rails run around the legs, never across the middle of the stool
    assert np.linalg.norm(points[:, :2], axis=1).min() > 0.25 * mesh.extents[0] / 2


EXPECTED_PARTS = {
    "an armchair": {"seat", "backrest", "armrest", "leg"},
    "a stool": {"seat", "leg"},
    "a park bench": {"seat", "backrest", "leg"},
    "a dining table": {"tabletop", "leg"},
    "a coffee table": {"tabletop"},
    "a desk": {"tabletop"},
    "a floor lamp": {"base", "pole", "shade"},
    "a bookcase": {"side", "shelf", "back"},
    "a waste bin with a lid": {"wall", "bottom", "rim", "lid"},
    "a deep bowl": {"wall", "bottom", "rim"},
    "a vase": {"wall", "bottom", "rim"},
    "a crate": {"wall", "bottom"},
}


@pytest.mark.parametrize("prompt", sorted(EXPECTED_PARTS))
def test_every_seed_keeps_the_parts_that_matter(prompt):
    for seed in range(5):
        assert EXPECTED_PARTS[prompt] <= set(build_mesh(prompt, seed=seed).part_names)


def test_generated_meshes_round_trip_through_json():
    mesh = build_mesh("Make me a chair")
    assert t2a.Mesh.model_validate_json(mesh.model_dump_json()) == mesh
