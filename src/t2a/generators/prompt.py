"""The request reader: an everyday-object request in plain English -> an `ObjectRequest`.

`read_request` finds what object is asked for (by its name or one of its many
synonyms, in any word order and among any extra words) and what the prompt
says about it: round or square, tall, low, wide, small or large, how many
tiers, shelves or legs, with or without armrests, a backrest or a lid, and
sizes stated in metres, centimetres, millimetres, inches or feet ("80 cm
tall", "1.2 m wide", "120 x 60 cm", "30 inches"). Numbers may be digits or
words ("two tiers", "a three-legged stool").

Object names are in `t2a.generators.names`, size notation in
`t2a.generators.sizes`. The reader knows nothing about geometry;
`t2a.generators.parametric` turns an `ObjectRequest` into a mesh. An empty
prompt, or one that names no known object, raises `t2a.PromptError` listing the
objects it knows.
"""

from __future__ import annotations

import re
import warnings
from typing import Literal

from pydantic import BaseModel, ConfigDict

from t2a._lazy import deprecated_names
from t2a._text import NUMBER_WORDS, TENS, clean_prompt, tokens
from t2a.errors import PromptError, T2AWarning
from t2a.generators.names import CATEGORIES, CATEGORY_WORDS, HINTS
from t2a.generators.sizes import (
    DIMENSIONS,
    UNITS,
    is_number,
    read_sizes,
    spell_sizes,
    times_to_by,
)
from t2a.generators.spelling import respell, unknown_object

__all__ = ["CATEGORIES", "ObjectRequest", "read_request"]

# Counts as words: the shared ones (`t2a._text.NUMBER_WORDS`) and the prompt's own idioms.
_NUMBER_WORDS = {**NUMBER_WORDS, "single": 1, "double": 2, "twin": 2, "triple": 3, "dozen": 12}

_ADJECTIVES: dict[str, str] = {
    **dict.fromkeys(["tall", "high", "taller", "higher", "towering"], "tall"),
    **dict.fromkeys(["low", "short", "lower", "shorter", "squat"], "low"),
    **dict.fromkeys(["wide", "broad", "wider", "broader", "chunky"], "wide"),
    **dict.fromkeys(["narrow", "slim", "thin", "slender", "skinny", "narrower"], "narrow"),
    **dict.fromkeys(
        ["small", "little", "tiny", "mini", "compact", "miniature", "smaller", "petite"], "small"
    ),
    **dict.fromkeys(
        ["large", "big", "huge", "giant", "oversized", "bigger", "larger", "jumbo", "massive"],
        "large",
    ),
    **dict.fromkeys(["deep", "deeper"], "deep"),
    **dict.fromkeys(["shallow", "flat"], "shallow"),
    **dict.fromkeys(["long", "longer", "lengthy"], "long"),
    **dict.fromkeys(["kid", "child", "children", "toddler", "childrens", "kiddie"], "small"),
}

_SHAPES: dict[str, str] = {
    **dict.fromkeys(["round", "circular", "oval", "cylindrical", "circle", "rounded"], "round"),
    **dict.fromkeys(["square", "squared", "cubic", "cube", "boxy"], "square"),
    **dict.fromkeys(["rectangular", "rectangle", "oblong"], "rectangular"),
}

# Feature words: stem -> (feature, value when not negated).
_FEATURES: dict[str, tuple[str, bool]] = {
    "armrest": ("armrests", True),
    "arm": ("armrests", True),
    "armless": ("armrests", False),
    "backrest": ("back", True),
    "back": ("back", True),
    "backless": ("back", False),
    "lid": ("lid", True),
    "cover": ("lid", True),
    "lidded": ("lid", True),
    "covered": ("lid", True),
    "lidless": ("lid", False),
    "open": ("lid", False),
    "stretcher": ("stretchers", True),
    "crossbar": ("stretchers", True),
    "rung": ("stretchers", True),
    "footrest": ("stretchers", True),
    "pedestal": ("pedestal", True),
    "shelf": ("shelf", True),
    "leg": ("legs", True),
    "legless": ("legs", False),
    "bar": ("bar height", True),
    "pub": ("bar height", True),
    # parts the reader recognises although no builder makes them (see `ObjectRequest.features`)
    "drawer": ("drawers", True),
    "door": ("doors", True),
    "cabinet": ("doors", True),
    "wheel": ("wheels", True),
    "caster": ("wheels", True),
    "castor": ("wheels", True),
    "cushion": ("cushion", True),
    "pillow": ("cushion", True),
    "upholstered": ("cushion", True),
    "padded": ("cushion", True),
    "handle": ("handles", True),
    "knob": ("handles", True),
    "headrest": ("headrest", True),
    "mirror": ("mirror", True),
    "chimney": ("chimney", True),
    "headboard": ("headboard", True),
    "footboard": ("footboard", True),
}

