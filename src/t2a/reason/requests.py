"""Reading a person's feedback request ("no panels on the backrest") without a model.

A request is read in two steps. `parse_request` turns the words into edits:
each clause has an operation (*set*, *add* or *remove*) and targets (a part
word with an optional "bottom two"-style selection, label numbers, "all", or
"the rest"). `apply_request` then applies the edits to the current labels,
with a callback that finds each target's labels on the object.

The reading is by keywords and grammar cues, not a phrase table: negations
(no, not, without, remove, take off, leave bare...) make *remove*; "also",
"too", "add", "as well", "plus" and a request that opens with "and" make
*add*; "only", "just", "nothing but" and a plain "put panels on X" make
*set* (the new full set, as in the paper's task 3).
"except", "apart from" and "but" after "everything" invert the clause
before them. Words it cannot place raise `t2a.AssignmentError` with phrasings
that work; nothing is guessed silently.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

from t2a._text import clean_text
from t2a.errors import AssignmentError
from t2a.reason.functions import OBJECTS, PART_WORDS, tokens

__all__ = [
    "Edit",
    "Request",
    "Selection",
    "Target",
    "apply_request",
    "parse_request",
    "suggestions",
]

Op = Literal["set", "add", "remove"]


@dataclass(frozen=True)
class Selection:
    """Which levels of a part: ``count`` levels from the ``end`` ("bottom" or "top"),
    the ``nth`` level (1-based) counted from that end, or, with ``end="middle"``,
    the middle level (the middle two of an even number)."""

    end: Literal["bottom", "top", "middle"]
    count: int = 1
    nth: int | None = None

    def __post_init__(self) -> None:
        if self.count < 1 or (self.nth is not None and self.nth < 1):
            raise AssignmentError(
                f"'{self.end} {self.count if self.nth is None else self.nth}' selects no level: "
                "ask for one level or more ('the bottom two tiers'), or say "
                "'remove all panels' to clear them."
            )

    @property
    def wanted(self) -> int:
        """How many levels the selection asks for (1 for an nth level or the middle)."""
        return self.count if self.nth is None and self.end != "middle" else 1

    def pick(self, levels: list[tuple[int, ...]]) -> list[tuple[int, ...]]:
        """The chosen levels of levels ordered lowest first."""
        if self.end == "middle":
            n = len(levels)
            return levels[(n - 1) // 2 : n // 2 + 1] if n > 2 else []
        ordered = levels if self.end == "bottom" else levels[::-1]
        if self.nth is not None:
            return ordered[self.nth - 1 : self.nth]
        return ordered[: self.count]

    def __str__(self) -> str:
        if self.end == "middle":
            return "the middle one"
        if self.nth is not None:
            return f"level {self.nth} from the {self.end}"
        return f"the {self.end} {self.count}" if self.count > 1 else f"the {self.end} one"


@dataclass(frozen=True)
class Target:
    """What a clause points at.

    Attributes:
        kind: ``"part"`` (a canonical part word), ``"labels"`` (numbers the person
            read off the labeled image), ``"all"`` (every label) or ``"rest"``
            (every label not named elsewhere in the request).
        part: the canonical part word (a key of `t2a.reason.functions.PART_WORDS`).
        labels: the label numbers, for ``kind == "labels"``.
        select: levels of the part ("the bottom two tiers"), or None for all of it.
        text: the words it was read from.
    """

    kind: Literal["part", "labels", "all", "rest"]
    part: str | None = None
    labels: tuple[int, ...] = ()
    select: Selection | None = None
    text: str = ""


@dataclass(frozen=True)
class Edit:
    """One clause: an operation on some targets."""

    op: Op
    targets: tuple[Target, ...]
    text: str


@dataclass(frozen=True)
class Request:
    """A parsed request: its edits in order."""

    text: str
    edits: tuple[Edit, ...]

    def describe(self) -> str:
        """The reading in words: "remove backrest; add labels 3"."""
        parts = []
        for e in self.edits:
            names = []
            for t in e.targets:
                if t.kind == "part" and t.select and t.part == t.select.end:
                    names.append(str(t.select))
                elif t.kind == "part":
                    names.append(f"{t.select} {t.part}" if t.select else str(t.part))
                elif t.kind == "labels":
                    names.append("labels " + ", ".join(map(str, t.labels)))
                else:
                    names.append("everything" if t.kind == "all" else "everything else")
            parts.append(f"{e.op} {' + '.join(names)}")
        return "; ".join(parts)


_NUMBERS = {
    "zero": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "both": 2,
    "couple": 2,
    "pair": 2,
}
_ORDINALS = {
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


def _number(word: str) -> int | None:
    """A count written as a word ("two") or in digits ("10"), else None."""
    if word in _NUMBERS:
        return _NUMBERS[word]
    if word.isdigit() and len(word) < 3:
        return int(word)
    return None


_LOW = {"bottom", "lowest", "lower", "bottommost", "last"}
_MIDDLE = {"middle", "center", "centre", "central", "midlevel"}
#: Position words the reader cannot place on a voxel model (it has no front or left).
_UNPLACEABLE = {"left", "right", "front", "leftmost", "rightmost", "lefthand", "righthand"}
_HIGH = {"top", "highest", "upper", "topmost", "uppermost", "higher"}
_NEGATIONS = {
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
_REMOVAL_VERBS = {"remove", "removing", "delete", "drop", "strip", "take", "rid", "ditch", "scrap"}
_ADDS = {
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
_ONLY = {"only", "just", "solely", "exclusively", "alone", "purely", "merely", "nothing but"}
_UNIVERSAL = {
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
_REST = {"else", "elsewhere", "rest", "other", "remaining", "others"}
_LABEL_WORDS = r"(?:labels?|faces?|regions?|numbers?|nos?|#)"
_LABELS = re.compile(rf"{_LABEL_WORDS}\s*((?:\d+\s*(?:,|and|&|or|\+|/)?\s*)+)")
_DIGITS = re.compile(r"\d+")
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
_STOP = set(_STOP_TEXT.split())
_OBJECT_WORDS = {t for obj in OBJECTS for w in obj.words for t in tokens(w)}
_PREP_BEFORE_TARGET = {"on", "onto", "from", "off", "over", "around", "to"}


def _phrase_table() -> list[tuple[tuple[str, ...], str]]:
    table = [(tuple(tokens(w)), canon) for canon, words in PART_WORDS.items() for w in words]
    table.sort(key=lambda item: -len(item[0]))
    return table


_PART_PHRASES = _phrase_table()

# Clause boundaries; "!" marks an exception ("except ..."), "^" a soft one ("but ..."),
# "," a list item that keeps the operation before it unless it has its own.
_SPLITS: tuple[tuple[re.Pattern[str], str], ...] = (
    (re.compile(r"[.;!?]+"), " | "),
    (re.compile(r"\b(?:except(?: for)?|apart from|other than|save for|aside from)\b"), " |! "),
    (re.compile(r"\bbut\b"), " |^ "),
    (re.compile(r"\b(?:however|though|although|whereas|while|instead)\b"), " | "),
    (re.compile(r",\s*(?=(?:and\s+)?(?:not|no|nothing|none|nowhere|never)\b)"), " | "),
    (re.compile(r"\band(?=\s+(?:not|no|nothing|nowhere)\b)"), " | "),
    (re.compile(r"(?:,\s*|\band\s+)(?=(?:also|plus|add)\b)"), " | "),
    (re.compile(r"(?<=\w)\s+(?=also\b)"), " | "),
    (re.compile(r","), " |, "),
)


def _clauses(text: str) -> list[tuple[str, str]]:
    t = " " + re.sub(r"[|^!]", ".", text.lower()).replace("’", "'").replace("-", " ") + " "
    t = t.replace("'", "")
    t = re.sub(r"\bas well\b", " aswell ", t)
    t = re.sub(r"\bnothing but\b", " only ", t)
    # Idioms whose ordinals count nothing.
    t = re.sub(r"\b(?:on|at) second thoughts?\b|\bfirst of all\b|\bfirst off\b", " ", t)
    t = re.sub(r"\bdo not\b|\bdon t\b", " dont ", t)
    t = re.sub(r"\bnone of\b|\bno more\b", " no ", t)
    for pattern, repl in _SPLITS:
        t = pattern.sub(repl, t)
    out = []
    for piece in t.split("|"):
        mark = ""
        if piece and piece[0] in "!^,":
            mark, piece = piece[0], piece[1:]
        if piece.strip() or mark:
            out.append((mark, piece.strip()))
    return out


def _targets(words: list[str], raw: str) -> tuple[list[Target], set[int]]:
    """Targets in one clause's words, and the word positions they used."""
    used: set[int] = set()
    found: list[tuple[int, Target]] = []
    for m in _LABELS.finditer(raw):
        numbers = tuple(int(n) for n in _DIGITS.findall(m.group(1)))
        found.append((m.start(), Target("labels", labels=numbers, text=m.group(0).strip())))
        for n in numbers:
            used.update(i for i, w in enumerate(words) if w == str(n))
    used.update(i for i, w in enumerate(words) if re.fullmatch(_LABEL_WORDS, w))
    hits: list[tuple[int, int, str]] = []
    taken = [False] * len(words)
    for phrase, canon in _PART_PHRASES:
        n = len(phrase)
        for i in range(len(words) - n + 1):
            if tuple(words[i : i + n]) == phrase and not any(taken[i : i + n]):
                hits.append((i, i + n, canon))
                for j in range(i, i + n):
                    taken[j] = True
    hits.sort()
    # "top"/"bottom" right before another part word select levels of it.
    selectors = {i for i, (s, e, c) in enumerate(hits) if c in ("top", "bottom")}
    consumed: set[int] = set()
    for k, (start, end, canon) in enumerate(hits):
        if k in consumed:
            continue
        if k in selectors and (
            (start > 0 and words[start - 1] == "from")
            or (start > 1 and words[start - 2 : start] == ["from", "the"])
            or words[end : end + 1] == ["of"]
        ):
            used.update(range(start, end))
            continue
        if k in selectors and k + 1 < len(hits):
            gap = words[end : hits[k + 1][0]]
            if all(w in _NUMBERS or w.isdigit() or w in ("the", "most") for w in gap):
                continue
        tail = words[end : end + 2]
        number = _number(tail[0]) if tail else None
        count = 1 if number is None else number
        stop = end + (0 if number is None else 1)
        if (
            k in selectors
            and (stop > end or words[end : end + 1] in (["one"], ["ones"], ["level"]))
            and (k + 1 >= len(hits) or hits[k + 1][0] > stop + 1)
        ):
            # "the top one", "the bottom two": levels of the part named before;
            # resolved by parse_request.
            if words[stop : stop + 1] in (["one"], ["ones"], ["level"]):
                stop += 1
            used.update(range(start, stop))
            side: Literal["bottom", "top"] = "top" if canon == "top" else "bottom"
            found.append(
                (
                    start,
                    Target(
                        "part",
                        part="~" + canon,
                        select=Selection(side, count),
                        text=" ".join(words[start:stop]),
                    ),
                )
            )
            continue
        select, first = _selection(words, start, hits, k)
        used.update(range(first, end))
        text = " ".join(words[first:end])
        found.append((start, Target("part", part=canon, select=select, text=text)))
    found.sort(key=lambda item: item[0])
    return [t for _, t in found], used


