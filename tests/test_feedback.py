"""Conversational feedback (task 3) with the offline reader, and the revision history."""

from __future__ import annotations

import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from assign_objects import OBJECTS, build, labels_of, parts_of
from t2a.reason.requests import parse_request


def _design(name, prompt, method="heuristic"):
    grid, faces = build(OBJECTS[name]() if name != "chair+arms" else OBJECTS["chair"](arms=True))
    return grid, faces, t2a.assign(prompt, faces, grid=grid, method=method)


def _revise(a, text, faces, grid):
    b = t2a.feedback(a, text, faces, grid=grid)
    assert b.revision == a.revision + 1 and b.feedback == text
    assert set(b.labels) <= set(faces.labels)
    return b


# --- the paper's requests -----------------------------------------------------------


def test_panels_only_on_the_seat():
    grid, faces, a = _design("chair", "Make me a chair")
    b = _revise(a, "panels only on the seat", faces, grid)
    assert parts_of(faces, b.labels) == {"seat"} and b.parts == ("seat",)
    assert "read 'panels only on the seat' as: set seat" in b.notes[0]


def test_no_panels_on_the_backrest():
    grid, faces, a = _design("chair", "Make me a chair")
    b = _revise(a, "no panels on the backrest", faces, grid)
    assert parts_of(faces, b.labels) == {"seat"}


def test_put_panels_on_the_lampshade():
    grid, faces, a = _design("lamp", "Assemble a lamp", method="rule")
    b = _revise(a, "Put panels on the lampshade", faces, grid)
    assert parts_of(faces, b.labels) == {"shade"}
    assert b.method == "heuristic" and "rule does not revise" in b.notes[0]


def test_only_the_bottom_two_tiers():
    grid, faces, a = _design("shelf", "Build a shelf with three tiers")
    b = _revise(a, "only the bottom two tiers", faces, grid)
    heights = sorted(float(faces.region(label).centroid[2]) for label in b.labels)
    assert len(b.labels) == 2 and heights[-1] < 0.5
    assert parts_of(faces, b.labels) == {"shelf"}


def test_remove_all_panels():
    grid, faces, a = _design("chair", "Make me a chair")
    b = _revise(a, "remove all panels", faces, grid)
    assert b.labels == () and b.parts == ()


def test_also_the_base():
    grid, faces, a = _design("lamp", "Assemble a lamp")
    b = _revise(a, "also the base", faces, grid)
    assert parts_of(faces, b.labels) == {"shade", "base"}
    assert set(a.labels) < set(b.labels)


# --- paraphrases written for this test only ---------------------------------------

CHAIR_PARAPHRASES = {
    "could you take the panels off the back rest?": {"seat"},
    "leave the chair back bare": {"seat"},
    "I'd like the seat to be the only panelled part": {"seat"},
    "just the sitting surface please": {"seat"},
    "get rid of every single panel": set(),
    "the legs need panels as well": {"seat", "backrest", "leg"},
    "keep the seat but drop the backrest": {"seat"},
    "hmm, no backrest panels; the seat is enough": {"seat"},
    "Back support only.": {"backrest"},
    "seat yes, backrest no": {"seat"},
    "no panels on the seat, backrest or legs": set(),
    "panels on the seat, the chair back and the legs": {"seat", "backrest", "leg"},
}


@pytest.mark.parametrize(("text", "parts"), list(CHAIR_PARAPHRASES.items()))
def test_chair_paraphrases(text, parts):
    grid, faces, a = _design("chair", "a chair")
    b = _revise(a, text, faces, grid)
    assert parts_of(faces, b.labels) == parts


def test_everywhere_except_the_legs():
    grid, faces, a = _design("chair", "a chair")
    b = _revise(a, "panels everywhere except on the legs", faces, grid)
    assert not labels_of(faces, "leg") & set(b.labels)
    assert len(b.labels) > len(a.labels)