#: Categories that have a bar-height variant ("a bar table" is about 1.05 m tall).
BAR_HEIGHT_CATEGORIES = ("chair", "stool", "table")

# Nouns that numbers count: stem -> count name.
_COUNT_NOUNS: dict[str, str] = {
    **dict.fromkeys(["tier", "level", "layer", "deck", "storey", "story", "shelf"], "tiers"),
    **dict.fromkeys(["ball", "snowball"], "tiers"),  # a snowman's
    "leg": "legs",
    **dict.fromkeys(["step", "stair", "tread"], "steps"),
    "rung": "rungs",
    "door": "doors",
    "drawer": "drawers",
    **{w: f"{w}s" for w in ("post", "section", "span", "wheel", "fin", "tower", "sail")},
    "blade": "sails",
}
_COUNT_LIMITS = {
    "tiers": (1, 12),
    "legs": (1, 8),
    "steps": (1, 24),
    "rungs": (1, 30),
    "doors": (1, 6),
    "drawers": (1, 8),
    "posts": (1, 40),
    "sections": (1, 39),
    "spans": (1, 12),
    "wheels": (1, 18),
    "fins": (1, 12),
    "towers": (1, 12),
    "sails": (1, 12),
}
# Counts that also ask for a part ("3 drawers" asks for drawers, "4 rungs" for stretchers).
_COUNTED_FEATURES = {
    "drawers": "drawers",
    "doors": "doors",
    "rungs": "stretchers",
    "wheels": "wheels",
}
# Words after an object's name that make it a modifier ("a cabinet-style nightstand").
_MODIFIER_AFTER = {"style", "styled", "shaped", "like", "inspired"}

_NEGATORS = {"without", "no", "not", "none", "minus", "lacking", "sans", "never", "nor"}
_SCOPE_BREAKS = {"with", "but", "having", "has", "plus", "including", ","}
_PREPOSITIONS = {
    "for", "on", "in", "with", "beside", "next", "near", "under", "by", "behind", "above",
    "below", "at", "to", "from", "of", "inside", "into", "onto", "like", "without", "over",
    "beneath", "alongside", "against", "underneath", "besides",
}  # fmt: skip
# Derived words that mean a part or count noun ("three-legged", "two-tiered").
_DERIVED = {
    "tiered": "tier",
    "legged": "leg",
    "footed": "leg",
    "levelled": "level",
    "leveled": "level",
    "layered": "layer",
    "decker": "deck",
    "armed": "arm",
    "backed": "back",
}


def _vocabulary() -> set[str]:
    words: set[str] = set()
    for phrase in (*CATEGORY_WORDS, *HINTS):
        words.update(phrase.split())
    for table in (UNITS, DIMENSIONS, _ADJECTIVES, _SHAPES, _FEATURES, _COUNT_NOUNS):
        words.update(table)
    return words


_VOCAB = _vocabulary()
_MAX_PHRASE = max(len(p.split()) for p in CATEGORY_WORDS)


def _tokens(text: str) -> list[str]:
    """Word stems (`t2a._text.tokens`: singular where the reader knows the singular),
    numbers as decimal strings and ``,`` for punctuation; sizes are spelt out first."""
    t = text.lower().replace("é", "e").replace("è", "e")
    t = re.sub(r"\bw/o\b", " without ", t)
    t = re.sub(r"\bfoot[\s-]*(?:bar|rail)s?\b", " footrest ", t)
    t = spell_sizes(t, text)
    t = re.sub(r"(\d)([a-z])", r"\1 \2", t)
    t = re.sub(r"([a-z])(\d)", r"\1 \2", t)
    t = re.sub(r"(?<!\d)\.|\.(?!\d)", " , ", t)
    t = re.sub(r"[×*]", " x ", t)
    words = [_DERIVED.get(w, w) for w in tokens(t, known=_VOCAB, marks=True)]
    return _numbers_to_digits(times_to_by(words))


