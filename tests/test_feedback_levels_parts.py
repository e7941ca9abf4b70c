"""Feedback on levels, on parts beyond the panelled ones, and on wrong input types.

Levels said without a part ("the top one"), requests that continue the design
("and the legs"), level counts that are zero or more than exist, a shelf's
back, a container's inner walls (reachable or not), and arguments of the
wrong type. The phrasings here are written for these tests only.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from assign_objects import OBJECTS, build, labels_of, parts_of
from t2a.reason.requests import Selection, parse_request


def _design(name, prompt, boxes=None):
    grid, faces = build(boxes if boxes is not None else OBJECTS[name]())
    return grid, faces, t2a.assign(prompt, faces, grid=grid)


def _levels(faces, labels):
    return sorted(labels, key=lambda label: faces.region(label).centroid[2])


# --- "the top one" with no part named before -----------------------------------------


@pytest.mark.parametrize(
    ("text", "keep"),
    [
        ("I'd rather not have the top one", slice(None, -1)),
        ("drop the uppermost one please", slice(None, -1)),
        ("skip the bottom one", slice(1, None)),
        ("leave the lowest two bare", slice(2, None)),
        ("just the top, please", slice(-1, None)),
    ],
)
def test_a_bare_level_word_names_a_level_of_the_boards(text, keep):
    grid, faces, a = _design("shelf", "a bookcase")
    levels = _levels(faces, a.labels)
    b = t2a.feedback(a, text, faces, grid=grid)
    assert set(b.labels) == set(levels[keep])


def test_a_removal_counts_among_the_levels_that_carry_panels():
    grid, faces, a = _design("shelf", "a bookcase")
    levels = _levels(faces, a.labels)
    low = t2a.feedback(a, "keep only the three lowest boards", faces, grid=grid)
    assert set(low.labels) == set(levels[:3])
    fewer = t2a.feedback(low, "on second thought, lose the highest one", faces, grid=grid)
    assert set(fewer.labels) == set(levels[:2])
    assert "panelled level" in fewer.notes[1]
    # A removal after a set counts among all the levels again.
    every = t2a.feedback(low, "panel all the boards except the highest one", faces, grid=grid)
    assert set(every.labels) == set(levels[:-1])


def test_a_bare_level_word_is_the_whole_part_on_objects_without_levels():
    grid, faces, a = _design("lamp", "a lamp")
    b = t2a.feedback(a, "I'd rather not have the top one", faces, grid=grid)
    assert not labels_of(faces, "shade") & set(b.labels)
    grid, faces, a = _design("table", "a table")
    c = t2a.feedback(a, "the top one alone is fine", faces, grid=grid)
    assert parts_of(faces, c.labels) == {"tabletop"}


def test_not_the_top_one_on_a_real_bookcase(shared_meshes):
    mesh = t2a.normalize(t2a.load_mesh(shared_meshes / "cube_bookcase.obj"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, 0.1)
        faces = t2a.label_faces(grid)
    a = t2a.assign("a cube bookcase", faces, grid=grid)
    levels = {}
    for label in a.labels:
        levels.setdefault(round(faces.region(label).centroid[2], 3), set()).add(label)
    assert len(levels) >= 3
    b = t2a.feedback(a, "we can do without the highest one", faces, grid=grid)
    assert set(b.labels) == set(a.labels) - levels[max(levels)]
    two = t2a.feedback(a, "only the two lowest tiers", faces, grid=grid)
    heights = sorted(levels)
    assert set(two.labels) == levels[heights[0]] | levels[heights[1]]
    one = t2a.feedback(two, "we can do without the highest one", faces, grid=grid)
    assert set(one.labels) == levels[heights[0]]
    # The bookcase is open at the back and the front: there is no back to find.
    with pytest.raises(t2a.AssignmentError, match="open at the back"):
        t2a.feedback(a, "the rear could use panels too", faces, grid=grid)


def test_a_level_on_an_object_without_levels_says_so():
    grid, faces, a = _design("chair", "a chair")
    with pytest.raises(t2a.AssignmentError, match=r"names a level, but a chair has no levels"):
        t2a.feedback(a, "get rid of the highest one", faces, grid=grid)
    with pytest.raises(t2a.AssignmentError, match="must be a string"):
        parse_request(3.5)


# --- requests that continue the design -----------------------------------------------


@pytest.mark.parametrize("text", ["and the legs", "And the legs, please.", "plus the legs"])
def test_a_leading_and_or_plus_adds(text):
    grid, faces, a = _design("table", "a table")
    b = t2a.feedback(a, text, faces, grid=grid)
    assert set(a.labels) < set(b.labels)
    assert "tabletop" in parts_of(faces, b.labels) and "leg" in parts_of(faces, b.labels)


def test_as_well_as_adds():
    grid, faces, a = _design("chair", "a chair")
    b = t2a.feedback(a, "as well, the legs", faces, grid=grid)
    assert parts_of(faces, b.labels) == {"seat", "backrest", "leg"}


def test_and_after_a_clause_keeps_that_clause_operation():
    grid, faces, a = _design("chair", "a chair")
    b = t2a.feedback(a, "no panels on the seat, and the backrest", faces, grid=grid)
    assert b.labels == ()


# --- counting levels --------------------------------------------------------------------


def test_the_first_n_levels_are_n_levels():
    grid, faces, a = _design("shelf", "a bookcase")
    levels = _levels(faces, a.labels)
    assert len(levels) == 4
    b = t2a.feedback(a, "the first three boards and that's it", faces, grid=grid)
    assert set(b.labels) == set(levels[:3])
    c = t2a.feedback(a, "just the first two layers from the top", faces, grid=grid)
    assert set(c.labels) == set(levels[-2:])
    d = t2a.feedback(a, "only the second one from the bottom", faces, grid=grid)
    assert set(d.labels) == {levels[1]}


@pytest.mark.parametrize("text", ["keep only the lowest 0 boards", "the top zero shelves only"])
def test_zero_levels_are_refused(text):
    grid, faces, a = _design("shelf", "a bookcase")
    with pytest.raises(t2a.AssignmentError, match=r"selects no level.*remove all panels"):
        t2a.feedback(a, text, faces, grid=grid)


def test_more_levels_than_exist_warn_and_say_how_many():
    grid, faces, a = _design("shelf", "a bookcase")
    with pytest.warns(t2a.T2AWarning, match="only 4 levels"):
        b = t2a.feedback(a, "panels on the lowest seven tiers only", faces, grid=grid)
    assert set(b.labels) == set(a.labels)
    assert any("only 4 levels" in note for note in b.notes)


def test_a_coarse_bookcase_with_one_tier_warns(shared_meshes):
    mesh = t2a.normalize(t2a.load_mesh(shared_meshes / "cube_bookcase.obj"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, 0.4)  # one board level left at this pitch
        faces = t2a.label_faces(grid)
    a = t2a.assign("a cube bookcase", faces, grid=grid)
    with pytest.warns(t2a.T2AWarning, match=r"only 1 level .*finer pitch"):
        t2a.feedback(a, "the two lowest shelves only", faces, grid=grid)


# --- a shelf's back ------------------------------------------------------------------


def test_the_back_of_a_shelf_can_be_added_and_removed():
    grid, faces, a = _design("shelf", "a bookcase")
    b = t2a.feedback(a, "please cover the rear as well", faces, grid=grid)
    added = set(b.labels) - set(a.labels)
    assert added and all("back" in faces.region(label).parts for label in added)
    # The largest added face is the outer back sheet, facing away from the front.
    outer = max(added, key=lambda label: faces.region(label).area)
    assert "back" in faces.region(outer).parts and faces.region(outer).direction == "+y"
    assert "back" in b.parts
    c = t2a.feedback(b, "actually leave the back bare", faces, grid=grid)
    assert set(c.labels) == set(a.labels)


def _turned(boxes):
    """The shelf turned a quarter about z (its back now faces +x)."""
    return [(n, (y0, y1, x0, x1, z0, z1)) for n, (x0, x1, y0, y1, z0, z1) in boxes]


def _flipped(boxes):
    """The shelf mirrored front to back (its back now faces -y)."""
    return [(n, (x0, x1, 6 - y1, 6 - y0, z0, z1)) for n, (x0, x1, y0, y1, z0, z1) in boxes]


@pytest.mark.parametrize(("change", "facing"), [(_turned, "+x"), (_flipped, "-y")])
def test_the_back_is_found_whichever_way_the_shelf_faces(change, facing):
    grid, faces, a = _design("shelf", "a bookcase", change(OBJECTS["shelf"]()))
    b = t2a.feedback(a, "put a panel on its back too", faces, grid=grid)
    added = set(b.labels) - set(a.labels)
    outer = max(added, key=lambda label: faces.region(label).area)
    assert faces.region(outer).direction == facing
    assert all("back" in faces.region(label).parts for label in added)


def test_a_closed_all_round_object_has_no_back_to_tell():
    grid, faces = build(OBJECTS["trash can"]())
    a = t2a.assign("storage", faces, grid=grid, object="shelf")
    with pytest.raises(t2a.AssignmentError, match="closed on every side"):
        t2a.feedback(a, "panel the back as well", faces, grid=grid, object="shelf")


# --- a table's apron ------------------------------------------------------------------


def _generated(prompt, cubes=10):
    generate = getattr(t2a, "generate", None)
    if generate is None:
        pytest.skip("t2a.generate unavailable")
    mesh = t2a.normalize(generate(prompt))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, float(np.ptp(mesh.vertices, axis=0).max()) / cubes)
        faces = t2a.label_faces(grid)
    return grid, faces, t2a.assign(prompt, faces, grid=grid)


def test_the_apron_under_a_desk_top_can_be_named():
    grid, faces, a = _generated("a desk")
    b = t2a.feedback(a, "could the skirt under the top get panels as well", faces, grid=grid)
    added = set(b.labels) - set(a.labels)
    assert added and all(faces.region(label).parts == ("apron",) for label in added)
    assert b.parts == ("top", "apron")


def test_an_apron_merged_with_the_legs_is_reported_not_guessed():
    grid, faces, a = _generated("a dining table")
    with pytest.raises(t2a.AssignmentError, match="merged with the legs"):
        t2a.feedback(a, "panel the apron too", faces, grid=grid)


# --- containers ------------------------------------------------------------------------


def _inward(faces, labels):
    for label in labels:
        r = faces.region(label)
        axis = {"x": 0, "y": 1}[r.direction[1]]
        sign = 1 if r.direction[0] == "+" else -1
        centre = np.mean([faces.region(x).centroid for x in faces.labels], axis=0)
        yield sign * (centre[axis] - r.centroid[axis]) > 0


def test_reachable_inner_walls_of_a_bin_can_get_panels():
    grid, faces, a = _design("trash can", "a waste bin")
    b = t2a.feedback(a, "line the interior walls with panels too", faces, grid=grid)
    added = set(b.labels) - set(a.labels)
    assert added and all(_inward(faces, added))
    assert "inner wall" in b.parts
    only = t2a.feedback(a, "only the inside please", faces, grid=grid)
    assert set(only.labels) == added


def _deep_narrow_bin():
    """Walls 0.55 m high around a 0.1 m gap: the robot cannot reach inside."""
    return [
        ("bottom", (0, 4, 0, 4, 0, 1)),
        ("wall", (0, 4, 0, 1, 1, 12)),
        ("wall", (0, 4, 3, 4, 1, 12)),
        ("wall", (0, 1, 1, 3, 1, 12)),
        ("wall", (3, 4, 1, 3, 1, 12)),
    ]


def test_unreachable_inner_walls_are_explained():
    grid, faces, a = _design("trash can", "a waste bin", _deep_narrow_bin())
    with pytest.raises(t2a.AssignmentError, match="cannot be reached by the robot"):
        t2a.feedback(a, "could the inside walls get panels", faces, grid=grid)


def _narrowing_bin():
    """Thin walls 0.5 m apart on top of thick ones 0.2 m apart (unreachable inside)."""
    boxes = [("bottom", (0, 12, 0, 12, 0, 1))]
    for lo, hi, t in ((1, 6, 4), (6, 12, 1)):
        boxes += [
            ("wall", (0, 12, 0, t, lo, hi)),
            ("wall", (0, 12, 12 - t, 12, lo, hi)),
            ("wall", (0, t, t, 12 - t, lo, hi)),
            ("wall", (12 - t, 12, t, 12 - t, lo, hi)),
        ]
    return boxes


def test_partly_reachable_inner_walls_say_what_stays_bare():
    grid, faces, a = _design("trash can", "a waste bin", _narrowing_bin())
    b = t2a.feedback(a, "the inside walls want panels too", faces, grid=grid)
    added = set(b.labels) - set(a.labels)
    assert added and all(_inward(faces, added))
    assert all(faces.region(label).centroid[2] > 0.3 for label in added)
    assert "cannot be reached by the robot" in b.notes[1]


def test_a_planter_panels_its_bottom_and_a_trash_can_does_not():
    _g, faces, planter = _design("trash can", "a planter for tomatoes")
    assert planter.parts == ("wall", "bottom")
    _grid, _faces, bin_ = _design("trash can", "a kitchen trash can")
    assert bin_.parts == ("wall",)
    (floor,) = set(planter.labels) - set(bin_.labels)
    assert faces.region(floor).direction == "+z" and faces.region(floor).parts == ("bottom",)
    assert all(faces.region(label).direction != "+z" for label in bin_.labels)


# --- wrong types -------------------------------------------------------------------------


def test_a_prompt_or_request_that_is_not_text_says_it_must_be_a_string():
    grid, faces, a = _design("chair", "a chair")
    with pytest.raises(t2a.PromptError, match=r"must be a string.*got int"):
        t2a.assign(42, faces, grid=grid)
    with pytest.raises(t2a.AssignmentError, match=r"must be a string.*got int"):
        t2a.feedback(a, 42, faces, grid=grid)
    with pytest.raises(t2a.AssignmentError, match=r"must be a string.*got NoneType"):
        t2a.feedback(a, None, faces, grid=grid)


# --- properties of level selections --------------------------------------------------

_COUNT_WORDS = {2: "two", 3: "three", 4: "four", 5: "five", 7: "seven", 10: "ten", 12: "twelve"}


@settings(max_examples=100, deadline=None)
@given(
    n=st.integers(0, 12),
    count=st.integers(1, 15),
    end=st.sampled_from(["bottom", "top"]),
)
def test_a_count_picks_that_many_levels_from_its_end_or_all_there_are(n, count, end):
    levels = [(i,) for i in range(n)]
    picked = Selection(end, count).pick(levels)
    assert len(picked) == min(count, n)
    assert picked == (levels[:count] if end == "bottom" else levels[::-1][:count])


@settings(max_examples=100, deadline=None)
@given(
    count=st.sampled_from(sorted(_COUNT_WORDS)),
    digits=st.booleans(),
    end=st.sampled_from([("lowest", "bottom"), ("bottom", "bottom"), ("upper", "top")]),
    noun=st.sampled_from(["tiers", "shelves", "boards", "levels", "layers"]),
    form=st.sampled_from(["only the {end} {n} {noun}", "just the {n} {end} {noun} please"]),
)
def test_counted_levels_read_as_that_count(count, digits, end, noun, form):
    n = str(count) if digits else _COUNT_WORDS[count]
    request = parse_request(form.format(end=end[0], n=n, noun=noun))
    (edit,) = request.edits
    (target,) = edit.targets
    assert edit.op == "set" and target.part == "shelf"
    assert target.select == Selection(end[1], count)


@settings(max_examples=50, deadline=None)
@given(
    count=st.sampled_from(sorted(_COUNT_WORDS)),
    noun=st.sampled_from(["tiers", "shelves", "boards", "levels"]),
    top=st.booleans(),
)
def test_the_first_n_levels_count_from_the_bottom_unless_told(count, noun, top):
    text = f"the first {_COUNT_WORDS[count]} {noun} " + ("from the top" if top else "only")
    (target,) = parse_request(text).edits[0].targets
    assert target.select == Selection("top" if top else "bottom", count)


@pytest.mark.parametrize("zero", ["0", "zero"])
@pytest.mark.parametrize("form", ["only the bottom {z} tiers", "the top {z} one", "the first {z}"])
def test_zero_levels_never_parse(zero, form):
    with pytest.raises(t2a.AssignmentError):
        parse_request(form.format(z=zero))
