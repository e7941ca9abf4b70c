"""The offline heuristic on built things: beds, cabinets, stairs, ladders, houses, mugs...

Each object is made the way a run makes it (`t2a.generate`, fitted to a few
cubes across at a 10 cm cube, voxelized, labeled) and judged by geometry a
user would check on the picture: which faces carry panels, how high, which
way they face. Never by the generator's part names (the heuristic does not
read them, and neither do these tests). Hand-made stairs and ladders of any
proportions (hypothesis) check that the rules are geometric, not tuned to
the generator.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import t2a
from assign_objects import build
from t2a.pipeline.scale import fit_mesh
from t2a.reason.heuristic.descriptors import describe
from t2a.reason.heuristic.recognize import object_for

PITCH = 0.1
SIDEWAYS = ("+x", "-x", "+y", "-y")


def _model(prompt: str, cubes: int, turn: float = 0.0):
    """Grid, labeled faces and descriptors of the generator's object for ``prompt``,
    turned ``turn`` degrees about z, ``cubes`` cubes across its largest extent."""
    mesh = t2a.generate(prompt, seed=0)
    if turn:
        tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
        tm.apply_transform(trimesh.transformations.rotation_matrix(np.radians(turn), [0, 0, 1]))
        mesh = t2a.Mesh(vertices=tm.vertices, faces=tm.faces)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(fit_mesh(mesh, pitch=PITCH, cubes=cubes), PITCH)
        faces = t2a.label_faces(grid)
    return grid, faces, describe(faces, grid)


def _assign(prompt: str, faces, grid):
    """The heuristic's assignment, refusing a "does not recognise" warning."""
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        a = t2a.assign(prompt, faces, grid=grid, method="heuristic")
    assert not [w for w in seen if "does not recognise" in str(w.message)]
    return a


def _panelled(faces, a) -> list[int]:
    """Indices into ``faces.regions`` of the regions that carry panels."""
    chosen = set(a.labels)
    return [i for i, r in enumerate(faces.regions) if r.label in chosen]


def _heights(d, idx) -> list[float]:
    return sorted({round(float(d.z_mid[i]), 3) for i in idx})


# --- recognition ----------------------------------------------------------------------

PHRASINGS = {
    "a bed": "bed",
    "a bunk bed for two kids": "bed",
    "a crib for the baby": "bed",
    "a place for my dog to sleep": "bed",  # no object named: what it is for
    "a staircase": "staircase",
    "a flight of stairs up to the loft": "staircase",
    "five steps": "staircase",
    "a cabinet": "cabinet",
    "a tall wardrobe for my coats": "cabinet",
    "a chest of drawers for the bedroom": "cabinet",
    "a kitchen island with stools": "cabinet",
    "somewhere to hang my clothes": "cabinet",
    "a ladder to reach the top shelf": "ladder",
    "a step ladder": "ladder",
    "something to climb": "ladder",
    "a dog house": "house",
    "a kennel for a big dog": "house",
    "a little birdhouse on a pole": "house",
    "a garden shed": "house",
    "a tower": "tower",
    "a tall lighthouse": "tower",
    "a mug": "mug",
    "a cup of tea": "mug",
    "a coffee mug with a handle": "mug",
    "a step pyramid": "pyramid",
    "a stone archway": "arch",
    "the letter A": "letter",
    "the digit 7": "letter",
    "a serving tray": "tray",
    "a picket fence": "fence",
    "a footbridge over the stream": "bridge",
    "a castle": "castle",
    "a podium": "pedestal",
    "a toy car": "vehicle",
    "a rowboat": "boat",
    "a rocket": "rocket",
    "a snowman": "snowman",
    "a sign": "sign",
    "a garden gate": "fence",
    "a wishing well": "well",
    "a windmill by the river": "windmill",
}


@pytest.mark.parametrize(("prompt", "name"), PHRASINGS.items())
def test_each_family_is_recognised_from_several_phrasings(prompt, name):
    with warnings.catch_warnings():
        warnings.simplefilter("error", t2a.T2AWarning)
        obj, how = object_for(prompt)
    assert obj.name == name, how


