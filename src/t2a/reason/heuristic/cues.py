"""The words the feedback reader keys on: operations, levels, counts, targets, filler.

`t2a.reason.heuristic.reader` reads a request by these cues, not by a phrase
table: negations make *remove*, "also"/"add" make *add*, "only" makes *set*;
level words ("bottom", "top", "middle", ordinals, counts) select levels of a
part; part words come from `t2a.reason.heuristic.objects.PART_WORDS`.
All words are as `t2a._text.tokens` gives them (lower case, singular).
"""

from __future__ import annotations

import re

from t2a._text import NUMBER_WORDS, tokens
from t2a.reason.heuristic.objects import OBJECTS, PART_WORDS

__all__ = [
    "ADDS",
    "DIGITS",
    "HIGH",
    "LABELS",
    "LABEL_WORDS",
    "LOW",
    "MIDDLE",
    "NEGATIONS",
    "NUMBERS",
    "OBJECT_WORDS",
    "ONLY",
    "ORDINALS",
    "PART_PHRASES",
    "PREP_BEFORE_TARGET",
    "REMOVAL_VERBS",
    "REST",
    "STOP",
    "UNIVERSAL",
    "UNPLACEABLE",
    "content",
    "number",
]

#: Counts as words: the shared ones (`t2a._text.NUMBER_WORDS`) and the request's own idioms.
NUMBERS = {**NUMBER_WORDS, "both": 2, "couple": 2, "pair": 2}
ORDINALS = {
    "first": 1,
    "1st": 1,
    "second": 2,
    "2nd": 2,
    "third": 3,
    "3rd": 3,
    "fourth": 4,
    "4th": 4,
    "fifth": 5,
    "5th": 5,
    "sixth": 6,
    "6th": 6,
}


def number(word: str) -> int | None:
    """A count written as a word ("two") or in digits ("10"), else None."""
    if word in NUMBERS:
        return NUMBERS[word]
    if word.isdigit() and len(word) < 3:
        return int(word)
    return None


LOW = {"bottom", "lowest", "lower", "bottommost", "last"}
MIDDLE = {"middle", "center", "centre", "central", "midlevel"}
#: Position words the reader cannot place on a voxel model (it has no front or left).
UNPLACEABLE = {"left", "right", "front", "leftmost", "rightmost", "lefthand", "righthand"}
HIGH = {"top", "highest", "upper", "topmost", "uppermost", "higher"}
NEGATIONS = {
    "no",
    "not",
    "dont",
    "doesnt",
    "shouldnt",
    "without",
    "remove",
    "removed",
    "removing",
    "delete",
    "drop",
    "strip",
    "omit",
    "exclude",
    "excluding",
    "skip",
    "none",
    "nothing",
    "nowhere",
    "bare",
    "uncovered",
    "empty",
    "clear",
    "off",
    "rid",
    "never",
    "unpanel",
    "lose",
    "ditch",
    "forget",
    "forgo",
    "scrap",
    "undo",
    "away",
    "neither",
    "nor",
    "free",
}
REMOVAL_VERBS = {"remove", "removing", "delete", "drop", "strip", "take", "rid", "ditch", "scrap"}
ADDS = {
    "also",
    "too",
    "add",
    "adding",
    "plus",
    "additionally",
    "include",
    "including",
    "extend",
    "addition",
    "additional",
    "more",
    "besides",
    "aswell",
}
ONLY = {"only", "just", "solely", "exclusively", "alone", "purely", "merely", "nothing but"}
UNIVERSAL = {
    "all",
    "every",
    "everything",
    "everywhere",
    "anywhere",
    "any",
    "each",
    "entire",
    "whole",
    "altogether",
    "completely",
    "entirely",
}
REST = {"else", "elsewhere", "rest", "other", "remaining", "others"}
LABEL_WORDS = r"(?:labels?|faces?|regions?|numbers?|nos?|#)"
LABELS = re.compile(rf"{LABEL_WORDS}\s*((?:\d+\s*(?:,|and|&|or|\+|/)?\s*)+)")
DIGITS = re.compile(r"\d+")
_STOP_TEXT = (
    "a an the i me my we us you it its this that these those please could would can "
    "will shall should want wanted wants like love prefer need needs needed put place "
    "placed panel paneled panelled paneling panelling cover covered covering on onto "
    "to from of at in over for with and or is are be was were there have has had get "
    "make let lets some them they their really actually maybe kindly thank thanks "
    "instead also keep kept leave leaving go goes do does did so then than as well id "
    "ill im ive okay ok hey hi now here mean think guess looks look better nicer "
    "prefer rather prefered preferred which what where part parts piece pieces bit "
    "area areas one ones side's face surfaces give set apply applied attach attached "
    "mount mounted stick fit install installed just only"
)
STOP = set(_STOP_TEXT.split())
OBJECT_WORDS = {t for obj in OBJECTS for w in obj.words for t in tokens(w)}
PREP_BEFORE_TARGET = {"on", "onto", "from", "off", "over", "around", "to"}


#: Every part phrase, as tokens, longest first, with its canonical part word.
PART_PHRASES = sorted(
    ((tuple(tokens(w)), canon) for canon, words in PART_WORDS.items() for w in words),
    key=lambda item: -len(item[0]),
)


def content(word: str) -> bool:
    """Whether a word could name a target (not filler, not an operation word)."""
    return not (
        word in STOP
        or word in OBJECT_WORDS
        or word in NEGATIONS
        or word in UNIVERSAL
        or word in REST
        or word in ADDS
        or word in ONLY
        or word in NUMBERS
        or word in ORDINALS
        or word in LOW
        or word in HIGH
        or word.isdigit()
    )
