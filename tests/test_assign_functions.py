"""Recognising the object in a prompt, and the built-in table of object functions."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from t2a.reason.functions import OBJECTS, PART_WORDS, known_objects, lemma, recognize, tokens
from t2a.reason.locate import FINDERS

PAPER_PROMPTS = {
    "Make me a chair": "chair",
    "I want a chair": "chair",
    "A wide bowl": "bowl",
    "Assemble a lamp": "lamp",
    "Build a shelf with two tiers": "shelf",
    "I want a round coffee table": "coffee table",
    "a table": "table",
    "a trash can": "trash can",
    "a stool": "stool",
}

# Phrasings written for this test only: synonyms, word order, extra words.
PARAPHRASES = {
    "I'd love a sturdy wooden armchair to read in": "chair",
    "could you put together a couch for the lounge?": "sofa",
    "we need somewhere for our books, maybe a tall bookcase": "shelf",
    "one of those little end tables, please": "table",
    "a reading lamp for my nightstand": "lamp",
    "Garbage cans, two of them": "trash can",
    "the office chair next to my desk": "chair",
    "a kitchen bar stool with four legs": "stool",
    "planter for a ficus": "planter",
    "low oval coffee table in oak": "coffee table",
    "a writing desk with drawers": "desk",
    "a wooden crate": "box",
    "a long park bench": "bench",
    "deep serving bowls": "bowl",
}


@pytest.mark.parametrize(("prompt", "name"), [*PAPER_PROMPTS.items(), *PARAPHRASES.items()])
def test_recognizes_the_object(prompt, name):
    found = recognize(prompt)
    assert found is not None and found.name == name


@pytest.mark.parametrize("prompt", ["a spaceship", "something nice", "", "42"])
def test_unknown_objects_are_none(prompt):
    assert recognize(prompt) is None


def test_every_object_names_panel_parts_with_known_finders_and_reasons():
    assert {
        "chair",
        "table",
        "lamp",
        "shelf",
        "trash can",
        "bowl",
        "stool",
        "bench",
        "sofa",
        "desk",
        "vase",
    } <= set(known_objects())
    for obj in OBJECTS:
        assert obj.panel_parts, obj.name
        for part in obj.parts:
            assert part.finder in FINDERS
            assert part.why
            assert set(part.words) <= set(PART_WORDS) | {part.name}


def test_legs_poles_and_bases_never_need_panels():
    for obj in OBJECTS:
        for part in obj.parts:
            if part.name in ("leg", "pole", "base", "side"):
                assert not part.panel, (obj.name, part.name)


@pytest.mark.parametrize(
    ("word", "singular"),
    [
        ("shelves", "shelf"),
        ("bookshelves", "bookshelf"),
        ("legs", "leg"),
        ("glass", "glass"),
        ("benches", "bench"),
        ("boxes", "box"),
        ("tiers", "tier"),
    ],
)
def test_lemma(word, singular):
    assert lemma(word) == singular


@given(st.text(max_size=200))
def test_recognize_never_raises(text):
    recognize(text)
    assert all(t == t.lower() for t in tokens(text))