@pytest.mark.parametrize(
    ("prompt", "name"),
    [
        ("a bookcase", "shelf"),
        ("a bedside table", "table"),
        ("a step stool", "stool"),
        ("a raised bed for herbs", "planter"),
        ("a salad bowl", "bowl"),
        ("a toy box", "box"),
    ],
)
def test_neighbours_keep_their_own_objects(prompt, name):
    assert object_for(prompt)[0].name == name


# --- the panels of each family ----------------------------------------------------------


@pytest.mark.parametrize("turn", [0.0, 90.0])
def test_staircase_treads_step_up_one_per_height(turn):
    grid, faces, d = _model("a staircase with 4 steps", cubes=8, turn=turn)
    a = _assign("a staircase", faces, grid)
    chosen = _panelled(faces, a)
    assert a.parts == ("tread",)
    assert chosen and all(faces.regions[i].direction == "+z" for i in chosen)
    assert len(_heights(d, chosen)) == len(chosen) >= 3  # one tread per height
    # Every step's top open to the sky is a tread; they climb in one direction.
    open_up = {i for i in range(d.count) if d.up[i] and d.labeled[i] and d.exposed[i] >= 0.5}
    assert set(chosen) == open_up
    axis = 0 if turn else 1
    along = [float(d.centroid[i, axis]) for i in sorted(chosen, key=lambda i: d.z_mid[i])]
    assert along == sorted(along) or along == sorted(along, reverse=True)
    assert "climbing toward" in " ".join(a.notes)


def test_feedback_counts_the_steps_of_a_staircase():
    grid, faces, d = _model("a staircase with 4 steps", cubes=8)
    a = _assign("a staircase", faces, grid)
    heights = _heights(d, _panelled(faces, a))
    b = t2a.feedback(a, "no panel on the bottom step", faces, grid=grid)
    assert _heights(d, _panelled(faces, b)) == heights[1:]
    c = t2a.feedback(a, "only the top two treads", faces, grid=grid)
    assert _heights(d, _panelled(faces, c)) == heights[-2:]


def test_ladder_panels_lie_on_the_rungs_between_its_rails():
    grid, faces, d = _model("a ladder with 6 rungs", cubes=16)
    a = _assign("a ladder", faces, grid)
    chosen = _panelled(faces, a)
    assert a.parts == ("rung",)
    assert all(faces.regions[i].direction == "+z" for i in chosen)
    # Below the top, held between rails rising on both sides, several heights.
    assert all(d.z_mid[i] < d.height - 0.5 * PITCH for i in chosen)
    assert all(d.held[i] > 0 for i in chosen)
    assert len(_heights(d, chosen)) >= 3


def test_a_ladder_too_coarse_for_its_rungs_says_so():
    grid, faces, _d = _model("a ladder", cubes=8)
    a = _assign("a ladder", faces, grid)
    assert a.labels == ()
    assert any("merge with the rails" in n for n in a.notes)


def test_bed_panels_the_mattress_and_the_headboard_face_toward_it():
    grid, faces, d = _model("a bed", cubes=10)
    a = _assign("a bed", faces, grid)
    chosen = _panelled(faces, a)
    up = [i for i in chosen if d.up[i]]
    side = [i for i in chosen if d.vertical[i]]
    assert a.parts == ("mattress", "headboard")
    # The mattress: the largest upward surface, and nothing narrow (headboard tops).
    largest = max((i for i in range(d.count) if d.up[i] and d.labeled[i]), key=lambda i: d.area[i])
    assert largest in up and all(d.width[i] >= 2 for i in up)
    # The headboard: faces rising above the mattress, looking back at it.
    mattress_z = max(d.z_mid[i] for i in up)
    assert side and all(d.z_min[i] >= mattress_z - 0.5 * PITCH for i in side)
    middle = np.average(d.centroid[up, :2], axis=0, weights=d.area[up])
    for i in side:
        normal = np.array(
            {"+x": (1, 0), "-x": (-1, 0), "+y": (0, 1), "-y": (0, -1)}[faces.regions[i].direction]
        )
        assert normal @ (middle - d.centroid[i, :2]) > 0


