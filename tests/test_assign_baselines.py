"""The paper's baselines: `rule` (every upward face) and `random` (a seeded subset)."""

from __future__ import annotations

import pytest

import t2a
from assign_objects import OBJECTS, build, parts_of
from t2a.reason.baselines import random_count
from test_assign_heuristic import PROMPTS, judge


@pytest.mark.parametrize("name", list(OBJECTS))
def test_rule_is_every_upward_labeled_face(name):
    _grid, faces = build(OBJECTS[name]())
    a = t2a.assign(PROMPTS[name], faces, method="rule")
    up = {r.label for r in faces.regions if r.label and r.direction == "+z"}
    assert set(a.labels) == up and a.method == "rule"


@pytest.mark.parametrize("name", ["table", "shelf"])
def test_rule_is_right_on_horizontal_objects(name):
    _grid, faces = build(OBJECTS[name]())
    judge(faces, t2a.assign(PROMPTS[name], faces, method="rule"), name)


@pytest.mark.parametrize("name", ["chair", "lamp", "trash can"])
def test_rule_is_wrong_where_the_paper_says(name):
    grid, faces = build(OBJECTS[name]())
    rule = t2a.assign(PROMPTS[name], faces, method="rule")
    heuristic = t2a.assign(PROMPTS[name], faces, grid=grid)
    judge(faces, heuristic, name)
    # The functional faces of these objects stand upright; the rule never picks one.
    assert all(faces.region(label).direction == "+z" for label in rule.labels)
    assert any(faces.region(label).direction != "+z" for label in heuristic.labels)


def test_rule_puts_panels_on_a_lamp_base():
    _grid, faces = build(OBJECTS["lamp"]())
    rule = t2a.assign("a lamp", faces, method="rule")
    assert "base" in parts_of(faces, rule.labels)


def test_rule_on_a_chair_misses_the_backrest_face():
    _grid, faces = build(OBJECTS["chair"]())
    rule = t2a.assign("a chair", faces, method="rule")
    assert all(faces.region(label).direction == "+z" for label in rule.labels)
    assert "backrest" in parts_of(faces, rule.labels)  # only its narrow top edge


def test_random_is_seeded_and_draws_as_many_as_the_rule():
    _grid, faces = build(OBJECTS["bowl"]())
    a = t2a.assign("a bowl", faces, method="random", seed=3)
    b = t2a.assign("a bowl", faces, method="random", seed=3)
    c = t2a.assign("a bowl", faces, method="random", seed=4)
    rule = t2a.assign("a bowl", faces, method="rule")
    assert a.labels == b.labels and a.labels != c.labels
    assert len(a.labels) == len(rule.labels)
    assert set(a.labels) <= set(faces.labels)
    assert "seed 3" in a.notes[0]


def test_random_count_and_fraction():
    _grid, faces = build(OBJECTS["shelf"]())
    n = len(faces.labels)
    assert len(t2a.assign("x", faces, method="random", count=2).labels) == 2
    assert len(t2a.assign("x", faces, method="random", count=10_000).labels) == n
    assert len(t2a.assign("x", faces, method="random", fraction=0.5).labels) == round(n / 2)
    with pytest.raises(t2a.AssignmentError, match="either count or fraction"):
        t2a.assign("x", faces, method="random", count=2, fraction=0.5)
    with pytest.raises(t2a.T2AError, match="bad option"):
        t2a.assign("x", faces, method="random", count=-1)


def test_random_count_rule():
    assert random_count(0, 0) == 0
    assert random_count(10, 0) == 1
    assert random_count(10, 4) == 4
    assert random_count(3, 7) == 3


def test_feedback_on_a_baseline_goes_to_the_heuristic_without_its_options():
    grid, faces = build(OBJECTS["chair"]())
    a = t2a.assign("a chair", faces, method="random", seed=5)
    b = t2a.feedback(a, "panels only on the seat", faces, grid=grid, seed=5)
    assert b.method == "heuristic" and b.revision == 1
    assert parts_of(faces, b.labels) == {"seat"}
    assert "random does not revise" in b.notes[0] and "seed" in b.notes[0]