def _selection(
    words: list[str], start: int, hits: list[tuple[int, int, str]], k: int
) -> tuple[Selection | None, int]:
    """A "bottom two" / "second from the top" selection around a part word."""
    first = start
    end_word: Literal["bottom", "top", "middle"] | None = None
    count: int | None = None
    nth: int | None = None
    i = start - 1
    while i >= 0 and start - i <= 4:
        w = words[i]
        if w in _LOW:
            end_word = "bottom"
        elif w in _HIGH:
            end_word = "top"
        elif w in _MIDDLE:
            end_word = "middle"
        elif _number(w) is not None:
            count = _number(w)
        elif w in _ORDINALS:
            nth = _ORDINALS[w]
        elif w not in ("the", "most", "very"):
            break
        first = i
        i -= 1
    after = words[hits[k][1] : hits[k][1] + 4]
    if "from" in after and ("top" in after or "bottom" in after):
        end_word = "top" if "top" in after else "bottom"
    if end_word is None and nth is None:
        return None, start
    if end_word is None:
        end_word = "bottom"
    return _levels(end_word, count, nth), first


def _levels(
    end: Literal["bottom", "top", "middle"], count: int | None, nth: int | None
) -> Selection:
    """The selection for an end, a count and an ordinal: "the first two" is a count of
    two from that end, "the second (one)" the second level, "the third two" is refused."""
    if nth is not None and count is not None and count != 1:
        if nth != 1:
            raise AssignmentError(
                f"I cannot tell which levels 'the {nth} {count}' means; say 'the bottom "
                f"{count}', 'the top {count}' or 'the level {nth} from the bottom'"
            )
        return Selection(end, count)
    if nth is not None:
        return Selection(end, 1, nth)
    return Selection(end, 1 if count is None else count)


