"""What a new user notices: sizes in every common notation, stated sizes built exactly or
refused, features that cannot be built named in a warning, and wrong argument types.

The phrasings here are written for these tests; none of them is in the reader's tables.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.generators import build_mesh, read_request
from t2a.generators.parametric import OPTIONAL_PARTS, ignored_features
from t2a.generators.parametric.sizing import LIMITS

# -- size notations ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "sizes"),
    [
        ("a kitchen table 1.6 m x 0.8 m please", {"width": 1.6, "depth": 0.8}),
        ("desk, 150cm × 70cm", {"width": 1.5, "depth": 0.7}),
        ("a crate 45 cm x 35 cm x 25 cm", {"width": 0.45, "depth": 0.35, "height": 0.25}),
        ("a coffee table 0,45 m high", {"height": 0.45}),
        ("a bookcase 1,85m tall", {"height": 1.85}),
        ("a floor lamp of 1.7e2 cm", {"size": 1.7}),
        ("a desk 7.5e-1 m high", {"height": 0.75}),
        ("a 5 ft bookcase", {"size": 1.524}),
        ('a 36" high table', {"height": 0.9144}),
        ("a 0.9m stool", {"size": 0.9}),
    ],
)
def test_size_notations(text, sizes):
    got = read_request(text).sizes
    assert got.keys() == sizes.keys()
    for key, value in sizes.items():
        assert got[key] == pytest.approx(value)


@given(
    st.integers(30, 300),
    st.integers(30, 200),
    st.sampled_from(["x", " x ", "×", " by "]),
    st.booleans(),
)
def test_width_by_depth_with_a_unit_on_each_or_only_the_last(w, d, sep, both):
    text = f"a table {w}{' cm' if both else ''}{sep}{d} cm"
    got = read_request(text).sizes
    assert got == pytest.approx({"width": w / 100, "depth": d / 100})


@given(st.integers(1, 9), st.integers(0, 99), st.sampled_from(["m", " m", " metres"]))
def test_a_decimal_comma_reads_as_a_decimal_point(whole, frac, unit):
    text = f"a bench {whole},{frac:02d}{unit} long"
    assert read_request(text).sizes["length"] == pytest.approx(whole + frac / 100)


@given(st.floats(0.1, 9.9), st.integers(-2, 2))
def test_exponent_notation_is_read_as_its_value(mantissa, exponent):
    text = f"a lamp {mantissa:.2f}e{exponent} m tall"
    expected = float(f"{mantissa:.2f}") * 10.0**exponent
    if 0.01 <= expected <= 10.0:
        assert read_request(text).sizes["height"] == pytest.approx(expected)
    else:
        with pytest.raises(t2a.PromptError, match="size"):
            read_request(text)


def test_a_comma_before_three_digits_is_ambiguous_and_refused():
    with pytest.raises(t2a.PromptError, match=r"1250.*1\.250"):
        read_request("a desk 1,250 mm wide")


def test_a_huge_exponent_is_refused_not_misread():
    with pytest.raises(t2a.PromptError, match="too large"):
        read_request("a bowl 1e999 cm across")


def test_a_negative_size_is_refused():
    with pytest.raises(t2a.PromptError, match="negative"):
        read_request("a planter -40 cm wide")


def test_a_thousand_centimetre_table_is_read_as_ten_metres_then_refused():
    assert read_request("a dinner table 1e3 cm high").sizes["height"] == pytest.approx(10.0)
    with pytest.raises(t2a.PromptError, match=r"10 m tall.*0\.3 to 1\.2 m"):
        build_mesh("a dinner table 1e3 cm high")


# -- stated sizes win or are refused ------------------------------------------------------

_WORD = {"width": "wide", "depth": "deep", "height": "tall"}
#: Long things whose width is across them (x is their length): "long" is x, "wide" y.
_ACROSS_WORD = {"width": "long", "depth": "wide", "height": "tall"}
_ACROSS = ("bridge", "vehicle", "boat")
_DEPTH_MEANS_HEIGHT = ("bowl", "trash can")
_EXTRAS = ["", " with a lid", " with armrests", " without a backrest", " with stretchers"]


@settings(max_examples=150, deadline=None)
@given(
    st.sampled_from(sorted(LIMITS)),
    st.sampled_from([0, 1, 2]),
    st.floats(0.0, 1.0),
    st.sampled_from(_EXTRAS),
    st.sampled_from(["round ", "square ", ""]),
    st.integers(0, 50),
)
def test_a_size_inside_the_limits_is_built_exactly(category, axis, frac, extra, shape, seed):
    name = ("width", "depth", "height")[axis]
    if name == "depth" and category in _DEPTH_MEANS_HEIGHT:
        name, axis = "height", 2
    lo, hi = LIMITS[category][axis]
    cm = round((lo + frac * (hi - lo)) * 100, 1)
    word = (_ACROSS_WORD if category in _ACROSS else _WORD)[name]
    prompt = f"a {shape}{category} {cm:g} cm {word}{extra}"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        try:
            mesh = build_mesh(prompt, seed=seed)
        except t2a.PromptError as exc:  # only a round object's diameter may exceed its depth
            assert shape == "round" and name == "depth", str(exc)
            return
    extents = np.ptp(np.asarray(mesh.vertices), axis=0)
    assert extents[axis] == pytest.approx(cm / 100, abs=1e-6)


@pytest.mark.parametrize(
    ("prompt", "says"),
    [
        ("a doll-sized armchair 6 cm tall", r"0\.06 m tall.*0\.4 to 1\.6 m tall"),
        ("a stool twelve cm tall", r"0\.12 m tall.*0\.2 to 1\.1"),
        ("a standing desk 3.5 m high", r"3\.5 m tall.*0\.5 to 1\.3"),
        ("a fruit bowl 2.5 m across", r"2\.5 m wide.*0\.1 to 1\.5"),
    ],
)
def test_a_size_outside_the_limits_is_refused_saying_the_range(prompt, says):
    with pytest.raises(t2a.PromptError, match=says) as info:
        t2a.generate(prompt)
    assert "t2a.normalize" in str(info.value)


def _part_z(mesh: t2a.Mesh, part: str) -> np.ndarray:
    """z of the vertices of the faces named ``part``."""
    v = np.asarray(mesh.vertices)
    faces = np.asarray(mesh.faces)[np.asarray(mesh.face_part) == mesh.part_names.index(part)]
    return v[faces, 2]


def test_a_small_chair_at_the_lower_limit_keeps_its_seat_above_the_floor():
    mesh = build_mesh("a child's chair 42 cm tall")
    assert np.ptp(np.asarray(mesh.vertices)[:, 2]) == pytest.approx(0.42)
    assert _part_z(mesh, "seat").min() > 0.05


# -- features that cannot be built -------------------------------------------------------


@pytest.mark.parametrize(
    ("prompt", "named"),
    [
        ("an office desk fitted with two drawers", "drawer"),
        ("a legless armchair, please", "legless"),
        ("a footstool on castors", "castor"),
        ("a tall vase that comes with a lid", "lid"),
        ("a cabinet-style nightstand with doors", "door"),
        ("a pub-style bench for the garden", "pub"),
        ("a seat with no legs at all", "no leg"),
    ],
)
def test_a_feature_that_cannot_be_built_is_named_in_a_warning(prompt, named):
    with pytest.warns(t2a.T2AWarning, match=named):
        mesh = t2a.generate(prompt)
    assert isinstance(mesh, t2a.Mesh)
    assert ignored_features(read_request(prompt))


@pytest.mark.parametrize(
    "prompt",
    [
        "a kitchen chair with four legs",
        "a fruit bowl, no lid needed",
        "a toy trunk with its lid",
        "a round pedestal café table",
        "a tall bar-height stool",
        "a sofa with arms and a back",
        "a garden bench without any stretchers",
    ],
)
def test_features_that_are_built_raise_no_warning(prompt):
    with warnings.catch_warnings():
        warnings.simplefilter("error", t2a.T2AWarning)
        build_mesh(prompt)
    assert ignored_features(read_request(prompt)) == {}


_PART_OF = {"armrests": "armrest", "stretchers": "stretcher", "shelf": "shelf",
            "pedestal": "base", "lid": "lid", "headboard": "headboard",
            "footboard": "footboard", "doors": "door", "drawers": "drawer",
            "chimney": "chimney", "handles": "handle"}  # fmt: skip
_NAME = {"table": "dinner table", "coffee table": "cocktail table"}


@pytest.mark.parametrize(
    ("category", "feature"),
    sorted((c, f) for c, fs in OPTIONAL_PARTS.items() for f in fs if f != "bar height"),
)
def test_every_optional_part_is_built_when_asked_and_left_out_when_refused(category, feature):
    part = _PART_OF.get(feature, "back" if category == "shelf" else "backrest")
    word = {"back": "backrest", "armrests": "armrests", "stretchers": "stretchers"}.get(
        feature, feature
    )
    noun = _NAME.get(category, category)
    for seed in range(4):
        with_it = build_mesh(f"a {noun} having a {word}", seed=seed)
        without = build_mesh(f"a {noun} lacking a {word}", seed=seed)
        assert part in with_it.part_names, (seed, with_it.part_names)
        assert part not in without.part_names, (seed, without.part_names)


@pytest.mark.parametrize("prompt", ["a bar-height table for the patio", "a pub table"])
def test_a_bar_table_stands_at_bar_height(prompt):
    for seed in range(5):
        height = np.ptp(np.asarray(build_mesh(prompt, seed=seed).vertices)[:, 2])
        assert 1.0 <= height <= 1.1


def test_a_bar_chair_has_a_high_seat_and_a_footrest():
    mesh = build_mesh("a bar-height dining chair")
    assert 0.65 <= _part_z(mesh, "seat").max() <= 0.8
    assert "stretcher" in mesh.part_names


def test_what_was_read_is_recorded_on_the_request():
    r = read_request("an armless reading chair with a cushion")
    assert r.features == {"armrests": False, "cushion": True}
    assert r.feature_words == {"armrests": "armless", "cushion": "cushion"}
    assert ignored_features(r) == {"cushion": "cushion"}


# -- wrong argument types ----------------------------------------------------------------


@pytest.mark.parametrize("bad", [42, 3.5, None, ["a chair"], b"a chair"])
def test_a_prompt_that_is_not_text_is_a_prompt_error_naming_the_type(bad):
    for call in (t2a.generate, read_request, build_mesh):
        with pytest.raises(t2a.PromptError, match=f"str.*{type(bad).__name__}"):
            call(bad)


@pytest.mark.parametrize("bad", [None, 7, ["chair.obj"], b"chair.obj"])
def test_a_mesh_path_that_is_not_a_path_is_a_mesh_error_naming_the_type(bad):
    with pytest.raises(t2a.MeshError, match=f"path.*{type(bad).__name__}"):
        t2a.load_mesh(bad)


def test_a_foot_before_a_name_is_no_size_and_a_foot_bar_is_a_footrest():
    assert read_request("a low foot stool, padded").sizes == {}
    assert read_request("a lamp just a foot tall").sizes == {"height": pytest.approx(0.3048)}
    r = read_request("an oak kitchen chair with a foot bar")
    assert r.variant is None and r.features == {"stretchers": True}
