"""Words the request reader does not know: near misses respelt, and the closest objects.

`respell` puts right a misspelt object name ("a chiar", "a round coffe
table", "a lampp"): a word the reader does not know that is one slip away
from exactly one word of the object names: two neighbouring letters swapped,
one letter too many or one missing. A changed letter is not a slip ("a
horse" is not "a house"). The reader uses it only when that changes what
object is read, and says so in a warning.
`closest_categories` ranks the objects spelt most like a request that names
none, and `unknown_object` is the error that lists them.
"""

from __future__ import annotations

import difflib
from collections.abc import Collection

from t2a.errors import PromptError
from t2a.generators.names import CATEGORIES, CATEGORY_WORDS

__all__ = ["closest_categories", "one_slip", "respell", "unknown_object"]

#: Shorter words are never respelt.
_MIN_LENGTH = 4

#: Families suggested when no word of an unknown request resembles a known name:
#: simple solids that every cube grid shows well.
_FALLBACK_SUGGESTIONS = ("box", "tower", "house")

_NAME_WORDS = sorted({word for phrase in CATEGORY_WORDS for word in phrase.split()})


def respell(words: list[str], known: Collection[str]) -> tuple[list[str], dict[str, str]]:
    """``words`` with each near miss of an object name's word replaced by that word.

    Args:
        words: the request's tokens.
        known: every word the reader understands; these are never respelt.

    Returns:
        The words (same length and order) and ``{misspelt: respelt}``.
    """
    out, changed = list(words), {}
    for i, word in enumerate(words):
        if len(word) < _MIN_LENGTH or not word.isalpha() or word in known:
            continue
        close = [name for name in _NAME_WORDS if one_slip(word, name)]
        if len(close) == 1:
            out[i] = changed[word] = close[0]
    return out, changed


def one_slip(word: str, name: str) -> bool:
    """True when ``word`` is ``name`` with two neighbouring letters swapped, one letter
    added or one left out."""
    if abs(len(word) - len(name)) > 1 or word == name:
        return False
    if len(word) == len(name):
        diff = [i for i, (a, b) in enumerate(zip(word, name)) if a != b]
        return (
            len(diff) == 2
            and diff[1] == diff[0] + 1
            and (word[diff[0]], word[diff[1]]) == (name[diff[1]], name[diff[0]])
        )
    short, long_ = sorted((word, name), key=len)
    return any(long_[:i] + long_[i + 1 :] == short for i in range(len(long_)))


def closest_categories(words: list[str], n: int = 3) -> list[str]:
    """The categories whose names are spelt most like the request's words (at most ``n``).

    Args:
        words: the request's tokens.
        n: how many categories to return.

    Returns:
        Categories of `CATEGORIES`, closest first; `_FALLBACK_SUGGESTIONS` when
        no word is close to any name ("a giraffe").
    """
    names = sorted(CATEGORY_WORDS)
    scored: list[tuple[float, str]] = []
    for w in words:
        if len(w) < 3 or not w.isalpha():
            continue
        for name in difflib.get_close_matches(w, names, n=5, cutoff=0.6):
            ratio = difflib.SequenceMatcher(None, w, name).ratio()
            scored.append((ratio, CATEGORY_WORDS[name][0]))
    ranked = [c for _, c in sorted(scored, key=lambda rc: -rc[0])]
    found = list(dict.fromkeys(ranked))[:n]
    return found or list(_FALLBACK_SUGGESTIONS[:n])


def unknown_object(text: str, words: list[str]) -> PromptError:
    """The error for a request that names no object the parametric generator builds."""
    known = "; ".join(CATEGORIES.values())
    closest = ", ".join(closest_categories(words))
    return PromptError(
        f"the parametric generator cannot tell what object {text!r} asks for; the "
        f"closest objects it builds are: {closest}. It builds: {known}. Name one of "
        f"them (e.g. 'a round coffee table', 'a staircase with 5 steps'). To build "
        f"anything else, let a language model write it as a part program with "
        f"`--generator parts --vlm gemini|openai|anthropic` (needs its API key), write the "
        f"part program yourself and build it with `--parts FILE` (docs/generators.md), "
        f"bring your own mesh with `--mesh FILE`, or use a text-to-3D generator ('meshy' "
        f"or 'http')."
    )