def _bare_selection(words: list[str]) -> Selection | None:
    """A level named without its part ("but the lowest", "the top two")."""
    end: Literal["bottom", "top", "middle"] | None = None
    count: int | None = None
    nth: int | None = None
    for w in words:
        if end is None and w in _LOW:
            end = "bottom"
        elif end is None and w in _HIGH:
            end = "top"
        elif end is None and w in _MIDDLE:
            end = "middle"
        elif _number(w) is not None:
            count = _number(w)
        elif w in _ORDINALS:
            nth = _ORDINALS[w]
    if end is None:
        return None
    return _levels(end, count, nth)


def _said_as_level(words: list[str]) -> bool:
    """Whether a top or bottom word is used as a noun phrase ("the highest (one)")."""
    return any(
        w in _LOW | _HIGH and i > 0 and words[i - 1] in ("the", "very") for i, w in enumerate(words)
    )


def _unplaceable(words: list[str]) -> list[str]:
    """Position words naming a side ("the left side", "front"), not verbs ("left bare")."""
    odd = []
    for i, w in enumerate(words):
        if w not in _UNPLACEABLE:
            continue
        before = words[i - 1] if i else ""
        after = words[i + 1] if i + 1 < len(words) else ""
        if (
            w in ("left", "right")
            and before not in ("the", "on", "to", "at", "its")
            and after
            not in (
                "side",
                "hand",
                "half",
                "end",
                "one",
            )
        ):
            continue
        odd.append(w)
    return sorted(set(odd))