def test_lamp_and_shelf_paraphrases():
    grid, faces, a = _design("lamp", "a lamp")
    b = _revise(a, "I want the shade covered, and nothing else", faces, grid)
    assert parts_of(faces, b.labels) == {"shade"}
    c = _revise(b, "could the foot get panels too", faces, grid)
    assert parts_of(faces, c.labels) == {"shade", "base"}
    grid, faces, a = _design("shelf", "a bookcase")
    top = _revise(a, "just the highest shelf", faces, grid)
    assert len(top.labels) == 1
    assert faces.region(top.labels[0]).centroid[2] == max(
        faces.region(label).centroid[2] for label in a.labels
    )
    lowest = _revise(a, "panels on the lowest board, none elsewhere", faces, grid)
    assert len(lowest.labels) == 1
    second = _revise(a, "the second level from the top only", faces, grid)
    assert len(second.labels) == 1 and second.labels != top.labels


def test_labels_can_be_named():
    grid, faces, a = _design("chair", "a chair")
    extra = next(label for label in faces.labels if label not in a.labels)
    b = _revise(a, f"add label {extra}", faces, grid)
    assert set(b.labels) == set(a.labels) | {extra}
    c = _revise(b, f"remove face {extra}", faces, grid)
    assert set(c.labels) == set(a.labels)
    with pytest.raises(t2a.AssignmentError, match="no label 999"):
        t2a.feedback(a, "add label 999", faces)


# --- requests it cannot read -------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    ["make it prettier", "more panels please", "no panels on the spaceship", "   ", "?!"],
)
def test_unintelligible_requests_raise_and_suggest(text):
    grid, faces, a = _design("chair", "a chair")
    with pytest.raises(t2a.AssignmentError) as err:
        t2a.feedback(a, text, faces, grid=grid)
    message = str(err.value)
    assert "panels only on the" in message or "say what to change" in message


def test_a_part_the_object_lacks_is_named():
    grid, faces, a = _design("chair", "a chair")
    with pytest.raises(t2a.AssignmentError, match=r"no 'lampshade'.*seat, backrest"):
        t2a.feedback(a, "put panels on the lampshade", faces, grid=grid)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=80))
def test_the_reader_raises_nothing_but_assignment_errors(text):
    try:
        request = parse_request(text)
    except t2a.AssignmentError:
        return
    assert request.edits


# --- history ------------------------------------------------------------------------


def test_history_undo_redo_and_round_trip():
    grid, faces, a = _design("chair", "a chair")
    history = t2a.History(a)
    history.feedback("panels only on the seat", faces, grid=grid)
    history.feedback("also the backrest", faces, grid=grid)
    assert [r.revision for r in history] == [0, 1, 2]
    assert set(history.current.labels) == set(a.labels)
    assert history.undo().revision == 1
    assert parts_of(faces, history.current.labels) == {"seat"}
    again = t2a.History.from_json(history.to_json())
    assert again.current == history.current and again.can_redo
    assert again.redo().revision == 2
    history.feedback("remove all panels", faces, grid=grid)
    assert not history.can_redo and history.current.revision == 2
    history.undo()
    history.undo()
    with pytest.raises(t2a.AssignmentError, match="nothing to undo"):
        history.undo()


def test_history_refuses_out_of_order_revisions():
    _grid, _faces, a = _design("chair", "a chair")
    history = t2a.History(a)
    with pytest.raises(t2a.AssignmentError, match="expects revision 1"):
        history.push(a)
    with pytest.raises(t2a.AssignmentError, match="not a saved assignment history"):
        t2a.History.from_json("{")
    with pytest.raises(t2a.AssignmentError, match="revisions 0, 1, 2"):
        t2a.History.from_dict({"revisions": [a.model_dump(mode="json")] * 2})
    with pytest.raises(t2a.AssignmentError, match="empty"):
        _ = t2a.History().current


_CHAIR = build(OBJECTS["chair"]())
_VOCABULARY = (
    "no not only also the seat back backrest legs panels remove add top bottom two all "
    "except but label 3 please , . shade tiers everything else none lowest"
)
_WORDS = st.sampled_from(_VOCABULARY.split())


@pytest.mark.filterwarnings("ignore::t2a.errors.T2AWarning")
@settings(max_examples=150, deadline=None)
@given(st.one_of(st.text(max_size=60), st.lists(_WORDS, max_size=10).map(" ".join)))
def test_any_text_revises_validly_or_raises_an_assignment_error(text):
    grid, faces = _CHAIR
    a = t2a.assign("a chair", faces, grid=grid)
    try:
        b = t2a.feedback(a, text, faces, grid=grid)
    except t2a.AssignmentError:
        return
    assert set(b.labels) <= set(faces.labels) and b.revision == 1


