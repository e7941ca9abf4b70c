"""Reading ``Parts = [...]`` and ``Labels = [...]`` out of a model's reply, tolerantly and safely.

Models do not always answer in exactly the asked format. The readers accept
what they commonly send instead: code fences, quoted items (``['4', '6']``),
``Labels: 4, 6`` without brackets, markdown emphasis (``**Labels**``), JSON
(``{"labels": [4, 6]}``), several answers (the last one counts), and prose
around the answer. Text is only scanned, never evaluated: no ``eval``, no
``literal_eval``, no JSON decoding of the reply.

`parse_parts` and `parse_labels` raise only `t2a.ProviderError`, with a message
that says what was wrong and shows the reply. `read_parts` and `read_labels`
return the problem instead, for callers that ask again.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Generic, TypeVar

from t2a.errors import ProviderError

__all__ = ["Reading", "parse_labels", "parse_parts", "read_labels", "read_parts"]

T = TypeVar("T")

#: Longest reply scanned, characters; the rest is ignored (answers are short).
MAX_REPLY = 100_000
#: Longest part name accepted, characters and words.
MAX_PART_CHARS = 60
MAX_PART_WORDS = 6
#: Most digits in one label number.
MAX_DIGITS = 9

_FENCE = re.compile(r"(?:```|~~~)[A-Za-z0-9_+\-]*")
_KEYS = {
    "parts": re.compile(r"(?<![A-Za-z])parts?(?![A-Za-z])[ \t\"'*_`]*[:=]", re.IGNORECASE),
    "labels": re.compile(
        r"(?<![A-Za-z])labels?(?:[ \t]+numbers?)?(?![A-Za-z])[ \t\"'*_`]*[:=]", re.IGNORECASE
    ),
}
_OPEN = {"[": "]", "(": ")", "{": "}"}
_TOKEN = re.compile(r"[0-9]+|[^\W\d_]+|\S")
_LABEL_WORDS = {"label", "labels", "no", "number", "numbers", "face", "faces", "and"}
_SEPARATORS = set(",;&/")
_IGNORED = set("\"'`*#_")
_SKIPPED = _SEPARATORS | _IGNORED | set("[](){}")
_SENTENCE = re.compile(r"[.!?:]")
_PART_SPLIT = re.compile(r"[,;\n]|&|\band\b", re.IGNORECASE)
_PART_STRIP = " \t\r\"'`*_-•.:"


@dataclass(frozen=True)
class Reading(Generic[T]):
    """The outcome of reading a reply: a value, or the problem that prevented it."""

    value: T | None
    problem: str | None = None

    @property
    def ok(self) -> bool:
        """True when a value was read."""
        return self.problem is None


def _is_number(token: str) -> bool:
    """ASCII digits only: '¹' or '٤' are not label numbers."""
    return token.isascii() and token.isdigit()


def _prepare(reply: object) -> str:
    if not isinstance(reply, str):
        return ""
    return _FENCE.sub("\n", reply[:MAX_REPLY])


def _value_after(text: str, start: int) -> tuple[str, bool]:
    """The answer that starts at ``start``: a bracketed list or the rest of the line."""
    i = start
    while i < len(text) and text[i] in " \t":
        i += 1
    if i < len(text) and text[i] in _OPEN:
        opener, closer = text[i], _OPEN[text[i]]
        depth = 0
        for j in range(i, len(text)):
            if text[j] == opener:
                depth += 1
            elif text[j] == closer:
                depth -= 1
                if depth == 0:
                    return text[i + 1 : j], True
        return text[i + 1 :], True
    end = text.find("\n", i)
    return (text[i:] if end < 0 else text[i:end]), False


def _candidates(text: str, key: str) -> list[tuple[str, bool]]:
    """Every answer after the keyword, last first; the bare reply if there is none."""
    found = [_value_after(text, m.end()) for m in _KEYS[key].finditer(text)]
    if found:
        return found[::-1]
    bare = text.strip()
    if bare[:1] in _OPEN:
        value, _ = _value_after(bare, 0)
        return [(value, True)]
    if bare and "\n" not in bare and (key == "labels" or not _SENTENCE.search(bare)):
        return [(bare, False)]  # a bare "4, 6" or "seat, backrest", but not a sentence
    return []


def _labels_from(value: str, bracketed: bool) -> Reading[tuple[int, ...]]:
    labels: list[int] = []
    tokens = [m.group(0) for m in _TOKEN.finditer(value)]
    for index, token in enumerate(tokens):
        following = tokens[index + 1] if index + 1 < len(tokens) else ""
        after = tokens[index + 2] if index + 2 < len(tokens) else ""
        if _is_number(token):
            if following == "." and _is_number(after):
                return Reading(None, f"{token}.{after} is not a whole label number")
            if len(token) > MAX_DIGITS:
                return Reading(None, f"{token[:12]}... is not a label number")
            labels.append(int(token))
        elif token in _SKIPPED or token.lower() in _LABEL_WORDS:
            continue
        elif token == "-" and _is_number(following):
            return Reading(None, f"-{following} is not a label number (labels are positive)")
        elif bracketed:
            return Reading(None, f"{token!r} is not a label number")
        else:
            break  # prose after an unbracketed answer
    if not labels and not bracketed:
        return Reading(None, "no label numbers follow")
    unique = tuple(dict.fromkeys(labels))
    return Reading(unique)


def read_labels(reply: str) -> Reading[tuple[int, ...]]:
    """Read ``Labels = [...]`` from a reply, or say why not.

    Returns:
        A `Reading` whose value is the label numbers in reply order without
        repeats (possibly empty for ``Labels = []``).
    """
    text = _prepare(reply)
    candidates = _candidates(text, "labels")
    if not _KEYS["labels"].search(text):
        first_problem: str | None = "the reply has no 'Labels = [...]'"
    else:
        first_problem = None
    if not candidates:
        return Reading(
            None, "the reply has no 'Labels = [...]'" if text.strip() else "the reply is empty"
        )
    for value, bracketed in candidates:
        reading = _labels_from(value, bracketed)
        if reading.ok:
            return reading
        first_problem = first_problem or reading.problem
    return Reading(None, first_problem)


def _part_from(item: str) -> str | None:
    name = " ".join(item.strip(_PART_STRIP).split()).strip(_PART_STRIP)
    return name or None


def _parts_from(value: str, bracketed: bool) -> Reading[tuple[str, ...]]:
    parts: list[str] = []
    for item in _PART_SPLIT.split(value):
        name = _part_from(item.replace("[", " ").replace("]", " "))
        if name is None:
            continue
        if not any(ch.isalpha() for ch in name):
            return Reading(None, f"{name[:40]!r} is not a part name")
        if len(name) > MAX_PART_CHARS or len(name.split()) > MAX_PART_WORDS:
            return Reading(None, f"{name[:40]!r}... is a sentence, not a part name")
        parts.append(name)
    if not parts and not bracketed:
        return Reading(None, "no part names follow")
    seen: dict[str, str] = {}
    for name in parts:
        seen.setdefault(name.casefold(), name)
    return Reading(tuple(seen.values()))


def read_parts(reply: str) -> Reading[tuple[str, ...]]:
    """Read ``Parts = [...]`` from a reply, or say why not.

    Returns:
        A `Reading` whose value is the part names in reply order, without
        repeats (compared case-insensitively), possibly empty for ``Parts = []``.
    """
    text = _prepare(reply)
    candidates = _candidates(text, "parts")
    if not _KEYS["parts"].search(text):
        first_problem: str | None = "the reply has no 'Parts = [...]'"
    else:
        first_problem = None
    if not candidates:
        return Reading(
            None, "the reply has no 'Parts = [...]'" if text.strip() else "the reply is empty"
        )
    for value, bracketed in candidates:
        reading = _parts_from(value, bracketed)
        if reading.ok:
            return reading
        first_problem = first_problem or reading.problem
    return Reading(None, first_problem)


def _raise(what: str, problem: str | None, reply: object) -> ProviderError:
    shown = reply[:400] if isinstance(reply, str) else repr(reply)[:400]
    return ProviderError(
        f"could not read {what} from the model's reply: {problem}. The reply was: {shown!r}"
    )


def parse_labels(reply: str) -> tuple[int, ...]:
    """The label numbers of a reply (see the module docstring for what is accepted).

    Raises:
        ProviderError: no label list could be read; the message shows the reply.
    """
    reading = read_labels(reply)
    if reading.value is None:
        raise _raise("labels", reading.problem, reply)
    return reading.value


def parse_parts(reply: str) -> tuple[str, ...]:
    """The part names of a reply (see the module docstring for what is accepted).

    Raises:
        ProviderError: no part list could be read; the message shows the reply.
    """
    reading = read_parts(reply)
    if reading.value is None:
        raise _raise("parts", reading.problem, reply)
    return reading.value
