"""The request reader puts right a slip in an object's name, says so, and reads a stated
length and width as the object's two plan extents."""

from __future__ import annotations

import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.generators import build_mesh, read_request
from t2a.generators.spelling import one_slip, respell


@pytest.mark.parametrize(
    ("text", "category", "slip"),
    [
        ("a chiar", "chair", "'chiar' as 'chair'"),
        ("a tabel with 3 legs", "table", "'tabel' as 'table'"),
        ("a lampp", "lamp", "'lampp' as 'lamp'"),
        ("a round coffe table", "coffee table", "'coffe' as 'coffee'"),
        ("a bookcsae", "shelf", "'bookcsae' as 'bookcase'"),
    ],
)
def test_a_slip_in_the_name_is_read_and_said(text: str, category: str, slip: str) -> None:
    with pytest.warns(t2a.T2AWarning, match=slip):
        assert read_request(text).category == category


@pytest.mark.parametrize("text", ["a horse", "a giraffe", "a chsir"])
def test_a_changed_letter_is_not_a_slip(text: str) -> None:
    with pytest.raises(t2a.PromptError, match="cannot tell what object"):
        read_request(text)


def test_words_it_knows_are_never_respelt() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_request("a round coffee table").category == "coffee table"
        assert read_request("a wide table").category == "table"


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(["chair", "table", "bookcase", "ladder", "wardrobe", "fence"]), st.data())
def test_one_slip_of_a_name_reads_as_that_name(name: str, data: st.DataObject) -> None:
    kind = data.draw(st.sampled_from(["swap", "extra", "missing"]))
    i = data.draw(st.integers(0, len(name) - 2))
    if kind == "swap":
        word = name[:i] + name[i + 1] + name[i] + name[i + 2 :]
    elif kind == "extra":
        word = name[: i + 1] + name[i] + name[i + 1 :]
    else:
        word = name[:i] + name[i + 1 :]
    if word == name:  # swapping two equal letters changes nothing
        return
    assert one_slip(word, name)
    respelt, changes = respell(["a", word], known=set())
    assert changes in ({word: name}, {}) and (respelt[1] == name or not changes)


def test_a_stated_length_and_width_are_the_two_plan_extents() -> None:
    mesh = build_mesh("a table 1.8 m long and 90 cm wide")
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    assert (hi - lo)[:2] == pytest.approx((1.8, 0.9), abs=0.005)
    mesh = build_mesh("a table 1.3 m wide")
    assert (mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0))[0] == pytest.approx(1.3)


def test_a_bed_is_long_from_head_to_foot() -> None:
    mesh = build_mesh("a single bed 2 m long")
    w, d, _ = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
    assert d == pytest.approx(2.0, abs=0.005) and w < 1.5
    mesh = build_mesh("a bed 2.1 m long and 1.6 m wide")
    w, d, _ = mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)
    assert (w, d) == pytest.approx((1.6, 2.1), abs=0.005)