def _anaphora(target: Target, last_part: str | None) -> Target:
    """Resolve "the top one" to a level of the part named before.

    With no part named before it stays a level of the part word "top" or "bottom":
    the object decides what that is (its top, or the top level of its shelves).
    """
    if target.kind != "part" or not (target.part or "").startswith("~"):
        return target
    end = str(target.part)[1:]
    if last_part is None:
        return Target("part", part=end, select=target.select, text=target.text)
    return Target("part", part=last_part, select=target.select, text=target.text)


def _op(words: list[str]) -> tuple[Op, bool]:
    """The clause's own operation, and whether it had an operation word at all."""
    ws = set(words)
    neg = bool(ws & _NEGATIONS) or ("take" in ws and ws & {"off", "away", "out"} != set())
    only = bool(ws & _ONLY)
    add = bool(ws & _ADDS)
    if only and neg:
        return ("remove" if ws & _REMOVAL_VERBS else "set"), True
    if neg:
        return "remove", True
    if only:
        return "set", True
    if add:
        return "add", True
    return "set", False


def parse_request(text: str) -> Request:
    """Read a feedback request into edits.

    Args:
        text: the person's words ("panels only on the seat, not the backrest").

    Returns:
        the `Request`, with at least one edit.

    Raises:
        AssignmentError: the request is not a string, is empty or is not valid
            text (`t2a._text.clean_text`: control characters and escape sequences
            are read as spaces, bytes that are not UTF-8 refused), asks for zero
            levels, names something after "on",
            "from", "to"... that is no part or label it knows, says what to do
            but not where, uses left/right/front, or has nothing it can read.
            The message suggests phrasings that work.
    """
    if not isinstance(text, str):
        raise AssignmentError(
            "the feedback request must be a string saying what to change; "
            f"got {type(text).__name__}"
        )
    text = clean_text(text, what="feedback request", error=AssignmentError)
    if not text:
        raise AssignmentError(
            "the feedback request is empty; say what to change, for example "
            "'panels only on the seat' or 'no panels on the backrest'"
        )
    edits: list[Edit] = []
    unknown: list[str] = []
    last_part: str | None = None
    prev_op: Op | None = None
    prev_universal = False
    clauses = _clauses(text)
    for k, (mark, clause) in enumerate(clauses):
        words = tokens(clause)
        odd = _unplaceable(words)
        if odd:
            raise AssignmentError(
                f"I cannot tell {', '.join(repr(w) for w in odd)} on the voxel model in "
                f"{text!r}: it has no front, back or sides of its own. Name the labels "
                "you see on the labeled image instead, e.g. 'add labels 3 and 5'."
            )
        targets, used = _targets(words, clause)
        targets = [_anaphora(t, last_part) for t in targets]
        if not targets and last_part is not None:
            level = _bare_selection(words)
            if level is not None:
                targets = [Target("part", part=last_part, select=level, text=str(level))]
        elif not targets and _said_as_level(words):
            # "the uppermost one" with no part before: a level of the part word itself.
            level = _bare_selection(words)
            if level is not None and level.end != "middle":
                targets = [Target("part", part=level.end, select=level, text=str(level))]
        for t in targets:
            if t.kind == "part" and t.part not in ("top", "bottom"):
                last_part = t.part
        universal = not targets and bool(set(words) & _UNIVERSAL)
        rest = bool(set(words) & _REST) and (
            bool(set(words) & _UNIVERSAL) or "the" in words or bool(set(words) & _NEGATIONS)
        )
        op, explicit = _op(words)
        if not explicit and not mark and prev_op is None and words[:1] == ["and"]:
            # "and the legs" as a whole request continues the current design: add.
            op, explicit = "add", True
        if mark == "!" and prev_op is not None:
            op = "set" if prev_op == "remove" else "remove"
        elif mark == "," and not explicit and prev_op is not None:
            op = prev_op
        elif mark == "^" and not explicit and prev_op is not None:
            if prev_universal:
                op = "set" if prev_op == "remove" else "remove"
            else:
                op = "add" if prev_op == "remove" else prev_op
        before = len(unknown)
        for i, w in enumerate(words):
            if (
                w in _PREP_BEFORE_TARGET
                and i + 1 < len(words)
                and not _targets_cover(i, used, words)
            ):
                j = i + 1
                while j < len(words) and words[j] in ("the", "its", "my", "this", "that", "a"):
                    j += 1
                if j < len(words) and j not in used and _content(words[j]):
                    unknown.append(words[j])
        if len(unknown) > before:
            continue
        if rest and not targets:
            targets = [Target("rest", text="everything else")]
        elif universal:
            targets = [Target("all", text="everything")]
        elif not targets and op == "remove" and ("panel" in words or not words):
            targets = [Target("all", text="every panel")]
        if targets:
            edits.append(Edit(op, tuple(targets), clause))
            prev_op = op
            prev_universal = any(t.kind == "all" for t in targets) or bool(set(words) & _UNIVERSAL)
        elif explicit and k + 1 < len(clauses) and clauses[k + 1][0] == ",":
            # "as well, the legs": the operation carries to the list that follows.
            prev_op = op
        elif explicit and op != "remove":
            raise AssignmentError(
                f"I understood that you want to {op} panels in {text!r}, but not where. "
                + suggestions()
            )
    if unknown:
        names = ", ".join(repr(u) for u in dict.fromkeys(unknown))
        raise AssignmentError(
            f"I could not understand {names} in the request {text!r}: it names no part "
            "I know. " + suggestions()
        )
    if not edits:
        raise AssignmentError(f"I could not understand the request {text!r}. " + suggestions())
    return Request(text=text, edits=tuple(edits))