def _numbers_to_digits(words: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        if w in TENS:
            value = TENS[w]
            if (
                i + 1 < len(words)
                and words[i + 1] in _NUMBER_WORDS
                and _NUMBER_WORDS[words[i + 1]] in range(1, 10)
            ):
                value += _NUMBER_WORDS[words[i + 1]]
                i += 1
            out.append(str(value))
        elif w in ("couple", "pair") and i + 1 < len(words) and words[i + 1] == "of":
            if out and out[-1] in ("a", "an"):
                out.pop()
            out.append("2")
            i += 1
        elif w in _NUMBER_WORDS:
            if w in ("dozen",) and out and out[-1] in ("a", "an"):
                out.pop()
            out.append(str(_NUMBER_WORDS[w]))
        else:
            out.append(w)
        i += 1
    return out


class ObjectRequest(BaseModel):
    """What a prompt asks for, as read by `read_request`.

    Attributes:
        text: the prompt as given.
        category: one of `CATEGORIES`.
        matched: the words that named the object (after singular forms).
        variant: a sub-kind the name implies ("bar" stool, "floor" lamp,
            "side" table, "bookcase", "planter", "crate", "dog" house...), or
            None; for a letter, the glyph asked for ("A", "7").
        shape: "round", "square" or "rectangular" if the prompt says so.
        adjectives: size words found, from tall, low, wide, narrow, small,
            large, deep, shallow, long.
        counts: "tiers", "legs", "steps", "rungs", "doors", "drawers", "posts",
            "sections", "spans", "wheels", "fins", "towers" and/or "sails" (or
            blades) if the prompt gives a number of them.
        features: parts asked for (True) or refused (False): armrests, back,
            lid, stretchers, pedestal, shelf, legs, "bar height", chimney,
            headboard, footboard, drawers, doors, handles, wheels (built by
            some categories only), and parts no builder makes (cushion,
            headrest, mirror), so that the builder can say it ignored them.
        feature_words: for each feature, the prompt's words that set it
            ("without leg", "drawer"; a name's preset in parentheses).
        sizes: stated sizes in metres under height, width, depth, length,
            diameter, or size (a size with no dimension word).
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    text: str
    category: str
    matched: str = ""
    variant: str | None = None
    shape: Literal["round", "square", "rectangular"] | None = None
    adjectives: tuple[str, ...] = ()
    counts: dict[str, int] = {}
    features: dict[str, bool] = {}
    feature_words: dict[str, str] = {}
    sizes: dict[str, float] = {}

    def has(self, adjective: str) -> bool:
        """Whether the prompt used this size word (e.g. ``"tall"``)."""
        return adjective in self.adjectives

    def feature(self, name: str, default: bool | None = None) -> bool | None:
        """The prompt's yes/no for a feature, or ``default`` when it does not say."""
        return self.features.get(name, default)


def _read_glyph(words: list[str], end: int) -> str | None:
    """The letter or digit named right after a letter's name ("letter a", "digit 7")."""
    if end < len(words) and re.fullmatch(r"[a-z0-9]", words[end]):
        return words[end].upper()
    return None


def read_request(text: str) -> ObjectRequest:
    """Read an everyday-object request.

    Args:
        text: the user's prompt, e.g. ``"Build a shelf with two tiers"``.

    Returns:
        The `ObjectRequest`: the object category and what the prompt says about it.

    Raises:
        PromptError: the prompt is empty, is not valid text (a byte that is not
            UTF-8), names no known object, or states an impossible size or count.
            Control characters and terminal escape sequences are read as spaces
            (`t2a._text.clean_text`).
    """
    text = clean_prompt(text)
    words = _tokens(text)
    used: set[int] = set()
    sizes = read_sizes(words, used, text)
    counts, counted = _read_counts(words, used, text)
    found = _find_category(words, counted)
    respelt, changes = respell(words, _VOCAB)
    again = _find_category(respelt, counted) if changes else None
    if again is not None and (found is None or set(found[2].split()) < set(again[2].split())):
        words, found = respelt, again  # "a chiar", "a round coffe table"
        said = ", ".join(f"{wrong!r} as {right!r}" for wrong, right in changes.items())
        warnings.warn(f"{text!r}: read {said}", T2AWarning, stacklevel=2)
    if found is None:
        raise unknown_object(text, words)
    start, end, phrase = found
    category, preset = CATEGORY_WORDS.get(phrase) or HINTS[phrase]
    used.update(range(start, end))
    features = dict(preset.get("features", {}))
    feature_words = dict.fromkeys(features, f"({phrase})")
    read, read_words = _read_features(words, used)
    features.update(read)
    feature_words.update(read_words)
    for name, feature in _COUNTED_FEATURES.items():
        if name in counts and feature not in features:
            features[feature] = True
            feature_words[feature] = f"{counts[name]} {name}"
    if category in ("shelf",):
        features.pop("shelf", None)
        feature_words.pop("shelf", None)
    variant = preset.get("variant")
    if category == "letter":
        variant = _read_glyph(words, end) or variant
    if features.get("bar height") and category in BAR_HEIGHT_CATEGORIES:
        variant = "bar"
    adjectives = list(preset.get("adjectives", ()))
    shape = preset.get("shape")
    for i, w in enumerate(words):
        if i in used:
            continue
        if w in _ADJECTIVES and _ADJECTIVES[w] not in adjectives:
            adjectives.append(_ADJECTIVES[w])
        if w in _SHAPES:
            shape = _SHAPES[w]
    merged_counts = dict(preset.get("counts", {}))
    merged_counts.update(counts)
    return ObjectRequest(
        text=text,
        category=category,
        matched=phrase,
        variant=variant,
        shape=shape,
        adjectives=tuple(adjectives),
        counts=merged_counts,
        features=features,
        feature_words=feature_words,
        sizes=sizes,
    )


def _find_category(words: list[str], counted: set[int]) -> tuple[int, int, str] | None:
    """The phrase that names the object: longest matches, the first one not after a preposition."""
    matches: list[tuple[int, int, str]] = []
    for n in range(_MAX_PHRASE, 0, -1):
        for start in range(len(words) - n + 1):
            phrase = " ".join(words[start : start + n])
            if phrase in CATEGORY_WORDS:
                matches.append((start, start + n, phrase))
    chosen: list[tuple[int, int, str]] = []
    taken: set[int] = set()
    for start, end, phrase in matches:  # longest first
        span = set(range(start, end))
        if span & taken:
            continue
        chosen.append((start, end, phrase))
        taken |= span
    if not chosen:
        hints = [(i, i + 1, w) for i, w in enumerate(words) if w in HINTS]
        return hints[0] if hints else None

    # where a chosen name ends right before another, unless a longer name runs across
    # the join ("a toy rocket ship": "rocket ship")
    joins = {start for start, _, _ in chosen} - {k for s, e, _ in matches for k in range(s + 1, e)}

    def rank(match: tuple[int, int, str]) -> tuple[int, int, int]:
        start, end, _ = match
        is_counted = int(any(i in counted for i in range(start, end)))
        # "a pedestal dining table": a name right before another names what the object is like
        modifier = end < len(words) and (words[end] in _MODIFIER_AFTER or end in joins)
        return (is_counted or modifier, int(_after_preposition(words, start)), start)

    return min(chosen, key=rank)


def _after_preposition(words: list[str], start: int) -> bool:
    """Whether a preposition comes up to three words before ``start`` (so a modifier)."""
    for i in range(start - 1, max(start - 4, -1), -1):
        w = words[i]
        if w == ",":
            return False
        if w in _PREPOSITIONS:
            return True
    return False


def _read_features(words: list[str], used: set[int]) -> tuple[dict[str, bool], dict[str, str]]:
    """Parts asked for or refused, and the words that said so ("without leg")."""
    found: dict[str, bool] = {}
    said: dict[str, str] = {}
    for i, w in enumerate(words):
        if i in used or w not in _FEATURES:
            continue
        name, value = _FEATURES[w]
        phrase = w
        for j in range(i - 1, max(i - 6, -1), -1):
            if words[j] in _SCOPE_BREAKS:
                break
            if words[j] in _NEGATORS:
                value = not value
                phrase = " ".join(words[j : i + 1])
                break
        found[name] = value
        said[name] = phrase
    return found, said


def _read_counts(words: list[str], used: set[int], text: str) -> tuple[dict[str, int], set[int]]:
    """Numbers that count tiers or legs ("two tiers", "3 shelves", "four-legged")."""
    counts: dict[str, int] = {}
    counted: set[int] = set()
    for i, w in enumerate(words):
        if i in used or not is_number(w):
            continue
        for j in (i + 1, i + 2):
            if j >= len(words) or j in used:
                break
            noun = words[j]
            if noun in _COUNT_NOUNS:
                name = _COUNT_NOUNS[noun]
                value = float(w)
                lo, hi = _COUNT_LIMITS[name]
                if value != int(value) or not lo <= value <= hi:
                    raise PromptError(
                        f"{text!r} asks for {w} {name}; the parametric generator makes "
                        f"{lo} to {hi} {name}"
                    )
                counts[name] = int(value)
                used.update((i, j))
                counted.add(j)
                break
            if is_number(noun) or noun == ",":
                break
    return counts, counted


__getattr__ = deprecated_names(
    __name__, {"Request": (ObjectRequest, "t2a.generators.ObjectRequest")}
)