def test_bunk_bed_has_a_mattress_at_two_heights_and_feedback_picks_one():
    grid, faces, d = _model("a bunk bed", cubes=10)
    a = _assign("a bunk bed", faces, grid)
    up = [i for i in _panelled(faces, a) if d.up[i]]
    assert len(_heights(d, up)) == 2
    top = t2a.feedback(a, "only the top bunk", faces, grid=grid)
    kept = [i for i in _panelled(faces, top) if d.up[i]]
    assert _heights(d, kept) == [max(_heights(d, up))]


@pytest.mark.parametrize("prompt", ["a cabinet", "a wardrobe", "a dresser", "a kitchen island"])
def test_closed_cases_get_their_top_and_their_front_not_their_sides(prompt):
    grid, faces, d = _model(prompt, cubes=10)
    a = _assign(prompt, faces, grid)
    chosen = {faces.regions[i].direction for i in _panelled(faces, a)}
    assert {"top", "door"} <= set(a.parts)
    assert chosen == {"+z", "-y"}  # the top, and the front (the build frame's -y)
    top = max(range(d.count), key=lambda i: (d.up[i] and d.labeled[i], d.z_mid[i]))
    assert faces.regions[top].label in a.labels
    assert any("build frame's front" in n for n in a.notes)


def test_feedback_on_a_cabinet_names_its_doors():
    grid, faces, _d = _model("a cupboard", cubes=10)
    a = _assign("a cupboard", faces, grid)
    top_only = t2a.feedback(a, "no panels on the doors", faces, grid=grid)
    assert {faces.region(label).direction for label in top_only.labels} == {"+z"}
    back = t2a.feedback(top_only, "also the doors", faces, grid=grid)
    assert set(back.labels) == set(a.labels)


@pytest.mark.parametrize("prompt", ["a house", "a dog house", "a shed", "a birdhouse"])
def test_houses_get_their_roof_and_their_walls(prompt):
    grid, faces, d = _model(prompt, cubes=10)
    a = _assign(prompt, faces, grid)
    chosen = set(_panelled(faces, a))
    assert a.parts == ("roof", "outer wall")
    # The roof: every upward surface open to the sky in the upper half, the ridge too.
    roof = {
        i
        for i in range(d.count)
        if d.up[i] and d.labeled[i] and d.exposed[i] >= 0.5 and d.band[i] >= 0.5
    }
    assert roof and roof <= chosen
    assert max(roof, key=lambda i: d.z_mid[i]) in chosen
    # The walls face out on every side; a post or a foot under a birdhouse does not.
    walls = [i for i in chosen if d.vertical[i] and d.z_max[i] - d.z_min[i] > 2 * PITCH]
    assert {faces.regions[i].direction for i in walls} == set(SIDEWAYS)
    assert all(d.outward[i] > 0 for i in walls)
    eave = min(d.z_mid[i] for i in roof)
    assert all(d.z_max[i] >= eave - 1.5 * PITCH for i in walls)


def test_no_panel_on_the_roof_leaves_the_walls():
    grid, faces, _d = _model("a house", cubes=10)
    a = _assign("a house", faces, grid)
    b = t2a.feedback(a, "no panels on the roof", faces, grid=grid)
    assert b.labels and all(faces.region(label).direction != "+z" for label in b.labels)
    assert b.parts == ("outer wall",)


def test_mug_gets_its_outer_walls_and_inner_bottom_not_its_handle():
    grid, faces, d = _model("a mug", cubes=10)
    a = _assign("a mug", faces, grid)
    chosen = _panelled(faces, a)
    assert a.parts == ("wall", "bottom")
    bottoms = [i for i in chosen if d.up[i]]
    assert bottoms and all(d.enclosed[i] >= 0.5 for i in bottoms)
    assert all(d.outward[i] > 0 for i in chosen if d.vertical[i])
    # The handle sticks out on one side: its outermost face stays bare.
    axis = int(np.argmax(d.size[:2]))
    far = max((i for i in range(d.count) if d.labeled[i]), key=lambda i: abs(d.centroid[i, axis]))
    assert far not in chosen
    with_handle = t2a.feedback(a, "also the handle", faces, grid=grid)
    assert faces.regions[far].label in with_handle.labels