def _targets_cover(i: int, used: set[int], words: list[str]) -> bool:
    """Whether the words after position ``i`` start with a recognised target."""
    j = i + 1
    while j < len(words) and words[j] in ("the", "its", "my", "this", "that", "a"):
        j += 1
    return j in used


def _content(word: str) -> bool:
    """Whether a word could name a target (not filler, not an operation word)."""
    return not (
        word in _STOP
        or word in _OBJECT_WORDS
        or word in _NEGATIONS
        or word in _UNIVERSAL
        or word in _REST
        or word in _ADDS
        or word in _ONLY
        or word in _NUMBERS
        or word in _ORDINALS
        or word in _LOW
        or word in _HIGH
        or word.isdigit()
    )


def suggestions(parts: tuple[str, ...] = ("seat", "backrest")) -> str:
    """Phrasings the offline reader understands, using the object's own part names."""
    a = parts[0] if parts else "seat"
    b = parts[1] if len(parts) > 1 else a
    return (
        f"Try, for example: 'panels only on the {a}', 'no panels on the {b}', "
        f"'also the {b}', 'only the bottom two tiers', 'remove all panels', "
        "or name labels from the labeled image: 'add labels 3 and 5'."
    )


#: Finds a target's labels and says how: ``resolve(target, standing)``. ``standing``
#: is, for a removal that acts on the design as it stands (no *set* or *add* before
#: it in the request), the labels that carry panels now, so that "not the top one"
#: can mean the top one of the panelled levels; None otherwise.
Resolver = Callable[[Target, "set[int] | None"], tuple[set[int], str]]


