"""The request reader: synonyms, word order, extra words, counts and sizes.

The paraphrases below are written here on purpose: none of them appears in
the reader's tables, so they test that it reads requests, not that it matches a list.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

import t2a
from t2a.generators import CATEGORIES, read_request

PARAPHRASES = {
    "Could you please put together a comfy armchair for my reading nook?": "chair",
    "chair, wooden, four legs": "chair",
    "I'd like something to sit on: a simple kitchen chair with no arms": "chair",
    "make two dining chairs": "chair",
    "a tall barstool for the kitchen island": "stool",
    "give me a little three-legged milking stool": "stool",
    "a long park bench for the garden": "bench",
    "A nightstand next to my bed": "table",
    "build me a round side table to put a lamp on": "table",
    "a table for the dining room that seats six": "table",
    "I need a low cocktail table for the living room": "coffee table",
    "a sturdy computer desk for two monitors": "desk",
    "Design a standing lamp with a big shade": "lamp",
    "a reading lamp for my desk": "lamp",
    "a bookcase that holds lots of novels": "shelf",
    "Please make some shelving with four levels": "shelf",
    "somewhere to throw my garbage": "trash can",
    "a wastepaper basket under the desk": "trash can",
    "A recycling bin for the office": "trash can",
    "a big salad bowl": "bowl",
    "a flowerpot for my ficus": "vase",
    "a tall ceramic vase for sunflowers": "vase",
    "a wooden crate for apples": "box",
    "a toy chest with a lid": "box",
    "BOOKSHELF!!!": "shelf",
    "coffee-table, round": "coffee table",
}


@pytest.mark.parametrize(("text", "category"), sorted(PARAPHRASES.items()))
def test_paraphrases_are_read(text, category):
    assert read_request(text).category == category


@pytest.mark.parametrize(
    ("text", "category"),
    [
        ("Make me a chair", "chair"),
        ("I want a chair", "chair"),
        ("A wide bowl", "bowl"),
        ("Assemble a lamp", "lamp"),
        ("Build a shelf with two tiers", "shelf"),
        ("I want a round coffee table", "coffee table"),
        ("a table", "table"),
        ("a trash can", "trash can"),
        ("a stool", "stool"),
    ],
)
def test_the_papers_prompts(text, category):
    assert read_request(text).category == category


def test_the_object_not_the_thing_it_goes_with():
    assert read_request("a lamp to stand on the table").category == "lamp"
    assert read_request("for my desk, a lamp").category == "lamp"
    assert read_request("a chair for the desk").category == "chair"
    assert read_request("a desk chair").category == "chair"
    assert read_request("a coffee table with a shelf").category == "coffee table"


def test_attributes():
    r = read_request("Build a shelf with two tiers")
    assert r.counts == {"tiers": 2}
    assert read_request("a bookcase with 3 shelves").counts == {"tiers": 3}
    assert read_request("a 4-tiered rack").counts == {"tiers": 4}
    assert read_request("a stool with three legs").counts == {"legs": 3}
    assert read_request("I want a round coffee table").shape == "round"
    assert read_request("a square side table").shape == "square"
    assert read_request("A wide bowl").adjectives == ("wide",)
    assert set(read_request("a tiny, deep bowl").adjectives) == {"small", "deep"}
    r = read_request("a chair with arms but without a back")
    assert r.features == {"armrests": True, "back": False}
    assert read_request("a backless bench").features == {"back": False}
    assert read_request("a bin without lid").features == {"lid": False}
    assert read_request("an armchair").features == {"armrests": True}
    assert read_request("a floor lamp").variant == "floor"


@pytest.mark.parametrize(
    ("text", "sizes"),
    [
        ("a lamp 80 cm tall", {"height": 0.8}),
        ("a table, 1.2 m wide", {"width": 1.2}),
        ("a 30 inch stool", {"size": 0.762}),
        ('a 30" stool', {"size": 0.762}),
        ("a stool 2 ft high", {"height": 0.6096}),
        ("a desk 140x70 cm", {"width": 1.4, "depth": 0.7}),
        ("a desk 1.4 m by 0.7 m and 75cm high", {"width": 1.4, "depth": 0.7, "height": 0.75}),
        ("a bowl with a diameter of 40 cm", {"diameter": 0.4}),
        ("a vase 300 mm in height", {"height": 0.3}),
        ("a lamp two metres tall", {"height": 2.0}),
        ("a bench a metre long", {"length": 1.0}),
        ("a round table with a 45 cm radius", {"diameter": 0.9}),
    ],
)
def test_sizes(text, sizes):
    got = read_request(text).sizes
    assert got.keys() == sizes.keys()
    for key, value in sizes.items():
        assert got[key] == pytest.approx(value)


def test_a_preposition_in_is_not_inches():
    r = read_request("a lamp with 3 in the box")
    assert "size" not in r.sizes


@pytest.mark.parametrize("text", ["", "   ", "\n\t"])
def test_empty_prompt(text):
    with pytest.raises(t2a.PromptError, match="empty"):
        read_request(text)


@pytest.mark.parametrize("text", ["a spaceship", "make me a giraffe", "something nice"])
def test_unknown_object_lists_categories_and_other_ways(text):
    with pytest.raises(t2a.PromptError) as info:
        read_request(text)
    message = str(info.value)
    for category in CATEGORIES:
        assert category in message
    assert "--mesh FILE" in message and "meshy" in message and "http" in message


def test_impossible_sizes_and_counts():
    with pytest.raises(t2a.PromptError, match="size"):
        read_request("a table 50 m wide")
    with pytest.raises(t2a.PromptError, match="tiers"):
        read_request("a shelf with 40 tiers")


NUMBER_WORDS = ["one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]


@given(st.integers(1, 10), st.booleans(), st.sampled_from(["tiers", "shelves", "levels"]))
def test_tier_counts_in_digits_or_words(n, as_word, noun):
    number = NUMBER_WORDS[n - 1] if as_word else str(n)
    assert read_request(f"a bookcase with {number} {noun}").counts["tiers"] == n


UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "inches": 0.0254, "feet": 0.3048}


@given(
    st.sampled_from(sorted(UNITS)),
    st.integers(1, 999),
    st.sampled_from([("tall", "height"), ("wide", "width"), ("deep", "depth"), ("high", "height")]),
    st.booleans(),
)
def test_sizes_in_any_unit(unit, amount, word, glued):
    metres = amount * UNITS[unit]
    if not 0.01 <= metres <= 10:
        return
    adjective, dimension = word
    gap = "" if glued and unit in ("m", "cm", "mm") else " "
    r = read_request(f"a desk {amount}{gap}{unit} {adjective}")
    assert r.category == "desk"
    assert r.sizes[dimension] == pytest.approx(metres)


@given(
    st.lists(st.sampled_from(["please", "nice", "wooden", "really", "very", "modern"]), max_size=4),
    st.sampled_from(["stool", "vase", "desk", "bookcase"]),
)
def test_extra_words_do_not_matter(extra, noun):
    text = " ".join(["a", *extra, noun, *extra])
    assert read_request(text).category == read_request(f"a {noun}").category


@pytest.mark.parametrize(
    ("text", "category"),
    [
        ("Can you make a place to put my books?", "shelf"),
        ("I need somewhere to sit", "chair"),
        ("something for my flowers", "vase"),
        ("a little light for the hallway", "lamp"),
    ],
)
def test_hints_when_no_object_is_named(text, category):
    assert read_request(text).category == category


def test_a_named_object_beats_a_hint():
    assert read_request("a light table").category == "table"
    assert read_request("a box for books").category == "box"


@given(st.text(max_size=80))
def test_any_text_is_read_or_refused_with_a_prompt_error(text):
    try:
        request = read_request(text)
    except t2a.PromptError as exc:
        assert str(exc)
    else:
        assert request.category in CATEGORIES
        assert all(0.01 <= v <= 10.0 for v in request.sizes.values())