@pytest.mark.parametrize(
    ("name", "prompt", "text", "parts"),
    [
        ("trash can", "a waste bin", "put the bottom in as well", {"wall", "bottom"}),
        ("trash can", "a waste bin", "only its floor", {"bottom"}),
        ("bowl", "a wide bowl", "Panels only for the bottom", {"bottom"}),
        ("bowl", "a wide bowl", "forget the walls", {"bottom"}),
        ("table", "a dining table", "the legs could use panels too", {"tabletop", "leg", "apron"}),
        ("table", "a dining table", "just the table top", {"tabletop"}),
        ("coffee table", "a coffee table", "add the pedestal", {"tabletop", "leg", "base"}),
    ],
)
def test_paraphrases_on_other_objects(name, prompt, text, parts):
    grid, faces, a = _design(name, prompt)
    b = _revise(a, text, faces, grid)
    assert parts_of(faces, b.labels) == parts


@pytest.mark.parametrize(
    ("prompt", "text", "parts", "mixed"),
    [
        ("Make me a chair", "I want panels on the seat", {"seat"}, set()),
        ("Make me a chair", "no panels on the backrest", {"seat"}, set()),
        ("Assemble a lamp", "Put panels on the lampshade", {"shade"}, set()),
        ("Assemble a lamp", "also the base", {"shade", "base"}, {"pole"}),
        ("Build a shelf with three tiers", "only the bottom two tiers", {"shelf"}, set()),
        ("A wide bowl", "Panels only for the bottom", {"bottom"}, {"wall"}),
        ("a trash can", "remove all panels", set(), set()),
    ],
)
def test_paper_requests_on_parametric_objects(prompt, text, parts, mixed):
    """``mixed``: parts that may share a region with a wanted part (never alone)."""
    generate = getattr(t2a, "generate", None)
    if generate is None:
        pytest.skip("t2a.generate unavailable")
    mesh = t2a.normalize(generate(prompt))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, 0.05)
        faces = t2a.label_faces(grid)
    a = t2a.assign(prompt, faces, grid=grid)
    b = _revise(a, text, faces, grid)
    regions = [faces.region(label) for label in b.labels]
    touched = {p for r in regions for p in r.parts}
    assert parts <= touched <= parts | mixed
    assert all(set(r.parts) & parts for r in regions)
    if text.startswith("only the bottom two"):
        assert len(b.labels) == 2
        assert max(r.centroid[2] for r in regions) < max(
            faces.region(label).centroid[2] for label in a.labels
        )


def test_levels_by_position_and_by_reference():
    grid, faces, a = _design("shelf", "a bookcase")
    z = {label: float(faces.region(label).centroid[2]) for label in a.labels}
    levels = sorted(z, key=z.get)
    but_top = _revise(a, "panels on every tier except the top one", faces, grid)
    assert set(but_top.labels) == set(levels[:-1])
    middle = _revise(a, "only the middle board", faces, grid)
    assert set(middle.labels) == set(levels[1:3])  # four levels: the middle two


@pytest.mark.parametrize("text", ["only the left side", "panels on the front", "the right one"])
def test_left_right_and_front_are_refused_not_guessed(text):
    grid, faces, a = _design("shelf", "a bookcase")
    with pytest.raises(t2a.AssignmentError, match=r"[Nn]ame the labels"):
        t2a.feedback(a, text, faces, grid=grid)


@pytest.mark.parametrize(
    ("text", "keep"),
    [
        ("panel every shelf but the lowest", slice(1, None)),
        ("all tiers except the top two", slice(None, -2)),
        ("the shelves, but not the highest", slice(None, -1)),
        ("I'd prefer the top shelf left empty", slice(None, -1)),
        ("the lowest two boards and nothing else", slice(None, 2)),
    ],
)
def test_levels_named_without_their_part(text, keep):
    grid, faces, a = _design("shelf", "a bookcase")
    levels = sorted(a.labels, key=lambda label: faces.region(label).centroid[2])
    b = _revise(a, text, faces, grid)
    assert set(b.labels) == set(levels[keep])
