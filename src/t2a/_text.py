"""Text a person types (prompts, feedback requests): cleaning it and reading its words.

`clean_text` is the one rule for such text:

- Text that is not valid Unicode is refused: a lone surrogate (what Python
  makes of a byte that is not UTF-8 in ``sys.argv``, e.g. ``"\\udcff"``)
  raises the caller's error naming its position, since it cannot be saved
  and a guess could change what the words say.
- Terminal escape sequences (colours, cursor moves, titles: ``"\\x1b[31m"``)
  are removed, and every other control character (newlines, tabs, NUL, DEL,
  C1 codes) and bidirectional override is read as a space.
- Runs of white space become one space; the ends are stripped.

An empty result is left to the caller, which knows what to ask for; a prompt
is checked by `clean_prompt` and a feedback request by `clean_request`, the
one check each that every entry point uses.

Names that are only labels (a mesh file's name, recorded with the run) are not
refused: `label_text` replaces each lone surrogate with U+FFFD, so that the
label can be saved.

The words of the text are read by `tokens` (lower case, singular by
`singular`), counted with `NUMBER_WORDS` and `TENS`, and matched against a
table of phrases by `find_phrases`: the prompt reader
(`t2a.generators.prompt`) and the feedback reader
(`t2a.reason.heuristic.reader`) share these and keep their own vocabularies.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Collection, Iterator, Sequence
from typing import TypeVar

from t2a.errors import AssignmentError, PromptError, T2AError

T = TypeVar("T")

__all__ = [
    "NUMBER_WORDS",
    "TENS",
    "clean_prompt",
    "clean_request",
    "clean_text",
    "find_phrases",
    "label_text",
    "singular",
    "slug",
    "tokens",
]

#: ANSI/ECMA-48 escape sequences: CSI (``ESC [`` or C1 ``\x9b``), OSC/DCS/APC
#: strings up to BEL or ``ESC \``, and the short two- and three-character forms.
_ESCAPES = re.compile(
    r"(?:\x1b\[|\x9b)[0-?]*[ -/]*[@-~]?"
    r"|(?:\x1b[\]PX^_]|[\x90\x9d\x9e\x9f])[^\x07\x1b\x9c]*(?:\x07|\x1b\\|\x9c)?"
    r"|\x1b[ -/]*[0-~]?"
)
#: Bidirectional embeddings, overrides and isolates: they reorder what is displayed.
_BIDI = frozenset("\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069")


def clean_text(text: str, *, what: str, error: type[T2AError]) -> str:
    """``text`` without control characters or escape sequences, white space collapsed.

    Args:
        text: what the person typed.
        what: how to name it in a message ("prompt", "feedback request").
        error: the exception to raise (`t2a.PromptError`, `t2a.AssignmentError`).

    Raises:
        error: ``text`` is not a str, or holds a lone surrogate (not valid text).
    """
    if not isinstance(text, str):
        raise error(f"the {what} must be text (a str), got {type(text).__name__}")
    for i, ch in enumerate(text):
        if "\ud800" <= ch <= "\udfff":
            raise error(_surrogate_message(text, i, what))
    text = _ESCAPES.sub("", text)
    text = "".join(" " if ch in _BIDI or unicodedata.category(ch) == "Cc" else ch for ch in text)
    return " ".join(text.split())


def clean_prompt(prompt: object) -> str:
    """The prompt as every stage keeps it: `clean_text`, and never empty.

    Raises:
        PromptError: ``prompt`` is not a str, is not valid text, or is empty once cleaned.
    """
    return _clean_input(
        prompt,
        what="prompt",
        error=PromptError,
        purpose="describing the object, e.g. 'a chair'",
        empty="describe the object, e.g. 'a chair' or 'a shelf with two tiers'",
    )


def clean_request(text: object) -> str:
    """A feedback request as every assigner reads it: `clean_text`, and never empty.

    Raises:
        AssignmentError: ``text`` is not a str, is not valid text, or is empty once cleaned.
    """
    return _clean_input(
        text,
        what="feedback request",
        error=AssignmentError,
        purpose="saying what to change, e.g. 'panels only on the seat' (the order is "
        "feedback(previous, text, faces))",
        empty="say what to change, for example 'panels only on the seat' or "
        "'no panels on the backrest'",
    )


def _clean_input(
    text: object, *, what: str, error: type[T2AError], purpose: str, empty: str
) -> str:
    if not isinstance(text, str):
        raise error(
            f"the {what} must be a string (str) {purpose}; got {type(text).__name__} {text!r:.60}"
        )
    cleaned = clean_text(text, what=what, error=error)
    if not cleaned:
        raise error(f"the {what} is empty; {empty}")
    return cleaned


def slug(text: str) -> str:
    """A run folder name from a prompt: its first six words, lower case, joined by
    hyphens ("Make me a chair!" -> ``make-me-a-chair``; ``design`` when none).

    Raises:
        PromptError: the text is not valid Unicode (see `clean_text`).
    """
    from t2a.errors import PromptError

    text = clean_text(text, what="prompt", error=PromptError)
    words = "".join(ch.lower() if ch.isalnum() else " " for ch in text).split()
    return "-".join(words[:6]) or "design"


def label_text(name: str) -> str:
    """``name`` with each lone surrogate (a byte that was not UTF-8) replaced by U+FFFD."""
    return "".join("\ufffd" if "\ud800" <= ch <= "\udfff" else ch for ch in name)


def _surrogate_message(text: str, i: int, what: str) -> str:
    code = ord(text[i])
    before = text[max(0, i - 20) : i].encode("utf-8", "backslashreplace").decode("utf-8")
    where = f"character {i + 1}" + (f" (after {before!r})" if before else "")
    if 0xDC80 <= code <= 0xDCFF:  # surrogateescape: a byte that was not UTF-8
        found = f"the byte 0x{code - 0xDC00:02x}, which is not UTF-8"
        fix = (
            "the terminal or file is probably not UTF-8: set a UTF-8 locale "
            "(e.g. LANG=C.UTF-8) or retype the text"
        )
    else:
        found = f"a lone surrogate U+{code:04X}, which is not a character"
        fix = "remove it or retype the text"
    return f"the {what} is not valid text: {where} is {found}; {fix}"


_ONES = (
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen",
    "nineteen",
)  # fmt: skip
#: Counts written as words, "zero" to "nineteen".
NUMBER_WORDS: dict[str, int] = {w: i for i, w in enumerate(_ONES)}
#: The tens written as words; "twenty five" is read by the caller as 25.
TENS: dict[str, int] = {
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fifty": 50,
    "sixty": 60,
    "seventy": 70,
    "eighty": 80,
    "ninety": 90,
}

#: Plurals the suffix rules of `singular` get wrong, and words they must not touch.
_IRREGULAR = {"feet": "feet", "lenses": "lens", "species": "species", "chassis": "chassis"}

_WORD = re.compile(r"[a-z0-9]+")
_WORD_OR_MARK = re.compile(r"\d+\.\d+|[a-z0-9]+|[,;:!?()\[\]]")


def singular(word: str, known: Collection[str] | None = None) -> str:
    """``word`` in singular form ("shelves" -> "shelf", "legs" -> "leg"); other words unchanged.

    Without a vocabulary only the safe suffix rules apply (not to short words, nor to
    "-ss", "-us" and "-is"); with one, every suffix rule is tried and only a form in
    it is taken.

    Args:
        word: one lower-case word.
        known: a vocabulary: a word in it is kept as it is, else the first
            singular form in it is taken, else the word is kept.
    """
    if known is None:
        return _IRREGULAR.get(word) or next((f for f, safe in _endings(word) if safe), word)
    if word in known:
        return word
    forms = (_IRREGULAR.get(word), *(f for f, _ in _endings(word)))
    return next((f for f in forms if f is not None and f in known), word)


def _endings(word: str) -> Iterator[tuple[str, bool]]:
    """Singular forms by suffix, in order, each with whether it is safe without a vocabulary."""
    n = len(word)
    if word.endswith("ies"):
        yield word[:-3] + "y", n > 4
    if word.endswith("ves"):
        yield word[:-3] + "f", n > 5 and word.endswith("lves")
    if word.endswith("es"):
        yield word[:-2], n > 4 and word.endswith(("ches", "shes", "xes", "sses"))
    if word.endswith("s"):
        yield word[:-1], n > 3 and not word.endswith(("ss", "us", "is"))


def tokens(text: str, *, known: Collection[str] | None = None, marks: bool = False) -> list[str]:
    """Lower-case singular words of a text (`singular`); apostrophes join, other characters split.

    Args:
        text: the text (cleaned by `clean_text`).
        known: passed to `singular`.
        marks: keep decimal numbers ("1.5") whole and give each punctuation mark
            ``, ; : ! ? ( ) [ ]`` as a ``","`` token, for readers that use them as breaks.
    """
    found = (_WORD_OR_MARK if marks else _WORD).findall(text.lower().replace("'", ""))
    return ["," if w in ",;:!?()[]" else singular(w, known) for w in found]


def find_phrases(
    words: list[str], table: Sequence[tuple[tuple[str, ...], T]]
) -> list[tuple[int, int, T]]:
    """Non-overlapping mentions ``(start, end, value)`` of the phrases of ``table`` in
    ``words``, in word order; where phrases overlap, the one earlier in ``table`` wins.

    Args:
        words: tokens (`tokens`).
        table: ``(phrase tokens, value)`` pairs, longest phrases first.
    """
    found: list[tuple[int, int, T]] = []
    taken = [False] * len(words)
    for phrase, value in table:
        n = len(phrase)
        for i in range(len(words) - n + 1):
            if tuple(words[i : i + n]) == phrase and not any(taken[i : i + n]):
                found.append((i, i + n, value))
                taken[i : i + n] = [True] * n
    found.sort(key=lambda m: m[0])
    return found
