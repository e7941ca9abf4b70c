"""Sizes stated in a prompt: "80 cm tall", "1.2 m wide", "120 x 60 cm", "30 inches".

`spell_sizes` rewrites size notation in the text before it is tokenized
(exponents, decimal commas, inch and foot marks, "x" between numbers);
`read_sizes` then reads the sizes from the tokens, in metres, under the
dimension they are said of. Sizes outside 0.01-10 m, negative sizes and
ambiguous numbers raise `t2a.PromptError`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable

from t2a.errors import PromptError

__all__ = ["DIMENSIONS", "UNITS", "is_number", "read_sizes", "spell_sizes", "times_to_by"]

UNITS: dict[str, float] = {
    "m": 1.0,
    "metre": 1.0,
    "meter": 1.0,
    "cm": 0.01,
    "centimetre": 0.01,
    "centimeter": 0.01,
    "mm": 0.001,
    "millimetre": 0.001,
    "millimeter": 0.001,
    "in": 0.0254,
    "inch": 0.0254,
    "ft": 0.3048,
    "foot": 0.3048,
    "feet": 0.3048,
}

DIMENSIONS: dict[str, str] = {
    "tall": "height",
    "high": "height",
    "height": "height",
    "wide": "width",
    "width": "width",
    "broad": "width",
    "breadth": "width",
    "deep": "depth",
    "depth": "depth",
    "long": "length",
    "length": "length",
    "diameter": "diameter",
    "across": "diameter",
    "radius": "radius",
    "size": "size",
}

_FILLER = {
    "of", "is", "about", "around", "roughly", "approximately", "approx", "a", "an", "at",
    "most", "least", "to", "be", "should", "must", "with", "its", "total", "overall",
    "maximum", "max", "minimum", "min", "exactly", "just", "under", "over", "and", ":",
}  # fmt: skip

_UNIT_AHEAD = (
    r"(?=\s*(?:m|cm|mm|in|inch|inches|ft|foot|feet|metres?|meters?|centimetres?|"
    r"centimeters?|millimetres?|millimeters?)(?![a-z])|\s*[\"”″'’′])"
)


def _expand_exponent(text: str) -> Callable[[re.Match[str]], str]:
    """A replacement that writes "1e3" as "1000" (refusing numbers too large to read)."""

    def expand(match: re.Match[str]) -> str:
        value = float(match.group(0))
        if not math.isfinite(value) or value > 1e6:
            raise PromptError(
                f"{text!r} states the number {match.group(0)}, which is too large to be a "
                f"size; say the size in m, cm, mm, inches or feet (e.g. '80 cm tall')"
            )
        return f"{value:.9f}".rstrip("0").rstrip(".") or "0"

    return expand


def _decimal_comma(text: str) -> Callable[[re.Match[str]], str]:
    """A replacement for "1,5 m" -> "1.5 m" that refuses "1,500 m" (a decimal or a thousand?)."""

    def convert(match: re.Match[str]) -> str:
        whole, frac = match.group(1), match.group(2)
        if len(frac) == 3:
            raise PromptError(
                f"{text!r} states {whole},{frac}, which reads as {whole}{frac} with a thousands "
                f"comma or {whole}.{frac} with a decimal comma; write it without the comma "
                f"({whole}{frac}) or with a decimal point ({whole}.{frac})"
            )
        return f"{whole}.{frac}"

    return convert


def spell_sizes(t: str, text: str) -> str:
    """Lower-case prompt text ``t`` with sizes spelt out for the tokenizer: "1e3" as
    "1000", "1,5 m" as "1.5 m", 30" as "30 inch", 6' as "6 ft", "120x60" as "120 by 60".

    Args:
        t: the text being tokenized.
        text: the prompt as given, quoted in errors.

    Raises:
        PromptError: a number too large to be a size, a comma that could be a
            thousands or a decimal separator ("1,500 m"), or a negative size.
    """
    t = re.sub(r"(?<![\d.])(\d+(?:\.\d+)?)e([+-]?\d+)(?![\d.])", _expand_exponent(text), t)
    t = re.sub(r"(?<![\d.,])(\d+),(\d+)(?![\d,])" + _UNIT_AHEAD, _decimal_comma(text), t)
    negative = re.search(r"(?<![\w.])[-−–]\d+(?:[.,]\d+)?" + _UNIT_AHEAD, t)
    if negative:
        raise PromptError(
            f"{text!r} states a negative size ({negative.group(0).strip()}); sizes are "
            f"lengths, so give a positive number with its unit, e.g. '30 cm tall'"
        )
    t = re.sub(r"(\d)\s*(?:\"|”|″|'')", r"\1 inch ", t)
    t = re.sub(r"(\d)\s*(?:'|’|′)(?![a-z])", r"\1 ft ", t)
    t = re.sub(r"(\d)\s*[x×*]\s*(?=\d)", r"\1 by ", t)
    t = re.sub(r"(\d)\s*(?:x|×)\s+", r"\1 by ", t)
    t = re.sub(r"(\d\s*(?:m|cm|mm|in|ft|inch|inches|metres?|meters?))x(?=\s*\d)", r"\1 x ", t)
    return t


def times_to_by(words: list[str]) -> list[str]:
    """ "2 m x 1 m" -> "2 m by 1 m": an "x" between a size and a number joins them."""
    out = list(words)
    for k in range(1, len(out) - 1):
        before = out[k - 1]
        if out[k] == "x" and is_number(out[k + 1]) and (is_number(before) or before in UNITS):
            out[k] = "by"
    return out


def is_number(word: str) -> bool:
    """Whether a token is a number ("3", "1.5")."""
    return bool(re.fullmatch(r"\d+(?:\.\d+)?", word))


def read_sizes(words: list[str], used: set[int], text: str) -> dict[str, float]:
    """Stated sizes in metres: "80 cm tall", "height of 1.2 m", "120 by 60 cm", "30 inches"."""
    sizes: dict[str, float] = {}
    i = 0
    while i < len(words):
        chain, j = _read_chain(words, i)
        if not chain:
            i += 1
            continue
        unit = next((u for _, u in reversed(chain) if u is not None), None)
        if unit is None:
            i += 1
            continue
        values = [v * UNITS[u if u is not None else unit] for v, u in chain]
        span = set(range(i, j))
        for v in values:
            if not 0.01 <= v <= 10.0:
                raise PromptError(
                    f"{text!r} states a size of {v:g} m; the parametric generator builds "
                    f"objects between 0.01 m and 10 m, so say the size in m, cm, mm or inches"
                )
        if len(values) >= 2:
            for name, v in zip(("width", "depth", "height"), values):
                sizes[name] = v
            dim, dim_at = _dimension_after(words, j)
            if dim_at is not None:
                span.add(dim_at)
        else:
            dim, dim_at = _dimension_after(words, j)
            if dim is None:
                dim, dim_at = _dimension_before(words, i)
            value = values[0]
            if dim == "radius":
                dim, value = "diameter", 2 * value
            sizes[dim or "size"] = value
            if dim_at is not None:
                span.add(dim_at)
        used.update(span)
        i = j
    return sizes


def _read_chain(words: list[str], i: int) -> tuple[list[tuple[float, str | None]], int]:
    """A number with a unit, or several joined by "by": [(value, unit or None)], end index."""
    chain: list[tuple[float, str | None]] = []
    j = i
    while j < len(words):
        w = words[j]
        if is_number(w):
            value, j = float(w), j + 1
        elif w in ("a", "an", "one") and j + 1 < len(words) and words[j + 1] in UNITS:
            # "a metre long", "a foot tall"; but "a foot stool" is no size
            if words[j + 1] == "in" or _dimension_after(words, j + 2)[0] is None:
                break
            value, j = 1.0, j + 1
        else:
            break
        unit = None
        if j < len(words) and words[j] in UNITS and (words[j] != "in" or _inch_reading(words, j)):
            unit, j = words[j], j + 1
        chain.append((value, unit))
        if j < len(words) and words[j] == "by" and j + 1 < len(words) and is_number(words[j + 1]):
            j += 1
            continue
        break
    if chain and all(u is None for _, u in chain):
        return [], i
    return chain, j


def _inch_reading(words: list[str], j: int) -> bool:
    """Whether "in" after a number means inches (end, punctuation or a dimension follows)."""
    nxt = words[j + 1] if j + 1 < len(words) else None
    return nxt is None or nxt == "," or nxt in DIMENSIONS or nxt == "by"


def _dimension_after(words: list[str], j: int) -> tuple[str | None, int | None]:
    for k in range(j, min(j + 3, len(words))):
        w = words[k]
        if w in DIMENSIONS:
            return DIMENSIONS[w], k
        if w not in ("in", "of", "total", "overall") and w not in _FILLER:
            break
    return None, None


def _dimension_before(words: list[str], i: int) -> tuple[str | None, int | None]:
    for k in range(i - 1, max(i - 5, -1), -1):
        w = words[k]
        if w in DIMENSIONS:
            # "tall" before a number ("a tall 2 m lamp") reads as a size word, not a label
            if w in ("height", "width", "depth", "length", "diameter", "radius", "size"):
                return DIMENSIONS[w], k
            return None, None
        if w not in _FILLER and w != ",":
            break
    return None, None
