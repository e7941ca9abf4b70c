"""`clean_text`: the one rule for text a person types (prompts and feedback requests).

- Text that is not valid Unicode is refused: a lone surrogate (what Python
  makes of a byte that is not UTF-8 in ``sys.argv``, e.g. ``"\\udcff"``)
  raises the caller's error naming its position, since it cannot be saved
  and a guess could change what the words say.
- Terminal escape sequences (colours, cursor moves, titles: ``"\\x1b[31m"``)
  are removed, and every other control character (newlines, tabs, NUL, DEL,
  C1 codes) and bidirectional override is read as a space.
- Runs of white space become one space; the ends are stripped.

An empty result is left to the caller, which knows what to ask for.

Names that are only labels (a mesh file's name, recorded with the run) are not
refused: `label_text` replaces each lone surrogate with U+FFFD, so that the
label can be saved.
"""

from __future__ import annotations

import re
import unicodedata

from t2a.errors import T2AError

__all__ = ["clean_text", "label_text"]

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
