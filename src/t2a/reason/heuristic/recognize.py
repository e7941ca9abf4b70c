"""Which object of the table a prompt asks for: `recognize`, and `object_for` with an override.

Recognition reads the head noun of the prompt's first noun phrase, so
"a lamp for my desk" is a lamp and "a desk chair" is a chair. A prompt that
names no object is read for what the object is for ("something to sit on" is
a chair, "somewhere for my books" a shelf: `ObjectFunction.uses`). Words are
read by `t2a._text.tokens` (lower case, singular).
"""

from __future__ import annotations

import warnings

from t2a._text import find_phrases, tokens
from t2a.errors import AssignmentError, T2AWarning
from t2a.reason.heuristic.objects import GENERIC, OBJECTS, ObjectFunction, known_objects

__all__ = ["object_for", "recognize", "recognize_use"]

_PREPOSITIONS_TEXT = (
    "for with on under beside next by near in into onto to that which who from of "
    "where made having without behind above below inside outside like at and or plus"
)
_PREPOSITIONS = frozenset(_PREPOSITIONS_TEXT.split())


#: Every phrase that names an object, as tokens, longest first.
_OBJECT_PHRASES = sorted(
    ((tuple(tokens(w)), obj) for obj in OBJECTS for w in obj.words), key=lambda item: -len(item[0])
)

#: Every phrase of what an object is for, as tokens, longest first.
_USE_PHRASES = sorted(
    ((tuple(tokens(w)), obj) for obj in OBJECTS for w in obj.uses), key=lambda item: -len(item[0])
)


def recognize(prompt: str) -> ObjectFunction | None:
    """The object a prompt asks for, or None when the table knows none of its words.

    The head of the first noun phrase wins: among the mentions before the first
    preposition or conjunction ("a lamp *for* my desk"), the last one (in "a
    small light wooden table" the head is "table"); with no mention there, the
    first mention anywhere.

    Args:
        prompt: the user's description ("I want a round coffee table").
    """
    words = tokens(prompt)
    mentions = find_phrases(words, _OBJECT_PHRASES)
    if not mentions:
        return None
    cut = next((i for i, w in enumerate(words) if w in _PREPOSITIONS and i > 0), len(words))
    head = [m for m in mentions if m[1] <= cut]
    return (head[-1] if head else mentions[0])[2]


def recognize_use(prompt: str) -> tuple[ObjectFunction, str] | None:
    """The object a prompt asks for by its use, and the words of that use; or None.

    For prompts that name no object (`recognize` is None): the first mention of
    what an object of the table is for ("something to *sit* on with a back").

    Args:
        prompt: the user's description.
    """
    words = tokens(prompt)
    mentions = find_phrases(words, _USE_PHRASES)
    if not mentions:
        return None
    start, end, obj = mentions[0]
    return obj, " ".join(words[start:end])


def object_for(prompt: str, override: str | None = None) -> tuple[ObjectFunction, str]:
    """The object function for a prompt, and a note saying how it was chosen.

    With no known object in the prompt, the object its use names
    (`recognize_use`); with neither, `GENERIC` (broad top surfaces) with a
    `t2a.T2AWarning`.

    Args:
        prompt: the user's description.
        override: an object name from the table that wins over the prompt.

    Raises:
        AssignmentError: ``override`` is not an object the table knows.
    """
    if override is not None:
        for obj in OBJECTS:
            if obj.name == override:
                return obj, f"object {obj.name!r} given as an option"
        raise AssignmentError(
            f"the heuristic knows no object {override!r}; it knows {', '.join(known_objects())}"
        )
    found = recognize(prompt)
    if found is None and (use := recognize_use(prompt)) is not None:
        obj, words = use
        return obj, (
            f"no object named in {prompt!r}, but {words!r} is what {_a(obj.name)} is for: "
            f"taken as {_a(obj.name)} ({obj.purpose})"
        )
    if found is None:
        warnings.warn(
            f"the heuristic does not recognise the object in {prompt!r}; it assumes the broad "
            f"top surfaces are used. Name one of {', '.join(known_objects())} in the prompt, "
            "pass object=..., or use method='vlm'.",
            T2AWarning,
            stacklevel=4,
        )
        return GENERIC, (
            f"no known object in {prompt!r}: assumed the broad top surfaces are what it is used by"
        )
    return found, f"recognised {_a(found.name)} in {prompt!r}: {found.purpose}"


def _a(name: str) -> str:
    """The object's name with its article: "a chair", "an arch"."""
    return ("an " if name[:1] in "aeiou" else "a ") + name
