"""Reading `Parts = [...]` and `Labels = [...]` from replies: tolerant, safe, only T2AErrors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.reason.parse import parse_labels, parse_parts, read_labels, read_parts


@pytest.mark.parametrize(
    "reply",
    [
        "Labels = [4, 6]",
        "Labels = 4, 6",
        "Labels: 4, 6",
        "labels=[4,6]",
        "Labels = ['4', '6']",
        'Labels = ["4", "6"]',
        "```\nLabels = [4, 6]\n```",
        "```python\nLabels = [4, 6]\n```",
        "**Labels** = [4, 6]",
        '{"labels": [4, 6]}',
        "Label numbers: 4 and 6",
        "Labels = [label 4, label 6]",
        "Labels = [4, 6, 4]",
        "Labels = (4; 6)",
        "The seat is label 4 and the backrest is 6.\nLabels = [4, 6]",
        "Labels = [4, 6] (seat and backrest)",
        "Labels: 4, 6. These are the seat and the backrest.",
        "First guess Labels = [1]\nOn reflection:\nLabels = [4, 6]",
        "[4, 6]",
        "4, 6",
        "  Labels =\t[ 4 ,6 ]  \n",
    ],
)
def test_label_replies_models_send(reply: str) -> None:
    assert parse_labels(reply) == (4, 6)


def test_an_empty_label_list_is_an_answer() -> None:
    assert parse_labels("Labels = []") == ()
    assert parse_labels("```\nLabels = [ ]\n```") == ()


@pytest.mark.parametrize(
    ("reply", "problem"),
    [
        ("", "empty"),
        ("I cannot tell from the image.", "Labels"),
        ("Labels = [seat, backrest]", "'seat' is not a label number"),
        ("Labels = [4.5]", "not a whole label number"),
        ("Labels = [-3]", "positive"),
        ("Labels = [12345678901234567890]", "not a label number"),
        ("Parts = [seat]", "Labels"),
    ],
)
def test_unusable_label_replies_say_why_and_show_the_reply(reply: str, problem: str) -> None:
    reading = read_labels(reply)
    assert reading.value is None and problem in (reading.problem or "")
    with pytest.raises(t2a.ProviderError, match="could not read labels") as info:
        parse_labels(reply)
    assert repr(reply[:400]) in str(info.value)


@pytest.mark.parametrize(
    "reply",
    [
        "Parts = [seat, backrest]",
        "Parts = seat, backrest",
        "Parts: seat and backrest",
        "Parts = ['seat', 'backrest']",
        '```\nParts = ["seat", "backrest"]\n```',
        "**Parts** = [seat, backrest]",
        '{"parts": ["seat", "backrest"]}',
        "Parts = [\n  'seat',\n  'backrest',\n]",
        "Parts = [seat, backrest, Seat]",
        "The chair needs surfaces to sit and lean on.\nParts = [seat, backrest]",
        "seat, backrest",
        "[seat, backrest]",
    ],
)
def test_part_replies_models_send(reply: str) -> None:
    assert parse_parts(reply) == ("seat", "backrest")


def test_multi_word_parts_keep_their_words() -> None:
    assert parse_parts("Parts = [table top, lower shelf board]") == (
        "table top",
        "lower shelf board",
    )
    assert parse_parts("Parts = []") == ()


@pytest.mark.parametrize(
    ("reply", "problem"),
    [
        ("", "empty"),
        ("Here is my long reasoning.\nI think the seat matters.", "Parts"),
        ("Parts = [4, 6]", "not a part name"),
        (
            "Parts = [the part on which a person sits when they use the chair normally]",
            "sentence",
        ),
    ],
)
def test_unusable_part_replies_say_why(reply: str, problem: str) -> None:
    reading = read_parts(reply)
    assert reading.value is None and problem in (reading.problem or "")
    with pytest.raises(t2a.ProviderError, match="could not read parts"):
        parse_parts(reply)


def test_parsing_never_evaluates_the_reply() -> None:
    hostile = "Labels = [__import__('os').system('echo pwned')]"
    with pytest.raises(t2a.ProviderError):
        parse_labels(hostile)
    (part,) = parse_parts("Parts = [__import__('os')]")  # read as a name, never run
    assert isinstance(part, str) and "import" in part


# --- properties ---------------------------------------------------------------

labels_lists = st.lists(st.integers(min_value=1, max_value=10**6), max_size=12, unique=True)
words = st.text("abcdefghijklmnopqrstuvwxyz", min_size=2, max_size=9).filter(lambda w: w != "and")
part_names = st.lists(
    st.lists(words, min_size=1, max_size=3).map(" ".join), min_size=1, max_size=6, unique=True
)


@given(st.text(max_size=400))
@settings(max_examples=300, deadline=None)
def test_any_text_gives_labels_or_a_provider_error(text: str) -> None:
    try:
        labels = parse_labels(text)
    except t2a.ProviderError:
        return
    assert all(isinstance(label, int) and label >= 0 for label in labels)


@given(st.text(max_size=400))
@settings(max_examples=300, deadline=None)
def test_any_text_gives_parts_or_a_provider_error(text: str) -> None:
    try:
        parts = parse_parts(text)
    except t2a.ProviderError:
        return
    assert all(isinstance(p, str) and p.strip() == p and p for p in parts)


@given(
    st.sampled_from(["Labels", "labels", "**Labels**", "LABELS", '"labels"']),
    st.sampled_from([" = ", "=", ": ", " : "]),
    labels_lists,
    st.sampled_from(["[{}]", "{}", "({})", "['{}']"]),
    st.sampled_from(["", "Sure.\n", "```\n", "The labels match the request.\n"]),
    st.sampled_from(["", "\n```", "\nThese are the seat and backrest.", " (seat)"]),
)
@settings(max_examples=200, deadline=None)
def test_labels_survive_formatting(key, sep, labels, shape, before, after) -> None:
    if not labels and shape in ("{}",):
        return  # "Labels = " with nothing after it is not an answer
    if shape == "['{}']":
        body = "[" + ", ".join(f"'{n}'" for n in labels) + "]"
    else:
        body = shape.format(", ".join(map(str, labels)))
    if not labels and shape == "({})":
        body = "[]"
    reply = f"{before}{key}{sep}{body}{after}"
    assert parse_labels(reply) == tuple(labels)


@given(
    st.sampled_from(["Parts = ", "parts: ", "**Parts** = "]),
    part_names,
    st.sampled_from(["'", '"', ""]),
    st.sampled_from(["", "```\n", "Here you go.\n"]),
)
@settings(max_examples=100, deadline=None)
def test_parts_survive_formatting(key, parts, quote, before) -> None:
    reply = before + key + "[" + ", ".join(f"{quote}{p}{quote}" for p in parts) + "]"
    assert parse_parts(reply) == tuple(parts)


@given(st.binary(max_size=200))
@settings(max_examples=100, deadline=None)
def test_non_text_replies_are_provider_errors(data: bytes) -> None:
    with pytest.raises(t2a.ProviderError):
        parse_labels(data)  # type: ignore[arg-type]
