"""Old path of `t2a.reason.heuristic.objects` (the object table) and
`t2a.reason.heuristic.recognize`, kept for existing imports; ``lemma`` and
``tokens`` are `t2a._text.singular` and `t2a._text.tokens`."""

from __future__ import annotations

from t2a._text import singular as lemma
from t2a._text import tokens
from t2a.reason.heuristic.objects import (
    GENERIC,
    OBJECTS,
    PART_WORDS,
    ObjectFunction,
    PartFunction,
    known_objects,
)
from t2a.reason.heuristic.recognize import recognize

__all__ = [
    "GENERIC",
    "OBJECTS",
    "PART_WORDS",
    "ObjectFunction",
    "PartFunction",
    "known_objects",
    "lemma",
    "recognize",
    "tokens",
]
