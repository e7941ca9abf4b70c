"""The request reader: an everyday-object request in plain English -> a `Request`.

`read_request` finds what object is asked for (by its name or one of its many
synonyms, in any word order and among any extra words) and what the prompt
says about it: round or square, tall, low, wide, small or large, how many
tiers, shelves or legs, with or without armrests, a backrest or a lid, and
sizes stated in metres, centimetres, millimetres, inches or feet ("80 cm
tall", "1.2 m wide", "120 x 60 cm", "30 inches"). Numbers may be digits or
words ("two tiers", "a three-legged stool").

The reader knows nothing about geometry; `t2a.generators.parametric` turns a
`Request` into a mesh. An empty prompt, or one that names no known object,
raises `t2a.PromptError` listing the objects it knows.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict

from t2a._text import clean_text
from t2a.errors import PromptError

__all__ = ["CATEGORIES", "Request", "read_request"]

#: Every object category the parametric generator builds, with a few of the names it answers to.
CATEGORIES: dict[str, str] = {
    "chair": "chair, armchair, dining/office chair",
    "stool": "stool, bar stool, footstool",
    "bench": "bench, park bench, settee",
    "table": "table: dining, round, square, side table, nightstand",
    "coffee table": "coffee table, cocktail table (round or square)",
    "desk": "desk, writing/computer desk",
    "lamp": "lamp: table, desk or floor lamp, with a shade",
    "shelf": "shelf, bookshelf, bookcase, shelving unit (N tiers)",
    "trash can": "trash can, waste bin, garbage can, dustbin",
    "bowl": "bowl (wide or deep)",
    "vase": "vase, planter, flower pot",
    "box": "box, crate, storage box, chest",
}

Preset = dict[str, Any]

# Category names people use, as space-separated word stems -> (category, presets).
# Presets may set "variant", "shape", "adjectives" (tuple), "features" (dict), "counts" (dict).
_CATEGORY_WORDS: dict[str, tuple[str, Preset]] = {
    # chair
    "chair": ("chair", {}),
    "armchair": ("chair", {"features": {"armrests": True}}),
    "arm chair": ("chair", {"features": {"armrests": True}}),
    "easy chair": ("chair", {"features": {"armrests": True}}),
    "lounge chair": ("chair", {"features": {"armrests": True}, "adjectives": ("low",)}),
    "recliner": ("chair", {"features": {"armrests": True}}),
    "throne": ("chair", {"features": {"armrests": True}, "adjectives": ("tall",)}),
    "desk chair": ("chair", {}),
    "office chair": ("chair", {"features": {"armrests": True}}),
    "dining chair": ("chair", {}),
    "kitchen chair": ("chair", {}),
    "side chair": ("chair", {}),
    "rocking chair": ("chair", {"features": {"armrests": True}}),
    "seat": ("chair", {}),
    # stool
    "stool": ("stool", {}),
    "bar stool": ("stool", {"variant": "bar"}),
    "barstool": ("stool", {"variant": "bar"}),
    "counter stool": ("stool", {"variant": "bar"}),
    "kitchen stool": ("stool", {"variant": "bar"}),
    "step stool": ("stool", {"variant": "step"}),
    "footstool": ("stool", {"variant": "step"}),
    "foot stool": ("stool", {"variant": "step"}),
    "milking stool": ("stool", {"variant": "step", "counts": {"legs": 3}}),
    "ottoman": ("stool", {"variant": "step", "shape": "square"}),
    "pouf": ("stool", {"variant": "step"}),
    "tabouret": ("stool", {}),
    # bench
    "bench": ("bench", {}),
    "park bench": ("bench", {"features": {"back": True}}),
    "garden bench": ("bench", {"features": {"back": True}}),
    "settee": ("bench", {"features": {"back": True, "armrests": True}}),
    "loveseat": ("bench", {"features": {"back": True, "armrests": True}}),
    "love seat": ("bench", {"features": {"back": True, "armrests": True}}),
    "sofa": ("bench", {"features": {"back": True, "armrests": True}}),
    "couch": ("bench", {"features": {"back": True, "armrests": True}}),
    "pew": ("bench", {"features": {"back": True}}),
    # table
    "table": ("table", {}),
    "dining table": ("table", {"variant": "dining"}),
    "kitchen table": ("table", {"variant": "dining"}),
    "dinner table": ("table", {"variant": "dining"}),
    "side table": ("table", {"variant": "side"}),
    "end table": ("table", {"variant": "side"}),
    "lamp table": ("table", {"variant": "side"}),
    "accent table": ("table", {"variant": "side"}),
    "bedside table": ("table", {"variant": "side"}),
    "nightstand": ("table", {"variant": "side"}),
    "night stand": ("table", {"variant": "side"}),
    "night table": ("table", {"variant": "side"}),
    "console table": ("table", {"variant": "console"}),
    "hall table": ("table", {"variant": "console"}),
    "pedestal table": ("table", {"features": {"pedestal": True}, "shape": "round"}),
    "bistro table": ("table", {"variant": "side", "shape": "round"}),
    "cafe table": ("table", {"variant": "side", "shape": "round"}),
    "plant stand": ("table", {"variant": "side"}),
    "tv stand": ("table", {"variant": "console", "adjectives": ("low",)}),
    # coffee table
    "coffee table": ("coffee table", {}),
    "cocktail table": ("coffee table", {}),
    "tea table": ("coffee table", {}),
    "center table": ("coffee table", {}),
    "centre table": ("coffee table", {}),
    "low table": ("coffee table", {}),
    # desk
    "desk": ("desk", {}),
    "writing desk": ("desk", {}),
    "computer desk": ("desk", {}),
    "office desk": ("desk", {}),
    "work desk": ("desk", {}),
    "study table": ("desk", {}),
    "writing table": ("desk", {}),
    "workstation": ("desk", {}),
    # lamp
    "lamp": ("lamp", {}),
    "table lamp": ("lamp", {"variant": "table"}),
    "desk lamp": ("lamp", {"variant": "table"}),
    "bedside lamp": ("lamp", {"variant": "table"}),
    "reading lamp": ("lamp", {"variant": "table"}),
    "floor lamp": ("lamp", {"variant": "floor"}),
    "standing lamp": ("lamp", {"variant": "floor"}),
    "standard lamp": ("lamp", {"variant": "floor"}),
    "lampshade": ("lamp", {}),
    "lamp shade": ("lamp", {}),
    # shelf
    "shelf": ("shelf", {}),
    "bookshelf": ("shelf", {"variant": "bookcase"}),
    "book shelf": ("shelf", {"variant": "bookcase"}),
    "bookcase": ("shelf", {"variant": "bookcase"}),
    "book case": ("shelf", {"variant": "bookcase"}),
    "shelving": ("shelf", {}),
    "shelving unit": ("shelf", {}),
    "shelf unit": ("shelf", {}),
    "etagere": ("shelf", {}),
    "rack": ("shelf", {}),
    "shoe rack": ("shelf", {"adjectives": ("low",)}),
    "storage rack": ("shelf", {}),
    "display rack": ("shelf", {}),
    # trash can
    "trash can": ("trash can", {}),
    "trashcan": ("trash can", {}),
    "trash bin": ("trash can", {}),
    "garbage can": ("trash can", {}),
    "garbage bin": ("trash can", {}),
    "waste bin": ("trash can", {}),
    "waste can": ("trash can", {}),
    "wastebin": ("trash can", {}),
    "wastebasket": ("trash can", {}),
    "waste basket": ("trash can", {}),
    "wastepaper basket": ("trash can", {}),
    "waste paper basket": ("trash can", {}),
    "rubbish bin": ("trash can", {}),
    "dustbin": ("trash can", {}),
    "litter bin": ("trash can", {}),
    "recycling bin": ("trash can", {}),
    "pedal bin": ("trash can", {"features": {"lid": True}}),
    "bin": ("trash can", {}),
    "trash": ("trash can", {}),
    "garbage": ("trash can", {}),
    "rubbish": ("trash can", {}),
    "litter": ("trash can", {}),
    # bowl
    "bowl": ("bowl", {}),
    "salad bowl": ("bowl", {"adjectives": ("wide",)}),
    "fruit bowl": ("bowl", {"adjectives": ("wide",)}),
    "serving bowl": ("bowl", {}),
    "mixing bowl": ("bowl", {"adjectives": ("deep",)}),
    "basin": ("bowl", {"adjectives": ("wide",)}),
    # vase
    "vase": ("vase", {}),
    "urn": ("vase", {}),
    "amphora": ("vase", {}),
    "planter": ("vase", {"variant": "planter"}),
    "planter box": ("vase", {"variant": "planter", "shape": "square"}),
    "window box": ("vase", {"variant": "planter", "shape": "rectangular"}),
    "flowerpot": ("vase", {"variant": "planter"}),
    "flower pot": ("vase", {"variant": "planter"}),
    "plant pot": ("vase", {"variant": "planter"}),
    "pot": ("vase", {"variant": "planter"}),
    # box
    "box": ("box", {}),
    "storage box": ("box", {}),
    "storage bin": ("box", {}),
    "toy box": ("box", {}),
    "toolbox": ("box", {"features": {"lid": True}}),
    "tool box": ("box", {"features": {"lid": True}}),
    "crate": ("box", {"variant": "crate"}),
    "chest": ("box", {"features": {"lid": True}}),
    "toy chest": ("box", {"features": {"lid": True}}),
    "trunk": ("box", {"features": {"lid": True}}),
    "container": ("box", {}),
    "tote": ("box", {}),
}

# Words that hint at an object without naming it, used only when no name is found:
# "somewhere to sit" is a chair, "a place for my books" a shelf.
_HINTS: dict[str, tuple[str, Preset]] = {
    "seating": ("chair", {}),
    "sit": ("chair", {}),
    "sitting": ("chair", {}),
    "book": ("shelf", {"variant": "bookcase"}),
    "novel": ("shelf", {"variant": "bookcase"}),
    "flower": ("vase", {}),
    "bouquet": ("vase", {}),
    "plant": ("vase", {"variant": "planter"}),
    "lighting": ("lamp", {}),
    "light": ("lamp", {}),
    "reading": ("lamp", {}),
    "dining": ("table", {"variant": "dining"}),
    "waste": ("trash can", {}),
    "footrest": ("stool", {"variant": "step"}),
}

_ONES = (
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen", "eighteen",
    "nineteen",
)  # fmt: skip
_NUMBER_WORDS: dict[str, int] = {w: i for i, w in enumerate(_ONES)}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70}
_NUMBER_WORDS.update({"single": 1, "double": 2, "twin": 2, "triple": 3, "dozen": 12})

_UNITS: dict[str, float] = {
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

_DIMENSIONS: dict[str, str] = {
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
    # parts the reader recognises although no builder makes them (see `Request.features`)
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
}

#: Categories that have a bar-height variant ("a bar table" is about 1.05 m tall).
BAR_HEIGHT_CATEGORIES = ("chair", "stool", "table")

# Nouns that numbers count: stem -> count name.
_COUNT_NOUNS: dict[str, str] = {
    **dict.fromkeys(["tier", "level", "layer", "deck", "storey", "story", "shelf"], "tiers"),
    "leg": "legs",
}
_COUNT_LIMITS = {"tiers": (1, 12), "legs": (1, 8)}

_NEGATORS = {"without", "no", "not", "none", "minus", "lacking", "sans", "never", "nor"}
_SCOPE_BREAKS = {"with", "but", "having", "has", "plus", "including", ","}
_PREPOSITIONS = {
    "for", "on", "in", "with", "beside", "next", "near", "under", "by", "behind", "above",
    "below", "at", "to", "from", "of", "inside", "into", "onto", "like", "without", "over",
    "beneath", "alongside", "against", "underneath", "besides",
}  # fmt: skip
_FILLER = {
    "of", "is", "about", "around", "roughly", "approximately", "approx", "a", "an", "at",
    "most", "least", "to", "be", "should", "must", "with", "its", "total", "overall",
    "maximum", "max", "minimum", "min", "exactly", "just", "under", "over", "and", ":",
}  # fmt: skip

_IRREGULAR = {
    "shelves": "shelf",
    "shelving": "shelving",
    "tiered": "tier",
    "legged": "leg",
    "footed": "leg",
    "stories": "story",
    "storeys": "storey",
    "inches": "inch",
    "metres": "metre",
    "meters": "meter",
    "centimetres": "centimetre",
    "centimeters": "centimeter",
    "millimetres": "millimetre",
    "millimeters": "millimeter",
    "benches": "bench",
    "boxes": "box",
    "couches": "couch",
    "levelled": "level",
    "leveled": "level",
    "layered": "layer",
    "decker": "deck",
    "armed": "arm",
    "backed": "back",
    "cm": "cm",
    "mm": "mm",
}


def _vocabulary() -> set[str]:
    words: set[str] = set()
    for phrase in (*_CATEGORY_WORDS, *_HINTS):
        words.update(phrase.split())
    for table in (_UNITS, _DIMENSIONS, _ADJECTIVES, _SHAPES, _FEATURES, _COUNT_NOUNS):
        words.update(table)
    return words


_VOCAB = _vocabulary()
_MAX_PHRASE = max(len(p.split()) for p in _CATEGORY_WORDS)


def _stem(word: str) -> str:
    """Singular form of ``word`` if that form is a word the reader knows; else ``word``."""
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    if word in _VOCAB:
        return word
    candidates = []
    if word.endswith("ies"):
        candidates.append(word[:-3] + "y")
    if word.endswith("ves"):
        candidates.append(word[:-3] + "f")
    if word.endswith("es"):
        candidates.append(word[:-2])
    if word.endswith("s"):
        candidates.append(word[:-1])
    for cand in candidates:
        if cand in _VOCAB:
            return cand
    return word


_PUNCT = ",;:!?()[]"


def _tokens(text: str) -> list[str]:
    """Lower-case word stems, numbers (as decimal strings) and ``,`` for punctuation."""
    t = text.lower().replace("é", "e").replace("è", "e")
    t = re.sub(r"\bw/o\b", " without ", t)
    t = re.sub(r"\bfoot[\s-]*(?:bar|rail)s?\b", " footrest ", t)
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
    t = re.sub(r"(\d)([a-z])", r"\1 \2", t)
    t = re.sub(r"([a-z])(\d)", r"\1 \2", t)
    t = re.sub(r"(?<!\d)\.|\.(?!\d)", " , ", t)
    raw = re.findall(r"\d+(?:\.\d+)?|[a-z]+|[,;:!?()\[\]×*]", t)
    words = ["," if w in _PUNCT else "x" if w in "×*" else _stem(w) for w in raw]
    return _numbers_to_digits(_times_to_by(words))


def _times_to_by(words: list[str]) -> list[str]:
    """ "2 m x 1 m" -> "2 m by 1 m": an "x" between a size and a number joins them."""
    out = list(words)
    for k in range(1, len(out) - 1):
        before = out[k - 1]
        if out[k] == "x" and _is_number(out[k + 1]) and (_is_number(before) or before in _UNITS):
            out[k] = "by"
    return out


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


def _numbers_to_digits(words: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        if w in _TENS:
            value = _TENS[w]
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


def _is_number(word: str) -> bool:
    return bool(re.fullmatch(r"\d+(?:\.\d+)?", word))


class Request(BaseModel):
    """What a prompt asks for, as read by `read_request`.

    Attributes:
        text: the prompt as given.
        category: one of `CATEGORIES`.
        matched: the words that named the object (after singular forms).
        variant: a sub-kind the name implies ("bar" stool, "floor" lamp,
            "side" table, "bookcase", "planter", "crate"...), or None.
        shape: "round", "square" or "rectangular" if the prompt says so.
        adjectives: size words found, from tall, low, wide, narrow, small,
            large, deep, shallow, long.
        counts: "tiers" and/or "legs" if the prompt gives a number of them.
        features: parts asked for (True) or refused (False): armrests, back,
            lid, stretchers, pedestal, shelf, legs, "bar height", and parts
            no builder makes (drawers, doors, wheels, cushion, handles,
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


def _unknown_object(text: str) -> PromptError:
    known = "; ".join(CATEGORIES.values())
    return PromptError(
        f"the parametric generator cannot tell what object {text!r} asks for. "
        f"It builds: {known}. Name one of them (e.g. 'a round coffee table', "
        f"'a bookshelf with 3 shelves'), or bring your own mesh with `--mesh FILE` "
        f"(generator 'file'), or use a text-to-3D generator ('meshy' or 'http')."
    )


def read_request(text: str) -> Request:
    """Read an everyday-object request.

    Args:
        text: the user's prompt, e.g. ``"Build a shelf with two tiers"``.

    Returns:
        The `Request`: the object category and what the prompt says about it.

    Raises:
        PromptError: the prompt is empty, is not valid text (a byte that is not
            UTF-8), names no known object, or states an impossible size or count.
            Control characters and terminal escape sequences are read as spaces
            (`t2a._text.clean_text`).
    """
    if not isinstance(text, str):
        raise PromptError(
            f"the prompt must be text (a str) describing the object, e.g. 'a chair'; "
            f"got {type(text).__name__} {text!r:.60}"
        )
    text = clean_text(text, what="prompt", error=PromptError)
    if not text:
        raise PromptError(
            "the prompt is empty; describe the object to build, e.g. 'a chair' or "
            "'a shelf with two tiers'"
        )
    words = _tokens(text)
    used: set[int] = set()
    sizes = _read_sizes(words, used, text)
    counts, counted = _read_counts(words, used, text)
    found = _find_category(words, counted)
    if found is None:
        raise _unknown_object(text)
    start, end, phrase = found
    category, preset = _CATEGORY_WORDS.get(phrase) or _HINTS[phrase]
    used.update(range(start, end))
    features = dict(preset.get("features", {}))
    feature_words = dict.fromkeys(features, f"({phrase})")
    read, read_words = _read_features(words, used)
    features.update(read)
    feature_words.update(read_words)
    if category in ("shelf",):
        features.pop("shelf", None)
        feature_words.pop("shelf", None)
    variant = preset.get("variant")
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
    return Request(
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
            if phrase in _CATEGORY_WORDS:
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
        hints = [(i, i + 1, w) for i, w in enumerate(words) if w in _HINTS]
        return hints[0] if hints else None

    def rank(match: tuple[int, int, str]) -> tuple[int, int, int]:
        start, end, _ = match
        is_counted = int(any(i in counted for i in range(start, end)))
        return (is_counted, int(_after_preposition(words, start)), start)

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
        if i in used or not _is_number(w):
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
            if _is_number(noun) or noun == ",":
                break
    return counts, counted


def _read_sizes(words: list[str], used: set[int], text: str) -> dict[str, float]:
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
        values = [v * _UNITS[u if u is not None else unit] for v, u in chain]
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
        if _is_number(w):
            value, j = float(w), j + 1
        elif w in ("a", "an", "one") and j + 1 < len(words) and words[j + 1] in _UNITS:
            # "a metre long", "a foot tall"; but "a foot stool" is no size
            if words[j + 1] == "in" or _dimension_after(words, j + 2)[0] is None:
                break
            value, j = 1.0, j + 1
        else:
            break
        unit = None
        if j < len(words) and words[j] in _UNITS and (words[j] != "in" or _inch_reading(words, j)):
            unit, j = words[j], j + 1
        chain.append((value, unit))
        if j < len(words) and words[j] == "by" and j + 1 < len(words) and _is_number(words[j + 1]):
            j += 1
            continue
        break
    if chain and all(u is None for _, u in chain):
        return [], i
    return chain, j


def _inch_reading(words: list[str], j: int) -> bool:
    """Whether "in" after a number means inches (end, punctuation or a dimension follows)."""
    nxt = words[j + 1] if j + 1 < len(words) else None
    return nxt is None or nxt == "," or nxt in _DIMENSIONS or nxt == "by"


def _dimension_after(words: list[str], j: int) -> tuple[str | None, int | None]:
    for k in range(j, min(j + 3, len(words))):
        w = words[k]
        if w in _DIMENSIONS:
            return _DIMENSIONS[w], k
        if w not in ("in", "of", "total", "overall") and w not in _FILLER:
            break
    return None, None


def _dimension_before(words: list[str], i: int) -> tuple[str | None, int | None]:
    for k in range(i - 1, max(i - 5, -1), -1):
        w = words[k]
        if w in _DIMENSIONS:
            # "tall" before a number ("a tall 2 m lamp") reads as a size word, not a label
            if w in ("height", "width", "depth", "length", "diameter", "radius", "size"):
                return _DIMENSIONS[w], k
            return None, None
        if w not in _FILLER and w != ",":
            break
    return None, None


def presets(category: str) -> Mapping[str, tuple[str, Preset]]:
    """The names that map to ``category`` (for documentation and tests)."""
    return {k: v for k, v in _CATEGORY_WORDS.items() if v[0] == category}