def test_tower_gets_its_walls_and_its_top_platform():
    grid, faces, d = _model("a tower", cubes=10)
    a = _assign("a tower", faces, grid)
    chosen = _panelled(faces, a)
    assert set(a.parts) == {"outer wall", "top"}
    assert {faces.regions[i].direction for i in chosen} == {"+z", *SIDEWAYS}
    assert max(range(d.count), key=lambda i: d.z_mid[i] if d.up[i] else -1) in chosen


def test_pyramid_gets_the_top_of_every_tier_and_arch_its_lintel():
    grid, faces, d = _model("a step pyramid", cubes=10)
    a = _assign("a step pyramid", faces, grid)
    chosen = _panelled(faces, a)
    assert all(d.up[i] for i in chosen) and len(_heights(d, chosen)) >= 3
    grid, faces, d = _model("an arch", cubes=10)
    a = _assign("an arch", faces, grid)
    (only,) = _panelled(faces, a)
    assert d.up[only] and d.z_mid[only] == pytest.approx(d.height)


@pytest.mark.parametrize("prompt", ["a tray", "a boat"])
def test_a_tray_or_a_boat_too_shallow_for_a_walled_floor_carries_on_its_deck(prompt):
    grid, faces, d = _model(prompt, cubes=10)
    a = _assign(prompt, faces, grid)
    chosen = _panelled(faces, a)
    up = [i for i in range(d.count) if d.up[i] and d.labeled[i] and d.exposed[i] >= 0.5]
    largest = max(up, key=lambda i: d.area[i])
    assert largest in chosen
    assert all(d.outward[i] > 0 for i in chosen if d.vertical[i])


@pytest.mark.parametrize("prompt", ["a picket fence", "a sign", "the letter A"])
def test_flat_things_are_panelled_on_the_faces_they_are_seen_by(prompt):
    grid, faces, d = _model(prompt, cubes=10)
    a = _assign(prompt, faces, grid)
    chosen = _panelled(faces, a)
    thin = int(np.argmin(d.size[:2]))
    assert chosen and all(d.vertical[i] and d.direction[i] // 2 == thin for i in chosen)


# --- hand-made stairs and ladders of any proportions ---------------------------------------


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    steps=st.integers(2, 6),
    rise=st.integers(1, 3),
    going=st.integers(1, 3),
    width=st.integers(2, 6),
)
def test_any_flight_of_stairs_gets_one_tread_per_step(steps, rise, going, width):
    boxes = [
        ("step", (0, width, k * going, steps * going, 0, (k + 1) * rise)) for k in range(steps)
    ]
    grid, faces = build(boxes)
    a = t2a.assign("stairs", faces, grid=grid)
    chosen = [faces.region(label) for label in a.labels]
    assert all(r.direction == "+z" for r in chosen)
    assert sorted(round(float(r.centroid[2]), 4) for r in chosen) == [
        round(float(grid.origin[2] + grid.pitch * ((k + 1) * rise - 0.5)), 4) for k in range(steps)
    ]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rungs=st.integers(2, 7), gap=st.integers(2, 4), span=st.integers(1, 5))
def test_any_ladder_gets_panels_on_its_rungs_only(rungs, gap, span):
    tall = (rungs + 1) * gap + 1
    boxes = [("rail", (0, 1, 0, 1, 0, tall)), ("rail", (span + 1, span + 2, 0, 1, 0, tall))]
    boxes += [("rung", (1, span + 1, 0, 1, k * gap, k * gap + 1)) for k in range(1, rungs + 1)]
    grid, faces = build(boxes)
    a = t2a.assign("a ladder", faces, grid=grid)
    chosen = [faces.region(label) for label in a.labels]
    assert {p for r in chosen for p in r.parts} == {"rung"}  # judged by the truth only
    assert len(chosen) == rungs and all(r.direction == "+z" for r in chosen)