def apply_request(
    request: Request, current: set[int], every: set[int], resolve: Resolver
) -> tuple[set[int], list[str]]:
    """Apply a parsed request to the current labels.

    The first *set* clause replaces the labels; later *set* clauses and *add*
    clauses add to them; *remove* clauses take away.

    Args:
        request: from `parse_request`.
        current: the labels of the assignment being revised.
        every: every label of the labeled faces.
        resolve: finds a part or label target's labels and says how, or raises
            `t2a.AssignmentError` (see `Resolver`).

    Returns:
        the new labels, and one note per target on how it was read.
    """
    notes: list[str] = []
    resolved: list[tuple[Edit, set[int]]] = []
    positives: set[int] = set()
    standing = True
    for edit in request.edits:
        labels: set[int] = set()
        standing = standing and edit.op == "remove"
        for t in edit.targets:
            if t.kind in ("all", "rest"):
                continue
            got, how = resolve(t, set(current) if standing else None)
            labels |= got
            notes.append(f"{edit.op} {t.text!r}: {how}")
        if edit.op != "remove":
            positives |= labels
        resolved.append((edit, labels))
    result = set(current)
    first_set = True
    for edit, labels in resolved:
        for t in edit.targets:
            if t.kind == "all":
                labels = labels | every
                notes.append(f"{edit.op} everything: all {len(every)} labels")
            elif t.kind == "rest":
                labels = labels | (every - positives)
                notes.append(f"{edit.op} everything else: {len(every - positives)} labels")
        if edit.op == "set":
            result = set(labels) if first_set else result | labels
            first_set = False
        elif edit.op == "add":
            result |= labels
        else:
            result -= labels
    return result & every, notes
